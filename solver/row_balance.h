#pragma once
// How the threads' rows are dealt out. Each thread owns one contiguous block of rows
// (simulation_threads.cc); the blocks split the run's work model (a rod or listed pair one
// unit, a particle's drift and kick 1.5) by each thread's share of it. With equal shares a run
// is bit-identical for a given thread count. The measured balance moves the shares towards
// equal busy times, from what each thread measured over a window of steps (busy_seconds), so
// that the thread whose rows hold what the model does not count (a chip's
// contacts, the mesh pass, lines shared with the other core) or whose core the host slows gets
// fewer rows. Results then depend on the timing, at round-off: the partition decides the order
// of a few sums (halos, the threads' energy terms).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace demcal::solver {

// A thread's busy seconds in a window of `wall` seconds in which it ran `cpu` seconds on a
// core (its thread CPU clock) and spent `waited` seconds (wall) at barriers and flags: its CPU
// time less the waits' share of it, cpu (1 - waited / wall), taking the time it was off its
// core as spread evenly over work and waits. Without it a thread that the host or another
// process takes off its core for milliseconds at a time (far longer than a step) reads as a
// slow one, and fewer rows do not help such a thread: the threads meet every step, so both
// progress only while it runs, and the other then has more rows to do (measured at stop 28,
// docs/scaling.md: 0.62 of fixed rows on the block). A thread that is on its core throughout
// gets wall - waited. 0 for an empty window.
[[nodiscard]] double busy_seconds(double wall, double cpu, double waited);

// The shares, in place, after a window in which thread t, holding shares[t] of the work, was
// busy busy[t] seconds: halfway from the present shares to those that would have made every thread's busy
// time equal (share / busy is a thread's speed in shares per second; equal times need shares
// proportional to the speeds). Halfway, because a share is measured on the rows a thread held
// and the rows it gets next may cost more or less per unit: a full step can swing, half a step
// converges geometrically where the cost per unit is smooth. No thread falls below a quarter of
// an equal share (a thread stalled by the host in one window must not lose its rows for
// good). Unchanged when any busy time is not positive and finite (a window too short to time).
void balance_shares(std::span<double> shares, std::span<const double> busy);

// The first row of each thread: rows[t] for t in [0, threads], rows[0] = 0, rows[threads] = n,
// with thread t's rows [rows[t], rows[t+1]) holding about shares[t] of work(n), where work(i)
// is the work of rows [0, i) (non-decreasing). Empty shares: equal ones, each boundary at
// total * t / threads exactly (the split of every run before the measured balance).
template <class Work>
void split_rows(std::size_t n, int threads, std::span<const double> shares, Work&& work, std::vector<std::uint32_t>& rows) {
  const double total = work(n);
  rows.assign(static_cast<std::size_t>(threads) + 1, 0);
  std::size_t i = 0;
  double before = 0;  // the shares of threads [0, t)
  for (int t = 1; t < threads; ++t) {
    double target = total * t / threads;
    if (!shares.empty()) before += shares[static_cast<std::size_t>(t) - 1], target = total * before;
    while (i < n && work(i) < target) ++i;
    rows[static_cast<std::size_t>(t)] = static_cast<std::uint32_t>(i);
  }
  rows[static_cast<std::size_t>(threads)] = static_cast<std::uint32_t>(n);
}

}  // namespace demcal::solver
