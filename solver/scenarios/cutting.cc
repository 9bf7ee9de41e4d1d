#include "solver/scenarios/cutting.h"

#include "solver/scenarios/cutting_rig.h"
#include "solver/scenarios/scenario_support.h"

namespace demcal::solver {

CuttingScenario::CuttingScenario() {
  // Defaults: section 14.3.2.6's rods (E_rod 1.8e11, eps_max 0.16, eps_0.2 0.003, k = 0.01 E_rod,
  // r = 0.04 mm) with the thermal data of steel Ck45 (beta 0.9), whose measured forces Table 14.2
  // gives; cutting_speed 100 m/min as in those experiments. friction 0.3: the chapter gives no
  // tool-chip coefficient; 0.3 is dry steel on carbide's order, and without friction the cut
  // layer slides off the rake face as a block (the force then falls with depth of cut).
  specs_ = pick_parameters({{"rod_modulus", 1.8e11}, {"yield_strain", 0.003}, "hardening_ratio", {"max_strain", 0.16}, "max_strain_radius",
                            "rod_damping", {"density", 7850}, {"heat_capacity", 470}, {"thermal_conductivity", 50},
                            {"taylor_quinney", 0.9}, {"contact_modulus", 2.1e11}, {"friction", 0.3}, "rolling_friction", "sphere_rolling_friction", "bonded_contact", "bond_model", "sphere_rotation",
                            {"particle_radius", 0.04e-3}, "packing", "seed", "lattice_angle", {"workpiece_length", 4e-3},
                            {"workpiece_height", 1.3e-3}, {"workpiece_width", 0.23e-3}, "rake_angle", "clearance_angle",
                            "depth_of_cut", "cutting_speed", "width_of_cut", "edge_radius", "tool_conductivity", "tool_contact", "tool_density", "tool_specific_heat", "periodic_sides", {"time_step_safety", 0.5}, "end_time"});
  // quick: the chapter's 4 mm long workpiece of coarser spheres (0.06 mm) cut at 20 m/s. A
  // shorter one (1.5 mm) lets the uncut layer ahead of the tool shear off along the cutting
  // plane before the window closes (cutting_rig.h): the forces then fall with depth.
  presets_["quick"] = {{"particle_radius", 0.06e-3}, {"workpiece_length", 4e-3}, {"workpiece_width", 0.34e-3},
                       {"workpiece_height", 1.3e-3}, {"cutting_speed", 20.0}, {"time_step_safety", 0.7}};
  // paper: the chapter's spheres in a 4 mm long workpiece at 100 m/min.
  presets_["paper"] = {{"particle_radius", 0.04e-3}, {"workpiece_length", 4e-3}, {"cutting_speed", 1.667}};
  // c45: Table 14.2's experiments (steel C45, rake 8 deg, clearance 5 deg, 100 m/min) at the
  // paper resolution with the chapter's cutting rods and steel's thermal data (the defaults).
  presets_["c45"] = {{"particle_radius", 0.04e-3}, {"workpiece_length", 4e-3}, {"cutting_speed", 1.667},
                     {"clearance_angle", 5.0}};
  // aluminium: the chapter's AlMgSi1.0 runs (Figs. 14.17-14.18: the same rods, beta 0.4, the
  // chapter's clearance of 4 deg) with aluminium's density, heat capacity, conductivity and
  // Young's modulus for the contacts (handbook values, the shared defaults of common_params.cc;
  // the chapter gives none); 100 m/min as for C45 (the chapter gives no speed for these runs).
  presets_["aluminium"] = {{"particle_radius", 0.04e-3}, {"workpiece_length", 4e-3}, {"cutting_speed", 1.667},
                           {"density", 2700.0},           {"heat_capacity", 900.0},   {"thermal_conductivity", 160.0},
                           {"taylor_quinney", 0.4},       {"contact_modulus", 7e10}};
  // c45_sliding: c45 on the model whose rake face slides (docs/validation.md, cutting: the fcc
  // lattice turned 35 deg about y so the cut layer does not delaminate along (001), rolling
  // resistance 0.3 at the tool and between spheres so the chip slides instead of rolling),
  // friction 0.48 from the Table 14.2 calibration (studies/examples/c45-table-14-2-rolling.json),
  // an 8 mm workpiece (on 4 mm the window's mean follows a crack from the edge), and the tool's
  // temperature (WC-Co carbide, a seized interface) for Table 14.1. Measured: F_p/F_c 0.51 /
  // 0.43 at h = 0.15 / 0.3 mm, F_c(0.3)/F_c(0.15) 1.56 (Table 14.2: 0.64-0.68, 0.49-0.50, 1.66);
  // its chip compression is not yet Table 14.2's.
  presets_["c45_sliding"] = {{"particle_radius", 0.04e-3}, {"workpiece_length", 8e-3}, {"cutting_speed", 1.667},
                             {"clearance_angle", 5.0},     {"lattice_angle", 35.0},       {"rolling_friction", 0.3},
                             {"sphere_rolling_friction", 0.3}, {"friction", 0.48},        {"tool_conductivity", 50.0},
                             {"tool_contact", std::string("face")}};
  results_ = cutting_rig_results();
}

std::optional<ScenarioError> CuttingScenario::check(const ParameterSet& given) const {
  return check_cutting_rig(*this, given);
}

ScenarioResult CuttingScenario::run(const ParameterSet& given, const RunContext& context) const {
  auto resolved = complete(*this, given);
  if (!resolved) return resolved.error();
  return run_cutting_rig(ParamValues(resolved.value()), context, false);
}

}  // namespace demcal::solver
