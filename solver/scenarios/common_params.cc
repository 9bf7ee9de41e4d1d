#include "solver/scenarios/common_params.h"

#include <cmath>
#include <limits>

namespace demcal::solver {
namespace {

ParamSpec real(std::string name, std::string unit, double def, double lo, double hi, std::string meaning) {
  return {std::move(name), std::move(unit), ParamKind::kReal, def, lo, hi, {}, std::move(meaning)};
}

ParamSpec integer(std::string name, double def, double lo, double hi, std::string meaning) {
  return {std::move(name), "", ParamKind::kInteger, def, lo, hi, {}, std::move(meaning)};
}

// The defaults are the chapter's where it gives one (Table 14.3 for the material, section
// 14.3.2.6 for cutting); a scenario overrides them where its experiment differs.
std::vector<ParamSpec> make_table() {
  return {
      // --- the granular solid (section 14.3.2.2, eq. 3-5) ---
      real("rod_modulus", "Pa", 5.31e10, 1e8, 1e12, "E_rod of the rods, eq. (3); the fcc lattice's E[100] is 0.7405 E_rod"),
      real("yield_strain", "", 0.00285, 1e-5, 0.1, "eps_0.2 of the rods: yield strain of eq. (3)"),
      real("hardening_ratio", "", 0.01, 0.0, 0.99, "k / E_rod: slope of the rods' hardening line, eq. (3)"),
      real("max_strain", "", 0.08, 1e-4, 1.0, "eps_max of eq. (5): a rod breaks at this tensile strain"),
      real("max_strain_radius", "m", 0.0, 0.0, 5e-3,
           "0: max_strain holds at every particle_radius (eq. 5); > 0: max_strain holds at this radius and is "
           "scaled at others to keep the fracture energy per area (crack band: r w(eps_max) fixed)"),
      real("rod_damping", "", 0.0, 0.0, 1.0, "rod dashpot as a fraction of the critical damping of two bonded particles"),
      real("density", "kg/m^3", 2700, 100, 25000, "handbook density of the solid (the spheres get density / packing fraction)"),
      real("heat_capacity", "J/(kg K)", 900, 1, 1e4, "specific heat capacity c of eq. (6)"),
      real("thermal_conductivity", "W/(m K)", 160, 0, 2000, "bulk conductivity of the solid; eq. (7)'s lambda is derived from it"),
      real("taylor_quinney", "", 0.9, 0, 1, "beta: share of the rods' plastic work that heats the particles"),
      real("contact_modulus", "Pa", 7e10, 1e8, 1e12, "Young's modulus of the Hertz contact between unbonded spheres and fixtures"),
      real("friction", "", 0.0, 0, 2, "Coulomb friction coefficient of the contacts"),
      real("rolling_friction", "", 0.0, 0, 2,
           "rolling resistance mu_r of the spheres' contacts with the fixtures (tool, anvils, striker): a torque mu_r r F_n against a "
           "sphere's spin relative to the fixture (not in the chapter; 0: the spin is free, and a sphere the fixture's friction "
           "drags rolls instead of sliding)"),
      real("sphere_rolling_friction", "", 0.0, 0, 2,
           "rolling resistance mu_r between touching spheres: a spring on their relative rolling that slips at the couple "
           "mu_r R* F_n (not in the chapter; 0: free, and spheres whose rods have broken roll over each other, since the rods "
           "carry no torque)"),
      integer("bonded_contact", 0, 0, 1,
              "1: overlapping bonded spheres also repel by Hertz (rod and contact in parallel; a crushed rod "
              "cannot let them interpenetrate); 0: a bonded pair feels its rod only (eq. 4)"),
      {"bond_model", "", ParamKind::kChoice, 0, 0, 0, {"rod", "beam"},
       "rod: the chapter's rods, axial force only (eq. 3-5); beam: the same rods plus the bending and twist of an "
       "Euler-Bernoulli bar of the rod's cross-section, perfectly plastic at the section's limit moment (every "
       "fibre at the rods' yield stress), broken when its extreme fibre's strain reaches max_strain "
       "(solver/beam_bonds.h; not in the chapter)"},
      {"sphere_rotation", "", ParamKind::kChoice, 0, 0, 0, {"free", "none"},
       "free: each sphere's spin follows Euler's equation (chapter eq. 2) under the contacts' friction torques; none: "
       "translational dynamics only (eq. 1 alone), the spheres keep zero spin and friction acts on their centres, so a "
       "sphere the tool drags slides instead of rolling (rod bonds only, no rolling resistance)"},
      // --- discretisation and run control ---
      real("particle_radius", "m", 0.4e-3, 1e-6, 5e-3, "radius of the (mono-disperse) spheres"),
      {"packing", "", ParamKind::kChoice, 0, 0, 0, {"fcc", "inflated"},
       "initial arrangement: fcc lattice or random inflated packing (Table 14.3)"},
      integer("seed", 1, 0, 2147483647, "seed of the random packing (unused by fcc)"),
      real("lattice_angle", "deg", 0, 0, 90,
           "packing = fcc: the lattice turned about y (the slice's periodic axis) by this angle before the workpiece "
           "is cut from it. 0: cube axes along x, y, z, so a (001) lattice plane lies in the cutting plane (not in "
           "the chapter)"),
      real("time_step_safety", "", 0.25, 0.01, 0.9, "time step as a share of the stable explicit limit"),
      {"integrator", "", ParamKind::kChoice, 0, 0, 0, {"verlet", "newmark"},
       "time integration: explicit velocity Verlet, or the chapter's implicit Newmark (average acceleration, "
       "Newton + sparse LDLT; pays off for slow quasi-static loading; no friction, no bonded_contact)"},
      real("newmark_step_factor", "", 10, 1, 1000,
           "integrator = newmark: time step as a multiple of the explicit stable limit (time_step_safety is unused)"),
      real("end_time", "s", 0.0, 0.0, 10.0, "simulated-time limit; 0 lets the scenario stop on its own criterion"),
      // --- specimen / workpiece ---
      real("workpiece_length", "m", 0.055, 1e-4, 1.0, "specimen length (tensile: along the pull; Charpy/cutting: along x)"),
      real("workpiece_height", "m", 0.01, 1e-4, 1.0, "specimen height (along z)"),
      real("workpiece_width", "m", 0.01, 1e-5, 1.0, "specimen width (along y)"),
      // --- tensile ---
      real("strain_rate", "1/s", 100, 1e-3, 1e5, "nominal strain rate of the pulled clamp"),
      // --- Charpy ---
      real("hammer_velocity", "m/s", 5.24, 0.1, 20, "striker speed at impact"),
      real("hammer_mass", "kg", 20, 0.01, 1000, "striker (effective pendulum) mass"),
      real("notch_depth", "m", 2e-3, 0, 0.05, "depth of the V-notch"),
      real("notch_angle", "deg", 45, 1, 120, "included angle of the V-notch"),
      real("span", "m", 0.04, 1e-3, 1.0, "distance between the anvils' edges"),
      // --- cutting ---
      real("rake_angle", "deg", 8, -45, 90, "tool rake angle alpha; rake + clearance must stay below 90"),
      real("clearance_angle", "deg", 4, 0, 45, "tool clearance angle gamma"),
      real("depth_of_cut", "m", 0.2e-3, 1e-6, 0.01, "depth of cut h below the workpiece's top"),
      real("cutting_speed", "m/s", 1.667, 1e-3, 200, "tool feed speed along x"),
      real("width_of_cut", "m", 1e-3, 1e-6, 1.0, "width of cut the absolute forces (and the elastic tool's torque) refer to; chapter: 1 mm"),
      integer("periodic_sides", 1, 0, 1, "1: the workpiece slice's y sides are periodic (plane strain; fcc only; the width rounded to whole lattice cells, at least "
              "the 2 the contact cut-off needs); 0: free"),
      real("edge_radius", "m", 0.0, 0.0, 1e-3, "cutting-edge radius of the tool (0: sharp)"),
      real("tool_conductivity", "W/(m K)", 0.0, 0, 2000,
           "the tool's conductivity: 0 keeps the chapter's adiabatic tool; above 0 the rake face and flank conduct heat "
           "into the tool (surface_heat.h), and the rake-zone temperature 0.25 mm from the edge is reported (Table 14.1)"),
      {"tool_contact", "", ParamKind::kChoice, 0, 0, 0, {"spot", "face"},
       "the flux surface of eq. 7 between a touching sphere and the tool (used when tool_conductivity > 0; "
       "solver/surface_heat.h): spot, the elastic contact's Hertz spot, as between touching spheres; face, a full "
       "interface of the rods' cross-section, as a chip seized on the rake face"},
      real("tool_density", "kg/m^3", 14500, 1000, 25000, "the tool's density (used when tool_conductivity > 0; 14500: WC-Co carbide)"),
      real("tool_specific_heat", "J/(kg K)", 220, 50, 5000,
           "the tool's specific heat capacity (used when tool_conductivity > 0; 220: WC-Co carbide)"),
      // --- elastically supported tool (section 14.3.2.7) ---
      real("w_e", "m", 0.02, 0, 1, "horizontal distance of the tool's pivot behind the tool tip"),
      real("b_e", "m", 0.04, 0, 1, "height of the tool's pivot above the tool tip"),
      real("tool_mass", "kg", 0.5, 1e-4, 100, "tool mass; its inertia about the pivot is tool_mass (w_e^2 + b_e^2)"),
      real("support_frequency", "1/s", 500, 1, 1e5, "natural frequency of the tool on its rotational spring"),
      real("support_damping_ratio", "", 0.05, 0, 2, "damping of the rotational support as a fraction of critical"),
      integer("coupling_steps", 10, 1, 10000, "particle steps per co-simulation exchange with the tool's integrator"),
  };
}

}  // namespace

const std::vector<ParamSpec>& shared_parameters() {
  static const std::vector<ParamSpec> table = make_table();
  return table;
}

std::vector<ParamSpec> pick_parameters(std::initializer_list<ParamPick> picks) {
  std::vector<ParamSpec> out;
  for (const ParamPick& pick : picks) {
    const ParamSpec* found = nullptr;
    for (const ParamSpec& s : shared_parameters()) {
      if (s.name == pick.name) found = &s;
    }
    if (found == nullptr) {
      out.push_back({std::string(pick.name), "", ParamKind::kReal, 0, 0, 0, {}, ""});
      continue;
    }
    out.push_back(*found);
    if (pick.has_default) out.back().default_value = pick.default_value;
  }
  return out;
}

double ParamValues::real(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::numeric_limits<double>::quiet_NaN();
  const auto* v = std::get_if<double>(&it->second);
  return v != nullptr ? *v : std::numeric_limits<double>::quiet_NaN();
}

long long ParamValues::integer(const std::string& name) const {
  const double v = real(name);
  return std::isfinite(v) ? static_cast<long long>(v) : 0;
}

std::string ParamValues::choice(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return "";
  const auto* v = std::get_if<std::string>(&it->second);
  return v != nullptr ? *v : "";
}

}  // namespace demcal::solver
