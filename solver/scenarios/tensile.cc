#include "solver/scenarios/tensile.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/checkpoint_io.h"
#include "solver/scenarios/scenario_checkpoint.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {
namespace {

// Particles of the (001) layer nearest to `target` (within a quarter radius of it).
ParticleGroup layer_near(const Simulation& sim, double target, double radius) {
  const Particles& p = sim.particles();
  double best = p.z[0];
  for (double z : p.z) {
    if (std::abs(z - target) < std::abs(best - target)) best = z;
  }
  return sim.select([&](double, double, double z) { return std::abs(z - best) < 0.25 * radius; });
}

double mean_z(const Particles& p, const ParticleGroup& g) {
  double s = 0;
  for (std::uint32_t i : g) s += p.z[i];
  return s / static_cast<double>(g.size());
}

// The specimen's refusals (tensile.h) and the box it packs.
std::optional<ScenarioError> specimen_refusal(const ParamValues& v) {
  const double r = v.real("particle_radius"), length = v.real("workpiece_length");
  if (length < 8 * r) {
    return refuse({"workpiece_length", "particle_radius"},
                  "workpiece_length = " + num(length) + " must hold two clamps and a gauge: at least 8 particle_radius = " +
                      num(8 * r));
  }
  return std::nullopt;
}
Box specimen_box(const ParamValues& v) {
  return {0, 0, 0, v.real("workpiece_width"), v.real("workpiece_height"), v.real("workpiece_length")};
}

}  // namespace

std::optional<ScenarioError> TensileScenario::check(const ParameterSet& given) const {
  return check_before_run(*this, given, specimen_refusal, specimen_box);
}

TensileScenario::TensileScenario() {
  specs_ = pick_parameters({"rod_modulus", "yield_strain", "hardening_ratio", "max_strain", "max_strain_radius", {"rod_damping", 0.1},
                            "density", "heat_capacity", "thermal_conductivity", "taylor_quinney", "contact_modulus",
                            "friction", "bonded_contact", "bond_model", "sphere_rotation", "particle_radius", "packing", "seed", {"workpiece_length", 0.03},
                            {"workpiece_height", 0.006}, {"workpiece_width", 0.006}, "strain_rate",
                            "time_step_safety", "integrator", "newmark_step_factor", "end_time"});
  // quick: 4 x 4 x 12 cells of the chapter's spheres, about 1,000 particles, under 2 s. The
  // thin section reads E 4% below the lattice's E[100] (free edges; 2% at the paper's 10 mm).
  presets_["quick"] = {{"particle_radius", 0.4e-3}, {"workpiece_width", 4.6e-3}, {"workpiece_height", 4.6e-3},
                       {"workpiece_length", 13.7e-3}, {"strain_rate", 500.0}, {"time_step_safety", 0.4}};
  // paper: Table 14.3's spheres in a 10 x 10 mm section, 30 mm long (8,748 particles).
  presets_["paper"] = {{"particle_radius", 0.4e-3}, {"workpiece_width", 10e-3}, {"workpiece_height", 10e-3},
                       {"workpiece_length", 30e-3}, {"strain_rate", 50.0}};
  results_ = {{"youngs_modulus", "Pa"}, {"yield_stress", "Pa"}, {"tensile_strength", "Pa"},
              {"elongation_at_break", ""}, {"broken_rods", ""}};
}

ScenarioResult TensileScenario::run(const ParameterSet& given, const RunContext& context) const {
  auto resolved = complete(*this, given);
  if (!resolved) return resolved.error();
  const ParameterSet& values = resolved.value();
  const ParamValues v(values);
  const double r = v.real("particle_radius");
  if (auto e = specimen_refusal(v)) return *e;
  auto packed = pack_box(v, specimen_box(v));
  if (!packed) return packed.error();
  PackedBlock& block = packed.value();
  auto material = material_options(v, context.threads, context.row_balance);
  if (!material) return material.error();
  SimulationOptions options = material.value();
  options.packing_fraction = block.packing_fraction;
  options.rods.gap_tolerance = block.gap_tolerance;
  auto created = Simulation::create(std::move(block.particles), options);
  if (!created) return refuse(created.error());
  std::unique_ptr<Simulation> sim = std::move(created).value();

  const Particles& p = sim->particles();
  const double z_lo = *std::min_element(p.z.begin(), p.z.end());
  const double z_hi = *std::max_element(p.z.begin(), p.z.end());
  const double grip_length = z_hi - z_lo;
  // Two (001) layers in each clamp (layer spacing a/2 = 1.414 r).
  const ParticleGroup bottom = sim->select([&](double, double, double z) { return z < z_lo + 2 * r; });
  const ParticleGroup top = sim->select([&](double, double, double z) { return z > z_hi - 2 * r; });
  const ParticleGroup gauge_lo = layer_near(*sim, z_lo + 0.25 * grip_length, r);
  const ParticleGroup gauge_hi = layer_near(*sim, z_lo + 0.75 * grip_length, r);
  const double gauge0 = mean_z(p, gauge_hi) - mean_z(p, gauge_lo);

  // Load-bearing cross-section (see tensile.h).
  double area = v.real("workpiece_width") * v.real("workpiece_height");
  if (block.packing == "fcc") {
    const ParticleGroup mid = layer_near(*sim, z_lo + 0.5 * grip_length, r);
    const double plane = mean_z(p, mid) + 0.5 * r;  // between two (001) layers
    std::size_t crossing = 0;
    const Rods& rods = sim->rods();
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      for (std::uint32_t k = rods.row_start[i]; k < rods.row_start[i + 1]; ++k) {
        const std::uint32_t j = rods.second[k];
        if ((p.z[i] < plane) != (p.z[j] < plane)) ++crossing;
      }
    }
    area = static_cast<double>(crossing) * block.lattice_constant * block.lattice_constant / 8.0;
  }

  const double strain_rate = v.real("strain_rate");
  const double speed = strain_rate * grip_length;
  const double wave_speed = std::sqrt(std::numbers::pi / (3 * std::sqrt(2.0)) * v.real("rod_modulus") / v.real("density"));
  const double ramp = 10.0 * grip_length / wave_speed;
  const double strain_cap = 5.0 * v.real("max_strain");
  const double natural_end = 0.5 * ramp + strain_cap / strain_rate;
  const double end_time = v.real("end_time") > 0 ? v.real("end_time") : natural_end;

  sim->fix(bottom);
  const auto steps_total = static_cast<std::uint64_t>(end_time / sim->time_step()) + 1;
  const std::uint64_t sample_every = std::max<std::uint64_t>(1, steps_total / 2000);
  std::vector<double> ts, grip, gauge, stress;
  double peak = 0, strain_at_peak = 0;
  bool ramp_done = false;

  // `p` is the simulation's live particle array: the initial clamp distance is kept by value.
  const double clamp0 = mean_z(p, top) - mean_z(p, bottom);
  // Checkpoints (RunContext::checkpoint): the samples so far and the ramp's phase go with
  // the simulation, so a resumed run ends bit-identical. From here on `p` is not used: a
  // resume replaces the simulation.
  ScenarioCheckpoint checkpoint(context);
  checkpoint.save_state = [&](std::ostream& o) {
    checkpoint::put(o, ts), checkpoint::put(o, grip), checkpoint::put(o, gauge), checkpoint::put(o, stress);
    checkpoint::put(o, peak), checkpoint::put(o, strain_at_peak), checkpoint::put(o, static_cast<std::uint8_t>(ramp_done));
  };
  checkpoint.load_state = [&](std::istream& i) {
    std::vector<double> t1, g1, g2, s1;
    double pk = 0, sp = 0;
    std::uint8_t rd = 0;
    if (!(checkpoint::get(i, t1) && checkpoint::get(i, g1) && checkpoint::get(i, g2) && checkpoint::get(i, s1) &&
          checkpoint::get(i, pk) && checkpoint::get(i, sp) && checkpoint::get(i, rd))) {
      return false;
    }
    ts = std::move(t1), grip = std::move(g1), gauge = std::move(g2), stress = std::move(s1);
    peak = pk, strain_at_peak = sp, ramp_done = rd != 0;
    return true;
  };
  checkpoint.resume(sim);
  StepLoop loop(*sim, context, end_time);
  loop.checkpoint = &checkpoint;
  // Nothing to read every step: the clamp's ramp every tenth and the samples need the whole
  // state, the steps between go to the solver in one call (StepLoop).
  loop.full_state_at = [&](std::uint64_t step) { return (!ramp_done && step % 10 == 1) || step % sample_every == 0; };
  loop.after_step = [&, clamp0] {
    const double t = sim->time();
    if (!ramp_done && sim->steps() % 10 == 1) {
      const double f = std::min(1.0, t / ramp);
      sim->prescribe_velocity(top, {0, 0, f * speed});
      ramp_done = f >= 1.0;
    }
    if (sim->steps() % sample_every != 0) return;
    const Particles& q = sim->particles();
    const double s = (sim->resultant_force(bottom)[2] - sim->resultant_force(top)[2]) / (2 * area);
    const double e = (mean_z(q, top) - mean_z(q, bottom)) / clamp0 - 1.0;
    ts.push_back(t);
    grip.push_back(e);
    gauge.push_back((mean_z(q, gauge_hi) - mean_z(q, gauge_lo)) / gauge0 - 1.0);
    stress.push_back(s);
    if (s > peak) peak = s, strain_at_peak = e;
  };
  loop.stop_when = [&]() -> std::string {
    if (stress.empty()) return "";
    if (sim->broken_rods() > 0 && peak > 0 && grip.back() > strain_at_peak && stress.back() < 0.1 * peak) {
      return "specimen broken (stress below 10% of its peak)";
    }
    if (grip.back() >= strain_cap) return "grip strain reached 5 max_strain unbroken";
    return "";
  };
  const LoopOutcome outcome = loop.run();
  if (!outcome.ok) return outcome.error;

  ScenarioOutput out;
  out.provenance = provenance_of(*sim, outcome);
  // Young's modulus: least squares through the elastic window (tensile.h).
  const double ey = v.real("yield_strain");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  std::size_t peak_index = 0;
  for (std::size_t i = 0; i < stress.size(); ++i) {
    if (stress[i] > stress[peak_index]) peak_index = i;
  }
  for (std::size_t i = 0; i <= peak_index && i < stress.size(); ++i) {
    if (gauge[i] < 0.2 * ey || gauge[i] > ey) continue;
    sx += gauge[i], sy += stress[i], sxx += gauge[i] * gauge[i], sxy += gauge[i] * stress[i], ++n;
  }
  if (n < 3) {
    ScenarioError e;
    e.kind = ScenarioError::Kind::kRefusedParameters;
    e.parameters = {"strain_rate", "yield_strain"};
    e.message = "strain_rate, yield_strain: only " + std::to_string(n) +
                " samples fell in the elastic window [0.2, 1] yield_strain; lower strain_rate";
    return e;
  }
  const double modulus = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  // 0.2% offset yield: first sample (up to the peak) on or below E (eps - 0.002), interpolated.
  double yield = peak;
  for (std::size_t i = 1; i <= peak_index; ++i) {
    const double g1 = stress[i] - modulus * (gauge[i] - 0.002);
    if (g1 > 0) continue;
    const double g0 = stress[i - 1] - modulus * (gauge[i - 1] - 0.002);
    const double w = g0 / (g0 - g1);
    yield = stress[i - 1] + w * (stress[i] - stress[i - 1]);
    break;
  }
  const double elongation = grip.empty() ? 0.0 : grip.back();
  out.scalars = {{"youngs_modulus", modulus, "Pa"},
                 {"yield_stress", yield, "Pa"},
                 {"tensile_strength", peak, "Pa"},
                 {"elongation_at_break", elongation, ""},
                 {"broken_rods", static_cast<double>(sim->broken_rods()), ""}};
  out.series.push_back(make_series("stress_strain", {"time", "grip_strain", "gauge_strain", "stress"},
                                   {"s", "", "", "Pa"}, {ts, grip, gauge, stress}));
  return out;
}

}  // namespace demcal::solver
