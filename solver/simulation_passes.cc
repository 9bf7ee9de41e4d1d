// What one force evaluation and one heat step compute: the rods (eq. 3-5, through
// solver/rod_pass.h), the listed Hertz contacts with friction, the meshes, the held particles'
// external power, and conduction (eq. 6-7). The rod and contact passes work on one thread's
// rows, the meshes and conduction on every particle from one thread; when each runs is the
// time loop's business (simulation_verlet.cc).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "solver/simulation.h"
#include "solver/thread_team.h"

namespace demcal::solver {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

void Simulation::find_mesh_candidates(int t, double moved) {
  // The thread's rows that can touch each body (after the bodies moved for this step), for
  // the mesh pass on mesh_pass_thread(): it then reads only the particles near a body, not
  // every row. Found in the reach grown by a margin, the lists serve the next steps too, as
  // long as every particle outside the grown reach then cannot have come into the present one:
  // the present reach, grown by the particles' largest move since, lies inside the grown one.
  // They then hold every particle of the thread's rows in the reach, in row order, and some
  // outside it, which the pass tests against the reach and passes over (mesh_contact.cc): the
  // same contacts in the same order, so the same bits. The scan of every row for every body
  // each step was 2.4 % of the paper cutting slice on one thread and 1.5 % of a paper Charpy
  // point (perf, stop 35). A thread whose superset list is not empty waits for the mesh pass
  // (has_mesh_candidates) when the pass might not touch its rows: a wait more, never one less.
  const std::size_t ts = static_cast<std::size_t>(t), bodies = bodies_.size();
  ThreadScratch& own = scratch_[ts];
  const std::uint32_t a = rows_[ts], b = rows_[ts + 1];
  own.mesh_moved += moved;
  bool valid = own.mesh_lists_valid && own.mesh_rows_a == a && own.mesh_rows_b == b &&
               own.mesh_list_reach.size() == bodies;
  for (std::size_t k = 0; valid && k < bodies; ++k) {
    const MeshContacts::Reach& grown = own.mesh_list_reach[k];
    const MeshContacts::Reach& now = mesh_reach_[k];
    for (int c = 0; c < 3; ++c) {
      valid = valid && grown.lo[c] <= now.lo[c] - own.mesh_moved && grown.hi[c] >= now.hi[c] + own.mesh_moved;
    }
  }
  if (valid) return;
  own.mesh_list_reach.resize(bodies);
  // Half a radius: a few more particles a list, which the pass tests against the reach, for
  // lists that last many steps (the scans' share of the paper cutting slice fell from 2.4 % to
  // 0.08 %, perf, one thread).
  const double margin = 0.5 * mesh_contacts_.largest_radius();
  const double *const x = p_.x.data(), *const y = p_.y.data(), *const z = p_.z.data();
  for (std::size_t k = 0; k < bodies; ++k) {
    std::vector<std::uint32_t>& list = mesh_candidates_[ts * bodies + k];
    list.clear();
    MeshContacts::Reach box = mesh_reach_[k];
    for (int c = 0; c < 3; ++c) box.lo[c] -= margin, box.hi[c] += margin;
    own.mesh_list_reach[k] = box;
    for (std::uint32_t i = a; i < b; ++i) {
      if (box.contains(x[i], y[i], z[i])) list.push_back(i);
    }
  }
  own.mesh_rows_a = a, own.mesh_rows_b = b, own.mesh_moved = 0, own.mesh_lists_valid = true;
}

int Simulation::mesh_pass_thread() const {
  // The pass reads and writes the particles near the bodies; run on the thread whose rows
  // hold most of them, those lines stay in its core (on thread 0 the cutting slice's contact
  // zone, in the last thread's rows, crossed between the cores twice a step). The pass
  // chooses the next step's thread from its own lists (verlet_steps): neighbouring steps
  // touch nearly the same particles.
  const std::size_t bodies = bodies_.size();
  int best = 0;
  std::size_t most = 0;
  for (int t = 0; t < threads_; ++t) {
    std::size_t count = 0;
    for (std::size_t k = 0; k < bodies; ++k) count += mesh_candidates_[static_cast<std::size_t>(t) * bodies + k].size();
    if (count > most) best = t, most = count;
  }
  return best;
}

bool Simulation::has_mesh_candidates(int t) const {
  const std::size_t ts = static_cast<std::size_t>(t), bodies = bodies_.size();
  for (std::size_t k = 0; k < bodies; ++k) {
    if (!mesh_candidates_[ts * bodies + k].empty()) return true;
  }
  return false;
}

void Simulation::mesh_pass(bool listed) {
  if (bodies_.empty()) return;
  const MeshCandidateLists lists{mesh_candidates_.data(), static_cast<std::size_t>(threads_)};
  const MeshContactStepEnergy e = mesh_contacts_.accumulate(p_, bodies_, mesh_law_, dt_, listed ? &lists : nullptr);
  viscous_ += e.damping_work;
  friction_ += e.friction_work;
  mesh_elastic_ = e.elastic_energy;
  if (mesh_law_.friction_heat_fraction > 0 && e.friction_work > 0) {
    // Only a particle touching a body has friction heat in heat_rate (the heat step spends
    // the rest), so the particles touched, in ascending order, book the same sum.
    for (const std::uint32_t i : mesh_contacts_.touched()) {
      heat_pending_[i] += p_.heat_rate[i] * dt_;
      heat_generated_ += p_.heat_rate[i] * dt_;
      p_.heat_rate[i] = 0;
    }
  }
}

void Simulation::update_external_power() {
  external_power_ = external_power_of(0, static_cast<std::uint32_t>(p_.size()));
}

RodPassSums Simulation::rod_pass(int t) {
  // Rods (eq. 3-5), in chunks of rows small enough that the chunk's buffer of rod forces is
  // still in cache when its particles gather it (solver/rod_pass.h). The rods read positions
  // and velocities only, through the mirrors, so they need no other thread's rows but those
  // that their boundary rods reach, which the higher threads drift first.
  const std::size_t ts = static_cast<std::size_t>(t);
  ThreadScratch& s = scratch_[ts];
  const std::uint32_t a = rows_[ts], b = rows_[ts + 1];
  const std::uint32_t late = late_gather_end_[ts], boundary = boundary_start_[ts], turn = boundary_turn_[ts];
  Particles& p = p_;
  const double beta_half = options_.heat.enabled ? 0.5 * options_.heat.taylor_quinney : 0.0;
  const auto clock0 = Clock::now();
  RodPassSums sums;
  {
    RodPass pass;
    pass.pos = position_mirror_.data(), pass.vel = velocity_mirror_.data();
    pass.first = rod_first_.data(), pass.second = rods_.second.data();
    pass.inv_rest_length = rods_.inv_rest_length.data(), pass.area = rods_.area.data();
    pass.damping = rods_.damping.data(), pass.radius = p.radius.data();
    pass.plastic_strain = rods_.plastic_strain.data(), pass.plastic_work = rods_.plastic_work.data();
    pass.broken = rods_.broken.data();
    pass.g = rod_force_.data();
    pass.pending_heat = heat_pending_.data(), pass.halo_heat = s.q.data(), pass.own_end = b;
    pass.law = rod_law_, pass.periodic = periodic_y();
    pass.bonded_hertz = options_.contact.bonded_pairs;
    pass.hertz_modulus = 4.0 / 3.0 * hertz_.effective_modulus;
    pass.taylor_quinney_half = beta_half;
    if (rods_.size() >= kRodPrefetchMinRods) pass.prefetch_end = static_cast<std::uint32_t>(rods_.size());
    const bool ring = s.rod_view.ring_span > 0;
    RodPass ring_pass = pass;  // the middle rows' rods into the thread's ring, when it has one
    if (ring) ring_pass.g = s.rod_ring.data(), ring_pass.g_mask = s.rod_view.ring_mask;
    // The boundary rows (whose rods reach a higher thread's rows) once the higher threads have
    // drifted the rows they reach; announced, for the higher threads' late gather.
    const auto boundary_rods = [&] {
      if (boundary < b) {
        const std::uint64_t drifts = ready_[ts].reach_drifts.load(std::memory_order_relaxed);
        for (int u = t + 1; u < threads_; ++u) wait_for_count(ready_[static_cast<std::size_t>(u)].reach_drifts, drifts, wait_tally(t));
        rod_forces(pass, rods_.row_start[boundary], rods_.row_start[b], sums);
      }
      ready_[ts].boundary_passes.fetch_add(1, std::memory_order_release);
    };
    // The other rows chunk by chunk, each gathered while its buffer is in cache, with the
    // boundary's rods halfway (boundary_turn_); then the boundary's gather.
    bool boundary_done = false;
    for (std::uint32_t c0 = a; c0 < boundary;) {
      if (!boundary_done && c0 >= turn) boundary_rods(), boundary_done = true;
      const std::uint32_t c1 = std::min(boundary, c0 + kRodChunkRows);
      if (!ring) {
        rod_forces(pass, rods_.row_start[c0], rods_.row_start[c1], sums);
      } else {  // the late rows' rods to rod_force_: their gather comes after the ring has moved on
        if (c0 < late) rod_forces(pass, rods_.row_start[c0], rods_.row_start[std::min(c1, late)], sums);
        if (c1 > late) rod_forces(ring_pass, rods_.row_start[std::max(c0, late)], rods_.row_start[c1], sums);
      }
      gather_rod_forces(t, std::max(c0, late), c1);
      c0 = c1;
    }
    if (!boundary_done) boundary_rods();
    gather_rod_forces(t, std::max(boundary, late), b);
  }
  // The particles with incoming rods from lower threads, once those threads' boundary rods
  // are done. Until they are, the lower threads do not drift these rows again either: the
  // next drift of this thread waits on nothing, so it is this wait that keeps the lower
  // threads' boundary rods from reading rows that have moved on.
  if (late > a) {
    const std::uint64_t passes = ready_[ts].boundary_passes.load(std::memory_order_relaxed);
    for (int u = 0; u < t; ++u) wait_for_count(ready_[static_cast<std::size_t>(u)].boundary_passes, passes, wait_tally(t));
    gather_rod_forces(t, a, late);
  }
  if (sums.halo_written) s.heat_halo_dirty = true;
  if (t == 0) phases_.rods += seconds_since(clock0);
  return sums;
}

void Simulation::contact_pass(int t, int slot, const RodPassSums& rods) {
  // Hertz contacts between listed, non-bonded pairs; then the step's sums of the thread.
  const PeriodicY per = periodic_y();
  const std::size_t ts = static_cast<std::size_t>(t);
  ThreadScratch& s = scratch_[ts];
  const std::uint32_t a = rows_[ts], b = rows_[ts + 1];
  const std::uint32_t halo_end = halo_end_[ts];
  Particles& p = p_;
  double* const fx = p.fx.data();
  double* const fy = p.fy.data();
  double* const fz = p.fz.data();
  double* const hfx = s.fx.data();
  double* const hfy = s.fy.data();
  double* const hfz = s.fz.data();
  double* const hq = s.q.data();
  // Outside [b, halo_end) the force halo is always zero (partition_rows clears it); inside,
  // only a pass that scattered into it leaves anything to clear (the higher threads added it
  // into their rows before this pass: verlet_steps). The heat halo waits for flush_heat_halos.
  if (s.halo_dirty) {
    for (std::uint32_t k = b; k < halo_end; ++k) s.fx[k] = s.fy[k] = s.fz[k] = s.tx[k] = s.ty[k] = s.tz[k] = 0;
  }
  bool halo_written = false, heat_halo_written = false;
  const double* const x = p.x.data();
  const double* const y = p.y.data();
  const double* const z = p.z.data();
  const double* const vx = p.vx.data();
  const double* const vy = p.vy.data();
  const double* const vz = p.vz.data();
  double heat = rods.heat;

  // Hertz contacts between listed, non-bonded pairs.
  const auto clock1 = Clock::now();
  double friction = 0, contact_viscous = 0;
  if (nl_.row_start[b] > nl_.row_start[a]) {
    double* const tx = p.tx.data();
    double* const ty = p.ty.data();
    double* const tz = p.tz.data();
    double* const htx = s.tx.data();
    double* const hty = s.ty.data();
    double* const htz = s.tz.data();
    const double mu = hertz_.friction, mu_r = hertz_.rolling_friction;
    const double dt = dt_;
    const double friction_heat_half = options_.heat.enabled ? 0.5 * options_.heat.friction_heat_share : 0.0;
    for (std::uint32_t i = a; i < b; ++i) {
      for (std::uint32_t k = nl_.row_start[i]; k < nl_.row_start[i + 1]; ++k) {
        const std::uint32_t j = nl_.second[k];
        const double dx = x[j] - x[i], dy = per.image(y[j] - y[i]), dz = z[j] - z[i];
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double sum = p.radius[i] + p.radius[j];
        if (d2 >= sum * sum) {
          nl_.sx[k] = nl_.sy[k] = nl_.sz[k] = 0;
          nl_.rx[k] = nl_.ry[k] = nl_.rz[k] = 0;
          continue;
        }
        const double d = std::sqrt(d2);
        const double inv_d = 1.0 / d;
        const double nx = dx * inv_d, ny = dy * inv_d, nz = dz * inv_d;  // from i to j
        const double overlap = sum - d;
        const HertzPair c = hertz_.pair(p.radius[i], p.radius[j], p.inv_mass[i], p.inv_mass[j]);
        const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i], dvz = vz[j] - vz[i];
        const double overlap_rate = -(dvx * nx + dvy * ny + dvz * nz);
        const double fn = hertz_normal_force(c, overlap, overlap_rate);
        const double f_elastic = c.stiffness * overlap * std::sqrt(overlap);
        contact_viscous += (fn - f_elastic) * overlap_rate * dt;
        double gx = -fn * nx, gy = -fn * ny, gz = -fn * nz;  // force on i
        double qx = 0, qy = 0, qz = 0;                        // torque on i
        double qjx = 0, qjy = 0, qjz = 0;                     // torque on j
        double slip = 0;  // the pair's friction work this step: Coulomb slip and rolling slip
        if (mu > 0) {
          // Relative velocity of j's surface point with respect to i's at the contact.
          const double ri = p.radius[i] - 0.5 * overlap, rj = p.radius[j] - 0.5 * overlap;
          const double wsx = ri * p.wx[i] + rj * p.wx[j], wsy = ri * p.wy[i] + rj * p.wy[j],
                       wsz = ri * p.wz[i] + rj * p.wz[j];
          // v_j + w_j x (-rj n) - v_i - w_i x (ri n) = dv - (ri w_i + rj w_j) x n
          double ux = dvx - (wsy * nz - wsz * ny), uy = dvy - (wsz * nx - wsx * nz), uz = dvz - (wsx * ny - wsy * nx);
          const double un = ux * nx + uy * ny + uz * nz;
          ux -= un * nx, uy -= un * ny, uz -= un * nz;
          double sx = nl_.sx[k], sy = nl_.sy[k], sz = nl_.sz[k];
          keep_in_tangent_plane(sx, sy, sz, nx, ny, nz);
          sx += ux * dt, sy += uy * dt, sz += uz * dt;
          const double kt = hertz_.tangential_ratio * hertz_normal_stiffness(c, overlap);
          const TangentialUpdate tu = coulomb_tangential(kt, mu, fn, sx, sy, sz);
          nl_.sx[k] = sx, nl_.sy[k] = sy, nl_.sz[k] = sz;
          slip = tu.slip_work;
          gx += tu.fx, gy += tu.fy, gz += tu.fz;
          // torque on i: (ri n) x F_t; on j: (-rj n) x (-F_t) = rj n x F_t
          const double cx = ny * tu.fz - nz * tu.fy, cy = nz * tu.fx - nx * tu.fz, cz = nx * tu.fy - ny * tu.fx;
          qx = ri * cx, qy = ri * cy, qz = ri * cz;
          qjx = rj * cx, qjy = rj * cy, qjz = rj * cz;
        }
        if (mu_r > 0) {
          // Rolling resistance (simulation_options.h): a spring on the pair's rolling
          // displacement xi, the integral of v_r = R* (w_i - w_j) x n, capped by mu_r F_n like
          // the tangential spring; its "force" F_r = -k xi acts as the couple R* n x F_r on i
          // and its opposite on j, so F_r . v_r is its power: elastic up to the cap, then the
          // slip dissipates mu_r F_n |slip| (booked with the friction). k is the Mindlin k_t of
          // the current overlap; the pair keeps eta = sqrt(k) xi, not xi, so that the stored
          // energy |eta|^2 / 2 does not change when the overlap (and k) does: a spring whose
          // stiffness changes under a held displacement would make or lose energy unbooked.
          const double r_eff = p.radius[i] * p.radius[j] / sum;
          const double wrx = p.wx[i] - p.wx[j], wry = p.wy[i] - p.wy[j], wrz = p.wz[i] - p.wz[j];
          const double kr = hertz_.tangential_ratio * hertz_normal_stiffness(c, overlap);
          const double root_kr = std::sqrt(kr);
          double ex = nl_.rx[k] / root_kr, ey = nl_.ry[k] / root_kr, ez = nl_.rz[k] / root_kr;
          keep_in_tangent_plane(ex, ey, ez, nx, ny, nz);
          ex += r_eff * (wry * nz - wrz * ny) * dt, ey += r_eff * (wrz * nx - wrx * nz) * dt,
              ez += r_eff * (wrx * ny - wry * nx) * dt;
          const TangentialUpdate ru = coulomb_tangential(kr, mu_r, fn, ex, ey, ez);  // ru.f = +k xi = -F_r
          nl_.rx[k] = root_kr * ex, nl_.ry[k] = root_kr * ey, nl_.rz[k] = root_kr * ez;
          // couple on i: R* n x F_r = -R* n x ru.f; on j the opposite.
          const double cx = ny * ru.fz - nz * ru.fy, cy = nz * ru.fx - nx * ru.fz, cz = nx * ru.fy - ny * ru.fx;
          qx -= r_eff * cx, qy -= r_eff * cy, qz -= r_eff * cz;
          qjx += r_eff * cx, qjy += r_eff * cy, qjz += r_eff * cz;
          slip += ru.slip_work;
        }
        if (mu > 0 || mu_r > 0) {
          // The friction work, and the heated share of it, half to each sphere.
          friction += slip;
          const double qh = friction_heat_half * slip;
          heat += 2.0 * qh;
          heat_pending_[i] += qh;
          if (j < b) {
            heat_pending_[j] += qh;
          } else {
            hq[j] += qh;
            heat_halo_written = true;
          }
        }
        fx[i] += gx, fy[i] += gy, fz[i] += gz;
        tx[i] += qx, ty[i] += qy, tz[i] += qz;
        if (j < b) {
          fx[j] -= gx, fy[j] -= gy, fz[j] -= gz;
          tx[j] += qjx, ty[j] += qjy, tz[j] += qjz;
        } else {
          hfx[j] -= gx, hfy[j] -= gy, hfz[j] -= gz;
          htx[j] += qjx, hty[j] += qjy, htz[j] += qjz;
          halo_written = true;
        }
      }
    }
  }
  if (t == 0) phases_.contacts += seconds_since(clock1);
  s.halo_dirty = halo_written;
  if (heat_halo_written) s.heat_halo_dirty = true;
  StepSums& out = s.step[slot];
  out.plastic = rods.plastic;
  out.viscous = rods.viscous_power * dt_ + contact_viscous;
  out.friction = friction;
  out.broken = rods.broken;
  out.broken_count = rods.broken_count;
  out.heat = heat;
}

double Simulation::external_power_of(std::uint32_t a, std::uint32_t b, bool kick_pending) const {
  // -sum F . v over the prescribed particles in [a, b), in list order (prescribed_ is sorted).
  // A prescribed particle has zero inverse mass and inertia, so the pending kick adds zeros;
  // it is applied all the same, so that the power has kick()'s bits to the sign of a zero.
  const double h = kick_pending ? 0.5 * dt_ : 0.0;
  double power = 0;
  for (auto it = std::lower_bound(prescribed_.begin(), prescribed_.end(), a); it != prescribed_.end() && *it < b; ++it) {
    const std::uint32_t i = *it;
    double vx = p_.vx[i], vy = p_.vy[i], vz = p_.vz[i], wx = p_.wx[i], wy = p_.wy[i], wz = p_.wz[i];
    if (kick_pending) {
      const double s = h * p_.inv_mass[i], u = h * inv_inertia_[i];
      vx += s * p_.fx[i], vy += s * p_.fy[i], vz += s * p_.fz[i];
      if (torques_possible()) wx += u * p_.tx[i], wy += u * p_.ty[i], wz += u * p_.tz[i];
    }
    power -= p_.fx[i] * vx + p_.fy[i] * vy + p_.fz[i] * vz + p_.tx[i] * wx + p_.ty[i] * wy + p_.tz[i] * wz;
  }
  return power;
}

void Simulation::heat_pass(double h) {
  const PeriodicY per = periodic_y();
  // Eq. (7) over intact rods (G = lambda A / L0) and touching contacts (G = lambda pi R* delta / d),
  // forward Euler over h [s]; then eq. (6) with the pending plastic and friction heat.
  const double lambda = conductivity_micro_;
  Particles& p = p_;
  const std::size_t n = p.size();
  std::fill(p.heat_rate.begin(), p.heat_rate.end(), 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    double qi = 0;
    const double ti = p.temperature[i];
    for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
      if (rods_.broken[r]) continue;
      const std::uint32_t j = rods_.second[r];
      const double q = lambda * rods_.area[r] * rods_.inv_rest_length[r] * (p.temperature[j] - ti);
      qi += q, p.heat_rate[j] -= q;
    }
    for (std::uint32_t k = nl_.row_start[i]; k < nl_.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl_.second[k];
      const double dx = p.x[j] - p.x[i], dy = per.image(p.y[j] - p.y[i]), dz = p.z[j] - p.z[i];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double overlap = p.radius[i] + p.radius[j] - d;
      if (overlap <= 0) continue;
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double q = lambda * std::numbers::pi * r_eff * overlap / d * (p.temperature[j] - ti);
      qi += q, p.heat_rate[j] -= q;
    }
    p.heat_rate[i] += qi;
  }
  if (!surface_heat_.empty()) surface_heat_exchange(h);
  // heat_rate is spent here: left set, the mesh pass would move it into the pending heat
  // with its friction heat and book this conduction a second time.
  for (std::size_t i = 0; i < n; ++i) {
    const double energy = h * p.heat_rate[i] + heat_pending_[i];
    heat_pending_[i] = 0;
    p.heat_rate[i] = 0;
    if (held_temperature_[i]) {
      heat_through_held_ += energy;
    } else if (p.heat_capacity[i] > 0) {
      p.temperature[i] += energy / p.heat_capacity[i];
    }
  }
}

void Simulation::surface_heat_exchange(double h) {
  // Each sphere touching a body with a thermal surface exchanges heat with the patch it
  // touches (simulation.h, set_surface_heat): over h, the two capacities C_i and C_s relax
  // towards each other through G exactly, dQ = (T_i - T_s) (1 - exp(-G h / C*)) C*, with
  // 1 / C* = 1 / C_i + 1 / C_s, so the exchange is stable at any h and conserves the heat.
  const double lambda = conductivity_micro_;
  Particles& p = p_;
  for (const MeshContactSpot& c : mesh_contacts_.spots()) {
    if (c.body >= surface_heat_.size()) continue;
    SurfaceHeat& surface = surface_heat_[c.body];
    if (surface.patches() == 0 || !(c.overlap > 0)) continue;
    const std::uint32_t i = c.particle;
    const double ci = p.heat_capacity[i];
    if (!(ci > 0)) continue;
    const std::size_t k = surface.nearest_patch(Eigen::Vector3d(c.bx, c.by, c.bz));
    const double g = surface.contact_conductance(lambda, p.radius[i], c.overlap);
    const double cs = surface.surface_heat_capacity(k);
    const double c_star = 1.0 / (1.0 / ci + 1.0 / cs);
    const double dq = (p.temperature[i] - surface.surface_temperature(k)) * -std::expm1(-g * h / c_star) * c_star;
    heat_pending_[i] -= dq;
    surface.deposit(k, dq);
  }
  for (SurfaceHeat& surface : surface_heat_) {
    if (surface.patches() > 0) surface.conduct(h);
  }
}

void Simulation::heat_passes() {
  const auto t0 = Clock::now();
  const double h = dt_ * heat_interval_ / heat_substeps_;
  for (int k = 0; k < heat_substeps_; ++k) heat_pass(h);
  phases_.heat += seconds_since(t0);
}

void Simulation::beam_pass(int t, int slot, double dt) {
  // The bonds of the thread's rows into the per-bond load buffer, once every thread has
  // drifted (and turned its spheres); the sums into the thread's own slot.
  const auto clock0 = Clock::now();
  const std::size_t ts = static_cast<std::size_t>(t);
  const double beta_half = options_.heat.enabled ? 0.5 * options_.heat.taylor_quinney : 0.0;
  const BeamPassSums sums =
      beams_.compute(p_, position_mirror_.data(), rods_, rod_force_.data(), rod_law_, periodic_y(), dt, beta_half,
                     options_.contact.bonded_pairs ? 4.0 / 3.0 * hertz_.effective_modulus : 0.0, rows_[ts], rows_[ts + 1]);
  StepSums& out = scratch_[ts].step[slot];
  out.plastic += sums.plastic, out.broken += sums.broken, out.heat += sums.heat;
  out.broken_count += sums.broken_count;
  if (t == 0) phases_.rods += seconds_since(clock0);
}

void Simulation::gather_beam_loads(int t) {
  // Once every thread's bonds are computed: the thread's rows add their bonds' loads and heat.
  const auto clock0 = Clock::now();
  const std::size_t ts = static_cast<std::size_t>(t);
  beams_.gather(p_, rods_, incoming_start_.data(), incoming_rod_.data(), heat_pending_.data(), rows_[ts],
                rows_[ts + 1]);
  if (t == 0) phases_.rods += seconds_since(clock0);
}

}  // namespace demcal::solver
