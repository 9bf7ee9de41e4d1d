// What can be read off a run between steps: the energy book, the forces on a group, local
// temperatures, the rods' virial stress and the memory per particle and per rod. None of them
// changes the state.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "solver/simulation.h"
#include "solver/thread_team.h"

namespace demcal::solver {

EnergyBook Simulation::energy() const {
  // Each thread sums its rows (particles, and the rods and pairs listed from them); the
  // partial sums are added in thread order, so the book is the same for the same threads.
  const PeriodicY per = periodic_y();
  struct alignas(64) Part {  // a cache line per thread: the sums are stored as they grow
    double kinetic = 0, rotational = 0, heat = 0, rod_elastic = 0, contact_elastic = 0;
  };
  std::vector<Part> parts(static_cast<std::size_t>(threads_));  // one allocation per check, not per step
  const Particles& p = p_;
  const auto sum_rows = [&](int t) {
    Part& b = parts[static_cast<std::size_t>(t)];
    const std::uint32_t lo = rows_[static_cast<std::size_t>(t)], hi = rows_[static_cast<std::size_t>(t) + 1];
    for (std::uint32_t i = lo; i < hi; ++i) {
      b.kinetic += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
      b.rotational += 0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
      b.heat += p.heat_capacity[i] * (p.temperature[i] - temperature0_[i]) + heat_pending_[i];
    }
    for (std::uint32_t i = lo; i < hi; ++i) {
      for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
        if (rods_.broken[r]) continue;
        const std::uint32_t j = rods_.second[r];
        const double dx = p.x[j] - p.x[i], dy = per.image(p.y[j] - p.y[i]), dz = p.z[j] - p.z[i];
        const double strain = std::sqrt(dx * dx + dy * dy + dz * dz) * rods_.inv_rest_length[r] - 1.0;
        b.rod_elastic += rod_elastic_energy_density(rod_law_, strain, rods_.plastic_strain[r]) * rods_.area[r] /
                         rods_.inv_rest_length[r];
        if (options_.contact.bonded_pairs) {
          const double overlap = p.radius[i] + p.radius[j] - (strain + 1.0) / rods_.inv_rest_length[r];
          if (overlap > 0) {
            b.contact_elastic += bonded_hertz_energy(4.0 / 3.0 * hertz_.effective_modulus, p.radius[i], p.radius[j], overlap);
          }
        }
      }
      for (std::uint32_t k = nl_.row_start[i]; k < nl_.row_start[i + 1]; ++k) {
        const std::uint32_t j = nl_.second[k];
        const double dx = p.x[j] - p.x[i], dy = per.image(p.y[j] - p.y[i]), dz = p.z[j] - p.z[i];
        const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
        if (overlap <= 0) continue;
        const HertzPair c = hertz_.pair(p.radius[i], p.radius[j], p.inv_mass[i], p.inv_mass[j]);
        const double kt = hertz_.tangential_ratio * hertz_normal_stiffness(c, overlap);
        b.contact_elastic += hertz_normal_energy(c, overlap) +
                             0.5 * kt * (nl_.sx[k] * nl_.sx[k] + nl_.sy[k] * nl_.sy[k] + nl_.sz[k] * nl_.sz[k]) +
                             0.5 * (nl_.rx[k] * nl_.rx[k] + nl_.ry[k] * nl_.ry[k] + nl_.rz[k] * nl_.rz[k]);
      }
    }
  };
  // No barriers in here: on a smaller team than asked for, the rows are summed one after another.
  int team = threads_;
  if (!for_each_thread(threads_, &team, sum_rows)) {
    for (int t = 0; t < threads_; ++t) sum_rows(t);
  }
  EnergyBook b;
  for (const Part& part : parts) {
    b.kinetic += part.kinetic, b.rotational += part.rotational, b.heat += part.heat;
    b.rod_elastic += part.rod_elastic, b.contact_elastic += part.contact_elastic;
  }
  b.contact_elastic += mesh_elastic_;
  if (beams_.enabled()) b.rod_elastic += beams_.elastic_energy(p_, rods_, per);
  b.plastic = plastic_;
  b.viscous = viscous_;
  b.friction = friction_;
  b.broken_rods = broken_energy_;
  b.external_work = external_;
  b.heat_generated = heat_generated_;
  b.heat_through_held = heat_through_held_;
  for (const SurfaceHeat& surface : surface_heat_) b.heat_in_bodies += surface.stored_heat();
  b.initial = initial_energy_;
  return b;
}

Vec3 Simulation::resultant_force(std::span<const std::uint32_t> group) const {
  Vec3 f{0, 0, 0};
  for (std::uint32_t i : group) f[0] += p_.fx[i], f[1] += p_.fy[i], f[2] += p_.fz[i];
  return f;
}

double Simulation::mean_temperature(std::span<const std::uint32_t> group) const {
  if (group.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (std::uint32_t i : group) s += p_.temperature[i];
  return s / static_cast<double>(group.size());
}

double Simulation::temperature_near(const Vec3& point, double radius) const {
  double s = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double dx = p_.x[i] - point[0], dy = p_.y[i] - point[1], dz = p_.z[i] - point[2];
    if (dx * dx + dy * dy + dz * dz <= radius * radius) s += p_.temperature[i], ++count;
  }
  return count > 0 ? s / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

std::array<double, 9> Simulation::virial_stress(std::span<const std::uint32_t> group, double volume_per_particle) const {
  const PeriodicY per = periodic_y();
  std::array<double, 9> sigma{};
  if (group.empty()) return sigma;
  std::vector<std::uint8_t> in(p_.size(), 0);
  for (std::uint32_t i : group) in[i] = 1;
  for (std::uint32_t i = 0; i < p_.size(); ++i) {
    for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods_.second[r];
      const int weight = in[i] + in[j];
      if (weight == 0 || rods_.broken[r]) continue;
      const double d[3] = {p_.x[j] - p_.x[i], per.image(p_.y[j] - p_.y[i]), p_.z[j] - p_.z[i]};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double strain = len * rods_.inv_rest_length[r] - 1.0;
      // The stored plastic strain was updated at these positions by the last force pass.
      const double stress = rod_law_.modulus * (strain - rods_.plastic_strain[r]);
      const double f_over_l = stress * rods_.area[r] / len;  // tension F / |l|
      for (int a = 0; a < 3; ++a) {
        for (int c = 0; c < 3; ++c) sigma[static_cast<std::size_t>(3 * a + c)] += 0.5 * weight * f_over_l * d[a] * d[c];
      }
    }
  }
  const double volume = volume_per_particle * static_cast<double>(group.size());
  for (double& s : sigma) s /= volume;
  return sigma;
}

double Simulation::bytes_per_particle() const {
  // Every array with one entry per particle: Particles' fields, the solver's own, the row
  // starts of the rod and pair lists, the neighbour list's positions at the last build and the
  // threads' halo buffers.
  const auto bytes = [](const auto& v) { return static_cast<double>(v.size() * sizeof(v[0])); };
  const Particles& p = p_;
  double total = 0;
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx,
                        &p.ty, &p.tz, &p.radius, &p.mass, &p.inv_mass, &p.inertia, &p.heat_capacity, &p.temperature,
                        &p.heat_rate, &p.x0, &p.y0, &p.z0, &inv_inertia_, &temperature0_, &heat_pending_}) {
    total += bytes(*v);
  }
  total += bytes(p.flags) + bytes(held_temperature_) + bytes(rods_.row_start) + bytes(nl_.row_start);
  total += bytes(incoming_start_) + bytes(position_mirror_) + bytes(velocity_mirror_);
  total += 3.0 * static_cast<double>(p.size() * sizeof(double));  // neighbour list's build positions
  for (const ThreadScratch& s : scratch_) {
    for (const auto* v : {&s.fx, &s.fy, &s.fz, &s.tx, &s.ty, &s.tz, &s.q}) total += bytes(*v);
  }
  total += beams_.bytes_per_particle() * static_cast<double>(p.size());
  return total / static_cast<double>(p.size());
}

double Simulation::bytes_per_rod() const {
  // Rods' own arrays and the rod pass's: first end, incoming index, the force buffer.
  return static_cast<double>(Rods::kBytesPerRod + 2 * sizeof(std::uint32_t) + sizeof(Quad)) + beams_.bytes_per_rod();
}

}  // namespace demcal::solver
