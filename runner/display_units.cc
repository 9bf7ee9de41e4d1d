#include "runner/display_units.h"

#include <cmath>
#include <initializer_list>
#include <utility>

namespace demcal::runner {
namespace {

// The largest step of `steps` (factor, name; smallest unit first) in which max_abs reads at least
// `least`, so that the shown values are >= least where they can be; the smallest when all are below.
DisplayUnit pick(std::initializer_list<std::pair<double, const char*>> steps, double max_abs, double least = 1.0) {
  DisplayUnit chosen{steps.begin()->first, steps.begin()->second};
  if (!(max_abs > 0) || !std::isfinite(max_abs)) {
    for (const auto& [factor, name] : steps) {
      if (factor == 1.0) return {factor, name};
    }
    return chosen;
  }
  for (const auto& [factor, name] : steps) {
    if (max_abs * factor >= least * (1 - 1e-12)) chosen = {factor, name};
  }
  return chosen;
}

}  // namespace

DisplayUnit display_unit(const std::string& si_unit, double max_abs) {
  // Lengths from 0.1 of a unit: depths of cut and strokes read 0.1-0.4 mm, as machinists give them.
  if (si_unit == "m") return pick({{1e6, "um"}, {1e3, "mm"}, {1.0, "m"}}, max_abs, 0.1);
  if (si_unit == "s") return pick({{1e9, "ns"}, {1e6, "us"}, {1e3, "ms"}, {1.0, "s"}}, max_abs);
  if (si_unit == "Pa") return pick({{1.0, "Pa"}, {1e-3, "kPa"}, {1e-6, "MPa"}, {1e-9, "GPa"}}, max_abs);
  if (si_unit == "J") return pick({{1e6, "uJ"}, {1e3, "mJ"}, {1.0, "J"}}, max_abs);
  if (si_unit == "N") return pick({{1.0, "N"}, {1e-3, "kN"}}, max_abs);
  if (si_unit == "N/m") return {1e-3, "N/mm"};  // forces per width of cut: N/mm, as cutting data are given
  return {1.0, si_unit};
}

}  // namespace demcal::runner
