// The threads' share of a run: the contiguous block of rows each thread owns, the halo beyond it
// that its contacts and rods scatter into, the rows whose rods reach a higher thread's and those
// that gather late, and the folds of the threads' sums in thread order (which is what keeps a
// run bit-identical for a given thread count, as long as the rows are dealt by the work model
// and not by measurement: row_balance.h). The meeting primitives are in thread_team.h.
#include <algorithm>
#include <cstdint>
#include <memory>

#include "solver/row_balance.h"
#include "solver/simulation.h"
#include "solver/thread_team.h"

namespace demcal::solver {

void Simulation::size_thread_scratch() {
  scratch_.assign(static_cast<std::size_t>(threads_), ThreadScratch{});
  ready_ = std::make_unique<ReadyFlag[]>(static_cast<std::size_t>(threads_));
  // The measured balance starts from equal shares, and its first window from here.
  row_shares_.clear();
  if (options_.row_balance == RowBalance::kMeasured && threads_ > 1) {
    row_shares_.assign(static_cast<std::size_t>(threads_), 1.0 / threads_);
  }
  balance_busy_.assign(row_shares_.size(), 0.0);
  balance_window_steps_ = 0;
  for (auto& s : scratch_) {
    for (auto* v : {&s.fx, &s.fy, &s.fz, &s.tx, &s.ty, &s.tz, &s.q}) v->assign(p_.size(), 0.0);
  }
}

void Simulation::partition_rows() {
  // Each thread's share of the work (equal ones, or the measured balance's: row_balance.h),
  // as contiguous row blocks: a rod or a listed pair is one unit, and a particle's drift and
  // kick (positions, velocities, spins, the rods' mirrors) 1.5 more. Measured on the paper cutting slice (perf, one thread): 0.85 samples per
  // particle in drift and kick against 0.59 per rod in the rod kernel and its gather. Without
  // the particle term, the thread whose rows hold the chip and the cut surface (fewer rods per
  // particle) drifted twice the other's particles and the other waited for it at every step.
  constexpr double kParticleWork = 1.5;
  const std::size_t n = p_.size();
  const auto work = [&](std::size_t i) {
    return static_cast<double>(rods_.row_start[i] + nl_.row_start[i]) + kParticleWork * static_cast<double>(i);
  };
  split_rows(n, threads_, row_shares_, work, rows_);
  // The halos start clear: contact_pass clears only the range it scattered into.
  for (ThreadScratch& s : scratch_) {
    for (auto* v : {&s.fx, &s.fy, &s.fz, &s.tx, &s.ty, &s.tz, &s.q}) std::fill(v->begin(), v->end(), 0.0);
    s.halo_dirty = false;
  }
  halo_end_.assign(static_cast<std::size_t>(threads_), 0);
  for (int t = 0; t < threads_; ++t) {
    const std::uint32_t end = rows_[static_cast<std::size_t>(t) + 1];
    std::uint32_t top = end;
    for (std::uint32_t a = rows_[static_cast<std::size_t>(t)]; a < end; ++a) {
      for (std::uint32_t r = rods_.row_start[a]; r < rods_.row_start[a + 1]; ++r) top = std::max(top, rods_.second[r] + 1);
      for (std::uint32_t s = nl_.row_start[a]; s < nl_.row_start[a + 1]; ++s) top = std::max(top, nl_.second[s] + 1);
    }
    halo_end_[static_cast<std::size_t>(t)] = top;
  }
  // The rows whose rods reach past the thread's rows (into a higher thread's) and the rows
  // that wait for a lower thread's rods (solver/simulation.h, late_gather_end_).
  boundary_start_.assign(static_cast<std::size_t>(threads_), 0);
  late_gather_end_.assign(static_cast<std::size_t>(threads_), 0);
  for (int t = 0; t < threads_; ++t) {
    const std::uint32_t a = rows_[static_cast<std::size_t>(t)], b = rows_[static_cast<std::size_t>(t) + 1];
    std::uint32_t first_leaving = b;
    for (std::uint32_t i = a; i < b && first_leaving == b; ++i) {
      for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
        if (rods_.second[r] >= b) {
          first_leaving = i;
          break;
        }
      }
    }
    boundary_start_[static_cast<std::size_t>(t)] = first_leaving;
    std::uint32_t late = a;
    for (std::uint32_t i = a; i < b; ++i) {
      for (std::uint32_t k = incoming_start_[i]; k < incoming_start_[i + 1]; ++k) {
        if (rod_first_[incoming_rod_[k]] < a) late = i + 1;
      }
    }
    late_gather_end_[static_cast<std::size_t>(t)] = late;
  }
  // Where each thread turns to its boundary rods: halfway through its other rods.
  boundary_turn_.assign(static_cast<std::size_t>(threads_), 0);
  for (int t = 0; t < threads_; ++t) {
    const std::uint32_t a = rows_[static_cast<std::size_t>(t)], boundary = boundary_start_[static_cast<std::size_t>(t)];
    const std::uint32_t half = rods_.row_start[a] + (rods_.row_start[boundary] - rods_.row_start[a]) / 2;
    std::uint32_t turn = a;
    while (turn < boundary && rods_.row_start[turn] < half) ++turn;
    boundary_turn_[static_cast<std::size_t>(t)] = turn;
  }
  size_rod_rings();
  // Listed pairs across the rows make the contact pass write into halos, which costs the time
  // loop two barriers per step (verlet_steps); a bonded solid, as a rule, has none.
  crossing_pairs_ = 0;
  for (int t = 0; t < threads_; ++t) {
    const std::uint32_t a = rows_[static_cast<std::size_t>(t)], b = rows_[static_cast<std::size_t>(t) + 1];
    for (std::uint32_t k = nl_.row_start[a]; k < nl_.row_start[b]; ++k) crossing_pairs_ += nl_.second[k] >= b ? 1 : 0;
  }
}

void Simulation::deal_rows_by_measurement() {
  for (std::size_t t = 0; t < scratch_.size(); ++t) balance_busy_[t] = scratch_[t].busy;
  balance_shares(row_shares_, balance_busy_);
  flush_heat_halos();  // before the rows move
  partition_rows();
  ++balance_deals_;
}

void Simulation::reduce_halo(int t) {
  // Thread t adds, in thread order, what the lower threads scattered into its rows.
  const std::uint32_t a = rows_[static_cast<std::size_t>(t)], b = rows_[static_cast<std::size_t>(t) + 1];
  Particles& p = p_;
  for (int u = 0; u < t; ++u) {
    const ThreadScratch& s = scratch_[static_cast<std::size_t>(u)];
    if (!s.halo_dirty) continue;
    const std::uint32_t lo = std::max(a, rows_[static_cast<std::size_t>(u) + 1]);
    const std::uint32_t hi = std::min(b, halo_end_[static_cast<std::size_t>(u)]);
    for (std::uint32_t k = lo; k < hi; ++k) {
      p.fx[k] += s.fx[k], p.fy[k] += s.fy[k], p.fz[k] += s.fz[k];
      p.tx[k] += s.tx[k], p.ty[k] += s.ty[k], p.tz[k] += s.tz[k];
    }
  }
}

void Simulation::flush_heat_halos() {
  // The heat that the threads booked on other threads' rows, into the pending heat, in
  // thread order; only where no thread is running (the heat is read at heat steps, by
  // energy() and by checkpoints, all after this), and before the rows move.
  for (std::size_t u = 0; u < scratch_.size(); ++u) {
    ThreadScratch& s = scratch_[u];
    if (!s.heat_halo_dirty) continue;
    for (std::uint32_t k = rows_[u + 1]; k < halo_end_[u]; ++k) heat_pending_[k] += s.q[k], s.q[k] = 0;
    s.heat_halo_dirty = false;
  }
}

void Simulation::announce_and_wait_for_lower(int t, std::atomic<std::uint64_t> ReadyFlag::*counter, double* tally) {
  const std::uint64_t mine = (ready_[static_cast<std::size_t>(t)].*counter).fetch_add(1, std::memory_order_release) + 1;
  for (int u = 0; u < t; ++u) wait_for_count(ready_[static_cast<std::size_t>(u)].*counter, mine, tally);
}

void Simulation::wait_for_drifts(int t) {
  const std::uint64_t drifts = ready_[static_cast<std::size_t>(t)].drifts.load(std::memory_order_relaxed);
  for (int u = 0; u < threads_; ++u) {
    if (u != t) wait_for_count(ready_[static_cast<std::size_t>(u)].drifts, drifts, wait_tally(t));
  }
}

void Simulation::fold_thread_sums(int slot) {
  // The step's energy terms from the threads' force passes, in thread order.
  for (const ThreadScratch& t : scratch_) {
    const StepSums& s = t.step[slot];
    plastic_ += s.plastic, viscous_ += s.viscous, friction_ += s.friction, broken_energy_ += s.broken;
    heat_generated_ += s.heat;
    if (s.broken_count > 0) {
      rods_.broken_count += s.broken_count;
      rebuild_requested_ = true;  // the broken pairs must enter the contact search
    }
  }
}

void Simulation::fold_external_power(int slot) {
  // The trapezoid of the power over the last step, from the threads' shares in thread order.
  double power = 0;
  for (const ThreadScratch& s : scratch_) power += s.step[slot].external_power;
  external_ += 0.5 * dt_ * (external_power_ + power);
  external_power_ = power;
}

void Simulation::size_rod_rings() {
  // A thread's middle rows [late, boundary): no other thread reads their rods, and each of
  // their chunks is gathered right after it (rod_pass). The rows before them go to rod_force_
  // because the late gather reads them last; the boundary rows because a higher thread does.
  // No ring with beam bonds, whose pass reads rod_force_ after the gather.
  for (int t = 0; t < threads_; ++t) {
    ThreadScratch& s = scratch_[static_cast<std::size_t>(t)];
    s.rod_view = RodForceView{rod_force_.data(), nullptr, 0, 0, 0};
    const std::uint32_t late = late_gather_end_[static_cast<std::size_t>(t)];
    const std::uint32_t boundary = boundary_start_[static_cast<std::size_t>(t)];
    if (rod_ring_slots_ == 0 || beams_.enabled() || late >= boundary) continue;
    const std::uint32_t lo = rods_.row_start[late], hi = rods_.row_start[boundary];
    if (rod_ring_slots_ >= hi - lo) continue;
    if (s.rod_ring.size() < rod_ring_slots_) s.rod_ring.resize(rod_ring_slots_);
    s.rod_view = RodForceView{rod_force_.data(), s.rod_ring.data(), lo, hi - lo, rod_ring_slots_ - 1};
  }
}

std::size_t Simulation::rod_ring_slots() const {
  std::size_t slots = 0;
  for (const ThreadScratch& s : scratch_) slots += s.rod_view.ring_span > 0 ? s.rod_view.ring_mask + std::size_t{1} : 0;
  return slots;
}

void Simulation::adopt_thread_count(int threads) {
  threads_ = std::max(threads, 1);
  size_thread_scratch();
  partition_rows();
}

}  // namespace demcal::solver
