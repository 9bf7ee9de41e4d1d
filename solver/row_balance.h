#pragma once
// The threads' shares of the rows by their measured speed (SimulationOptions::balance_threads).
// partition_rows gives each thread a contiguous block of rows holding its share of the work
// units (a rod, a listed pair, 1.5 per particle: simulation_threads.cc). Equal shares balance
// the threads only when every unit costs the same on every core: a core that the host slows,
// rows whose units cost more (a chip's contacts, the cut surface), or a thread that owns the
// mesh pass's particles leave the others waiting at every meeting. Here each thread's speed is
// measured as its share over the seconds it spent on its rows (waits excluded), and the shares
// move towards those that would have made the seconds equal.
#include <span>
#include <vector>

namespace demcal::solver {

struct RowBalance {
  // Steps between two balances: the seconds are summed over this many steps, and a balance
  // (a barrier and a new partition, O(rods + pairs)) costs about one step.
  static constexpr unsigned kInterval = 512;
  // Each move goes this part of the way to the measured balance, so that one interval's noise
  // (a step the host preempted) does not swing the rows back and forth.
  static constexpr double kStep = 0.5;
  // No thread's share goes below this part of an equal share: it keeps some rows, so that its
  // speed stays measured.
  static constexpr double kFloor = 0.2;
};

// The next shares from the current ones (summing to 1) and each thread's seconds on its rows
// over the same interval. A thread's speed is share / seconds; the balanced shares are the
// speeds normalised to 1 (equal seconds had each thread done its balanced share at its
// measured speed); the result moves kStep of the way there, raises any share below
// kFloor / threads to it, and is scaled to sum to 1. Unchanged when any seconds are not positive.
[[nodiscard]] std::vector<double> balanced_shares(std::span<const double> shares, std::span<const double> seconds);

}  // namespace demcal::solver
