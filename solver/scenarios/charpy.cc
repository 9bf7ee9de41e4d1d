#include "solver/scenarios/charpy.h"

#include "solver/checkpoint_io.h"
#include "solver/scenarios/scenario_checkpoint.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/mesh.h"
#include "solver/packing_fcc.h"
#include "solver/rigid_body.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {
namespace {

constexpr double kAnvilRadius = 1e-3;    // ISO 148-1 support radius [m]
constexpr double kStrikerRadius = 2e-3;  // ISO 148-1 striker edge radius [m]
constexpr double kClearTime = 50e-6;     // no striker force for this long: it is clear [s]
constexpr int kFacets = 32;              // facets of the anvils' and striker's round edges
constexpr double kStrikerAngle = 30;     // ISO 148-1 striker included angle [deg]

// The specimen's and fixtures' refusals (charpy.h).
std::optional<ScenarioError> specimen_refusal(const ParamValues& v) {
  const double r = v.real("particle_radius");
  const double length = v.real("workpiece_length"), height = v.real("workpiece_height");
  const double notch = v.real("notch_depth"), span = v.real("span");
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
  return std::nullopt;
}

// The bar's box, centred on x = 0 with a lattice plane there for fcc (charpy.h).
Box specimen_box(const ParamValues& v) {
  const double length = v.real("workpiece_length");
  Box box{-0.5 * length, 0, 0, 0.5 * length, v.real("workpiece_width"), v.real("workpiece_height")};
  if (v.choice("packing") == "fcc") {
    const double half = 0.5 * fcc_lattice_constant(v.real("particle_radius"));
    const double k = std::floor(0.5 * length / half);
    box.x0 = -k * half, box.x1 = k * half * (1 + 1e-12);
  }
  return box;
}

}  // namespace

std::optional<ScenarioError> CharpyScenario::check(const ParameterSet& given) const {
  return check_before_run(*this, given, specimen_refusal, specimen_box);
}

CharpyScenario::CharpyScenario() {
  specs_ = pick_parameters({"rod_modulus", "yield_strain", "hardening_ratio", "max_strain", "max_strain_radius", "rod_damping", "density",
                            "heat_capacity", "thermal_conductivity", "taylor_quinney", "contact_modulus", "friction", "rolling_friction", "sphere_rolling_friction", "bonded_contact", "bond_model", "sphere_rotation",
                            "particle_radius", "packing", "seed", "workpiece_length", "workpiece_height",
                            "workpiece_width", "notch_depth", "notch_angle", "span", "hammer_velocity", "hammer_mass",
                            "time_step_safety", "end_time"});
  // Both presets break the bar as the chapter's does: beam bonds with bonded Hertz (the
  // chapter's central rods fold it about a pin joint and never separate it; docs/validation.md,
  // charpy, issue 17), and max_strain meant at the paper's 0.4 mm spheres (crack band scaling),
  // so a max_strain calibrated on quick carries over to paper. Beam bonds need half the rods'
  // time_step_safety for an energy book within 1e-3 (their yield and breaks are not smooth).
  // quick: the full-size specimen with 1 mm spheres (1,240 particles): coarse, but the bar,
  // notch and span keep their size, and with the scaling it absorbs the paper bar's energy
  // within 10 % at max_strain 0.07-0.09.
  presets_["quick"] = {{"particle_radius", 1e-3},        {"time_step_safety", 0.35},
                       {"bond_model", std::string("beam")}, {"bonded_contact", 1.0},
                       {"max_strain_radius", 0.4e-3}};
  // paper: Table 14.3's regular specimen (r = 0.4 mm, 15,642 particles in 10 x 10 x 55 mm).
  presets_["paper"] = {{"particle_radius", 0.4e-3},       {"time_step_safety", 0.25},
                       {"bond_model", std::string("beam")}, {"bonded_contact", 1.0},
                       {"max_strain_radius", 0.4e-3}};
  results_ = {{"absorbed_energy", "J"},
              {"absorbed_energy_book", "J"},
              {"peak_force", "N"},
              {"broken_rods", ""},
              {"fractured", ""},
              {"final_striker_velocity", "m/s"},
              {"plastic_work_broken_bonds", "J"},
              {"plastic_work_intact_bonds", "J"},
              {"broken_bond_energy", "J"},
              {"kinetic_energy_left", "J"},
              {"elastic_energy_left", "J"},
              {"contact_dissipation", "J"}};
}

ScenarioResult CharpyScenario::run(const ParameterSet& given, const RunContext& context) const {
  auto resolved = complete(*this, given);
  if (!resolved) return resolved.error();
  const ParamValues v(resolved.value());
  const double r = v.real("particle_radius");
  const double height = v.real("workpiece_height");
  const double notch = v.real("notch_depth"), half_angle = 0.5 * v.real("notch_angle") * std::numbers::pi / 180;
  const double span = v.real("span");
  if (auto e = specimen_refusal(v)) return *e;

  // Specimen, centred on x = 0 with a lattice plane there (charpy.h).
  auto packed = pack_box(v, specimen_box(v));
  if (!packed) return packed.error();
  PackedBlock& block = packed.value();
  const Particles& raw = block.particles;
  const double z_bottom = *std::min_element(raw.z.begin(), raw.z.end());
  const double z_top = *std::max_element(raw.z.begin(), raw.z.end());
  double y_lo = raw.y[0], y_hi = raw.y[0];
  for (double y : raw.y) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  Particles particles;
  particles.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double depth = raw.z[i] - z_bottom;  // above the notched face
    if (depth < notch && std::abs(raw.x[i]) < (notch - depth) * std::tan(half_angle)) continue;
    particles.add(raw.x[i], raw.y[i], raw.z[i], raw.radius[i], 1.0, 0.0, 293.15);
  }
  const auto specimen_count = static_cast<std::uint32_t>(particles.size());

  auto material = material_options(v, context.threads, context.row_balance);
  if (!material) return material.error();
  SimulationOptions options = material.value();
  options.packing_fraction = block.packing_fraction;
  options.rods.gap_tolerance = block.gap_tolerance;
  auto created = Simulation::create(std::move(particles), options);
  if (!created) return refuse(created.error());
  std::unique_ptr<Simulation> sim = std::move(created).value();

  // Fixtures (charpy.h), a small gap (5% of a radius) away from the specimen's envelope.
  const double gap = 0.05 * r, y_mid = 0.5 * (y_lo + y_hi), half_length = 0.5 * (y_hi - y_lo) + 2 * r;
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  for (const double side : {-1.0, 1.0}) {
    auto anvil = make_cylinder(kAnvilRadius, half_length, kFacets);
    if (!anvil) return refuse(anvil.error());
    const Eigen::Vector3d at(side * 0.5 * span, y_mid, z_bottom - r - gap - kAnvilRadius);
    auto added = sim->add_body(RigidBody::kinematic(std::move(anvil).value(), at, identity, KinematicMotion{}));
    if (!added) return refuse(added.error());
  }
  const double mass = v.real("hammer_mass"), v0 = v.real("hammer_velocity");
  const double striker_z0 = z_top + r + gap;  // the striker edge's lowest point
  {
    auto edge = make_rounded_wedge(kStrikerRadius, kStrikerAngle, height, half_length, kFacets);
    if (!edge) return refuse(edge.error());
    TranslatingMotion motion;
    motion.mass = mass;
    motion.velocity = Eigen::Vector3d(0, 0, -v0);
    motion.axis = Eigen::Vector3d::UnitZ();
    auto added = sim->add_body(
        RigidBody::translating(std::move(edge).value(), Eigen::Vector3d(0, y_mid, striker_z0), identity, motion));
    if (!added) return refuse(added.error());
  }
  const std::size_t striker = 2;

  // Without fracture the bar is pushed between the anvils: the striker travels the height
  // plus half the span at most.
  const double max_travel = height + 0.5 * span;
  const double end_time = v.real("end_time") > 0 ? v.real("end_time") : 1.2 * max_travel / v0 + 10 * kClearTime;
  const double dt = sim->time_step();
  const std::uint64_t sample_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(end_time / dt) / 4000);
  std::vector<double> ts, travel, force, absorbed;
  double peak = 0, last_contact = 0;
  bool fractured = false;
  std::vector<std::uint8_t> member(sim->particles().size(), 0);
  std::fill(member.begin(), member.begin() + specimen_count, 1);
  const double min_piece = 0.1 * specimen_count;
  // Checkpoints (RunContext::checkpoint): the samples so far, the peak, the last contact and
  // the fracture flag go with the simulation (striker included), so a resumed run ends
  // bit-identical. The striker is looked up after a resume, which replaces the simulation.
  ScenarioCheckpoint checkpoint(context);
  checkpoint.save_state = [&](std::ostream& o) {
    checkpoint::put(o, ts), checkpoint::put(o, travel), checkpoint::put(o, force), checkpoint::put(o, absorbed);
    checkpoint::put(o, peak), checkpoint::put(o, last_contact), checkpoint::put(o, static_cast<std::uint8_t>(fractured));
  };
  checkpoint.load_state = [&](std::istream& i) {
    std::vector<double> t1, d1, f1, a1;
    double pk = 0, lc = 0;
    std::uint8_t fr = 0;
    if (!(checkpoint::get(i, t1) && checkpoint::get(i, d1) && checkpoint::get(i, f1) && checkpoint::get(i, a1) &&
          checkpoint::get(i, pk) && checkpoint::get(i, lc) && checkpoint::get(i, fr))) {
      return false;
    }
    ts = std::move(t1), travel = std::move(d1), force = std::move(f1), absorbed = std::move(a1);
    peak = pk, last_contact = lc, fractured = fr != 0;
    return true;
  };
  checkpoint.resume(sim);
  const RigidBody& hammer = sim->bodies()[striker];
  const auto absorbed_now = [&] {
    const double w = hammer.velocity().z();
    return 0.5 * mass * (v0 * v0 - w * w);
  };

  StepLoop loop(*sim, context, end_time);
  loop.checkpoint = &checkpoint;
  // Every step, from the striker alone (inside the solver's region: StepLoop): the specimen's
  // push on it at this step's positions (loads not yet applied), its peak and last contact.
  loop.observe_step = [&](std::uint64_t, double time) {
    const double f = hammer.force.z();
    if (f != 0) last_contact = time;
    peak = std::max(peak, std::abs(f));
  };
  loop.full_state_at = [&](std::uint64_t step) { return step % sample_every == 0; };
  loop.after_step = [&] {
    if (sim->steps() % sample_every != 0) return;
    const double f = hammer.force.z();
    ts.push_back(sim->time());
    travel.push_back(striker_z0 - hammer.position().z());
    force.push_back(f);
    absorbed.push_back(absorbed_now());
  };
  loop.stop_when = [&]() -> std::string {
    if (!fractured && sim->broken_rods() > 0) {
      const std::vector<std::size_t> pieces = piece_sizes(*sim, member);
      fractured = pieces.size() >= 2 && static_cast<double>(pieces[1]) >= min_piece;
    }
    if (fractured && sim->time() - last_contact > kClearTime) return "specimen fractured and striker clear";
    if (striker_z0 - hammer.position().z() > max_travel) return "striker travelled the height plus half the span";
    return "";
  };
  const LoopOutcome outcome = loop.run();
  if (!outcome.ok) return outcome.error;

  const EnergyBook book = sim->energy();
  // Where the absorbed energy went (the energy book's terms at the end): the plastic work of
  // the bonds that broke and of those that did not, the elastic energy the broken ones held,
  // what is left moving or stored, and the contacts' dashpots and slip.
  double plastic_broken = 0, plastic_intact = 0;
  const Rods& rods = sim->rods();
  for (std::size_t k = 0; k < rods.size(); ++k) (rods.broken[k] ? plastic_broken : plastic_intact) += rods.plastic_work[k];
  ScenarioOutput out;
  out.provenance = provenance_of(*sim, outcome);
  out.scalars = {{"absorbed_energy", absorbed_now(), "J"},
                 // The bodies' work on the specimen (the anvils are at rest and do none): the
                 // energy book's view of the same quantity.
                 {"absorbed_energy_book", book.external_work, "J"},
                 {"peak_force", peak, "N"},
                 {"broken_rods", static_cast<double>(sim->broken_rods()), ""},
                 {"fractured", fractured ? 1.0 : 0.0, ""},
                 {"final_striker_velocity", -hammer.velocity().z(), "m/s"},
                 {"plastic_work_broken_bonds", plastic_broken, "J"},
                 {"plastic_work_intact_bonds", plastic_intact, "J"},
                 {"broken_bond_energy", book.broken_rods, "J"},
                 {"kinetic_energy_left", book.kinetic + book.rotational, "J"},
                 {"elastic_energy_left", book.rod_elastic + book.contact_elastic, "J"},
                 {"contact_dissipation", book.viscous + book.friction, "J"}};
  out.series.push_back(make_series("striker_vs_time", {"time", "displacement", "force", "absorbed_energy"},
                                   {"s", "m", "N", "J"}, {ts, travel, force, absorbed}));
  out.series.push_back(make_series("striker_vs_displacement", {"displacement", "force", "absorbed_energy"},
                                   {"m", "N", "J"}, {travel, force, absorbed}));
  return out;
}

}  // namespace demcal::solver
