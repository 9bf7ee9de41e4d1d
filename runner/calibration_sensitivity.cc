#include "runner/calibration_sensitivity.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "runner/calibration_driver.h"

namespace demcal::runner {

Sensitivity estimate_sensitivity(const studies::Calibration& calibration, const std::vector<SampledEvaluation>& samples,
                                 const std::vector<double>& best_x) {
  Sensitivity s;
  const std::size_t n = calibration.free.size();
  const std::size_t targets = calibration.targets.size();
  auto scaled = [&](const std::vector<double>& x) {
    Eigen::VectorXd u(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) u[static_cast<Eigen::Index>(i)] = to_scaled(calibration.free[i], x[i]);
    return u;
  };
  const Eigen::VectorXd center = scaled(best_x);
  // Nearest successful evaluations first; enough of them to fit a plane with some redundancy.
  std::vector<std::pair<double, const SampledEvaluation*>> ranked;
  for (const auto& e : samples) {
    if (e.x.size() != n || e.simulated.size() != targets) continue;
    bool ok = true;
    for (double v : e.simulated) ok &= std::isfinite(v);
    if (ok) ranked.emplace_back((scaled(e.x) - center).norm(), &e);
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Nearest first, but no two closer than kMinSpacing of the scaled range: a local optimizer
  // ends with many evaluations a hair apart, and a plane through those fits the run-to-run
  // noise of the simulation (a chaotic contact problem), not its trend.
  constexpr double kMinSpacing = 0.01;
  const std::size_t wanted = std::max<std::size_t>(2 * n + 2, 6);
  std::vector<std::pair<double, const SampledEvaluation*>> picked;
  for (const auto& candidate : ranked) {
    if (picked.size() == wanted) break;
    bool far_enough = true;
    for (const auto& p : picked) {
      far_enough &= (scaled(candidate.second->x) - scaled(p.second->x)).norm() >= kMinSpacing;
    }
    if (far_enough) picked.push_back(candidate);
  }
  ranked = std::move(picked);
  if (ranked.size() < n + 1) {
    s.reason = "needs at least " + std::to_string(n + 1) + " successful evaluations, has " +
               std::to_string(ranked.size());
    return s;
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(ranked.size()), static_cast<Eigen::Index>(n + 1));
  for (std::size_t r = 0; r < ranked.size(); ++r) {
    a(static_cast<Eigen::Index>(r), 0) = 1.0;
    a.row(static_cast<Eigen::Index>(r)).tail(static_cast<Eigen::Index>(n)) = scaled(ranked[r].second->x) - center;
  }
  const auto qr = a.colPivHouseholderQr();
  if (qr.rank() < static_cast<Eigen::Index>(n + 1)) {
    s.reason = "the evaluations near the optimum do not span every parameter (they lie on a line or a point)";
    return s;
  }
  s.available = true;
  s.samples = static_cast<int>(ranked.size());
  for (std::size_t t = 0; t < targets; ++t) {
    Eigen::VectorXd y(static_cast<Eigen::Index>(ranked.size()));
    for (std::size_t r = 0; r < ranked.size(); ++r) y[static_cast<Eigen::Index>(r)] = ranked[r].second->simulated[t];
    const Eigen::VectorXd coef = qr.solve(y);
    const double scale = std::sqrt(calibration.targets[t].residual_weight());
    std::vector<double> slope(n), sig(n);
    for (std::size_t i = 0; i < n; ++i) {
      slope[i] = coef[static_cast<Eigen::Index>(i + 1)];
      sig[i] = slope[i] * scale;
    }
    s.slope.push_back(slope);
    s.in_sigmas.push_back(sig);
  }
  return s;
}

std::string format_sensitivity(const studies::Calibration& calibration, const Sensitivity& s) {
  if (!s.available) return "sensitivity: not available (" + s.reason + ")\n";
  std::string out = "sensitivity near the optimum (from " + std::to_string(s.samples) +
                    " stored evaluations): change of each target over each parameter's range, in sigmas\n";
  // The first column as wide as the longest target (an expression can be long), at least 28.
  int width = 28;
  for (const auto& t : calibration.targets) width = std::max(width, static_cast<int>(t.quantity.size()));
  char buf[64];
  auto cell = [&](const std::string& text) {
    out += "  " + text + std::string(static_cast<std::size_t>(width) - std::min(text.size(), static_cast<std::size_t>(width)), ' ');
  };
  cell("target \\ parameter");
  for (const auto& p : calibration.free) {
    std::snprintf(buf, sizeof buf, " %16s", p.name.c_str());
    out += buf;
  }
  out += "\n";
  for (std::size_t t = 0; t < calibration.targets.size(); ++t) {
    cell(calibration.targets[t].quantity);
    for (std::size_t i = 0; i < calibration.free.size(); ++i) {
      std::snprintf(buf, sizeof buf, " %16.3g", s.in_sigmas[t][i]);
      out += buf;
    }
    out += "\n";
  }
  out += "  (|value| >> 1: the target pins the parameter down; near 0: it says nothing about it)\n";
  return out;
}

}  // namespace demcal::runner
