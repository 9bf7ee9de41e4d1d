#include "solver/scenarios/cutting_elastic_tool.h"

#include "solver/scenarios/cutting_rig.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {

CuttingElasticToolScenario::CuttingElasticToolScenario() {
  // Section 14.3.2.7: the cutting parameters except E_rod = 5.9e10, initial depth 0.4 mm, a 4 mm
  // workpiece, the pivot at w_e = 0.02 m, b_e = 0.04 m. The support's stiffness and the tool's
  // mass are not in the chapter: 0.5 kg at 100 Hz (this scenario's default; the shared support_frequency
  // default is 500 Hz) are a test-bed tool's order (section 14.2.1).
  specs_ = pick_parameters({{"rod_modulus", 5.9e10}, {"yield_strain", 0.003}, "hardening_ratio", {"max_strain", 0.16}, "max_strain_radius",
                            "rod_damping", {"density", 7850}, {"heat_capacity", 470}, {"thermal_conductivity", 50},
                            {"taylor_quinney", 0.9}, {"contact_modulus", 2.1e11}, {"friction", 0.3}, "rolling_friction", "sphere_rolling_friction", "bonded_contact", "bond_model", "sphere_rotation",
                            {"particle_radius", 0.04e-3}, "packing", "seed", "lattice_angle", {"workpiece_length", 4e-3},
                            {"workpiece_height", 1.3e-3}, {"workpiece_width", 0.23e-3}, "rake_angle", "clearance_angle",
                            {"depth_of_cut", 0.4e-3}, "cutting_speed", "width_of_cut", "edge_radius", "tool_conductivity", "tool_contact", "tool_density", "tool_specific_heat", "periodic_sides", "w_e", "b_e", "tool_mass",
                            {"support_frequency", 100.0}, "support_damping_ratio", "coupling_steps", {"time_step_safety", 0.5},
                            "end_time"});
  // The support's default stiffness: 0.5 kg at 100 Hz gives k = J (2 pi f)^2 = 395 N m/rad,
  // the test bed's softest stiffness element (1000 N/mm, section 14.2.1) acting at the lever
  // w_e = 0.02 m (k w_e^2 = 400 N m/rad); cutting_elastic_tool.h says why this sets Fig. 14.23.
  // quick: the chapter's 4 mm long workpiece of cutting's quick spheres (0.06 mm) cut at 20 m/s,
  // 12 times faster: a 12 times lighter-and-faster support of the same stiffness (3.5 g at 1200
  // Hz: 398 N m/rad) keeps the ratio of the support's period to the cut's duration.
  presets_["quick"] = {{"particle_radius", 0.06e-3}, {"workpiece_length", 4e-3}, {"workpiece_width", 0.34e-3},
                       {"workpiece_height", 1.3e-3}, {"cutting_speed", 20.0}, {"time_step_safety", 0.7},
                       {"tool_mass", 3.5e-3}, {"support_frequency", 1200.0}};
  presets_["paper"] = {{"particle_radius", 0.04e-3}, {"workpiece_length", 4e-3}, {"cutting_speed", 1.667}};
  results_ = cutting_rig_results();
  results_.emplace_back("tool_tip_drop", "m");
  results_.emplace_back("final_depth_of_cut", "m");
}

std::optional<ScenarioError> CuttingElasticToolScenario::check(const ParameterSet& given) const {
  return check_cutting_rig(*this, given);
}

ScenarioResult CuttingElasticToolScenario::run(const ParameterSet& given, const RunContext& context) const {
  auto resolved = complete(*this, given);
  if (!resolved) return resolved.error();
  return run_cutting_rig(ParamValues(resolved.value()), context, true);
}

}  // namespace demcal::solver
