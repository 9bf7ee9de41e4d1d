// The parameters' uncertainty from stored evaluations (issue 20), against the closed form of a
// linear model: for sim = J x with Gaussian errors sigma_t, the least-squares estimate has the
// covariance (J^T W J)^-1, W = diag(1 / sigma_t^2).
#include "runner/calibration_uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace demcal::runner {
namespace {

studies::Target target(const std::string& quantity, double sigma) {
  studies::Target t;
  t.quantity = quantity;
  t.sigma = sigma;
  return t;
}

// Evaluations on a 3 x 3 grid around `best` of the linear model `j` (targets x parameters),
// in x, or in ln x for the parameters `logs` marks.
std::vector<SampledEvaluation> linear_samples(const Eigen::MatrixXd& j, const std::vector<double>& best,
                                              const std::vector<double>& step, std::vector<bool> logs = {false, false}) {
  std::vector<SampledEvaluation> out;
  for (int a = -1; a <= 1; ++a) {
    for (int b = -1; b <= 1; ++b) {
      SampledEvaluation e;
      e.x = {best[0] + a * step[0], best[1] + b * step[1]};
      const Eigen::Vector2d x(logs[0] ? std::log(e.x[0]) : e.x[0], logs[1] ? std::log(e.x[1]) : e.x[1]);
      const Eigen::VectorXd sim = j * x;
      for (Eigen::Index t = 0; t < sim.size(); ++t) e.simulated.push_back(sim[t]);
      out.push_back(e);
    }
  }
  return out;
}

TEST(CalibrationUncertainty, ALinearModelGivesTheGaussNewtonCovarianceInDeclaredUnits) {
  studies::Calibration c;
  c.free = {{"rod_modulus", 1e10, 2e11, 5e10, studies::Scale::Linear}, {"max_strain", 0.05, 0.5, 0.16, studies::Scale::Log}};
  c.targets = {target("a", 2.0), target("b", 0.5), target("c", 1.0)};
  Eigen::MatrixXd j(3, 2);
  j << 1e-10, 3.0, 2e-10, -1.0, 0.5e-10, 10.0;
  const std::vector<double> best{6e10, 0.16};
  // The model is linear in ln(max_strain), as the log-scaled variable is, so the fitted plane
  // is exact; at the best point d sim / d max_strain = J[:, 1] / 0.16.
  const auto samples = linear_samples(j, best, {2e9, 0.004}, {false, true});
  const Sensitivity s = estimate_sensitivity(c, samples, best);
  ASSERT_TRUE(s.available) << s.reason;
  const ParameterUncertainty u = estimate_uncertainty(c, s, best);
  ASSERT_TRUE(u.available) << u.reason;
  // The closed form in declared units.
  Eigen::MatrixXd jx = j;
  jx.col(1) /= best[1];
  const Eigen::Vector3d w(1 / 4.0, 1 / 0.25, 1.0);
  const Eigen::Matrix2d cov = (jx.transpose() * w.asDiagonal() * jx).inverse();
  EXPECT_NEAR(u.sigma[0] / std::sqrt(cov(0, 0)), 1.0, 1e-9);
  EXPECT_NEAR(u.sigma[1] / std::sqrt(cov(1, 1)), 1.0, 1e-9);
  EXPECT_NEAR(u.correlation[0][1], cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)), 1e-9);
  EXPECT_EQ(u.correlation[0][0], 1.0);
  EXPECT_NEAR(u.correlation[1][0], u.correlation[0][1], 1e-12);
}

TEST(CalibrationUncertainty, OneTargetForTwoParametersNamesTheCombinationItLeavesFree) {
  studies::Calibration c;
  c.free = {{"p", 0, 1, 0.5, studies::Scale::Linear}, {"q", 0, 1, 0.5, studies::Scale::Linear}};
  c.targets = {target("a", 0.1)};
  Eigen::MatrixXd j(1, 2);
  j << 1.0, 1.0;  // only p + q is measured; p - q is free
  const auto samples = linear_samples(j, {0.5, 0.5}, {0.05, 0.05});
  const ParameterUncertainty u = estimate_uncertainty(c, estimate_sensitivity(c, samples, {0.5, 0.5}), {0.5, 0.5});
  ASSERT_FALSE(u.available);
  EXPECT_NE(u.reason.find("u(p)"), std::string::npos) << u.reason;
  EXPECT_NE(u.reason.find("u(q)"), std::string::npos) << u.reason;
  EXPECT_NE(u.reason.find("do not pin every parameter down"), std::string::npos) << u.reason;
}

}  // namespace
}  // namespace demcal::runner
