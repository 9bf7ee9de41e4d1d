#include "solver/row_balance.h"

#include <algorithm>
#include <cstddef>

namespace demcal::solver {

std::vector<double> balanced_shares(std::span<const double> shares, std::span<const double> seconds) {
  std::vector<double> next(shares.begin(), shares.end());
  const std::size_t n = shares.size();
  if (n < 2 || seconds.size() != n) return next;
  double speed_sum = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (!(seconds[t] > 0) || !(shares[t] > 0)) return next;
    speed_sum += shares[t] / seconds[t];
  }
  const double floor = RowBalance::kFloor / static_cast<double>(n);
  double sum = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const double balanced = shares[t] / seconds[t] / speed_sum;
    next[t] = std::max(floor, shares[t] + RowBalance::kStep * (balanced - shares[t]));
    sum += next[t];
  }
  for (double& s : next) s /= sum;
  return next;
}

}  // namespace demcal::solver
