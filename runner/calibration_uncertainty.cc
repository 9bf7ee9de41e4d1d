#include "runner/calibration_uncertainty.h"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

#include "runner/command_support.h"

namespace demcal::runner {

ParameterUncertainty estimate_uncertainty(const studies::Calibration& calibration, const Sensitivity& sensitivity,
                                          const std::vector<double>& best_x, const std::vector<double>& target_noise) {
  ParameterUncertainty u;
  if (!sensitivity.available) {
    u.reason = "no local slopes: " + sensitivity.reason;
    return u;
  }
  const auto n = static_cast<Eigen::Index>(calibration.free.size());
  const auto targets = static_cast<Eigen::Index>(sensitivity.in_sigmas.size());
  Eigen::MatrixXd g(targets, n);
  for (Eigen::Index t = 0; t < targets; ++t) {
    // in_sigmas is slope / sigma; with the noise, slope / sqrt(sigma^2 + noise^2).
    double widen = 1.0;
    const auto ti = static_cast<std::size_t>(t);
    if (ti < target_noise.size() && std::isfinite(target_noise[ti]) && ti < calibration.targets.size()) {
      const double w = calibration.targets[ti].residual_weight();  // 1 / sigma^2
      widen = 1.0 / std::sqrt(1.0 + w * target_noise[ti] * target_noise[ti]);
    }
    for (Eigen::Index i = 0; i < n; ++i) g(t, i) = widen * sensitivity.in_sigmas[ti][static_cast<std::size_t>(i)];
  }
  const Eigen::MatrixXd fisher = g.transpose() * g;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(fisher);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  // A direction the targets move by less than 1e-6 sigma over the whole box is not pinned
  // down: its variance would be a number from round-off.
  if (!(lambda[n - 1] > 0) || lambda[0] < 1e-12 * std::max(1.0, lambda[n - 1])) {
    const Eigen::VectorXd free = eigen.eigenvectors().col(0);
    std::string combination;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (std::abs(free[i]) < 0.05) continue;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%.2f u(%s)", combination.empty() ? "" : " + ", free[i],
                    calibration.free[static_cast<std::size_t>(i)].name.c_str());
      combination += buf;
    }
    u.reason = "the targets do not pin every parameter down: they hardly change along " + combination +
               " (u: the parameter scaled to its box); add a target that depends on it, or fix one parameter";
    return u;
  }
  const Eigen::MatrixXd covariance = eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  u.available = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    const studies::FreeParameter& p = calibration.free[static_cast<std::size_t>(i)];
    const double dx_du = p.scale == studies::Scale::Log ? best_x[static_cast<std::size_t>(i)] * std::log(p.max / p.min)
                                                        : p.max - p.min;
    u.sigma.push_back(std::sqrt(covariance(i, i)) * dx_du);
    std::vector<double> row;
    for (Eigen::Index j = 0; j < n; ++j) row.push_back(covariance(i, j) / std::sqrt(covariance(i, i) * covariance(j, j)));
    u.correlation.push_back(std::move(row));
  }
  return u;
}

std::string format_uncertainty(const studies::Calibration& calibration, const ParameterUncertainty& u,
                               const std::vector<double>& best_x) {
  std::string out;
  if (!u.available) return "parameter uncertainty: not available: " + u.reason + "\n";
  out += "parameter uncertainty at the best point (1 sigma, linearised from the stored evaluations):\n";
  for (std::size_t i = 0; i < calibration.free.size(); ++i) {
    out += "  " + calibration.free[i].name + " = " + number_text(best_x[i], Digits::shown) + " +- " +
           number_text(u.sigma[i], Digits::shown) + " (" +
           number_text(100 * u.sigma[i] / std::abs(best_x[i]), Digits::shown) + " %)\n";
  }
  if (calibration.free.size() > 1) {
    out += "  correlation:\n";
    char buf[64];
    for (std::size_t i = 0; i < calibration.free.size(); ++i) {
      std::snprintf(buf, sizeof buf, "    %-20s", calibration.free[i].name.c_str());
      out += buf;
      for (double r : u.correlation[i]) {
        std::snprintf(buf, sizeof buf, " %6.3f", r);
        out += buf;
      }
      out += "\n";
    }
  }
  return out;
}

}  // namespace demcal::runner
