#include "solver/row_balance.h"

#include <algorithm>
#include <cmath>

namespace demcal::solver {

double busy_seconds(double wall, double cpu, double waited) {
  if (!(wall > 0)) return 0;
  const double on_core = std::clamp(cpu, 0.0, wall);  // two clocks: the CPU one may read a little over
  return on_core * (1 - std::clamp(waited, 0.0, wall) / wall);
}

void balance_shares(std::span<double> shares, std::span<const double> busy) {
  const std::size_t threads = shares.size();
  if (threads < 2 || busy.size() != threads) return;
  double speeds = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    if (!(busy[t] > 0) || !std::isfinite(busy[t]) || !(shares[t] > 0)) return;
    speeds += shares[t] / busy[t];
  }
  // Halfway to equal times (each share's own speed, so in place).
  for (std::size_t t = 0; t < threads; ++t) {
    const double even = (shares[t] / busy[t]) / speeds;
    shares[t] += 0.5 * (even - shares[t]);
  }
  // The floor, taken from the others in proportion to what they hold above it (they hold at
  // least what it takes: the floors sum to a quarter).
  const double floor = 0.25 / static_cast<double>(threads);
  double deficit = 0, above = 0;
  for (const double s : shares) (s < floor ? deficit : above) += s < floor ? floor - s : s - floor;
  if (deficit > 0) {
    for (double& s : shares) s = s < floor ? floor : s - deficit * (s - floor) / above;
  }
  double sum = 0;  // one, but for what many deals' rounding would add up to
  for (const double s : shares) sum += s;
  for (double& s : shares) s /= sum;
}

}  // namespace demcal::solver
