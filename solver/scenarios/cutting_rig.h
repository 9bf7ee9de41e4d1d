#pragma once
// The orthogonal-cutting rig shared by `cutting` (sections 14.3.2.5-14.3.2.6, Figs. 14.15/14.16)
// and `cutting_elastic_tool` (section 14.3.2.7, Fig. 14.22).
//
// Workpiece: workpiece_length (x) x workpiece_height (z) x workpiece_width (y) packed from the
// origin, its two bottom (001) layers held. With periodic_sides = 1 (fcc only) its y sides are
// periodic: the width is rounded to whole lattice cells, and is at least the 2 cells the
// contact cut-off needs at every particle_radius (so a radius sweep runs at every radius); the
// per-metre forces are per period. With free sides the width for the per-metre forces is the
// number of (010) sphere layers times a/2 (each layer of the fcc lattice stands for that much
// width, the volume per sphere being a^3/4), or for the random packing the box's width.
//
// Tool: a rigid triangle mesh (make_cutting_tool, mesh.h) with rake_angle alpha and
// clearance_angle gamma (rake face leaning back by alpha from +z, flank face rising by gamma
// behind the tip) and edge_radius, 4 h + 2 r of rake face and 8 r of flank, wider than the
// slice by 2 r on each side; its lowest edge point depth_of_cut below the workpiece's top
// envelope (highest centre + radius), its tip 0.05 r before the workpiece's left envelope. It
// meets the spheres by the Hertz law with the run's friction (mesh_contact.h). cutting: a
// kinematic body fed at cutting_speed along +x. The forces are the sum of the spheres' loads on
// the mesh: cutting force F_c = -F_x, passive force F_p = +F_z.
//
// Steady state: the forces are averaged while the tool's tip travels from 25% to 75% of the
// workpiece length (the window is reported). Over the last ~1.2 mm of the cut the uncut layer
// ahead of the tool shears off along the cutting plane as one block (an end effect of the free
// far end), so the window must close before that: workpieces shorter than about 3 mm for
// h = 0.4 mm do not reach a steady state. Chip (chip_flow.h), tallied at every series sample
// of the window: the workpiece's spheres that have risen above the original top and lie
// between 2 h and the face's 4 h + 2 r up the face and at most 4 h + 2 r out of it.
// chip_thickness = their mean number times a sphere's share of the cut's plane (its packing
// volume over the slice's width) over the window's length: the material's thickness, voids not
// counted; chip_compression = chip_thickness / depth_of_cut; chip_flow_compression = v_c over
// their mean speed up the face relative to the tool (mass conservation). Both are 0 when no
// chip reached the window. The older geometric measure, chip_thickness_on_face: at 11 evenly
// spaced tip positions the 95th-percentile distance from the rake face, plus a radius, of the
// cut layer's spheres beside the face; the median of the 11 (it reads a curling chip's curl
// and a serrated chip's voids as thickness, docs/validation.md "cutting");
// chip_largest_piece_share = the share of the cut layer's spheres (behind the tip at the end)
// held together by intact rods in one piece.
// The tool's temperature (tool_conductivity > 0; surface_heat.h): patches of about one
// particle_radius along the rake face and the flank from the edge, each over a column 1 mm into
// the tool (first cell r / 8, growing 1.2-fold), exchanging heat with the spheres that touch
// them through `tool_contact`'s flux surface. tool_rake_temperature_rise = the peak rise of
// the patch 0.25 mm up the rake face (Table 14.1's point), tool_max_temperature_rise that of
// the hottest patch, tool_heat_share = the heat in the tool over all heat generated, at the end;
// all three 0 with the adiabatic tool (tool_conductivity = 0, the chapter's).
// The tool's loads by face (the diagnosis of the passive force's sign, docs/validation.md
// "cutting"): over the steady window, the mean load through the rake face's triangles split
// into its normal part (rake_face_normal_force, the chip's pressure) and its friction along
// the face, positive up the face as the sliding chip drags it (rake_face_friction_force;
// their ratio is the friction the chip mobilises, mu when every contact slips), and the
// passive force split into what goes through the rake face and what goes through the edge
// and flank (every other triangle, and every contact on an edge or a vertex of the mesh:
// the sharp cutting edge, the rake face's top edge). rake_face_slip_share: at each chip sample, for the cut layer's
// spheres touching the rake face, the summed speed of their contact points up the face
// relative to the tool over that of their centres; the median over the samples. 1: they
// slide; 0: they roll on the face without slipping (then the friction is not mobilised).
// Temperatures: probes are the workpiece spheres within 0.75 a of the points at x = L/2, y =
// mid-width and 0.04, 0.17, 0.43, 0.56, 0.7, 1.0 mm below the top envelope, followed with the
// material (the chapter's probes in the chip move with it); each probe reports its largest
// mean temperature rise. max_temperature_rise is over all workpiece spheres.
//
// Elastic tool (elastic_tool = true): the mesh is a RigidBody::pivoting about a pivot w_e
// behind and b_e above its tip, carried at cutting_speed, with J = tool_mass (w_e^2 + b_e^2),
// k = J (2 pi support_frequency)^2 and c = 2 support_damping_ratio sqrt(k J) for width_of_cut
// of edge (the slice's torque drives J, k and c scaled by slice width / width_of_cut).
// Co-simulation (rigid_body.h): every coupling_steps particle steps the axial torque about the
// pivot, averaged over the interval, goes to the separate Newmark integrator
// (RotationalOscillator), and between exchanges the mesh moves with the extrapolated angle
// (angle + rate * elapsed). tool_tip_drop is the
// largest fall of the tip below its carried path; the series depth_of_cut is the initial depth
// plus that fall against tool travel.
#include "solver/scenarios/common_params.h"
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

// The probe depths below the top [m] (section 14.3.2.6, Figs. 14.18 and 14.20).
inline constexpr double kProbeDepths[] = {0.04e-3, 0.17e-3, 0.43e-3, 0.56e-3, 0.7e-3, 1.0e-3};
// Result names of the probes: "temperature_rise_0.04mm", ...
[[nodiscard]] std::vector<std::string> probe_result_names();

// The scalar results both cutting scenarios report, with their units, in the order
// run_cutting_rig() gives them (the elastic tool's two follow).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> cutting_rig_results();

// The rig's check() (Scenario::check): its geometry, the tool, the workpiece's box, the material.
[[nodiscard]] std::optional<ScenarioError> check_cutting_rig(const Scenario& scenario, const ParameterSet& given);

[[nodiscard]] ScenarioResult run_cutting_rig(const ParamValues& values, const RunContext& context, bool elastic_tool);

}  // namespace demcal::solver
