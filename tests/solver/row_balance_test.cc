// The threads' shares by measured speed (solver/row_balance.h): a fixed point where the shares
// are proportional to the speeds, so that every thread spends the same seconds.
#include "solver/row_balance.h"

#include <gtest/gtest.h>

#include <vector>

namespace demcal::solver {
namespace {

// The seconds each thread would spend on its share at the given speeds (work per second).
std::vector<double> seconds_at(const std::vector<double>& shares, const std::vector<double>& speeds) {
  std::vector<double> s(shares.size());
  for (std::size_t t = 0; t < shares.size(); ++t) s[t] = shares[t] / speeds[t];
  return s;
}

TEST(RowBalance, EqualSecondsLeaveTheSharesAsTheyAre) {
  const std::vector<double> shares{0.3, 0.7};
  const std::vector<double> next = balanced_shares(shares, std::vector<double>{0.02, 0.02});
  EXPECT_NEAR(next[0], 0.3, 1e-15);
  EXPECT_NEAR(next[1], 0.7, 1e-15);
}

TEST(RowBalance, ACoreAtHalfSpeedEndsWithAThirdOfTheWork) {
  // Speeds 2 : 1: the balance where both spend the same seconds is 2/3 : 1/3. Each move goes
  // halfway, so the error halves every interval.
  std::vector<double> shares{0.5, 0.5};
  const std::vector<double> speeds{2.0, 1.0};
  double error = 1.0 / 6.0;  // |0.5 - 2/3|
  for (int k = 0; k < 20; ++k) {
    shares = balanced_shares(shares, seconds_at(shares, speeds));
    const double now = std::abs(shares[0] - 2.0 / 3.0);
    EXPECT_LE(now, 0.5 * error + 1e-15) << "interval " << k;
    error = now;
    EXPECT_NEAR(shares[0] + shares[1], 1.0, 1e-15);
  }
  EXPECT_NEAR(shares[0], 2.0 / 3.0, 1e-6);
  const std::vector<double> s = seconds_at(shares, speeds);
  EXPECT_NEAR(s[0], s[1], 1e-6 * s[0]);
}

TEST(RowBalance, ThreeThreadsGoToSharesInProportionToTheirSpeeds) {
  std::vector<double> shares{1.0 / 3, 1.0 / 3, 1.0 / 3};
  const std::vector<double> speeds{1.0, 3.0, 2.0};
  for (int k = 0; k < 40; ++k) shares = balanced_shares(shares, seconds_at(shares, speeds));
  EXPECT_NEAR(shares[0], 1.0 / 6, 1e-9);
  EXPECT_NEAR(shares[1], 3.0 / 6, 1e-9);
  EXPECT_NEAR(shares[2], 2.0 / 6, 1e-9);
}

TEST(RowBalance, AStalledCoreKeepsTheFloorShare) {
  // A core at a hundredth of the other's speed would get under 1 % of the rows; it keeps
  // about kFloor of an equal share, so that its speed is still measured.
  std::vector<double> shares{0.5, 0.5};
  const std::vector<double> speeds{1.0, 0.01};
  for (int k = 0; k < 40; ++k) shares = balanced_shares(shares, seconds_at(shares, speeds));
  EXPECT_GT(shares[1], 0.9 * RowBalance::kFloor / 2);
  EXPECT_LT(shares[1], 1.1 * RowBalance::kFloor / 2);
  EXPECT_NEAR(shares[0] + shares[1], 1.0, 1e-15);
}

TEST(RowBalance, NoMeasurementMeansNoMove) {
  const std::vector<double> shares{0.4, 0.6};
  EXPECT_EQ(balanced_shares(shares, std::vector<double>{0.0, 0.01}), shares);
  EXPECT_EQ(balanced_shares(shares, std::vector<double>{0.01, -1.0}), shares);
  EXPECT_EQ(balanced_shares(shares, std::vector<double>{0.01}), shares);
  EXPECT_EQ(balanced_shares(std::vector<double>{1.0}, std::vector<double>{0.5}), std::vector<double>{1.0});
}

}  // namespace
}  // namespace demcal::solver
