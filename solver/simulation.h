#pragma once
// One run of the DEM model of section 14.3.2: bonded spheres (rods, eq. 3-5), Hertz contact
// with Coulomb friction between non-bonded spheres, heat (eq. 6-7), integrated by velocity
// Verlet (eq. 1-2) with an automatic stable time step, with an energy book and a RunReport.
//
// Life cycle: build Particles (packing_fcc.h, or by hand), set their flags/velocities or use
// the helpers below, Simulation::create() (validates, gives the particles the material's
// mass and heat capacity, joins the rods, picks the time step), then step() or run().
// Everything the time loop needs is allocated in create(); a step allocates nothing (the
// neighbour list only grows its buffers if a rebuild finds more pairs than ever before).
//
// Held particles: kParticleFixed particles never move; kParticlePrescribed particles move
// with the velocity they carry (a clamp or an impactor), whatever force acts on them. The
// work the clamps do on the rest is booked as external work.
//
// Threads: the rod and contact loops split the particle rows into one contiguous block per
// thread; a thread writes its own block directly and the few forces it scatters beyond its
// block into a small per-thread halo, summed in thread order afterwards. No atomics, so a run
// is bit-identical for a given thread count, and differs across thread counts at round-off.
// The blocks split a work model (rods, listed pairs, particles) evenly, or, with
// RowBalance::kMeasured, by each thread's measured busy time (row_balance.h): then the
// blocks, and so the results at round-off, depend on the timing.
//
// Rigid bodies (rigid_body.h) with triangle meshes (mesh_contact.h): each step moves the
// bodies over dt under the loads of the last evaluation (their own integrators), clears the
// loads and adds the sphere-triangle contacts at the new positions. The work the bodies do on
// the particles is external work; the mesh dashpots and slip go to viscous and friction work,
// the slip's heat share into the particles' temperature.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solver/beam_bonds.h"
#include "solver/checkpoint_error.h"
#include "solver/energy_book.h"
#include "solver/hertz_contact.h"
#include "solver/mesh_contact.h"
#include "solver/neighbor_list.h"
#include "solver/parameter_error.h"
#include "solver/particles.h"
#include "solver/periodic.h"
#include "solver/result.h"
#include "solver/rod_law.h"
#include "solver/rod_pass.h"
#include "solver/rigid_body.h"
#include "solver/rods.h"
#include "solver/run_report.h"
#include "solver/simulation_options.h"
#include "solver/surface_heat.h"

namespace demcal::solver {

using ParticleGroup = std::vector<std::uint32_t>;
using Vec3 = std::array<double, 3>;

class Simulation;

struct RunControl {
  double end_time = 0;           // stop once time() >= end_time [s]; 0: no limit
  std::uint64_t max_steps = 0;   // steps of this call; 0: no limit (one of the two must be set)
  // Called every check_interval steps; returning true stops the run (StopReason::kStopCondition).
  std::function<bool(const Simulation&)> stop_when;
  std::uint64_t check_interval = 200;  // steps between stop and divergence checks
};

class Simulation {
 public:
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Validates options and particles (positive radii, finite positions, at least one
  // particle), assigns mass = density / packing_fraction * volume, heat capacity and the
  // initial temperature, joins the rods and chooses the time step. Never null when ok().
  static Result<std::unique_ptr<Simulation>, ParameterError> create(Particles particles,
                                                                    const SimulationOptions& options);

  // --- set-up helpers (also usable between steps) -------------------------------------
  void fix(std::span<const std::uint32_t> group);
  // Holds the group at velocity v [m/s] from now on. Changing a held particle's velocity
  // changes its kinetic energy; that change is booked as external work.
  void prescribe_velocity(std::span<const std::uint32_t> group, const Vec3& v);
  // Sets the velocity of free particles (an initial condition; before the first step it
  // simply becomes part of E_0).
  void set_velocity(std::span<const std::uint32_t> group, const Vec3& v);
  // Adds a rigid body (its mesh meets the spheres with the run's contact law); refused with
  // the body's own validation message. Gives the body's index.
  Result<std::size_t, ParameterError> add_body(RigidBody body);
  [[nodiscard]] const std::vector<RigidBody>& bodies() const noexcept { return bodies_; }
  [[nodiscard]] std::vector<RigidBody>& mutable_bodies() noexcept { return bodies_; }
  // Gives body `body` a thermal surface (surface_heat.h): the heat pass then conducts between
  // the spheres touching it and its patches, through the contact (SurfaceHeat::
  // contact_conductance). Without one a body is adiabatic, as the chapter's tool. Refused with
  // heat off or for a body that does not exist.
  std::optional<ParameterError> set_surface_heat(std::size_t body, SurfaceHeat heat);
  // nullptr where the body has none.
  [[nodiscard]] const SurfaceHeat* surface_heat(std::size_t body) const noexcept {
    return body < surface_heat_.size() && surface_heat_[body].patches() > 0 ? &surface_heat_[body] : nullptr;
  }
  // Holds the temperature of the group at t [K] (a heat bath); its heat flow is booked.
  void hold_temperature(std::span<const std::uint32_t> group, double t);

  // --- time loop ------------------------------------------------------------------------
  void step();
  // n steps as one call: the same result as n calls of step(), bit for bit, with the threads
  // kept in one parallel region (run() advances from one check to the next this way).
  void advance(std::uint64_t n);
  // The same, calling observe(step, time) once each step is done as far as the rigid bodies
  // go (their positions, velocities and the loads of the step's evaluation are final), with
  // the step count and time after it, inside the region, on whichever thread ran the step's
  // mesh pass (thread 0 without meshes), one step after the other. It may read the bodies
  // and its own captures only: the particles are still moving on other threads. It returns
  // true when the caller needs the whole state after this step: advance then stops there
  // and returns the steps done (n when it never asks).
  using StepObserver = std::function<bool(std::uint64_t step, double time)>;
  std::uint64_t advance(std::uint64_t n, const StepObserver& observe);
  // The same with the observer in two parts, so that the other threads wait for a step's
  // answer only, not for its records (with observe, every thread waits for the call, which
  // comes after the serial mesh pass). stop_after(step, time) runs on thread 0 as soon as
  // the bodies have moved, before the step's forces: it may read the bodies' positions and
  // velocities of the step, not its loads, and true ends the call after this step.
  // record(step, time) runs where observe does, with the step's loads final, and no thread
  // waits for it. Either may be empty.
  using StepRecorder = std::function<void(std::uint64_t step, double time)>;
  using StepStopTest = std::function<bool(std::uint64_t step, double time)>;
  std::uint64_t advance(std::uint64_t n, const StepRecorder& record, const StepStopTest& stop_after);
  // Why the last implicit step failed (empty: none did); advance() stops there.
  [[nodiscard]] const std::string& solver_failure() const noexcept { return solver_failure_; }
  RunReport run(const RunControl& control);

  // --- checkpoints ------------------------------------------------------------------------
  // Writes the whole state (particles, rods with their plastic state, contact history, heat,
  // energy book, step and time, the rigid bodies with their meshes, motion and integrator
  // state, the mesh contacts' tangential history) to `path` (via path.tmp and a rename, so a
  // kill never leaves a half-written checkpoint), so that resume() continues bit-identically
  // to an uninterrupted run.
  [[nodiscard]] std::optional<CheckpointError> save_checkpoint(const std::string& path) const;
  // Continues a checkpointed run; `options` must be those the run was created with (the
  // thread count may differ, which changes results at round-off only). Options that do not
  // fit the file (another bond_model, or options create() would have refused) are the
  // checkpoint's failure too: they cannot be those of the run that wrote it.
  static Result<std::unique_ptr<Simulation>, CheckpointError> resume(const std::string& path,
                                                                     const SimulationOptions& options);

  // --- state and probes -------------------------------------------------------------------
  [[nodiscard]] const Particles& particles() const noexcept { return p_; }
  // Direct access for initial conditions (temperatures, velocities) before the first step.
  [[nodiscard]] Particles& mutable_particles() noexcept { return p_; }
  [[nodiscard]] const Rods& rods() const noexcept { return rods_; }
  [[nodiscard]] const NeighborList& neighbors() const noexcept { return nl_; }
  [[nodiscard]] const SimulationOptions& options() const noexcept { return options_; }
  // The periodic boundary along y of the options (periodic.h); length 0 when there is none.
  [[nodiscard]] PeriodicY periodic_y() const noexcept { return {options_.periodic_y, options_.periodic_y_origin}; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::uint64_t steps() const noexcept { return step_; }
  [[nodiscard]] double time_step() const noexcept { return dt_; }
  [[nodiscard]] double stable_time_step() const noexcept { return dt_stable_; }
  [[nodiscard]] int heat_interval() const noexcept { return heat_interval_; }
  // Newmark: conduction sub-steps per step (1 with Verlet, where heat_interval() applies).
  [[nodiscard]] int heat_substeps() const noexcept { return heat_substeps_; }
  // Newmark: Newton iterations of the last step, and the most any step has needed.
  [[nodiscard]] int newton_iterations() const noexcept { return newton_iterations_; }
  [[nodiscard]] int max_newton_iterations() const noexcept { return max_newton_iterations_; }
  // Newmark: sparse factorisations so far (modified Newton reuses one across steps).
  [[nodiscard]] std::uint64_t factorizations() const noexcept { return factorizations_; }
  [[nodiscard]] std::size_t broken_rods() const noexcept { return rods_.broken_count; }
  [[nodiscard]] const PhaseTimes& phase_times() const noexcept { return phases_; }
  // The measured row balance (SimulationOptions::row_balance): each thread's share of the
  // work model now (empty with RowBalance::kWork: equal shares), the first row of each
  // thread (threads + 1 entries), and how often the shares were dealt from measurements.
  [[nodiscard]] const std::vector<double>& row_shares() const noexcept { return row_shares_; }
  [[nodiscard]] const std::vector<std::uint32_t>& thread_rows() const noexcept { return rows_; }
  [[nodiscard]] std::uint64_t row_balance_deals() const noexcept { return balance_deals_; }
  // Slots of the rods' force rings in use, over all threads (0: every rod has its own slot).
  [[nodiscard]] std::size_t rod_ring_slots() const;
  // The energy book at the current state (O(particles + rods + pairs)).
  [[nodiscard]] EnergyBook energy() const;
  // Sum of the forces [N] the rest of the system exerts on the group in the last step: for a
  // held group (a clamp) the reaction it must supply, with the opposite sign.
  [[nodiscard]] Vec3 resultant_force(std::span<const std::uint32_t> group) const;
  // Mean temperature [K] of the group, and of the particles whose centre lies within
  // `radius` of a point (NaN when there are none).
  [[nodiscard]] double mean_temperature(std::span<const std::uint32_t> group) const;
  [[nodiscard]] double temperature_near(const Vec3& point, double radius) const;
  // Rod stress of the group [Pa], xx xy xz yx ... zz: the virial 1/V sum 1/2 F_ij l_ij (x) n_ij
  // over the group's rods (tension positive), V = volume_per_particle * group size
  // (a^3 / 4 for fcc). Exact for the periodic lattice when taken over interior particles.
  [[nodiscard]] std::array<double, 9> virial_stress(std::span<const std::uint32_t> group,
                                                    double volume_per_particle) const;
  // Particles whose centre satisfies pred(x, y, z).
  template <class Pred>
  [[nodiscard]] ParticleGroup select(Pred&& pred) const {
    ParticleGroup g;
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      if (pred(p_.x[i], p_.y[i], p_.z[i])) g.push_back(i);
    }
    return g;
  }
  // Memory held by the particle and rod arrays, per particle and per rod [bytes].
  [[nodiscard]] double bytes_per_particle() const;
  [[nodiscard]] double bytes_per_rod() const;

 private:
  Simulation();  // defined where NewmarkWorkspace is complete (simulation_newmark.cc)
  // A thread's share of one step: its energy terms [J], its rows' external power [W] and
  // their largest squared drift speed [m^2/s^2].
  struct StepSums {
    double plastic = 0, viscous = 0, friction = 0, broken = 0, heat = 0;
    double external_power = 0, v2max = 0;
    std::size_t broken_count = 0;
  };
  struct alignas(64) ThreadScratch {  // one per thread, on cache lines of its own
    std::vector<double> fx, fy, fz, tx, ty, tz;  // halo forces and torques, indexed by particle
    std::vector<double> q;                       // halo heat [J], indexed by particle
    // By the step's parity: the other threads read a step's sums while this thread is on
    // the next step already (verlet_steps says why two are enough).
    StepSums step[2];
    // The rods' force ring of the thread's middle rows [late_gather_end_, boundary_start_),
    // which no other thread reads and this one gathers soon after the pass (size_rod_rings);
    // the other rows' rods go to rod_force_, one slot per rod.
    std::vector<Quad> rod_ring;
    RodForceView rod_view;
    bool halo_dirty = false;       // the last contact pass wrote forces into the halo
    bool heat_halo_dirty = false;  // q holds heat that flush_heat_halos has not moved yet
    // The measured balance's window (row_balance.h): the seconds this thread waited in the
    // present region, its wall, CPU and waiting seconds in the window's earlier regions, and
    // its busy seconds at the window's end (busy_seconds), for thread 0 to deal by.
    double waited = 0;
    double window_wall = 0, window_cpu = 0, window_waited = 0;
    double busy = 0;
    // The thread's mesh candidate lists (mesh_candidates_) as find_mesh_candidates last found
    // them: over rows [mesh_rows_a, mesh_rows_b), in each body's reach grown by the margin
    // (mesh_list_reach), with mesh_moved the bound on any particle's move since. Valid within
    // one region only (particles may be placed between regions).
    std::vector<MeshContacts::Reach> mesh_list_reach;
    std::uint32_t mesh_rows_a = 0, mesh_rows_b = 0;
    double mesh_moved = 0;
    bool mesh_lists_valid = false;
  };

  std::optional<ParameterError> set_up();
  void derive_laws();
  void allocate_scratch();
  template <class F>
  void on_each_thread(F&& f);
  void adopt_thread_count(int threads);
  void size_thread_scratch();
  void evaluate_forces();
  // What advance() calls each step: any of the three, or none.
  struct StepWatch {
    const StepObserver* observe = nullptr;
    const StepRecorder* record = nullptr;
    const StepStopTest* stop_after = nullptr;
  };
  std::uint64_t advance_steps(std::uint64_t n, const StepWatch& watch);
  std::uint64_t verlet_steps(std::uint64_t n, const StepWatch& watch);
  void announce_stop(bool stop);
  void fold_thread_sums(int slot);
  // kick_pending: the rows' last half kick is not done yet (it goes with the next drift), so
  // the velocities are taken as that kick would leave them.
  [[nodiscard]] double external_power_of(std::uint32_t a, std::uint32_t b, bool kick_pending = false) const;
  void fold_external_power(int slot);
  void heat_passes();
  // kick_first: the last step's second half kick was left to this drift (verlet_steps), which
  // does both in one pass over the rows, with the same operations as kick() then drift.
  void drift(int t, int slot, bool kick_first);
  [[nodiscard]] double drift_rows(std::uint32_t a, std::uint32_t b, bool kick_first);
  void update_neighbors(double moved);
  void move_bodies();
  // A force evaluation in two parts: the rods (which do not read the neighbour list, so
  // they run before the neighbour decision), then the listed contacts and the step's sums.
  [[nodiscard]] RodPassSums rod_pass(int t);
  void contact_pass(int t, int slot, const RodPassSums& rods);
  void wait_for_drifts(int t);
  void flush_heat_halos();
  // Particles [a, b) add their rods' forces from the per-rod buffer (the second half of the
  // rod pass, solver/rod_pass.h): their own rows' g, less their incoming rods' g.
  void gather_rod_forces(int t, std::uint32_t a, std::uint32_t b);
  // Each thread's ring for the rows partition_rows has just set (or none), rod_ring_slots_ long.
  void size_rod_rings();
  // The rod pass takes a thread's rows in chunks of this many, each gathered right after.
  static constexpr std::uint32_t kRodChunkRows = 128;
  void refresh_mirrors(std::uint32_t a, std::uint32_t b);
  void index_rods();
  void reduce_halo(int t);
  void kick(int t);
  [[nodiscard]] bool torques_possible() const;
  void heat_pass(double h);
  void surface_heat_exchange(double h);  // spheres against the bodies' thermal surfaces
  // The implicit step (simulation_newmark.cc): Newton on Newmark's average-acceleration
  // equations; false when it did not converge (solver_failure_ says why).
  bool newmark_step();
  // Forces at the current positions and velocities, single-threaded, for the implicit step:
  // rods trial-updated from the committed plastic state (commit: updated for good, broken,
  // plastic heat booked), frictionless Hertz contacts; the tangent of each pair goes into
  // the workspace's matrix when `assemble`. Returns the viscous power [W].
  double newmark_forces(bool commit, bool assemble);
  void partition_rows();
  // Thread 0, between two barriers: new shares from every thread's busy time in the window
  // (scratch_[t].busy), and the rows dealt again by them.
  void deal_rows_by_measurement();
  // Where thread t tallies its waits: its scratch with the measured balance, else nowhere (the
  // waits are not timed).
  [[nodiscard]] double* wait_tally(int t) {
    return row_shares_.empty() ? nullptr : &scratch_[static_cast<std::size_t>(t)].waited;
  }
  void start_book();
  void update_external_power();
  // The spheres against the bodies' meshes, on one thread (mesh_pass_thread). listed: test
  // only the particles the threads found in each body's reach (find_mesh_candidates), else
  // every particle (the first evaluation, before any step has listed them).
  void mesh_pass(bool listed = false);
  // moved: the bound on any particle's move in this step's drift (the neighbour decision's).
  void find_mesh_candidates(int t, double moved);
  [[nodiscard]] int mesh_pass_thread() const;
  [[nodiscard]] bool has_mesh_candidates(int t) const;  // thread t's rows, this step
  // The beam bonds' shear, bending and twist (bond_model = beam) in two parts, each on every
  // thread over its rows with a barrier between (beam_bonds.h): the bonds of thread t's rows
  // into the per-bond buffer and thread t's sums of the step (dt = 0 at the first evaluation:
  // no motion to book a break's half step by), then thread t's particles' forces, torques and
  // pending heat from it.
  void beam_pass(int t, int slot, double dt);
  void gather_beam_loads(int t);

  Particles p_;
  SimulationOptions options_;
  Rods rods_;
  BeamBonds beams_;  // bond_model = beam only (enabled() false otherwise)
  NeighborList nl_;
  RodLawCoefficients rod_law_;
  HertzLaw hertz_;
  double conductivity_micro_ = 0;  // lambda of eq. (7) [W/(m K)]
  double dt_ = 0, dt_stable_ = 0;
  int heat_interval_ = 1;
  int threads_ = 1;
  double time_ = 0;
  std::uint64_t step_ = 0;
  bool started_ = false;
  bool rebuild_requested_ = false;  // rods broke: their pairs must enter the contact list (update_neighbors)
  double displacement_bound_ = 0;  // upper bound of the largest move since a particle was last listed [m]

  std::vector<double> inv_inertia_;
  std::vector<double> temperature0_;   // temperatures at the start, for the heat term
  std::vector<double> heat_pending_;   // plastic and friction heat not yet in T [J]
  std::vector<std::uint8_t> held_temperature_;
  ParticleGroup prescribed_;
  std::vector<std::uint32_t> rows_;      // thread t owns rows [rows_[t], rows_[t+1])
  std::vector<std::uint32_t> halo_end_;  // thread t scatters into [rows_[t+1], halo_end_[t])
  std::vector<ThreadScratch> scratch_;
  // Each thread's share of the work model (row_balance.h): empty with RowBalance::kWork
  // (equal shares, split exactly as before the measured balance), else dealt by measurement
  // from the threads' busy times, gathered into balance_busy_ (sized with the threads, so a
  // deal allocates nothing).
  std::vector<double> row_shares_;
  std::vector<double> balance_busy_;
  std::uint64_t balance_window_steps_ = 0;  // steps since the last deal (or the shares' start)
  std::uint64_t balance_deals_ = 0;
  // Per thread t and body k, [t * bodies + k]: the thread's particles in the body's reach this
  // step, and the reaches themselves (thread 0 computes them once the bodies moved).
  std::vector<std::vector<std::uint32_t>> mesh_candidates_;
  std::vector<MeshContacts::Reach> mesh_reach_;
  // The rod pass's arrays (solver/rod_pass.h): the first end of each rod, the incoming rods
  // of each particle (CSR, in rod order), each rod's force on its first end, and the Quad
  // mirrors of positions and velocities.
  std::vector<std::uint32_t> rod_first_;
  std::vector<std::uint32_t> incoming_start_, incoming_rod_;
  std::vector<Quad> rod_force_;
  // Slots of each thread's ring (index_rods: the reach of any chunk's gather, rounded up to a
  // power of two; it does not depend on the rows), 0 where the rods stay below
  // rod_ring_min_bytes.
  std::uint32_t rod_ring_slots_ = 0;
  std::vector<Quad> position_mirror_, velocity_mirror_;
  // Thread t's particles [rows_[t], late_gather_end_[t]) have incoming rods in a lower
  // thread's rows: they gather last, once every lower thread has published its boundary rods,
  // rows [boundary_start_[u], rows_[u+1]) (the only rows whose rods leave u's rows), which
  // each thread computes in its rod pass (at boundary_turn_) and announces through its ready flag.
  // A thread computes its boundary rods once it is halfway through the rest, at row
  // boundary_turn_[t], so that it may run up to half a rod pass ahead of or behind its
  // neighbours before either waits for the other.
  std::vector<std::uint32_t> late_gather_end_, boundary_start_, boundary_turn_;
  std::size_t crossing_pairs_ = 0;  // listed pairs whose two particles lie in different threads' rows
  // Counters that the threads raise (release) and wait on (acquire). Every thread drifts and
  // evaluates as often as every other, so its own count is the one to wait for.
  struct alignas(64) ReadyFlag {
    std::atomic<std::uint64_t> boundary_passes{0};  // force passes whose boundary rods are done
    std::atomic<std::uint64_t> reach_drifts{0};     // drifts of the rows that lower threads' rods read
    std::atomic<std::uint64_t> drifts{0};           // drifts of all the thread's rows
    // With meshes or listed pairs across the rows: contact passes done (the higher threads
    // then add this thread's halo), and rows ready for the mesh pass (halo added, beam loads
    // gathered, candidate lists found).
    std::atomic<std::uint64_t> contacts{0};
    std::atomic<std::uint64_t> beam_passes{0};  // beam passes whose bonds' loads are all in the buffer
    std::atomic<std::uint64_t> mesh_ready{0};
    std::atomic<std::uint64_t> bodies_moved{0};  // thread 0's only: the bodies moved, reaches found
  };
  std::unique_ptr<ReadyFlag[]> ready_;
  // Thread t raises its own counter (release) and waits until every lower thread has raised
  // its counter as often (the contacts' and the beam passes' flags).
  void announce_and_wait_for_lower(int t, std::atomic<std::uint64_t> ReadyFlag::*counter, double* tally);
  // The mesh passes done, by whichever thread ran them, and the thread that runs the next one
  // (chosen by the last pass from its lists; read by every thread after the step's
  // wait_for_drifts, which orders it after that pass).
  struct alignas(64) MeshPassFlag {
    std::atomic<std::uint64_t> passes{0};
    std::atomic<int> next_thread{0};
  };
  MeshPassFlag mesh_flag_;
  // The stop answers in advance() (a StepObserver's or a StepStopTest's), by the thread that
  // gave them, and whether the last one asked to stop (written before the count is raised).
  struct alignas(64) ObserverFlag {
    std::atomic<std::uint64_t> calls{0};
    std::atomic<bool> stop{false};
  };
  ObserverFlag observer_flag_;

  // accumulated energy terms [J]
  double plastic_ = 0, viscous_ = 0, friction_ = 0, broken_energy_ = 0, external_ = 0;
  double heat_generated_ = 0, heat_through_held_ = 0, initial_energy_ = 0;
  double external_power_ = 0;  // -sum F . v over prescribed particles at the last force evaluation [W]
  PhaseTimes phases_;

  struct NewmarkWorkspace;
  std::unique_ptr<NewmarkWorkspace> newmark_;  // created on the first implicit step
  int heat_substeps_ = 1;
  int newton_iterations_ = 0, max_newton_iterations_ = 0;
  std::uint64_t factorizations_ = 0;
  double newmark_viscous_power_ = std::numeric_limits<double>::quiet_NaN();  // at the last committed state [W]
  std::string solver_failure_;  // set when an implicit step failed; run() stops on it

  std::vector<RigidBody> bodies_;
  MeshContacts mesh_contacts_;
  std::vector<SurfaceHeat> surface_heat_;  // per body; one without patches is adiabatic
  MeshContactLaw mesh_law_;
  double mesh_elastic_ = 0;     // energy in the mesh contacts at the last evaluation [J]
  double body_load_work_ = 0;   // sum of the bodies' load_work() at the last evaluation [J]
};

}  // namespace demcal::solver
