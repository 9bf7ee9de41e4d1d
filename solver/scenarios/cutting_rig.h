#pragma once
// The orthogonal-cutting rig shared by `cutting` (sections 14.3.2.5-14.3.2.6, Figs. 14.15/14.16)
// and `cutting_elastic_tool` (section 14.3.2.7, Fig. 14.22).
//
// Workpiece: workpiece_length (x) x workpiece_height (z) x workpiece_width (y) packed from the
// origin, its two bottom (001) layers held. Its width for the per-metre forces is the number of
// (010) sphere layers times a/2 (each layer of the fcc lattice stands for that much width, the
// volume per sphere being a^3/4). Its sides are free: the solver has no periodic boundaries,
// so the default slice is two lattice cells wide and behaves closer to plane stress than to
// the chapter's plane strain.
//
// Tool: a wedge with rake_angle alpha and clearance_angle gamma (rake face leaning back by
// alpha from +z, flank face rising by gamma behind the tip), cutting in +x with its lowest
// point depth_of_cut below the workpiece's top envelope (highest centre + radius). Until the
// solver's time loop holds rigid triangle meshes, its two faces are rows of overlapping held
// spheres of particle_radius, centres one radius inside each face, every 0.7 radius along a
// face (the envelope ripples by 6% of a radius) and every radius across the width; a sphere
// touching both faces rounds the edge with the particle radius. Forces on the tool are the sums
// over these spheres: cutting force F_c = -F_x, passive force F_p = +F_z.
//
// Steady state: the forces are averaged while the tool's tip travels from 25% to 75% of the
// workpiece length (the window is reported). Chip: the cut layer's spheres that lie on the rake
// face when the tip reaches 75% of the length; chip_thickness = their 95th-percentile distance
// from the rake face plus a radius; chip_compression = chip_thickness / depth_of_cut;
// chip_largest_piece_share = the share of the cut layer's spheres (behind the tip at the end)
// held together by intact rods in one piece.
// Temperatures: probes are the workpiece spheres within 0.75 a of the points at x = L/2, y =
// mid-width and 0.04, 0.17, 0.43, 0.56, 0.7, 1.0 mm below the top envelope, followed with the
// material (the chapter's probes in the chip move with it); each probe reports its largest
// mean temperature rise. max_temperature_rise is over all workpiece spheres.
//
// Elastic tool (elastic_tool = true): the tool rotates about a pivot w_e behind and b_e above
// its tip, carried at cutting_speed, with J = tool_mass (w_e^2 + b_e^2), k = J (2 pi
// support_frequency)^2 and c = 2 support_damping_ratio sqrt(k J). Co-simulation: every
// coupling_steps particle steps the axial torque of the spheres' forces about the pivot,
// averaged over the interval, goes to the separate Newmark integrator (RotationalOscillator of
// rigid_body.h), and the tool spheres get the velocities that bring them to the pose of the
// extrapolated angle (angle + rate * interval) at the next exchange. tool_tip_drop is the
// largest fall of the tip below its carried path; the series depth_of_cut is the initial depth
// plus that fall against tool travel.
#include "solver/scenarios/common_params.h"
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

// The probe depths below the top [m] (section 14.3.2.6, Figs. 14.18 and 14.20).
inline constexpr double kProbeDepths[] = {0.04e-3, 0.17e-3, 0.43e-3, 0.56e-3, 0.7e-3, 1.0e-3};
// Result names of the probes: "temperature_rise_0.04mm", ...
[[nodiscard]] std::vector<std::string> probe_result_names();

[[nodiscard]] ScenarioResult run_cutting_rig(const ParamValues& values, const RunContext& context, bool elastic_tool);

}  // namespace demcal::solver
