// Checkpoints: the whole state of a run in one file, written beside its final name and renamed,
// and read back into a Simulation that continues bit-identically (simulation.h says what is in
// it). Bump kCheckpointVersion when the layout changes: an old file is refused, not misread.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "solver/checkpoint_io.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {
constexpr char kCheckpointMagic[8] = {'D', 'E', 'M', 'C', 'A', 'L', 'C', 'K'};
// 2: rigid bodies and their mesh-contact history are part of the checkpoint.
// 3: the beam bonds' state (bond_model = beam) at the end.
// 4: the bodies' thermal surfaces (surface_heat.h) after it.
constexpr std::uint32_t kCheckpointVersion = 4;

template <class Stream, class Fn>
void for_each_particle_field(Particles& p, Stream& s, Fn&& fn) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                  &p.tz, &p.radius, &p.mass, &p.inv_mass, &p.inertia, &p.heat_capacity, &p.temperature,
                  &p.heat_rate, &p.x0, &p.y0, &p.z0}) {
    fn(s, *v);
  }
  fn(s, p.flags);
}
}  // namespace

std::optional<CheckpointError> Simulation::save_checkpoint(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return CheckpointError{tmp, "cannot be opened for writing"};
    using checkpoint::put;
    out.write(kCheckpointMagic, sizeof kCheckpointMagic);
    put(out, kCheckpointVersion);
    for_each_particle_field(const_cast<Particles&>(p_), out, [](std::ostream& o, const auto& v) { put(o, v); });
    put(out, rods_.row_start), put(out, rods_.second), put(out, rods_.inv_rest_length), put(out, rods_.area);
    put(out, rods_.damping), put(out, rods_.plastic_strain), put(out, rods_.plastic_work), put(out, rods_.broken);
    put(out, static_cast<std::uint64_t>(rods_.broken_count));
    nl_.save(out);
    put(out, inv_inertia_), put(out, temperature0_), put(out, heat_pending_), put(out, held_temperature_);
    put(out, prescribed_);
    const double scalars[] = {dt_, dt_stable_, time_, displacement_bound_, plastic_, viscous_, friction_,
                              broken_energy_, external_, heat_generated_, heat_through_held_, initial_energy_,
                              external_power_, mesh_elastic_, body_load_work_, newmark_viscous_power_};
    for (double d : scalars) put(out, d);
    put(out, step_), put(out, heat_interval_), put(out, heat_substeps_), put(out, static_cast<std::uint8_t>(started_)),
        put(out, static_cast<std::uint8_t>(rebuild_requested_));
    put<std::uint64_t>(out, bodies_.size());
    for (const RigidBody& b : bodies_) b.save(out);
    put(out, mesh_contacts_.history());
    beams_.save(out);
    put<std::uint64_t>(out, surface_heat_.size());
    for (const SurfaceHeat& surface : surface_heat_) surface.save(out);
    if (!out) return CheckpointError{tmp, "write failed"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return CheckpointError{path, "rename failed: " + ec.message()};
  return std::nullopt;
}

Result<std::unique_ptr<Simulation>, CheckpointError> Simulation::resume(const std::string& path,
                                                                        const SimulationOptions& options) {
  const auto fail = [&](std::string what) { return CheckpointError{path, std::move(what)}; };
  // create() refused such options, so no run was written with them: they do not fit the file,
  // as another bond_model does not (below).
  if (auto e = validate(options)) return fail("options refused: " + e->message());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot be opened");
  char magic[8];
  std::uint32_t version = 0;
  if (!in.read(magic, sizeof magic) || std::string(magic, 8) != std::string(kCheckpointMagic, 8)) {
    return fail("not a demcal checkpoint");
  }
  if (!checkpoint::get(in, version) || version != kCheckpointVersion) return fail("unsupported checkpoint version");
  std::unique_ptr<Simulation> sim(new Simulation());
  Simulation& s = *sim;
  s.options_ = options;
  bool ok = true;
  for_each_particle_field(s.p_, in, [&](std::istream& i, auto& v) { ok = ok && checkpoint::get(i, v); });
  Rods& r = s.rods_;
  std::uint64_t broken_count = 0;
  ok = ok && checkpoint::get(in, r.row_start) && checkpoint::get(in, r.second) &&
       checkpoint::get(in, r.inv_rest_length) && checkpoint::get(in, r.area) && checkpoint::get(in, r.damping) &&
       checkpoint::get(in, r.plastic_strain) && checkpoint::get(in, r.plastic_work) && checkpoint::get(in, r.broken) &&
       checkpoint::get(in, broken_count);
  r.broken_count = broken_count;
  ok = ok && s.nl_.load(in);
  ok = ok && checkpoint::get(in, s.inv_inertia_) && checkpoint::get(in, s.temperature0_) &&
       checkpoint::get(in, s.heat_pending_) && checkpoint::get(in, s.held_temperature_) &&
       checkpoint::get(in, s.prescribed_);
  double* scalars[] = {&s.dt_, &s.dt_stable_, &s.time_, &s.displacement_bound_, &s.plastic_, &s.viscous_,
                       &s.friction_, &s.broken_energy_, &s.external_, &s.heat_generated_, &s.heat_through_held_,
                       &s.initial_energy_, &s.external_power_, &s.mesh_elastic_, &s.body_load_work_,
                       &s.newmark_viscous_power_};
  for (double* d : scalars) ok = ok && checkpoint::get(in, *d);
  std::uint8_t started = 0, rebuild = 0;
  ok = ok && checkpoint::get(in, s.step_) && checkpoint::get(in, s.heat_interval_) &&
       checkpoint::get(in, s.heat_substeps_) && checkpoint::get(in, started) &&
       checkpoint::get(in, rebuild);
  std::uint64_t n_bodies = 0;
  ok = ok && checkpoint::get(in, n_bodies) && n_bodies < (std::uint64_t{1} << 20);
  for (std::uint64_t k = 0; ok && k < n_bodies; ++k) {
    RigidBody body;
    ok = RigidBody::load(in, &body);
    if (ok) s.bodies_.push_back(std::move(body));
  }
  std::vector<MeshContactState> mesh_history;
  ok = ok && checkpoint::get(in, mesh_history);
  if (!ok) return fail("truncated or corrupt");
  for (const MeshContactState& c : mesh_history) {
    if (c.body >= s.bodies_.size() || c.particle >= s.p_.size()) return fail("inconsistent mesh contacts");
  }
  s.mesh_contacts_.restore_history(std::move(mesh_history));
  const std::size_t n = s.p_.size();
  if (r.row_start.size() != n + 1 || s.nl_.row_start.size() != n + 1 || s.inv_inertia_.size() != n) {
    return fail("inconsistent sizes");
  }
  s.started_ = started != 0, s.rebuild_requested_ = rebuild != 0;
  if (!s.beams_.load(in, n, r.size()) || s.beams_.enabled() != (options.rods.bond_model == BondModel::kBeam)) {
    return fail("beam bond state missing, truncated or of another bond_model");
  }
  std::uint64_t n_surfaces = 0;
  if (!checkpoint::get(in, n_surfaces) || n_surfaces > s.bodies_.size()) return fail("thermal surfaces missing or inconsistent");
  s.surface_heat_.resize(n_surfaces);
  for (SurfaceHeat& surface : s.surface_heat_) {
    if (!surface.load(in)) return fail("a thermal surface is truncated or corrupt");
    if (surface.patches() > 0) s.mesh_contacts_.record_spots(true);
  }
  s.derive_laws();
  s.allocate_scratch();
  return sim;
}

}  // namespace demcal::solver
