#include "runner/preset_ranges.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace demcal::runner {
namespace {

// The boundary between `inside` (passes) and `outside` (refused), from the inside.
double boundary(double inside, double outside, bool geometric, const std::function<bool(double)>& passes) {
  for (int k = 0; k < 60; ++k) {
    const double mid = geometric ? std::sqrt(inside * outside) : 0.5 * (inside + outside);
    (passes(mid) ? inside : outside) = mid;
    if (std::abs(outside - inside) <= 1e-9 * std::max(std::abs(inside), std::abs(outside))) break;
  }
  return inside;
}

}  // namespace

std::vector<ImpliedRange> implied_ranges(const solver::Scenario& scenario, const std::string& preset) {
  std::vector<ImpliedRange> out;
  const auto resolved = solver::resolve_parameters(scenario, preset, {});
  if (!resolved.ok()) return out;
  const solver::ParameterSet& base = resolved.value();
  if (scenario.check(base)) return out;  // the preset itself is refused: nothing to say around it
  for (const solver::ParamSpec& spec : scenario.parameters()) {
    if (spec.kind != solver::ParamKind::kReal) continue;
    const double v0 = std::get<double>(base.at(spec.name));
    const auto passes = [&](double v) {
      solver::ParameterSet set = base;
      set[spec.name] = v;
      return !scenario.check(set).has_value();
    };
    const bool geometric = spec.min > 0 && spec.max / spec.min > 100 && v0 > 0;
    // From the preset's value towards each end: 64 samples, so that a refused stretch inside
    // (a notch_depth above 0 but below a sphere's diameter) is found and the end is not taken
    // for the boundary, then bisection between the last sample that passes and the first that
    // does not.
    const auto towards = [&](double end) {
      double inside = v0;
      for (int k = 1; k <= 64; ++k) {
        const double t = k / 64.0;
        const double v = k == 64 ? end : geometric ? v0 * std::pow(end / v0, t) : v0 + (end - v0) * t;
        if (!passes(v)) return boundary(inside, v, geometric, passes);
        inside = v;
      }
      return end;
    };
    const double low = towards(spec.min), high = towards(spec.max);
    if (low != spec.min || high != spec.max) out.push_back({spec.name, low, high});
  }
  return out;
}

}  // namespace demcal::runner
