#include "solver/scenarios/charpy.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/packing_fcc.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {
namespace {

constexpr double kAnvilRadius = 1e-3;    // ISO 148-1 support radius [m]
constexpr double kStrikerRadius = 2e-3;  // ISO 148-1 striker edge radius [m]
constexpr double kClearTime = 50e-6;     // no striker force for this long: it is clear [s]

// A cylinder of `radius` along y from y0 to y1 through (x, z), as overlapping spheres of that
// radius every quarter radius (charpy.h). Returns the indices added.
ParticleGroup add_cylinder(Particles& p, double x, double z, double y0, double y1, double radius) {
  ParticleGroup g;
  const int n = std::max(2, static_cast<int>(std::ceil((y1 - y0) / (0.25 * radius))) + 1);
  for (int k = 0; k < n; ++k) {
    const double y = y0 + (y1 - y0) * k / (n - 1);
    g.push_back(static_cast<std::uint32_t>(p.add(x, y, z, radius, 1.0, 0.0, 293.15)));
  }
  return g;
}

}  // namespace

CharpyScenario::CharpyScenario() {
  specs_ = pick_parameters({"rod_modulus", "yield_strain", "hardening_ratio", "max_strain", "rod_damping", "density",
                            "heat_capacity", "thermal_conductivity", "taylor_quinney", "contact_modulus", "friction",
                            "particle_radius", "packing", "seed", "workpiece_length", "workpiece_height",
                            "workpiece_width", "notch_depth", "notch_angle", "span", "hammer_velocity", "hammer_mass",
                            "time_step_safety", "end_time"});
  // quick: the full-size specimen with 1 mm spheres (about 1,400 particles): coarse, but the
  // bar, notch and span keep their size, so the absorbed energy stays of the real order and a
  // calibration of max_strain can reach 6.99 J on it.
  presets_["quick"] = {{"particle_radius", 1e-3}, {"time_step_safety", 0.7}};
  // paper: Table 14.3's regular specimen (r = 0.4 mm, about 16,000 particles in 10 x 10 x 55 mm).
  presets_["paper"] = {{"particle_radius", 0.4e-3}, {"time_step_safety", 0.5}};
  results_ = {{"absorbed_energy", "J"}, {"absorbed_energy_book", "J"}, {"peak_force", "N"},
              {"broken_rods", ""},      {"fractured", ""},             {"final_striker_velocity", "m/s"}};
}

ScenarioResult CharpyScenario::run(const ParameterSet& given, const RunContext& context) const {
  auto resolved = complete(*this, given);
  if (auto* e = std::get_if<ScenarioError>(&resolved)) return *e;
  const ParamValues v(std::get<ParameterSet>(resolved));
  const double r = v.real("particle_radius");
  const double length = v.real("workpiece_length"), width = v.real("workpiece_width"),
               height = v.real("workpiece_height");
  const double notch = v.real("notch_depth"), half_angle = 0.5 * v.real("notch_angle") * std::numbers::pi / 180;
  const double span = v.real("span");
  if (notch >= 0.5 * height) {
    return refuse({"notch_depth", "workpiece_height"}, "notch_depth = " + num(notch) +
                                                           " must be below half the workpiece_height = " + num(height));
  }
  if (notch > 0 && 2 * r > notch) {
    return refuse({"particle_radius", "notch_depth"},
                  "particle_radius = " + num(r) + " is too large to fill the notch: its diameter exceeds notch_depth = " +
                      num(notch));
  }
  if (span + 2 * kAnvilRadius >= length) {
    return refuse({"span", "workpiece_length"}, "span = " + num(span) + " plus the anvils' radii leaves no bearing on a " +
                                                    num(length) + " m workpiece_length");
  }

  // Specimen, centred on x = 0 with a lattice plane there (charpy.h).
  Box box{-0.5 * length, 0, 0, 0.5 * length, width, height};
  if (v.choice("packing") == "fcc") {
    const double half = 0.5 * fcc_lattice_constant(r);
    const double k = std::floor(0.5 * length / half);
    box.x0 = -k * half, box.x1 = k * half * (1 + 1e-12);
  }
  auto packed = pack_box(v, box);
  if (auto* e = std::get_if<ScenarioError>(&packed)) return *e;
  PackedBlock& block = std::get<PackedBlock>(packed);
  const Particles& raw = block.particles;
  const double z_bottom = *std::min_element(raw.z.begin(), raw.z.end());
  const double z_top = *std::max_element(raw.z.begin(), raw.z.end());
  double y_lo = raw.y[0], y_hi = raw.y[0];
  for (double y : raw.y) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  Particles particles;
  particles.reserve(raw.size() + 200);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double depth = raw.z[i] - z_bottom;  // above the notched face
    if (depth < notch && std::abs(raw.x[i]) < (notch - depth) * std::tan(half_angle)) continue;
    particles.add(raw.x[i], raw.y[i], raw.z[i], raw.radius[i], 1.0, 0.0, 293.15);
  }
  const auto specimen_count = static_cast<std::uint32_t>(particles.size());
  // Fixtures, a small gap (5% of a radius) away so that no rod joins them to the specimen.
  const double gap = 0.05 * r;
  const ParticleGroup anvil_l =
      add_cylinder(particles, -0.5 * span, z_bottom - r - gap - kAnvilRadius, y_lo - r, y_hi + r, kAnvilRadius);
  const ParticleGroup anvil_r =
      add_cylinder(particles, 0.5 * span, z_bottom - r - gap - kAnvilRadius, y_lo - r, y_hi + r, kAnvilRadius);
  const double striker_z0 = z_top + r + gap + kStrikerRadius;
  const ParticleGroup striker = add_cylinder(particles, 0.0, striker_z0, y_lo - r, y_hi + r, kStrikerRadius);

  SimulationOptions options = material_options(v, context.threads);
  options.packing_fraction = block.packing_fraction;
  options.rods.gap_tolerance = block.gap_tolerance;
  ParameterError error;
  auto sim = Simulation::create(std::move(particles), options, &error);
  if (sim == nullptr) return refuse(error);
  sim->fix(anvil_l);
  sim->fix(anvil_r);
  const double mass = v.real("hammer_mass"), v0 = v.real("hammer_velocity");
  double v_mid = -v0;  // leapfrog half-step velocity of the striker (along z)
  sim->prescribe_velocity(striker, {0, 0, v_mid});
  const double striker_ke0 = [&] {
    double e = 0;
    for (std::uint32_t i : striker) e += 0.5 * sim->particles().mass[i] * v0 * v0;
    return e;
  }();

  const double end_time = v.real("end_time") > 0 ? v.real("end_time") : 2.0 * (height + gap) / v0 + 10 * kClearTime;
  const double dt = sim->time_step();
  const std::uint64_t sample_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(end_time / dt) / 4000);
  std::vector<double> ts, travel, force, absorbed;
  double velocity = -v0, peak = 0, last_contact = 0;
  bool fractured = false;
  std::vector<std::uint8_t> member(sim->particles().size(), 0);
  std::fill(member.begin(), member.begin() + specimen_count, 1);
  const double min_piece = 0.1 * specimen_count;

  StepLoop loop(*sim, context, end_time);
  loop.after_step = [&] {
    const double f = sim->resultant_force(striker)[2];  // the specimen pushes the striker up: f > 0
    velocity = v_mid + 0.5 * dt * f / mass;
    v_mid += dt * f / mass;
    sim->prescribe_velocity(striker, {0, 0, v_mid});
    if (f != 0) last_contact = sim->time();
    peak = std::max(peak, std::abs(f));
    if (sim->steps() % sample_every != 0) return;
    ts.push_back(sim->time());
    travel.push_back(striker_z0 - sim->particles().z[striker[0]]);
    force.push_back(f);
    absorbed.push_back(0.5 * mass * (v0 * v0 - velocity * velocity));
  };
  loop.stop_when = [&]() -> std::string {
    if (!fractured && sim->broken_rods() > 0) {
      const std::vector<std::size_t> pieces = piece_sizes(*sim, member);
      fractured = pieces.size() >= 2 && static_cast<double>(pieces[1]) >= min_piece;
    }
    if (fractured && sim->time() - last_contact > kClearTime) return "specimen fractured and striker clear";
    if (striker_z0 - sim->particles().z[striker[0]] > height) return "striker travelled the specimen height";
    return "";
  };
  const LoopOutcome outcome = loop.run();
  if (!outcome.ok) return outcome.error;

  const EnergyBook book = sim->energy();
  double striker_ke = 0;
  for (std::uint32_t i : striker) {
    const Particles& q = sim->particles();
    striker_ke += 0.5 * q.mass[i] * (q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i]);
  }
  ScenarioOutput out;
  out.provenance = provenance_of(*sim, outcome);
  out.scalars = {{"absorbed_energy", 0.5 * mass * (v0 * v0 - velocity * velocity), "J"},
                 // External work on the specimen by the striker's spheres, less their own kinetic
                 // energy change: the energy book's view of the same quantity.
                 {"absorbed_energy_book", book.external_work - (striker_ke - striker_ke0), "J"},
                 {"peak_force", peak, "N"},
                 {"broken_rods", static_cast<double>(sim->broken_rods()), ""},
                 {"fractured", fractured ? 1.0 : 0.0, ""},
                 {"final_striker_velocity", -velocity, "m/s"}};
  out.series.push_back(make_series("striker_vs_time", {"time", "displacement", "force", "absorbed_energy"},
                                   {"s", "m", "N", "J"}, {ts, travel, force, absorbed}));
  out.series.push_back(make_series("striker_vs_displacement", {"displacement", "force", "absorbed_energy"},
                                   {"m", "N", "J"}, {travel, force, absorbed}));
  return out;
}

}  // namespace demcal::solver
