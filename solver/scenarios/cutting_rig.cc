#include "solver/scenarios/cutting_rig.h"

#include "solver/checkpoint_io.h"
#include "solver/scenarios/scenario_checkpoint.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/mesh.h"
#include "solver/packing_fcc.h"
#include "solver/rigid_body.h"
#include "solver/scenarios/chip_flow.h"
#include "solver/scenarios/scenario_support.h"
#include "solver/surface_heat.h"

namespace demcal::solver {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRoomTemperature = 293.15;  // SimulationOptions' initial temperature [K]
constexpr double kRakeZoneDistance = 0.25e-3;  // Table 14.1's point up the rake face from the edge [m]

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

std::string probe_name(double depth) {
  return "temperature_rise_" + std::to_string(static_cast<int>(std::lround(depth * 1e6))) + "um";
}

// The tool (cutting_rig.h): 4 h + 2 r of rake face, 8 r of flank.
CuttingToolSpec tool_spec(const ParamValues& v, double half_width) {
  const double r = v.real("particle_radius"), h = v.real("depth_of_cut");
  CuttingToolSpec spec;
  spec.rake_angle = v.real("rake_angle");
  spec.clearance_angle = v.real("clearance_angle");
  spec.edge_radius = v.real("edge_radius");
  spec.rake_face_length = 4 * h + 2 * r;
  spec.flank_face_length = 8 * r;
  spec.half_width = half_width;
  return spec;
}

// The rig's refusals before it packs (cutting_rig.h).
std::optional<ScenarioError> rig_refusal(const ParamValues& v) {
  const double r = v.real("particle_radius"), height = v.real("workpiece_height"), h = v.real("depth_of_cut");
  if (v.real("rake_angle") >= 90) {
    return refuse({"rake_angle"}, "rake_angle = " + num(v.real("rake_angle")) + " must be below 90 (the rake face would lie flat)");
  }
  if (v.real("rake_angle") + v.real("clearance_angle") >= 90) {
    return refuse({"rake_angle", "clearance_angle"},
                  "rake_angle + clearance_angle = " + num(v.real("rake_angle") + v.real("clearance_angle")) +
                      " must be below 90 (the wedge needs a positive angle)");
  }
  if (h >= height - 3 * r) {
    return refuse({"depth_of_cut", "workpiece_height"}, "depth_of_cut = " + num(h) +
                                                            " must leave the held bottom layers of the workpiece_height = " +
                                                            num(height) + " uncut (at most height - 3 particle_radius)");
  }
  if (h < r) {
    return refuse({"depth_of_cut", "particle_radius"}, "depth_of_cut = " + num(h) + " is below one particle_radius = " + num(r) +
                                                            ": the tool would not cut a layer of spheres");
  }
  if (kProbeDepths[5] > height - 3 * r) {
    return refuse({"workpiece_height"}, "workpiece_height = " + num(height) +
                                            " must hold the deepest temperature probe (1 mm) above the held layers");
  }
  // The edge's rounding takes edge_radius / tan(wedge / 2) of each face (mesh.h); the faces'
  // lengths follow h and r, so say it in those.
  const double wedge = (90.0 - v.real("rake_angle") - v.real("clearance_angle")) * kDeg;
  const double shorter = std::min(4 * h + 2 * r, 8 * r);
  const double edge_max = 0.5 * shorter * std::tan(0.5 * wedge);
  if (!(v.real("edge_radius") < edge_max)) {
    return refuse({"edge_radius", "particle_radius", "depth_of_cut"},
                  "edge_radius = " + num(v.real("edge_radius")) + " must be below " + num(edge_max) +
                      " m: its rounding must take less than half of the tool's shorter face (flank 8 particle_radius = " +
                      num(8 * r) + " m, rake face 4 depth_of_cut + 2 particle_radius = " + num(4 * h + 2 * r) + " m)");
  }
  if (auto e = tool_spec(v, 0.5 * v.real("workpiece_width") + 2 * r).validate()) return refuse(*e);
  return std::nullopt;
}

// Periodic sides (cutting_rig.h): the width rounded to whole lattice cells, and at least the
// cells the contact cut-off needs (a period above twice the 2.25 r cut-off: 2 cells of
// 2 sqrt(2) r at every radius), so that a radius sweep runs at every radius.
double periodic_period(const ParamValues& v) {
  const double r = v.real("particle_radius"), a = fcc_lattice_constant(r);
  const double needed = std::floor(2 * 2.25 * r / a) + 1;
  return std::max(needed, std::round(v.real("workpiece_width") / a)) * a;
}

// The workpiece's box; with periodic sides the sites of the period's upper edge are left out
// (they are the images of those at y = 0).
Box rig_box(const ParamValues& v) {
  const bool periodic = v.integer("periodic_sides") == 1 && v.choice("packing") != "inflated";
  const double a = fcc_lattice_constant(v.real("particle_radius"));
  return {0, 0, 0, v.real("workpiece_length"), periodic ? periodic_period(v) - 0.25 * a : v.real("workpiece_width"),
          v.real("workpiece_height")};
}

}  // namespace

std::vector<std::string> probe_result_names() {
  std::vector<std::string> names;
  for (double d : kProbeDepths) names.push_back(probe_name(d));
  return names;
}

std::optional<ScenarioError> check_cutting_rig(const Scenario& scenario, const ParameterSet& given) {
  return check_before_run(scenario, given, rig_refusal, rig_box);
}

std::vector<std::pair<std::string, std::string>> cutting_rig_results() {
  std::vector<std::pair<std::string, std::string>> results = {
      {"cutting_force", "N/m"}, {"passive_force", "N/m"}, {"cutting_force_at_width", "N"},
      {"passive_force_at_width", "N"}, {"steady_window_start", "m"}, {"steady_window_end", "m"},
      {"chip_thickness", "m"}, {"chip_compression", ""}, {"chip_flow_compression", ""},
      {"chip_thickness_on_face", "m"}, {"chip_largest_piece_share", ""},
      {"rake_face_normal_force", "N/m"}, {"rake_face_friction_force", "N/m"}, {"rake_face_friction_ratio", ""},
      {"rake_face_slip_share", ""}, {"rake_face_passive_force", "N/m"}, {"edge_flank_passive_force", "N/m"},
      {"max_temperature_rise", "K"}, {"tool_rake_temperature_rise", "K"}, {"tool_max_temperature_rise", "K"},
      {"tool_heat_share", ""}};
  for (const std::string& name : probe_result_names()) results.emplace_back(name, "K");
  return results;
}

ScenarioResult run_cutting_rig(const ParamValues& v, const RunContext& context, bool elastic_tool) {
  const double r = v.real("particle_radius");
  const double length = v.real("workpiece_length");
  const double h = v.real("depth_of_cut"), alpha = v.real("rake_angle") * kDeg;
  const double speed = v.real("cutting_speed");
  if (auto e = rig_refusal(v)) return *e;
  const bool periodic = v.integer("periodic_sides") == 1 && v.choice("packing") != "inflated";
  const double a = fcc_lattice_constant(r);
  const double period = periodic_period(v);
  auto packed = pack_box(v, rig_box(v));
  if (!packed) return packed.error();
  PackedBlock& block = packed.value();
  Particles particles = std::move(block.particles);
  const auto workpiece = static_cast<std::uint32_t>(particles.size());
  const double z_bottom = *std::min_element(particles.z.begin(), particles.z.end());
  const double z_top = *std::max_element(particles.z.begin(), particles.z.end()) + r;  // top envelope
  double y_lo = particles.y[0], y_hi = particles.y[0];
  for (double y : particles.y) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  const double half_a = 0.5 * block.lattice_constant;
  // cutting_rig.h; a random packing's spheres stand for the box they were packed in.
  const double slice_width = periodic                   ? period
                             : block.lattice_constant > 0 ? (std::round((y_hi - y_lo) / half_a) + 1) * half_a
                                                          : v.real("workpiece_width");
  const std::vector<double> x_start(particles.x.begin(), particles.x.end());
  const std::vector<double> z_start(particles.z.begin(), particles.z.end());

  auto material = material_options(v, context.threads, context.row_balance);
  if (!material) return material.error();
  SimulationOptions options = material.value();
  options.packing_fraction = block.packing_fraction;
  options.rods.gap_tolerance = block.gap_tolerance;
  if (periodic) options.periodic_y = period, options.periodic_y_origin = -0.25 * a;
  auto created = Simulation::create(std::move(particles), options);
  if (!created) return refuse(created.error());
  std::unique_ptr<Simulation> sim = std::move(created).value();
  const ParticleGroup held = sim->select([&](double, double, double z) { return z < z_bottom + 2 * r; });
  sim->fix(held);

  // Tool (cutting_rig.h): a rigid triangle mesh, its lowest edge point depth_of_cut below the
  // top envelope and its tip a small gap before the workpiece's left envelope.
  const double x_left = *std::min_element(sim->particles().x.begin(), sim->particles().x.end()) - r;
  // Wider than the slice: with periodic sides particles may drift past the period's edges.
  const CuttingToolSpec spec = tool_spec(v, 0.5 * (y_hi - y_lo) + (periodic ? 10 : 2) * r);
  const double rake_length = spec.rake_face_length;
  auto made_tool = make_cutting_tool(spec);
  if (!made_tool) return refuse(made_tool.error());
  Mesh tool_mesh = std::move(made_tool).value();
  const Eigen::Vector3d edge = cutting_tool_lowest_point(spec);  // body frame, origin = virtual tip
  const double gap = 0.05 * r;
  const Eigen::Vector3d tip0(x_left - gap, 0.5 * (y_lo + y_hi), z_top - h - edge.z());
  const double w_e = v.real("w_e"), b_e = v.real("b_e"), width_of_cut = v.real("width_of_cut");
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  if (elastic_tool) {
    // The slice stands for width_of_cut of the tool's edge: a support with J, k and c scaled
    // by slice_width / width_of_cut under the slice's torque moves as the real one does.
    const double scale = slice_width / width_of_cut;
    PivotMotion pivot;
    pivot.pivot = tip0 + Eigen::Vector3d(-w_e, 0, b_e);
    pivot.axis = Eigen::Vector3d::UnitY();
    const double inertia = v.real("tool_mass") * (w_e * w_e + b_e * b_e);
    const double omega = 2 * std::numbers::pi * v.real("support_frequency");
    pivot.inertia = inertia * scale;
    pivot.stiffness = inertia * omega * omega * scale;
    pivot.damping = 2 * v.real("support_damping_ratio") * inertia * omega * scale;
    pivot.carrier_velocity = Eigen::Vector3d(speed, 0, 0);
    pivot.coupling_steps = static_cast<int>(v.integer("coupling_steps"));
    auto added = sim->add_body(RigidBody::pivoting(std::move(tool_mesh), tip0, identity, pivot));
    if (!added) return refuse(added.error());
  } else {
    KinematicMotion feed;
    feed.velocity = Eigen::Vector3d(speed, 0, 0);
    auto added = sim->add_body(RigidBody::kinematic(std::move(tool_mesh), tip0, identity, feed));
    if (!added) return refuse(added.error());
  }
  // The tool's thermal surface (cutting_rig.h): patches of one particle_radius along the rake
  // face and the flank from the edge, each a column 1 mm into the tool.
  const double clearance = v.real("clearance_angle") * kDeg;
  std::size_t rake_zone_patch = 0;
  if (v.real("tool_conductivity") > 0) {
    std::vector<SurfacePatch> patches;
    const auto add_face = [&](double length_along, double ux, double uz) {
      const int n = std::max(1, static_cast<int>(std::lround(length_along / r)));
      const double step = length_along / n;
      for (int k = 0; k < n; ++k) {
        const double s = (k + 0.5) * step;
        patches.push_back({edge + s * Eigen::Vector3d(ux, 0, uz), step * slice_width});
      }
    };
    add_face(rake_length, -std::sin(alpha), std::cos(alpha));
    // Table 14.1's point: the rake patch 0.25 mm up the face from the edge (the last one when the
    // face is shorter); the rake patches come first, of equal length.
    const std::size_t rake_patches = patches.size();
    rake_zone_patch = std::min(rake_patches - 1, static_cast<std::size_t>(kRakeZoneDistance * rake_patches / rake_length));
    add_face(spec.flank_face_length, -std::cos(clearance), std::sin(clearance));
    const SurfaceHeatMaterial tool_material{v.real("tool_conductivity"), v.real("tool_density"), v.real("tool_specific_heat")};
    const SurfaceColumnGrid grid{.depth = 1e-3, .first_cell = r / 8, .growth = 1.2};
    const SurfaceContact contact = v.choice("tool_contact") == "face" ? SurfaceContact::kFace : SurfaceContact::kSpot;
    auto surface = SurfaceHeat::create(std::move(patches), tool_material, grid, kRoomTemperature, contact);
    if (!surface) return refuse(surface.error());
    if (auto e = sim->set_surface_heat(0, std::move(surface).value())) return refuse(*e);
  }
  // A pointer, not a reference: a resume from a checkpoint replaces the simulation.
  const RigidBody* tool = &sim->bodies().front();

  // Probes (cutting_rig.h).
  std::vector<ParticleGroup> probes;
  for (double depth : kProbeDepths) {
    const double px = 0.5 * length, py = 0.5 * (y_lo + y_hi), pz = z_top - depth;
    probes.push_back(sim->select([&](double x, double y, double z) {
      const double dx = x - px, dy = y - py, dz = z - pz;
      return dx * dx + dy * dy + dz * dz <= std::pow(0.75 * block.lattice_constant, 2) && z < z_top;
    }));
    std::erase_if(probes.back(), [&](std::uint32_t i) { return i >= workpiece; });
  }

  const double travel_total = length + 2 * r + gap;  // until the tip passes the workpiece's end
  const double end_time = v.real("end_time") > 0 ? v.real("end_time") : travel_total / speed;
  const double dt = sim->time_step();
  const std::uint64_t sample_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(end_time / dt) / 2000);
  const double window_lo = 0.25 * length, window_hi = 0.75 * length;
  std::vector<double> tool_rake_series, tool_max_series;
  double tool_rake_peak = 0, tool_max_peak = 0;

  // The tool's loads split by face (cutting_rig.h): the rake face's triangles are those whose
  // outward normal is the rake face's; every other triangle is the edge's or the flank's.
  std::vector<int> rake_triangles, other_triangles;
  for (std::size_t t = 0; t < tool->mesh().size(); ++t) {
    const Eigen::Vector3d& n = tool->mesh().normals[t];
    (n.x() * std::cos(alpha) + n.z() * std::sin(alpha) > 1 - 1e-9 ? rake_triangles : other_triangles)
        .push_back(static_cast<int>(t));
  }
  double rake_normal_sum = 0, rake_friction_sum = 0, rake_fp_sum = 0, other_fp_sum = 0;
  std::vector<double> slip_samples;

  std::vector<double> ts, travel, fc_series, fp_series, depth_series;
  std::vector<std::vector<double>> probe_series(probes.size());
  std::vector<double> probe_peak(probes.size(), 0.0);
  double fc_sum = 0, fp_sum = 0;
  std::uint64_t window_steps = 0;
  double tip_drop = 0, depth_now = h;
  constexpr int kChipSamples = 11;  // chip thickness samples over the steady window (cutting_rig.h)
  int chip_samples_taken = 0;
  std::vector<double> chip_samples;
  // The chip's thickness and flow (chip_flow.h), at every series sample of the window: the
  // spheres that have risen above the original top, between 2 h and the rake face's end up
  // the face and at most the face's length out of it.
  ChipFlowTally chip_tally;
  std::vector<unsigned char> in_chip(workpiece, 0);
  const ChipFlowWindow chip_window{2 * h, rake_length, rake_length};
  const double nrx = std::cos(alpha), nrz = std::sin(alpha), drx = -std::sin(alpha), drz = std::cos(alpha);

  const double tip_z0 = tip0.z() + edge.z();
  const auto tip_position = [&](double* x, double* z) {
    const Eigen::Vector3d at = tool->to_world(edge);
    *x = at.x(), *z = at.z();
  };
  double tip_x0 = 0, tip_z_start = 0;
  tip_position(&tip_x0, &tip_z_start);

  // Checkpoints (RunContext::checkpoint): every sample, sum and flag of the loop goes with
  // the simulation; the probes and the tip's start were taken from the initial state above.
  ScenarioCheckpoint checkpoint(context);
  checkpoint.save_state = [&](std::ostream& o) {
    using checkpoint::put;
    put(o, ts), put(o, travel), put(o, fc_series), put(o, fp_series), put(o, depth_series);
    put<std::uint64_t>(o, probe_series.size());
    for (const auto& series : probe_series) put(o, series);
    put(o, probe_peak), put(o, fc_sum), put(o, fp_sum), put(o, window_steps), put(o, tip_drop), put(o, depth_now);
    put(o, chip_samples_taken), put(o, chip_samples);
    put(o, rake_normal_sum), put(o, rake_friction_sum), put(o, rake_fp_sum), put(o, other_fp_sum), put(o, slip_samples);
    put(o, chip_tally.spheres), put(o, chip_tally.along_speed), put<std::int64_t>(o, chip_tally.samples);
    put(o, tool_rake_series), put(o, tool_max_series), put(o, tool_rake_peak), put(o, tool_max_peak);
  };
  checkpoint.load_state = [&](std::istream& i) {
    using checkpoint::get;
    std::vector<double> t1, d1, c1, p1, z1, peak1, chip1;
    std::uint64_t n_probes = 0;
    double fc1 = 0, fp1 = 0, drop1 = 0, depth1 = 0;
    std::uint64_t window1 = 0;
    int taken1 = 0;
    double rn1 = 0, rf1 = 0, rp1 = 0, op1 = 0;
    std::vector<double> slip1;
    ChipFlowTally tally1;
    std::int64_t tally_samples = 0;
    std::vector<double> tool_rake1, tool_max1;
    double tool_rake_peak1 = 0, tool_max_peak1 = 0;
    if (!(get(i, t1) && get(i, d1) && get(i, c1) && get(i, p1) && get(i, z1) && get(i, n_probes)) ||
        n_probes != probe_series.size()) {
      return false;
    }
    std::vector<std::vector<double>> probes1(n_probes);
    for (auto& series : probes1) {
      if (!get(i, series)) return false;
    }
    if (!(get(i, peak1) && get(i, fc1) && get(i, fp1) && get(i, window1) && get(i, drop1) && get(i, depth1) &&
          get(i, taken1) && get(i, chip1) && get(i, rn1) && get(i, rf1) && get(i, rp1) && get(i, op1) && get(i, slip1) &&
          get(i, tally1.spheres) && get(i, tally1.along_speed) && get(i, tally_samples) &&
          get(i, tool_rake1) && get(i, tool_max1) && get(i, tool_rake_peak1) && get(i, tool_max_peak1))) {
      return false;
    }
    ts = std::move(t1), travel = std::move(d1), fc_series = std::move(c1), fp_series = std::move(p1);
    depth_series = std::move(z1), probe_series = std::move(probes1), probe_peak = std::move(peak1);
    fc_sum = fc1, fp_sum = fp1, window_steps = window1, tip_drop = drop1, depth_now = depth1;
    chip_samples_taken = taken1, chip_samples = std::move(chip1);
    rake_normal_sum = rn1, rake_friction_sum = rf1, rake_fp_sum = rp1, other_fp_sum = op1, slip_samples = std::move(slip1);
    chip_tally = tally1;
    chip_tally.samples = static_cast<long>(tally_samples);
    tool_rake_series = std::move(tool_rake1), tool_max_series = std::move(tool_max1);
    tool_rake_peak = tool_rake_peak1, tool_max_peak = tool_max_peak1;
    return true;
  };
  if (checkpoint.resume(sim)) tool = &sim->bodies().front();
  StepLoop loop(*sim, context, end_time);
  loop.checkpoint = &checkpoint;
  // The next chip sample is due once the tip has passed its place in the window.
  const auto chip_sample_due = [&](double tip_x) {
    return chip_samples_taken < kChipSamples &&
           tip_x >= window_lo + (window_hi - window_lo) * chip_samples_taken / (kChipSamples - 1);
  };
  // Every step, from the tool alone (inside the solver's region: StepLoop): the window's force
  // sums and the supported tool's drop; after_step is asked for when a chip sample is due,
  // which the tool's position says before the step's loads are known.
  loop.state_wanted = [&](std::uint64_t, double) {
    double tip_x = 0, tip_z = 0;
    tip_position(&tip_x, &tip_z);
    return chip_sample_due(tip_x);
  };
  loop.observe_step = [&](std::uint64_t, double) {
    // The workpiece's push on the tool at this step's positions: F_c = -F_x, F_p = +F_z.
    const double fc = -tool->force.x() / slice_width, fp = tool->force.z() / slice_width;  // per metre of width
    double tip_x = 0, tip_z = 0;
    tip_position(&tip_x, &tip_z);
    if (elastic_tool) {
      tip_drop = std::max(tip_drop, tip_z0 - tip_z);
      depth_now = h + (tip_z0 - tip_z);
    }
    if (tip_x >= window_lo && tip_x <= window_hi) {
      fc_sum += fc, fp_sum += fp, ++window_steps;
      const Eigen::Vector3d n_rake = tool->rotation() * Eigen::Vector3d(nrx, 0, nrz);
      const Eigen::Vector3d up_rake = tool->rotation() * Eigen::Vector3d(drx, 0, drz);
      Eigen::Vector3d normal_load = Eigen::Vector3d::Zero(), friction_load = Eigen::Vector3d::Zero();
      for (const int t : rake_triangles) {
        normal_load += tool->triangle_normal_load[static_cast<std::size_t>(t)];
        friction_load += tool->triangle_friction_load[static_cast<std::size_t>(t)];
      }
      double other_fz = tool->edge_normal_load.z() + tool->edge_friction_load.z();
      for (const int t : other_triangles) {
        other_fz += tool->triangle_normal_load[static_cast<std::size_t>(t)].z() +
                    tool->triangle_friction_load[static_cast<std::size_t>(t)].z();
      }
      rake_normal_sum += -normal_load.dot(n_rake) / slice_width;
      rake_friction_sum += friction_load.dot(up_rake) / slice_width;
      rake_fp_sum += (normal_load + friction_load).z() / slice_width;
      other_fp_sum += other_fz / slice_width;
    }
  };
  loop.full_state_at = [&](std::uint64_t step) { return step % sample_every == 0; };
  // The steps that read the particles: a chip sample when due, the series every sample_every.
  loop.after_step = [&] {
    const double t = sim->time();
    const Particles& p = sim->particles();
    const double fc = -tool->force.x() / slice_width, fp = tool->force.z() / slice_width;
    double tip_x = 0, tip_z = 0;
    tip_position(&tip_x, &tip_z);
    if (chip_sample_due(tip_x)) {
      ++chip_samples_taken;
      std::vector<double> d;
      for (std::uint32_t i = 0; i < workpiece; ++i) {
        if (z_start[i] <= z_top - h || x_start[i] >= tip_x) continue;
        const double ex = p.x[i] - tip_x, ez = p.z[i] - tip_z;
        const double along = ex * drx + ez * drz, normal = ex * nrx + ez * nrz;
        if (along >= 0 && along <= rake_length && normal > 0) d.push_back(normal);
      }
      if (!d.empty()) chip_samples.push_back(percentile(d, 0.95) + r);
      // Slip on the rake face (cutting_rig.h): the touching spheres' contact points against
      // their centres, both along the face and relative to the tool. Every workpiece sphere
      // counts, not only the cut layer's: the layer that touches the face comes from at and
      // below the cutting plane (measured: the cut layer's nearest spheres lie 1.7 r off it).
      const Eigen::Vector3d n_rake = tool->rotation() * Eigen::Vector3d(nrx, 0, nrz);
      const Eigen::Vector3d up_rake = tool->rotation() * Eigen::Vector3d(drx, 0, drz);
      double centre_speed = 0, contact_speed = 0;
      for (std::uint32_t i = 0; i < workpiece; ++i) {
        const double ex = p.x[i] - tip_x, ez = p.z[i] - tip_z;
        const double along = ex * drx + ez * drz, normal = ex * nrx + ez * nrz;
        if (!(along >= 0 && along <= rake_length && normal > 0 && normal < r)) continue;
        const Eigen::Vector3d c(p.x[i], p.y[i], p.z[i]);
        const Eigen::Vector3d v = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) - tool->velocity_at(c);
        const Eigen::Vector3d w(p.wx[i], p.wy[i], p.wz[i]);
        centre_speed += v.dot(up_rake);
        contact_speed += (v + w.cross(-r * n_rake)).dot(up_rake);
      }
      if (std::abs(centre_speed) > 0) slip_samples.push_back(contact_speed / centre_speed);
    }
    if (sim->steps() % sample_every != 0) return;
    if (tip_x >= window_lo && tip_x <= window_hi) {
      for (std::uint32_t i = 0; i < workpiece; ++i) in_chip[i] = p.z[i] > z_top ? 1 : 0;
      const Eigen::Vector3d tool_v = tool->velocity_at(Eigen::Vector3d(tip_x, 0.5 * (y_lo + y_hi), tip_z));
      chip_tally.add({tip_x, tip_z, drx, drz, nrx, nrz}, chip_window, std::span(p.x.data(), workpiece),
                     std::span(p.z.data(), workpiece), std::span(p.vx.data(), workpiece),
                     std::span(p.vz.data(), workpiece), in_chip, tool_v.x(), tool_v.z());
    }
    ts.push_back(t);
    travel.push_back(tip_x - tip_x0);
    fc_series.push_back(fc);
    fp_series.push_back(fp);
    depth_series.push_back(depth_now);
    for (std::size_t k = 0; k < probes.size(); ++k) {
      const double rise = probes[k].empty() ? 0.0 : sim->mean_temperature(probes[k]) - kRoomTemperature;
      probe_series[k].push_back(rise);
      probe_peak[k] = std::max(probe_peak[k], rise);
    }
    if (const SurfaceHeat* surface = sim->surface_heat(0)) {
      double hottest = 0;
      for (std::size_t k = 0; k < surface->patches(); ++k) hottest = std::max(hottest, surface->surface_temperature(k));
      const double rake = surface->surface_temperature(rake_zone_patch) - kRoomTemperature;
      tool_rake_series.push_back(rake), tool_max_series.push_back(hottest - kRoomTemperature);
      tool_rake_peak = std::max(tool_rake_peak, rake), tool_max_peak = std::max(tool_max_peak, hottest - kRoomTemperature);
    }
  };
  const LoopOutcome outcome = loop.run();
  if (!outcome.ok) return outcome.error;
  const double chip_thickness_on_face = percentile(chip_samples, 0.5);
  // A sphere's share of the cut's plane: its packing volume over the slice's width.
  const double area_per_sphere = 4.0 / 3.0 * std::numbers::pi * r * r * r / block.packing_fraction / slice_width;
  const double chip_thickness = chip_tally.thickness(chip_window, area_per_sphere).value_or(0.0);
  const double chip_flow_compression = chip_tally.flow_compression(speed).value_or(0.0);

  const Particles& p = sim->particles();
  double max_rise = 0;
  for (std::uint32_t i = 0; i < workpiece; ++i) max_rise = std::max(max_rise, p.temperature[i] - kRoomTemperature);
  // Chip cohesion: the cut layer behind the tip, pieces held by intact rods.
  double tip_x = 0, tip_z = 0;
  tip_position(&tip_x, &tip_z);
  std::vector<std::uint8_t> chip(p.size(), 0);
  std::size_t chip_count = 0;
  for (std::uint32_t i = 0; i < workpiece; ++i) {
    if (z_start[i] > z_top - h && x_start[i] < std::min(tip_x, length) - 2 * r) chip[i] = 1, ++chip_count;
  }
  const std::vector<std::size_t> pieces = piece_sizes(*sim, chip);
  const double largest_share = chip_count > 0 ? static_cast<double>(pieces.front()) / static_cast<double>(chip_count) : 0.0;
  const double fc_mean = window_steps > 0 ? fc_sum / static_cast<double>(window_steps) : 0.0;
  const double fp_mean = window_steps > 0 ? fp_sum / static_cast<double>(window_steps) : 0.0;
  const double per_step = window_steps > 0 ? 1.0 / static_cast<double>(window_steps) : 0.0;
  const double rake_normal = rake_normal_sum * per_step, rake_friction = rake_friction_sum * per_step;

  const EnergyBook book = sim->energy();
  const double tool_heat_share = book.heat_generated > 0 ? book.heat_in_bodies / book.heat_generated : 0.0;

  ScenarioOutput out;
  out.provenance = provenance_of(*sim, outcome);
  out.scalars = {{"cutting_force", fc_mean, "N/m"},
                 {"passive_force", fp_mean, "N/m"},
                 {"cutting_force_at_width", fc_mean * width_of_cut, "N"},
                 {"passive_force_at_width", fp_mean * width_of_cut, "N"},
                 {"steady_window_start", window_lo, "m"},
                 {"steady_window_end", window_hi, "m"},
                 {"chip_thickness", chip_thickness, "m"},
                 {"chip_compression", chip_thickness / h, ""},
                 {"chip_flow_compression", chip_flow_compression, ""},
                 {"chip_thickness_on_face", chip_thickness_on_face, "m"},
                 {"chip_largest_piece_share", largest_share, ""},
                 {"rake_face_normal_force", rake_normal, "N/m"},
                 {"rake_face_friction_force", rake_friction, "N/m"},
                 {"rake_face_friction_ratio", rake_normal > 0 ? rake_friction / rake_normal : 0.0, ""},
                 {"rake_face_slip_share", percentile(slip_samples, 0.5), ""},
                 {"rake_face_passive_force", rake_fp_sum * per_step, "N/m"},
                 {"edge_flank_passive_force", other_fp_sum * per_step, "N/m"},
                 {"max_temperature_rise", max_rise, "K"},
                 {"tool_rake_temperature_rise", tool_rake_peak, "K"},
                 {"tool_max_temperature_rise", tool_max_peak, "K"},
                 {"tool_heat_share", tool_heat_share, ""}};
  for (std::size_t k = 0; k < probes.size(); ++k) out.scalars.push_back({probe_name(kProbeDepths[k]), probe_peak[k], "K"});
  if (elastic_tool) {
    out.scalars.push_back({"tool_tip_drop", tip_drop, "m"});
    out.scalars.push_back({"final_depth_of_cut", depth_now, "m"});
  }
  out.series.push_back(make_series("forces", {"time", "tool_travel", "cutting_force", "passive_force"},
                                   {"s", "m", "N/m", "N/m"}, {ts, travel, fc_series, fp_series}));
  std::vector<std::string> columns{"time"}, units{"s"};
  std::vector<std::vector<double>> values{ts};
  for (std::size_t k = 0; k < probes.size(); ++k) {
    columns.push_back(probe_name(kProbeDepths[k]));
    units.push_back("K");
    values.push_back(probe_series[k]);
  }
  out.series.push_back(make_series("probe_temperatures", columns, units, values));
  if (sim->surface_heat(0) != nullptr) {
    out.series.push_back(make_series("tool_temperatures", {"time", "rake_zone_250um", "hottest_patch"}, {"s", "K", "K"},
                                     {ts, tool_rake_series, tool_max_series}));
  }
  if (elastic_tool) {
    out.series.push_back(make_series("depth_of_cut", {"tool_travel", "depth_of_cut", "cutting_force", "passive_force"},
                                     {"m", "m", "N/m", "N/m"}, {travel, depth_series, fc_series, fp_series}));
  }
  return out;
}

}  // namespace demcal::solver
