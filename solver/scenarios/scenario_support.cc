#include "solver/scenarios/scenario_support.h"
#include "solver/parameter_error.h"

#include "solver/rod_law.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>

#include "solver/packing_fcc.h"
#include "solver/packing_inflated.h"
#include "solver/scenarios/scenario_checkpoint.h"

namespace demcal::solver {
namespace {
constexpr double kInflatedGapTolerance = 0.05;
}  // namespace

ScenarioError refuse(std::vector<std::string> names, const std::string& rule) {
  ScenarioError e;
  e.kind = ScenarioError::Kind::kRefusedParameters;
  std::string head;
  for (const std::string& n : names) head += (head.empty() ? "" : ", ") + n;
  e.message = head + ": " + rule;
  e.parameters = std::move(names);
  return e;
}

ScenarioError refuse(const ParameterError& error) { return refuse(error.names, error.rule); }

Result<ParameterSet, ScenarioError> complete(const Scenario& scenario, const ParameterSet& given) {
  return resolve_parameters(scenario, "", given);
}

Result<SimulationOptions, ScenarioError> material_options(const ParamValues& v, int threads, RowBalance balance) {
  SimulationOptions o;
  const auto set = [&](const char* name, double& field) {
    const double x = v.real(name);
    if (std::isfinite(x)) field = x;
  };
  set("rod_modulus", o.rods.rod_modulus);
  set("yield_strain", o.rods.yield_strain);
  set("hardening_ratio", o.rods.hardening_ratio);
  set("max_strain", o.rods.max_strain);
  set("rod_damping", o.rods.rod_damping);
  set("density", o.material.density);
  set("heat_capacity", o.material.specific_heat);
  set("thermal_conductivity", o.material.conductivity);
  set("taylor_quinney", o.heat.taylor_quinney);
  set("contact_modulus", o.contact.contact_modulus);
  set("friction", o.contact.friction);
  set("rolling_friction", o.contact.rolling_friction);
  set("sphere_rolling_friction", o.contact.sphere_rolling_friction);
  o.contact.bonded_pairs = v.integer("bonded_contact") == 1;  // absent: 0, off
  if (v.choice("bond_model") == "beam") o.rods.bond_model = BondModel::kBeam;  // absent: the chapter's rod
  if (v.choice("sphere_rotation") == "none") o.sphere_rotation = false;  // absent: free spin
  set("time_step_safety", o.time_step_safety);
  if (v.choice("integrator") == "newmark") {  // absent (a scenario without the choice): Verlet
    o.integrator = Integrator::kNewmark;
    set("newmark_step_factor", o.newmark.step_factor);
  }
  o.threads = std::max(threads, 1);
  o.row_balance = balance;
  const double r_ref = v.real("max_strain_radius"), r = v.real("particle_radius");
  if (r_ref > 0 && r > 0) {  // absent (NaN) or 0: eq. (5) as it stands
    const double eps = scaled_rupture_strain(o.rods.rod_modulus, o.rods.yield_strain, o.rods.hardening_ratio,
                                             o.rods.max_strain, r_ref, r);
    if (!(eps > o.rods.yield_strain)) {
      return refuse({"max_strain", "max_strain_radius", "particle_radius", "yield_strain"},
                    "max_strain = " + num(o.rods.max_strain) + " at max_strain_radius = " + num(r_ref) +
                        " scales to a rupture strain of " + num(eps) + " at particle_radius = " + num(r) +
                        ", not above yield_strain = " + num(o.rods.yield_strain) +
                        ": the rods would break before they yield; use smaller spheres or a larger max_strain");
    }
    o.rods.max_strain = eps;
  }
  return o;
}

std::optional<ScenarioError> box_refusal(const ParamValues& v, const Box& box) {
  const double r = v.real("particle_radius");
  const std::string packing = v.choice("packing").empty() ? "fcc" : v.choice("packing");
  if (packing != "fcc" && packing != "inflated") return refuse({"packing"}, "packing = " + packing + ": unknown packing");
  // Refused before anything is allocated: a 1 m specimen of 1 um spheres would ask for
  // some 1e17 particles. Both packings fill at most the fcc fraction.
  {
    const double volume = (box.x1 - box.x0) * (box.y1 - box.y0) * (box.z1 - box.z0);
    const double estimate = volume * kFccPackingFraction / (4.0 / 3.0 * 3.14159265358979323846 * r * r * r);
    if (!(estimate <= static_cast<double>(kMaxParticles))) {
      return refuse({"particle_radius", "workpiece_length", "workpiece_width", "workpiece_height"},
                    "particle_radius = " + num(r) + " in this specimen gives about " + num(estimate) +
                        " particles, more than the limit " + std::to_string(kMaxParticles) +
                        " (docs/reliability.md); use larger spheres or a smaller specimen");
    }
  }
  if (packing == "fcc") {
    const double a = fcc_lattice_constant(r);
    const double sx = box.x1 - box.x0, sy = box.y1 - box.y0, sz = box.z1 - box.z0;
    if (sx < a || sy < a || sz < a) {
      return refuse({"particle_radius", "workpiece_length", "workpiece_width", "workpiece_height"},
                    "particle_radius = " + num(r) + " gives a lattice cell of " + num(a) +
                        " m, larger than the specimen's smallest side " + num(std::min({sx, sy, sz})) + " m");
    }
  }
  return std::nullopt;
}

std::optional<ScenarioError> material_refusal(const ParamValues& v) {
  auto material = material_options(v, 1);
  if (!material) return material.error();
  if (auto e = validate(*material)) return refuse(*e);
  return std::nullopt;
}

std::optional<ScenarioError> check_before_run(
    const Scenario& scenario, const ParameterSet& given,
    const std::function<std::optional<ScenarioError>(const ParamValues&)>& specimen,
    const std::function<Box(const ParamValues&)>& box) {
  auto resolved = complete(scenario, given);
  if (!resolved) return resolved.error();
  const ParamValues v(*resolved);
  if (specimen) {
    if (auto e = specimen(v)) return e;
  }
  if (auto e = box_refusal(v, box(v))) return e;
  return material_refusal(v);
}

Result<PackedBlock, ScenarioError> pack_box(const ParamValues& v, const Box& box) {
  const double r = v.real("particle_radius");
  const std::string packing = v.choice("packing").empty() ? "fcc" : v.choice("packing");
  PackedBlock out;
  out.packing = packing;
  if (auto e = box_refusal(v, box)) return *e;
  if (packing == "fcc") {
    const double a = fcc_lattice_constant(r);
    const double sx = box.x1 - box.x0, sy = box.y1 - box.y0, sz = box.z1 - box.z0;
    out.packing_fraction = kFccPackingFraction;
    out.lattice_constant = a;
    const double angle = v.real("lattice_angle");  // NaN where the scenario does not declare it
    if (!(std::isfinite(angle) && angle != 0)) {
      add_fcc_block(out.particles, {.radius = r, .size_x = sx, .size_y = sy, .size_z = sz,
                                    .origin_x = box.x0, .origin_y = box.y0, .origin_z = box.z0});
      return out;
    }
    // The lattice turned about y by `angle`: a block covering the box's x-z rectangle in any
    // turn, turned about the box's centre, cut to the box. y is untouched, so a y period of
    // whole cells stays one.
    const double cx = 0.5 * (box.x0 + box.x1), cz = 0.5 * (box.z0 + box.z1), half = 0.5 * std::hypot(sx, sz) + a;
    Particles cover;
    add_fcc_block(cover, {.radius = r, .size_x = 2 * half, .size_y = sy, .size_z = 2 * half,
                          .origin_x = cx - half, .origin_y = box.y0, .origin_z = cz - half});
    const double c = std::cos(angle * std::numbers::pi / 180), s = std::sin(angle * std::numbers::pi / 180);
    const double tol = 1e-9 * a;
    struct Site {
      double x, y, z;
    };
    std::vector<Site> kept;
    for (std::size_t i = 0; i < cover.size(); ++i) {
      const double dx = cover.x[i] - cx, dz = cover.z[i] - cz;
      const Site q{cx + c * dx + s * dz, cover.y[i], cz - s * dx + c * dz};
      if (q.x >= box.x0 - tol && q.x <= box.x1 + tol && q.z >= box.z0 - tol && q.z <= box.z1 + tol) kept.push_back(q);
    }
    // z-major, as add_fcc_block orders, so that bonded neighbours keep nearby indices.
    std::sort(kept.begin(), kept.end(), [&](const Site& p, const Site& q) {
      const double lp = std::floor((p.z - box.z0) / (0.5 * a)), lq = std::floor((q.z - box.z0) / (0.5 * a));
      if (lp != lq) return lp < lq;
      if (p.y != q.y) return p.y < q.y;
      return p.x < q.x;
    });
    out.particles.reserve(kept.size());
    for (const Site& q : kept) out.particles.add(q.x, q.y, q.z, r, 1.0, 0.0, 293.15);
    return out;
  }
  if (packing == "inflated") {
    // Section 14.3.2.3's second random approach (packing_inflated.h), mono-disperse like
    // Table 14.3's specimens; the spheres stand for the box's volume at the fraction reached.
    InflatedPackingOptions o;
    o.lower = {box.x0, box.y0, box.z0};
    o.upper = {box.x1, box.y1, box.z1};
    o.mean_radius = r;
    o.seed = static_cast<std::uint64_t>(v.integer("seed"));
    auto made = make_inflated_packing(o);
    if (!made) {
      return refuse({"packing", "particle_radius", "seed"},
                    "packing = inflated could not be built: " + made.error().message());
    }
    const InflatedPacking& packed = *made;
    out.particles.reserve(packed.x.size());
    for (std::size_t i = 0; i < packed.x.size(); ++i) {
      out.particles.add(packed.x[i], packed.y[i], packed.z[i], packed.radius[i], 1.0, 0.0, 293.15);
    }
    out.packing_fraction = packed.packing_fraction;
    out.gap_tolerance = kInflatedGapTolerance;
    return out;
  }
  return refuse({"packing"}, "packing = " + packing + ": unknown packing");
}

LoopOutcome StepLoop::run() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  LoopOutcome out;
  const std::uint64_t interval = std::max<std::uint64_t>(check_interval, 1);
  const double tolerance = sim_.options().divergence_tolerance;
  // The balance error is relative to E_0 + |W_external|, and a specimen at rest with a rigid
  // tool not yet touching has both at round-off (1e-30 J): an absolute floor, one millionth of
  // the elastic energy of one rod at yield (1/2 E eps_y^2 A L0 for the first particle's size),
  // keeps round-off from reading as divergence.
  const double r0 = sim_.particles().size() > 0 ? sim_.particles().radius[0] : 0.0;
  const RodParameters& rods = sim_.options().rods;
  const double floor = 1e-6 * 0.5 * rods.rod_modulus * rods.yield_strain * rods.yield_strain * 3.14159265358979 * r0 *
                       r0 * 2 * r0;
  std::uint64_t n = checkpoint != nullptr && checkpoint->resumed() ? checkpoint->loop_count() : 0;
  // A run of more than kMaxSteps steps is refused up front when end_time says so, and stopped
  // there otherwise (a stop condition that never comes true).
  const double dt = sim_.time_step();
  if (end_time_ > 0 && dt > 0 && (end_time_ - sim_.time()) / dt > static_cast<double>(kMaxSteps)) {
    out.ok = false;
    out.error.kind = ScenarioError::Kind::kRefusedParameters;
    out.error.message = "end_time " + num(end_time_) + " s at a time step of " + num(dt) + " s is " +
                        num((end_time_ - sim_.time()) / dt) + " steps, more than the limit " +
                        std::to_string(kMaxSteps) + " (docs/reliability.md); use larger spheres or a shorter run";
    return out;
  }
  // Snapshots: a frame before the first step, every frame_interval steps and at the end. Off,
  // they cost one compare per step (next_frame stays at UINT64_MAX).
  const bool snapshots = context_.frames != nullptr && context_.snapshots.on();
  std::uint64_t frame_interval = UINT64_MAX, next_frame = UINT64_MAX, last_frame = UINT64_MAX;
  auto capture = [&]() -> bool {
    last_frame = sim_.steps();
    if (std::string e = context_.frames->capture(sim_); !e.empty()) {
      out.ok = false;
      out.error.kind = ScenarioError::Kind::kInternal;
      out.error.message = "snapshots: " + e;
      return false;
    }
    return true;
  };
  if (snapshots) {
    if (context_.snapshots.kind == SnapshotSchedule::Kind::kEvery) {
      frame_interval = context_.snapshots.n;
    } else {
      const double dt = sim_.time_step();
      const double total = end_time_ > 0 && dt > 0 ? std::ceil((end_time_ - sim_.time()) / dt) : 0.0;
      const std::uint64_t gaps = std::max<std::uint64_t>(context_.snapshots.n - 1, 1);
      frame_interval = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(total / static_cast<double>(gaps))));
    }
    // A run resumed from a checkpoint continues the schedule (its frames start at the resume:
    // the frames of the killed attempt went with its temporary file).
    next_frame = (n / frame_interval + 1) * frame_interval;
    if (!capture()) {
      out.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
      return out;
    }
  }
  while (true) {
    if (end_time_ > 0 && sim_.time() >= end_time_ * (1.0 - 1e-12)) {
      out.stop_reason = "end_time";
      break;
    }
    if (n >= kMaxSteps) {
      out.ok = false;
      out.error.kind = ScenarioError::Kind::kInternal;
      out.error.message = "stopped after the step limit " + std::to_string(kMaxSteps) + " at t = " +
                          num(sim_.time()) + " s without reaching its stop condition (docs/reliability.md)";
      break;
    }
    if (!observe_step && !state_wanted && !full_state_at) {
      sim_.step();
      if (after_step) after_step();
      ++n;
    } else {
      // The steps up to the next check, frame, end or full-state step in one call; the
      // stop test may end it sooner. The end as the loop's own test finds it, step by step.
      std::uint64_t batch = interval - n % interval;
      if (next_frame != UINT64_MAX) batch = std::min(batch, next_frame - n);
      batch = std::min(batch, kMaxSteps - n);
      if (end_time_ > 0) {
        double t = sim_.time();
        std::uint64_t k = 0;
        while (k < batch && !(t >= end_time_ * (1.0 - 1e-12))) t += dt, ++k;
        batch = std::max<std::uint64_t>(k, 1);
      }
      const std::uint64_t s0 = sim_.steps();
      if (full_state_at) {
        for (std::uint64_t k = 1; k < batch; ++k) {
          if (full_state_at(s0 + k)) {
            batch = k;
            break;
          }
        }
      }
      bool asked = false;  // by the stop test, at the last step it saw
      Simulation::StepStopTest stop_after;
      if (state_wanted) stop_after = [&](std::uint64_t step, double time) { return asked = state_wanted(step, time); };
      const std::uint64_t ran = sim_.advance(batch, observe_step, stop_after);
      n += ran;
      if (ran < batch && !asked) {  // the implicit step did not converge: the state is that before it
        out.ok = false;
        out.error.kind = ScenarioError::Kind::kDiverged;
        out.error.message = "diverged_solver at step " + std::to_string(sim_.steps()) + ", t = " + num(sim_.time()) +
                            " s: " + sim_.solver_failure();
        break;
      }
      if (after_step && (asked || (full_state_at && full_state_at(sim_.steps())))) after_step();
    }
    if (n == next_frame) {
      next_frame += frame_interval;
      if (!capture()) break;
    }
    if (n % interval != 0) continue;
    const EnergyBook book = sim_.energy();
    const double total = book.stored() + book.dissipated() + book.external_work;
    const double scale = std::abs(book.initial) + std::abs(book.external_work);
    if (!std::isfinite(total) || std::abs(book.balance_residual()) > tolerance * std::max(scale, floor)) {
      out.ok = false;
      out.error.kind = ScenarioError::Kind::kDiverged;
      out.error.message = std::string(std::isfinite(total) ? "diverged_energy" : "diverged_non_finite") +
                          " at step " + std::to_string(sim_.steps()) + ", t = " + num(sim_.time()) +
                          " s, energy balance error " + num(book.balance_error()) +
                          " (lower time_step_safety or particle speeds)";
      break;
    }
    if (context_.cancel != nullptr && context_.cancel->load()) {
      out.ok = false;
      out.error.kind = ScenarioError::Kind::kCancelled;
      out.error.message = "cancelled at step " + std::to_string(sim_.steps()) + ", t = " + num(sim_.time()) + " s";
      break;
    }
    if (context_.progress) context_.progress(sim_.time(), end_time_);
    if (stop_when) {
      if (std::string reason = stop_when(); !reason.empty()) {
        out.stop_reason = "stop_condition: " + reason;
        break;
      }
    }
    if (checkpoint != nullptr && checkpoint->due()) (void)checkpoint->save(sim_, n);
  }
  if (snapshots && out.ok && last_frame != sim_.steps()) (void)capture();
  out.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

ScenarioProvenance provenance_of(const Simulation& sim, const LoopOutcome& outcome) {
  ScenarioProvenance p;
  p.particles = static_cast<long long>(sim.particles().size());
  p.rods = static_cast<long long>(sim.rods().size());
  p.time_step = sim.time_step();
  p.steps = static_cast<long long>(sim.steps());
  p.simulated_time = sim.time();
  p.wall_time = outcome.wall_time;
  p.energy_balance_error = std::abs(sim.energy().balance_error());
  p.stop_reason = outcome.stop_reason;
  p.threads = sim.options().threads;
  return p;
}

SeriesResult make_series(std::string name, std::vector<std::string> columns, std::vector<std::string> units,
                         std::vector<std::vector<double>> values) {
  return SeriesResult{std::move(name), std::move(columns), std::move(units), std::move(values)};
}

std::vector<std::size_t> piece_sizes(const Simulation& sim, const std::vector<std::uint8_t>& member) {
  const std::size_t n = sim.particles().size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const Rods& rods = sim.rods();
  const auto in = [&](std::uint32_t i) { return member.empty() || member[i] != 0; };
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!in(i)) continue;
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods.second[r];
      if (rods.broken[r] || !in(j)) continue;
      const std::uint32_t a = find(i), b = find(j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::size_t> count(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (in(i)) ++count[find(i)];
  }
  std::vector<std::size_t> sizes;
  for (std::size_t c : count) {
    if (c > 0) sizes.push_back(c);
  }
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

}  // namespace demcal::solver
