// The explicit time loop: velocity Verlet (eq. 1-2) over the threads' rows, the neighbour
// decision, the rigid bodies' motion, and run control (step, advance, run) for both
// integrators. verlet_steps says where and why the threads meet; the force and heat passes a
// step calls are in simulation_passes.cc. on_each_thread is defined here rather than with the
// other thread helpers because it is a member template: its callers' lambdas instantiate it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "solver/simulation.h"
#include "solver/drift_kernel.h"
#include "solver/parameter_error.h"
#include "solver/row_balance.h"
#include "solver/thread_team.h"

namespace demcal::solver {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

bool Simulation::torques_possible() const {
  // Only friction and rolling resistance (between spheres), the meshes and beam bonds turn a
  // sphere; without them every torque is zero, the angular velocities keep their values
  // exactly, and the integrator skips them.
  return hertz_.friction > 0 || hertz_.rolling_friction > 0 || !bodies_.empty() || beams_.enabled();
}

void Simulation::kick(int t) {
  // Second half kick v(t+dt) = v(t+dt/2) + dt/2 F/m on the thread's rows; held particles have
  // zero inverse mass and inertia, so the loop needs no branch.
  const double h = 0.5 * dt_;
  Particles& p = p_;
  const std::uint32_t a = rows_[static_cast<std::size_t>(t)], b = rows_[static_cast<std::size_t>(t) + 1];
  {
    double* __restrict vx = p.vx.data();
    double* __restrict vy = p.vy.data();
    double* __restrict vz = p.vz.data();
    const double* __restrict fx = p.fx.data();
    const double* __restrict fy = p.fy.data();
    const double* __restrict fz = p.fz.data();
    const double* __restrict im = p.inv_mass.data();
    for (std::uint32_t i = a; i < b; ++i) {
      const double s = h * im[i];
      vx[i] += s * fx[i], vy[i] += s * fy[i], vz[i] += s * fz[i];
    }
  }
  if (!torques_possible()) return;
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict ii = inv_inertia_.data();
  for (std::uint32_t i = a; i < b; ++i) {
    const double u = h * ii[i];
    wx[i] += u * tx[i], wy[i] += u * ty[i], wz[i] += u * tz[i];
  }
}

double Simulation::drift_rows(std::uint32_t a, std::uint32_t b, bool kick_first) {
  // First half kick and drift of rows [a, b), the rod pass's mirrors refreshed on the way
  // (the forces are not zeroed: the rod gather sets them, the step's first force on every
  // row, rod_pass.h). Returns the largest squared speed. With kick_first, the last step's
  // second half kick first, from the same forces (kick()'s operations, so the same bits as
  // the two passes), in the same pass over the rows (solver/drift_kernel.h).
  Particles& p = p_;
  DriftRows d;
  d.x = p.x.data(), d.y = p.y.data(), d.z = p.z.data();
  d.vx = p.vx.data(), d.vy = p.vy.data(), d.vz = p.vz.data();
  d.fx = p.fx.data(), d.fy = p.fy.data(), d.fz = p.fz.data(), d.inv_mass = p.inv_mass.data();
  d.pos = position_mirror_.data(), d.vel = velocity_mirror_.data();
  d.half_dt = 0.5 * dt_, d.dt = dt_;
  return solver::drift_rows(d, a, b, kick_first);
}

void Simulation::drift(int t, int slot, bool kick_first) {
  // The thread's rows drift, those that lower threads' rods read first (they are the rows
  // that gather late), so that those threads wait as little as possible for them; the
  // fastest speed bounds how far anything moved.
  const std::size_t ts = static_cast<std::size_t>(t);
  const std::uint32_t a = rows_[ts], late = late_gather_end_[ts], b = rows_[ts + 1];
  ReadyFlag& ready = ready_[ts];
  double v2max = drift_rows(a, late, kick_first);
  ready.reach_drifts.fetch_add(1, std::memory_order_release);
  v2max = std::max(v2max, drift_rows(late, b, kick_first));
  scratch_[ts].step[slot].v2max = v2max;
  if (torques_possible()) {  // else the torques are zero already
    Particles& p = p_;
    SpinRows spins;
    spins.wx = p.wx.data(), spins.wy = p.wy.data(), spins.wz = p.wz.data();
    spins.tx = p.tx.data(), spins.ty = p.ty.data(), spins.tz = p.tz.data();
    spins.inv_inertia = inv_inertia_.data(), spins.half_dt = 0.5 * dt_;
    spin_rows(spins, a, b, kick_first);
    // The rotational drift: the beam bonds read the orientations once every thread has drifted.
    if (beams_.enabled()) beams_.turn_orientations(p, dt_, a, b);
  }
  ready.drifts.fetch_add(1, std::memory_order_release);
}

void Simulation::refresh_mirrors(std::uint32_t a, std::uint32_t b) {
  const Particles& p = p_;
  Quad* __restrict pos = position_mirror_.data();
  Quad* __restrict vel = velocity_mirror_.data();
  for (std::uint32_t i = a; i < b; ++i) {
    pos[i] = Quad{{p.x[i], p.y[i], p.z[i], 0.0}};
    vel[i] = Quad{{p.vx[i], p.vy[i], p.vz[i], 0.0}};
  }
}

void Simulation::gather_rod_forces(int t, std::uint32_t a, std::uint32_t b) {
  const RodForceView& view = scratch_[static_cast<std::size_t>(t)].rod_view;
  if (view.ring_span == 0) {
    solver::gather_rod_forces(rods_.row_start.data(), incoming_start_.data(), incoming_rod_.data(), rod_force_.data(),
                              a, b, p_.fx.data(), p_.fy.data(), p_.fz.data());
  } else {
    solver::gather_rod_forces(rods_.row_start.data(), incoming_start_.data(), incoming_rod_.data(), view, a, b,
                              p_.fx.data(), p_.fy.data(), p_.fz.data());
  }
}

void Simulation::update_neighbors(double moved) {
  // moved: an upper bound of how far any particle went in this step [m].
  displacement_bound_ += moved;
  const double half_skin = 0.5 * nl_.skin();
  // At most this many particles past half the skin are listed again on their own
  // (NeighborList::relist_movers): each costs a pass over the particles, a build about 60.
  // On one thread only: the movers restart from their own positions, so relistings come
  // about eight times as often as the builds they replace (a paper Charpy point: 5,516
  // against 720), and with two threads each one costs two barriers and the movers' serial
  // search on thread 0: the quick cutting preset on two threads took 2.17 s that way against
  // 1.50 s with builds (stop 34), and 1.93 s even with the rows left where they were (stop 35).
  constexpr std::size_t kMostMovers = 16;
  bool rebuild = false;
  if (displacement_bound_ > half_skin) {
    // Less than half the skin so far (or again, after the movers): the bound restarts from
    // the measured largest move.
    const std::optional<double> moved_most = threads_ == 1 ? nl_.relist_movers(p_, rods_, kMostMovers, periodic_y())
                                                           : std::optional<double>(nl_.max_displacement(p_));
    rebuild = !moved_most || *moved_most > half_skin;
    if (!rebuild) displacement_bound_ = *moved_most;
  }
  if (rebuild) {
    flush_heat_halos();  // before the rows move
    nl_.build(p_, rods_, nl_.skin(), periodic_y());
    partition_rows();
    displacement_bound_ = 0;
  } else if (rebuild_requested_ && nl_.list_broken_pairs(p_, rods_, periodic_y()) > 0) {
    // Rods broke, and their pairs are on the list now (neighbor_list.h): the listed contacts
    // are those a build gives, as the forces are, so the rows (dealt by rods and listed
    // pairs) are dealt again as after a build. Until stop 34 every such step took a build
    // (the builds were 5 % of a paper Charpy point's time; 420 of its 1,141 came from breaks,
    // 695 of the rest from one sphere at 139 m/s). One thread has nothing to deal: its rows
    // are all, its halo empty (1.7 % of a paper Charpy point, perf, when it dealt them anyway
    // after its relistings).
    if (threads_ > 1) {
      flush_heat_halos();
      partition_rows();
    }
  }
  rebuild_requested_ = false;
}

template <class F>
void Simulation::on_each_thread(F&& f) {
  // A smaller team than asked for: the rows are dealt out again to the threads there are.
  int team = threads_;
  while (!for_each_thread(threads_, &team, f)) adopt_thread_count(team);
}

void Simulation::evaluate_forces() {
  // The forces of the present state without a step (a run's first evaluation): nothing
  // drifted, so the rod pass's mirrors are refreshed first.
  const int slot = static_cast<int>(step_ & 1);
  on_each_thread([&](int t) {
    const bool parallel = threads_ > 1;
    const std::size_t ts = static_cast<std::size_t>(t);
    refresh_mirrors(rows_[ts], rows_[ts + 1]);
    thread_barrier(parallel);
    const RodPassSums rods = rod_pass(t);
    contact_pass(t, slot, rods);
    thread_barrier(parallel);
    reduce_halo(t);
    if (beams_.enabled()) {
      beam_pass(t, slot, 0.0);
      thread_barrier(parallel);
      gather_beam_loads(t);
    }
  });
  fold_thread_sums(slot);
  flush_heat_halos();
  if (!bodies_.empty()) mesh_pass();
}

std::uint64_t Simulation::verlet_steps(std::uint64_t n, const StepWatch& watch) {
  // n velocity-Verlet steps in one parallel region. The threads meet only where the data
  // demands it: a region costs about two barriers (bench/openmp_sync), and each barrier costs
  // a thread every delay that the other threads met since the last one. Per step:
  //  - drift, the rows that lower threads' rods read first (drift);
  //  - rods, behind two flags: a thread's boundary rods wait for the higher threads to have
  //    drifted what they reach, its late gather for the lower threads' boundary rods
  //    (rod_pass). So a thread may run up to about half a step ahead of its neighbours;
  //  - the neighbour decision, from every thread's largest drift speed: each waits until
  //    every other has drifted (the rods do not read the list, so this comes late and rarely
  //    waits). A rebuild takes two barriers and moves the rows, all rods being done;
  //  - contacts, then the kick. With listed pairs across the rows (crossing_pairs_) or meshes,
  //    a thread waits after its contacts for the lower threads' (their halos into its rows,
  //    and their reading of its velocities, before its kick overwrites them); no thread
  //    waits for a higher one there. Beam bonds add their two halves, each thread over its
  //    rows: the pass once every thread has drifted (the neighbour decision's wait), the
  //    gather once the lower threads' passes are done (a flag each: their bonds reach its
  //    rows). Meshes add a serial pass on one thread once every thread has announced its
  //    rows ready for it (flags, not a barrier); only the threads whose rows it touches wait
  //    for it before their kick;
  //  - the kick is left to the next step's drift, which does both in one pass over the rows
  //    (the same operations), except before a heat step and at the region's end;
  //  - a heat step runs the conduction on thread 0 between two barriers.
  // Thread 0 folds a step's sums into the book at the next step's decision (or at a heat
  // step, or after the region), in thread order. Two slots of sums are enough: a thread
  // writes step k's sums (but its drift speed) only after its decision of step k, which
  // waits until every other thread has drifted for step k, that is, has finished step k-1
  // and read everything of step k-2. Every thread keeps its own copy of the neighbour
  // decision's inputs, computed alike from the same data, and reads nothing that thread 0
  // writes but between two barriers.
  const bool meshes = !bodies_.empty();
  const bool beams = beams_.enabled();
  const bool prescribed = !prescribed_.empty();
  const bool heat = options_.heat.enabled;
  const double half_skin = 0.5 * nl_.skin();
  const std::uint64_t step0 = step_;
  if (meshes) {  // sized here, outside the steps: threads and bodies are fixed within a region
    mesh_candidates_.resize(static_cast<std::size_t>(threads_) * bodies_.size());
    mesh_reach_.resize(bodies_.size());
    mesh_flag_.next_thread.store(mesh_pass_thread(), std::memory_order_relaxed);
    for (ThreadScratch& s : scratch_) s.mesh_lists_valid = false;
  }
  const std::uint64_t mesh_passes0 = mesh_flag_.passes.load(std::memory_order_relaxed);
  const std::uint64_t observed0 = observer_flag_.calls.load(std::memory_order_relaxed);
  const double time0 = time_;
  std::uint64_t done = n;  // the steps done: fewer when the observer stops the region
  bool fold_due = false;  // thread 0's: the last step's sums are not in the book yet
  const auto fold_step = [&](int slot) {
    fold_thread_sums(slot);
    if (prescribed) fold_external_power(slot);
  };
  // The measured balance (row_balance.h): every thread counts the window's steps alike and
  // times its own busy share of it (its CPU time less its waits' share, busy_seconds; the
  // serial passes that every thread waits for at a barrier, the rebuilds and heat steps on
  // thread 0, count as waits, as fewer rows would not shorten them).
  const bool balancing = !row_shares_.empty();
  const std::uint64_t deal_every = static_cast<std::uint64_t>(options_.balance_interval);
  std::uint64_t window_after = balance_window_steps_;
  on_each_thread([&](int t) {
    const bool parallel = threads_ > 1;
    const std::size_t ts = static_cast<std::size_t>(t);
    ThreadScratch& own = scratch_[ts];
    double& waited = own.waited;
    waited = 0;
    double* const tally = wait_tally(t);  // null without the measured balance: waits not timed
    auto wall0 = Clock::now();  // where this region's part of the window began
    double cpu0 = balancing ? thread_cpu_seconds() : 0.0;
    const auto close_segment = [&] {  // this region's part of the window, into its sums
      own.window_wall += seconds_since(wall0), own.window_cpu += thread_cpu_seconds() - cpu0;
      own.window_waited += waited;
    };
    std::uint64_t window = balance_window_steps_;
    double bound = displacement_bound_;
    bool requested = rebuild_requested_;
    bool kick_pending = false;  // the last step's second half kick, left to this step's drift
    double time_after = time0;  // time_ after step k, summed alike (thread 0 writes time_ late)
    for (std::uint64_t k = 0; k < n; ++k) {
      const int slot = static_cast<int>((step0 + k) & 1), last = slot ^ 1;
      time_after += dt_;
      const auto t0 = Clock::now();
      drift(t, slot, kick_pending);
      if (t == 0) phases_.integration += seconds_since(t0);
      const RodPassSums rods = rod_pass(t);
      const auto t1 = Clock::now();
      wait_for_drifts(t);
      if (t == 0 && fold_due) fold_step(last), fold_due = false;
      double v2max = 0;
      for (const ThreadScratch& s : scratch_) v2max = std::max(v2max, s.step[slot].v2max);
      if (k > 0) {  // rods broken in the last step enter the contact search
        for (const ThreadScratch& s : scratch_) requested = requested || s.step[last].broken_count > 0;
      }
      const double moved = std::sqrt(v2max) * dt_;
      // A quiet step is one that cannot rebuild: update_neighbors' own test, evaluated alike.
      // A deal of the measured balance takes the same path as a rebuild: the rows move there.
      const bool deal = balancing && ++window >= deal_every;
      const bool quiet = !requested && !(bound + moved > half_skin) && !deal;
      if (t == 0) {
        if (meshes) {  // the meshes only: the force passes do not read them
          move_bodies();
          for (std::size_t b = 0; b < bodies_.size(); ++b) mesh_reach_[b] = mesh_contacts_.reach(p_, bodies_[b]);
          ready_[0].bodies_moved.fetch_add(1, std::memory_order_release);
        }
        if (quiet) displacement_bound_ = bound + moved;
        // The stop test reads the bodies' new positions only, so the answer the other
        // threads wait for before their kicks is ready long before the mesh pass.
        if (watch.stop_after != nullptr) announce_stop((*watch.stop_after)(step0 + k + 1, time_after));
      }
      // The thread that runs this step's mesh pass: published by the last pass, which every
      // thread finished before its drift (read before this thread announces its rows ready,
      // which the pass that writes the next one waits for).
      const int mesh_thread = meshes ? mesh_flag_.next_thread.load(std::memory_order_relaxed) : 0;
      if (quiet) {
        bound += moved;
      } else {
        if (deal) {  // read by thread 0 next
          close_segment();
          own.busy = busy_seconds(own.window_wall, own.window_cpu, own.window_waited);
        }
        thread_barrier(parallel, tally);
        if (t == 0) {
          const auto serial0 = Clock::now();
          update_neighbors(moved);
          if (deal) deal_rows_by_measurement();
          waited += seconds_since(serial0);
        }
        thread_barrier(parallel, tally);
        bound = displacement_bound_, requested = rebuild_requested_;
        if (deal) {
          window = 0, waited = 0, wall0 = Clock::now(), cpu0 = thread_cpu_seconds();
          own.window_wall = own.window_cpu = own.window_waited = 0;
        }
      }
      if (t == 0) phases_.neighbor += seconds_since(t1);
      contact_pass(t, slot, rods);
      const auto t2 = Clock::now();
      double serial = 0;  // thread 0's beam and mesh passes, booked as rods and meshes, not integration
      if (meshes || crossing_pairs_ > 0) {
        // The lower threads' contacts are done: their halos are complete, and they have read
        // this thread's velocities, which its kick overwrites. No thread waits for a higher one.
        announce_and_wait_for_lower(t, &ReadyFlag::contacts, tally);
        reduce_halo(t);
        if (meshes) {  // the bodies moved (thread 0, before its contacts)
          if (t > 0) {
            wait_for_count(ready_[0].bodies_moved, ready_[ts].mesh_ready.load(std::memory_order_relaxed) + 1, tally);
          }
          find_mesh_candidates(t, moved);
        }
      }
      if (beams) {
        // The bonds read both ends' drift and turn, which every thread finished before the
        // neighbour decision (wait_for_drifts). A thread gathers, and then kicks, once the lower
        // threads' passes are done: its late rows add their bonds' loads, and those passes read
        // its rows' positions, velocities and orientations. No thread waits for a higher one
        // (the two barriers this took before cost every thread the other's delays each step).
        const auto t_beams = Clock::now();
        beam_pass(t, slot, dt_);
        announce_and_wait_for_lower(t, &ReadyFlag::beam_passes, tally);
        gather_beam_loads(t);
        if (t == 0) serial += seconds_since(t_beams);
      }
      if (meshes) {
        // The serial pass, on one thread (the one whose rows held most of the last step's
        // candidates), once every thread's rows are ready for it; a thread whose rows it
        // touches waits for it before the kick, the others go on.
        const auto t3 = Clock::now();
        const std::uint64_t ready = ready_[ts].mesh_ready.fetch_add(1, std::memory_order_release) + 1;
        const std::uint64_t pass = mesh_passes0 + k + 1;
        if (t == mesh_thread) {
          for (int u = 0; u < threads_; ++u) {
            if (u != t) wait_for_count(ready_[static_cast<std::size_t>(u)].mesh_ready, ready, tally);
          }
          const auto t4 = Clock::now();
          mesh_pass(true);
          mesh_flag_.next_thread.store(mesh_pass_thread(), std::memory_order_relaxed);
          phases_.meshes += seconds_since(t4);
          if (watch.observe != nullptr) announce_stop((*watch.observe)(step0 + k + 1, time_after));
          mesh_flag_.passes.fetch_add(1, std::memory_order_release);
          // Before this thread's next drift, which thread 0 waits for before it moves the
          // bodies again (wait_for_drifts): so the bodies hold still while it reads them.
          if (watch.record != nullptr) (*watch.record)(step0 + k + 1, time_after);
        } else if (watch.observe == nullptr && has_mesh_candidates(t)) {  // with observe, its call's wait below covers the pass
          wait_for_count(mesh_flag_.passes, pass, tally);
        }
        if (t == 0) serial += seconds_since(t3);
      } else if (t == 0) {
        if (watch.observe != nullptr) announce_stop((*watch.observe)(step0 + k + 1, time_after));
        if (watch.record != nullptr) (*watch.record)(step0 + k + 1, time_after);
      }
      // With an observer or a stop test every thread learns, before its kick, whether the
      // region ends here.
      bool stop = false;
      if (watch.observe != nullptr || watch.stop_after != nullptr) {
        wait_for_count(observer_flag_.calls, observed0 + k + 1, tally);
        stop = observer_flag_.stop.load(std::memory_order_relaxed);
      }
      // The second half kick goes with the next step's drift (one pass over the rows instead
      // of two), unless the region ends here or the heat step comes first: then the
      // velocities must be whole-step ones now.
      const bool heat_step = heat && (step0 + k + 1) % static_cast<std::uint64_t>(heat_interval_) == 0;
      kick_pending = k + 1 < n && !heat_step && !stop;
      if (!kick_pending) kick(t);
      if (prescribed) {
        scratch_[ts].step[slot].external_power = external_power_of(rows_[ts], rows_[ts + 1], kick_pending);
      }
      if (t == 0) {
        phases_.integration += seconds_since(t2) - serial;
        time_ += dt_;
        ++step_;
        fold_due = true;
      }
      if (heat_step) {
        thread_barrier(parallel, tally);
        if (t == 0) {
          const auto serial0 = Clock::now();
          fold_step(slot), fold_due = false;
          flush_heat_halos();
          heat_passes();
          waited += seconds_since(serial0);
        }
        thread_barrier(parallel, tally);
      }
      if (stop) {
        if (t == 0) done = k + 1;
        break;
      }
    }
    // The window goes on into the next region; the time between regions is the caller's.
    if (balancing) close_segment();
    if (t == 0) window_after = window;
  });
  balance_window_steps_ = window_after;
  if (fold_due) fold_step(static_cast<int>((step_ - 1) & 1));  // the last step's, once every thread has left
  flush_heat_halos();
  return done;
}

void Simulation::announce_stop(bool stop) {
  // The answer first, then the count that the other threads wait for (release).
  observer_flag_.stop.store(stop, std::memory_order_relaxed);
  observer_flag_.calls.fetch_add(1, std::memory_order_release);
}

void Simulation::move_bodies() {
  // Bodies move over dt under the loads of the last evaluation; their work on the particles
  // is minus the work the particles' loads did on them.
  const auto t0 = Clock::now();
  double load_work = 0;
  for (RigidBody& b : bodies_) {
    b.advance(dt_);
    b.clear_loads();
    load_work += b.load_work();
  }
  external_ -= load_work - body_load_work_;
  body_load_work_ = load_work;
  phases_.meshes += seconds_since(t0);
}

void Simulation::step() { advance(1); }

void Simulation::advance(std::uint64_t n) { (void)advance_steps(n, StepWatch{}); }

std::uint64_t Simulation::advance(std::uint64_t n, const StepObserver& observe) {
  return advance_steps(n, StepWatch{&observe, nullptr, nullptr});
}

std::uint64_t Simulation::advance(std::uint64_t n, const StepRecorder& record, const StepStopTest& stop_after) {
  // An empty one is none: no call, and no thread waits for a stop test that is not there.
  return advance_steps(n, StepWatch{nullptr, record ? &record : nullptr, stop_after ? &stop_after : nullptr});
}

std::uint64_t Simulation::advance_steps(std::uint64_t n, const StepWatch& watch) {
  if (n == 0) return 0;
  if (!started_) start_book();
  if (options_.mechanics && options_.integrator == Integrator::kVelocityVerlet) return verlet_steps(n, watch);
  std::uint64_t k = 0;
  while (k < n && solver_failure_.empty()) {
    if (options_.mechanics) {  // the implicit step
      const double power_before = external_power_;
      if (!newmark_step()) return k;  // state left at the start of the step; run() stops
      const auto t0 = Clock::now();
      update_external_power();
      external_ += 0.5 * dt_ * (power_before + external_power_);
      phases_.integration += seconds_since(t0);
    }
    time_ += dt_;
    ++step_;
    if (options_.heat.enabled && step_ % static_cast<std::uint64_t>(heat_interval_) == 0) heat_passes();
    ++k;
    if (watch.observe != nullptr && (*watch.observe)(step_, time_)) break;
    if (watch.record != nullptr) (*watch.record)(step_, time_);
    if (watch.stop_after != nullptr && (*watch.stop_after)(step_, time_)) break;
  }
  return k;
}

RunReport Simulation::run(const RunControl& control) {
  const auto wall0 = Clock::now();
  RunReport report;
  const std::uint64_t first = step_;
  const std::uint64_t interval = std::max<std::uint64_t>(control.check_interval, 1);
  report.reason = StopReason::kMaxSteps;
  if (control.end_time <= 0 && control.max_steps == 0) {
    report.message = "no end_time and no max_steps: nothing to run";
  }
  while (control.end_time > 0 || control.max_steps > 0) {
    if (control.end_time > 0 && time_ >= control.end_time * (1.0 - 1e-12)) {
      report.reason = StopReason::kEndTime;
      break;
    }
    if (control.max_steps > 0 && step_ - first >= control.max_steps) {
      report.reason = StopReason::kMaxSteps;
      break;
    }
    // The steps up to the next check (or the end) go in one call, one parallel region.
    const std::uint64_t done = step_ - first;
    std::uint64_t batch = interval - done % interval;
    if (control.max_steps > 0) batch = std::min(batch, control.max_steps - done);
    if (control.end_time > 0) {  // the same sums as the steps', so the same step stops
      double t = time_;
      std::uint64_t k = 0;
      while (k < batch && !(t >= control.end_time * (1.0 - 1e-12))) t += dt_, ++k;
      batch = k;
    }
    advance(batch);
    if (!solver_failure_.empty()) {
      report.reason = StopReason::kDivergedSolver;
      report.message = solver_failure_;
      break;
    }
    if ((step_ - first) % interval == 0) {
      const EnergyBook book = energy();
      const double total = book.stored() + book.dissipated() + book.external_work;
      if (!std::isfinite(total)) {
        report.reason = StopReason::kDivergedNonFinite;
        break;
      }
      if (std::abs(book.balance_error()) > options_.divergence_tolerance) {
        report.reason = StopReason::kDivergedEnergy;
        break;
      }
      if (control.stop_when && control.stop_when(*this)) {
        report.reason = StopReason::kStopCondition;
        break;
      }
    }
  }
  report.step = step_;
  report.time = time_;
  report.steps_run = step_ - first;
  report.particles = p_.size();
  report.rods = rods_.size();
  report.broken_rods = rods_.broken_count;
  report.time_step = dt_;
  report.stable_time_step = dt_stable_;
  report.heat_interval = heat_interval_;
  report.threads = threads_;
  report.neighbor_builds = nl_.builds();
  report.energy = energy();
  report.energy_balance_error = report.energy.balance_error();
  report.phases = phases_;
  report.wall_seconds = seconds_since(wall0);
  if (report.message.empty()) {
    char line[200];
    std::snprintf(line, sizeof line, "%s at step %llu, t = %.6e s", std::string(to_string(report.reason)).c_str(),
                  static_cast<unsigned long long>(report.step), report.time);
    report.message = line;
    if (report.reason == StopReason::kDivergedEnergy) {
      report.message += ", energy balance error " + num(report.energy_balance_error);
    }
  }
  return report;
}

}  // namespace demcal::solver
