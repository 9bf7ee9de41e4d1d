#pragma once
// A catalog for the studies/ tests: the four scenarios of issue 4 with its parameter names and
// ranges wide enough for the chapter's values. The real catalog comes from the solver's
// registry through runner/; these tests pin the study format, not the scenarios' ranges.
#include <limits>

#include "studies/catalog.h"

namespace demcal::studies::testing {

inline ParamSpec real(std::string name, std::string unit, double def, double min, double max, std::string meaning) {
  ParamSpec p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.default_value = def;
  p.min = min;
  p.max = max;
  p.meaning = std::move(meaning);
  return p;
}

inline ParamSpec choice(std::string name, std::vector<std::string> choices, std::string meaning) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = ParamSpec::Kind::Choice;
  p.default_choice = choices.front();
  p.choices = std::move(choices);
  p.meaning = std::move(meaning);
  return p;
}

inline std::vector<ParamSpec> common_params() {
  const ParamSpec packing = choice("packing", {"fcc", "inflated"}, "particle packing of the specimen");
  ParamSpec seed = real("seed", "", 1, 0, 2147483647, "random seed of packing and perturbations");
  seed.kind = ParamSpec::Kind::Integer;
  // As the real scenarios declare them (table-14-3-paper.json sets them through the preset; charpy-plus-cutting.json sets both).
  const ParamSpec bond_model = choice("bond_model", {"rod", "beam"}, "rod: axial force only; beam: also bending and twist");
  ParamSpec bonded_contact = real("bonded_contact", "", 0, 0, 1, "1: bonded spheres also repel by Hertz");
  bonded_contact.kind = ParamSpec::Kind::Integer;
  return {
      real("rod_modulus", "Pa", 5.31e10, 1e8, 1e13, "Young's modulus of the rods (eq. 14.3)"),
      real("yield_strain", "", 0.00285, 1e-5, 0.1, "rod strain at yield"),
      real("hardening_ratio", "", 0.01, 0.0, 1.0, "hardening modulus over rod modulus"),
      real("max_strain", "", 0.08, 0.001, 0.5, "rod strain at break"),
      real("max_strain_radius", "m", 0.0, 0.0, 5e-3, "particle radius at which max_strain holds (0: every radius)"),
      real("rod_damping", "", 0.05, 0.0, 10.0, "rod damping ratio"),
      real("density", "kg/m^3", 2700, 100, 30000, "particle material density"),
      real("heat_capacity", "J/(kg K)", 900, 1, 1e5, "specific heat capacity"),
      real("thermal_conductivity", "W/(m K)", 200, 0, 1e4, "thermal conductivity"),
      real("taylor_quinney", "", 0.9, 0.0, 1.0, "share of plastic work turned into heat"),
      real("contact_modulus", "Pa", 7e10, 1e6, 1e13, "Hertz contact modulus"),
      real("friction", "", 0.3, 0.0, 2.0, "Coulomb friction coefficient"),
      bonded_contact,
      bond_model,
      real("particle_radius", "m", 4e-4, 1e-6, 1e-2, "particle radius"),
      packing,
      seed,
      real("time_step_safety", "", 0.2, 0.01, 1.0, "fraction of the critical time step"),
      real("end_time", "s", 0.01, 1e-7, 10.0, "simulated time"),
  };
}

inline std::vector<ParamSpec> cutting_params() {
  std::vector<ParamSpec> p = common_params();
  p.push_back(real("rake_angle", "deg", 8, -30, 60, "tool rake angle"));
  p.push_back(real("clearance_angle", "deg", 4, 0, 30, "tool clearance angle"));
  p.push_back(real("depth_of_cut", "m", 2e-4, 1e-6, 1e-2, "depth of cut h"));
  p.push_back(real("cutting_speed", "m/s", 100.0 / 60.0, 0.01, 100, "tool speed"));
  p.push_back(real("workpiece_length", "m", 4e-3, 1e-4, 1, "workpiece length"));
  p.push_back(real("workpiece_height", "m", 1e-3, 1e-4, 1, "workpiece height"));
  p.push_back(real("workpiece_width", "m", 1e-4, 1e-5, 1, "workpiece width"));
  // The sliding-face model options of the rolling candidate (studies/examples/c45-table-14-2-rolling.json).
  p.push_back(real("lattice_angle", "deg", 0, -90, 90, "fcc lattice turned about y"));
  p.push_back(real("rolling_friction", "", 0, 0, 2, "rolling resistance at the tool"));
  p.push_back(real("sphere_rolling_friction", "", 0, 0, 2, "rolling resistance between spheres"));
  return p;
}

inline Catalog test_catalog() {
  Catalog c;
  ScenarioSpec tensile{"tensile", "tensile test", common_params(), {}, {"quick", "paper"}};
  tensile.params.push_back(real("strain_rate", "1/s", 1.0, 1e-3, 1e4, "pulling strain rate"));
  tensile.params.push_back(real("workpiece_length", "m", 0.03, 1e-4, 1, "specimen length along the pull"));
  tensile.results = {{"youngs_modulus", "Pa", ""}, {"yield_stress", "Pa", ""}, {"tensile_strength", "Pa", ""},
                     {"elongation_at_break", "", ""}};
  c.add(tensile);

  ScenarioSpec charpy{"charpy", "Charpy impact test", common_params(), {}, {"quick", "paper"}};
  charpy.params.push_back(real("hammer_velocity", "m/s", 5.24, 0.1, 20, "striker speed at impact"));
  charpy.params.push_back(real("hammer_mass", "kg", 20, 0.01, 1000, "striker mass"));
  charpy.results = {{"absorbed_energy", "J", ""}, {"peak_force", "N", ""}, {"broken_rods", "", ""},
                    {"fractured", "", ""}};
  c.add(charpy);

  ScenarioSpec cutting{"cutting", "orthogonal cutting", cutting_params(), {}, {"quick", "paper", "c45", "c45_sliding", "aluminium"}};
  cutting.results = {{"cutting_force", "N/m", "per metre of width"}, {"passive_force", "N/m", ""},
                     {"chip_thickness", "m", ""}, {"chip_compression", "", ""}, {"max_temperature_rise", "K", ""}};
  c.add(cutting);

  ScenarioSpec elastic{"cutting_elastic_tool", "cutting with a rotating tool", cutting_params(), cutting.results,
                       {"quick", "paper"}};
  elastic.params.push_back(real("w_e", "m", 0.02, 0.0, 1.0, "pivot offset along the feed"));
  elastic.params.push_back(real("b_e", "m", 0.04, 0.0, 1.0, "pivot offset normal to the feed"));
  elastic.results.push_back({"tool_tip_drop", "m", ""});
  c.add(elastic);
  return c;
}

}  // namespace demcal::studies::testing
