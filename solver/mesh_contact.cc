#include "solver/mesh_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "solver/triangle_geometry.h"

namespace demcal::solver {

std::optional<ParameterError> validate(const MeshContactLaw& law) {
  if (!(law.contact_modulus > 0) || !std::isfinite(law.contact_modulus)) {
    return ParameterError{{"contact_modulus"}, "contact_modulus = " + std::to_string(law.contact_modulus) +
                                                   " Pa must be a finite value > 0"};
  }
  if (!(law.poisson_ratio > -1 && law.poisson_ratio < 0.5)) {
    return ParameterError{{"poisson_ratio"},
                          "poisson_ratio = " + std::to_string(law.poisson_ratio) + " must lie in (-1, 0.5)"};
  }
  if (!(law.restitution > 0 && law.restitution <= 1)) {
    return ParameterError{{"restitution"}, "restitution = " + std::to_string(law.restitution) + " must lie in (0, 1]"};
  }
  if (!(law.friction >= 0) || !std::isfinite(law.friction)) {
    return ParameterError{{"friction"}, "friction = " + std::to_string(law.friction) + " must be >= 0"};
  }
  if (!(law.rolling_friction >= 0) || !std::isfinite(law.rolling_friction)) {
    return ParameterError{{"rolling_friction"}, "rolling_friction = " + std::to_string(law.rolling_friction) + " must be >= 0"};
  }
  if (!(law.friction_heat_fraction >= 0 && law.friction_heat_fraction <= 1)) {
    return ParameterError{{"friction_heat_fraction"}, "friction_heat_fraction = " +
                                                          std::to_string(law.friction_heat_fraction) +
                                                          " must lie in [0, 1]"};
  }
  return std::nullopt;
}

namespace {

// Rebound speed of the dimensionless collision u'' = -max(0, u^(3/2) + alpha u^(1/4) u'),
// u(0) = 0, u'(0) = 1 (lengths in delta_0, times in t_0 with v t_0 = delta_0 and
// m delta_0/t_0^2 = K delta_0^(3/2)), by classical Runge-Kutta; the undamped contact lasts
// 3.218 units, so h = 1e-4 leaves an error far below the 2% the law promises.
double rebound(double alpha) {
  const auto acc = [alpha](double u, double du) {
    if (u <= 0) return 0.0;
    const double f = u * std::sqrt(u) + alpha * std::sqrt(std::sqrt(u)) * du;
    return f > 0 ? -f : 0.0;
  };
  const double h = 1e-4;
  double u = 0, du = 1;
  for (int n = 0; n < 1000000; ++n) {
    const double a1 = acc(u, du);
    const double a2 = acc(u + 0.5 * h * du, du + 0.5 * h * a1);
    const double a3 = acc(u + 0.5 * h * (du + 0.5 * h * a1), du + 0.5 * h * a2);
    const double a4 = acc(u + h * (du + 0.5 * h * a2), du + h * a3);
    const double u1 = u + h * du + h * h / 6 * (a1 + a2 + a3);
    const double du1 = du + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (u1 <= 0 && n > 0) return -(du + (du1 - du) * u / (u - u1));
    u = u1, du = du1;
  }
  return 0.0;  // it never left the wall
}

}  // namespace

double mesh_damping_for_restitution(double restitution) {
  if (restitution >= 1) return 0.0;
  double lo = 0.0, hi = 0.5;
  while (rebound(hi) > restitution) hi *= 2;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (rebound(mid) > restitution) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

MeshContacts::Reach MeshContacts::reach(const Particles& p, const RigidBody& body) {
  if (r_max_count_ != p.size()) {
    r_max_ = 0;
    for (std::size_t i = 0; i < p.size(); ++i) r_max_ = std::max(r_max_, p.radius[i]);
    r_max_count_ = p.size();
  }
  const Mesh& mesh = body.mesh();
  const Eigen::Matrix3d& rot = body.rotation();
  const Eigen::Vector3d& pos = body.position();
  // World bounding box of the body's box, grown by the largest radius.
  Eigen::Vector3d wlo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), whi = -wlo;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? mesh.upper().x() : mesh.lower().x(),
                                 (k & 2) ? mesh.upper().y() : mesh.lower().y(),
                                 (k & 4) ? mesh.upper().z() : mesh.lower().z());
    const Eigen::Vector3d w = pos + rot * corner;
    wlo = wlo.cwiseMin(w), whi = whi.cwiseMax(w);
  }
  wlo.array() -= r_max_, whi.array() += r_max_;
  return {{wlo.x(), wlo.y(), wlo.z()}, {whi.x(), whi.y(), whi.z()}};
}

MeshContactStepEnergy MeshContacts::accumulate(Particles& p, std::vector<RigidBody>& bodies, const MeshContactLaw& law,
                                               double dt, const MeshCandidateLists* candidates) {
  if (law.restitution != alpha_restitution_) {
    alpha_ = mesh_damping_for_restitution(law.restitution);
    alpha_restitution_ = law.restitution;
  }
  const double e_star = law.contact_modulus / (1 - law.poisson_ratio * law.poisson_ratio);
  const double tangential_ratio = 2 * (1 - law.poisson_ratio) / (2 - law.poisson_ratio);

  std::swap(previous_, current_);
  current_.clear();
  spots_.clear();
  touched_.clear();
  std::size_t cursor = 0;  // into previous_, sorted like the loop below
  MeshContactStepEnergy energy;
  const std::size_t n = p.size();

  for (std::size_t b = 0; b < bodies.size(); ++b) {
    RigidBody& body = bodies[b];
    const Mesh& mesh = body.mesh();
    if (mesh.size() == 0) continue;
    const Eigen::Matrix3d& rot = body.rotation();
    const Eigen::Vector3d& pos = body.position();
    const Reach box = reach(p, body);
    // The particles to test, ascending: every one, or the threads' lists one after another.
    std::size_t list = 0, k = 0;
    const std::vector<std::uint32_t>* current_list = nullptr;
    const auto next_particle = [&](std::size_t* i) {
      if (candidates == nullptr) return (*i = k++) < n;
      while (true) {
        if (current_list != nullptr && k < current_list->size()) return (*i = (*current_list)[k++]), true;
        if (list >= candidates->threads) return false;
        current_list = &candidates->lists[list++ * bodies.size() + b], k = 0;
      }
    };
    for (std::size_t i = 0; next_particle(&i);) {
      if (!box.contains(p.x[i], p.y[i], p.z[i])) continue;
      const double r = p.radius[i];
      const Eigen::Vector3d c(p.x[i], p.y[i], p.z[i]);
      const Eigen::Vector3d cb = rot.transpose() * (c - pos);
      mesh.candidates(cb.array() - r, cb.array() + r, candidates_);
      // Nearest point of the mesh, by signed distance (see the header).
      double best = r;  // only signed distances below the radius touch
      Eigen::Vector3d best_q = Eigen::Vector3d::Zero(), best_n = Eigen::Vector3d::Zero();
      int best_t = -1;
      for (const int t : candidates_) {
        const Eigen::Vector3d& nt = mesh.normals[static_cast<std::size_t>(t)];
        const ClosestPoint cp = closest_point_on_triangle(cb, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2));
        const Eigen::Vector3d d = cb - cp.point;
        double s;
        Eigen::Vector3d normal;
        if (cp.feature == TriangleFeature::kFace) {
          s = d.dot(nt);
          normal = nt;
          if (s <= -r) continue;  // behind the face by more than a radius: not this face's
        } else {
          const double len = d.norm();
          if (!(len > 0) || d.dot(nt) < 0) continue;  // inside: a face of the mesh is nearer
          s = len;
          normal = d / len;
        }
        if (s < best) best = s, best_q = cp.point, best_n = normal, best_t = cp.feature == TriangleFeature::kFace ? t : -1;
      }
      while (cursor < previous_.size() &&
             (previous_[cursor].body < b || (previous_[cursor].body == b && previous_[cursor].particle < i))) {
        ++cursor;
      }
      if (!(best < r)) continue;

      // ---- the contact, in world coordinates ----
      const double overlap = r - best;
      const Eigen::Vector3d nw = rot * best_n, qw = pos + rot * best_q;
      const Eigen::Vector3d lever = qw - c;
      const Eigen::Vector3d w_i(p.wx[i], p.wy[i], p.wz[i]);
      const Eigen::Vector3d v_rel = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) + w_i.cross(lever) - body.velocity_at(qw);
      const double vn = v_rel.dot(nw);  // > 0: separating
      const double root = std::sqrt(overlap);
      const double k_hertz = 4.0 / 3.0 * e_star * std::sqrt(r);
      const double damper = alpha_ * std::sqrt(p.mass[i] * k_hertz);
      const double f_elastic = k_hertz * overlap * root;
      const double f_normal = std::max(0.0, f_elastic - damper * std::sqrt(root) * vn);

      // Tangential spring: the previous stretch turned into the new tangent plane (keeping its
      // length), plus this step's tangential displacement of the particle against the body.
      Eigen::Vector3d stretch = Eigen::Vector3d::Zero();
      if (cursor < previous_.size() && previous_[cursor].body == b && previous_[cursor].particle == i) {
        stretch = {previous_[cursor].sx, previous_[cursor].sy, previous_[cursor].sz};
        const double len = stretch.norm();
        stretch -= stretch.dot(nw) * nw;
        const double len_t = stretch.norm();
        if (len_t > 0) stretch *= len / len_t;
      }
      stretch += (v_rel - vn * nw) * dt;
      const double k_t = tangential_ratio * 2 * e_star * std::sqrt(r * overlap);
      Eigen::Vector3d f_t = -k_t * stretch;
      const double limit = law.friction * f_normal;
      const double ft = f_t.norm();
      double slip_work = 0;
      if (ft > limit) {
        // Slip: the spring is shortened to the Coulomb limit; mu F_n times the slip length.
        const double scale = ft > 0 ? limit / ft : 0.0;
        slip_work = limit * (ft - limit) / k_t;
        stretch *= scale;
        f_t *= scale;
      }
      const Eigen::Vector3d f = f_normal * nw + f_t;
      p.fx[i] += f.x(), p.fy[i] += f.y(), p.fz[i] += f.z();
      Eigen::Vector3d torque = lever.cross(f);
      if (law.rolling_friction > 0 && dt > 0) {
        // Rolling resistance against the spin relative to the body, never more than the
        // torque that stops it in this step (I |w_rel| / dt), so it cannot reverse it.
        const Eigen::Vector3d w_rel = w_i - body.angular_velocity();
        const double spin = w_rel.norm();
        if (spin > 0) {
          const double m_roll = std::min(law.rolling_friction * r * f_normal, p.inertia[i] * spin / dt);
          const Eigen::Vector3d m = (m_roll / spin) * w_rel;
          torque -= m;
          body.torque += m;  // the pair's reaction: a couple, no force
          slip_work += m_roll * spin * dt;
        }
      }
      p.tx[i] += torque.x(), p.ty[i] += torque.y(), p.tz[i] += torque.z();
      body.add_contact_load(best_t, -f_normal * nw, -f_t, qw);
      if (law.friction_heat_fraction > 0 && dt > 0) p.heat_rate[i] += law.friction_heat_fraction * slip_work / dt;

      energy.friction_work += slip_work;
      // Power of the dashpot's share of the normal force against the overlap rate -vn.
      energy.damping_work += (f_normal - f_elastic) * (-vn) * dt;
      energy.elastic_energy += 0.4 * f_elastic * overlap + 0.5 * k_t * stretch.squaredNorm();
      ++energy.contacts;
      current_.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(i), stretch.x(), stretch.y(),
                          stretch.z()});
      touched_.push_back(static_cast<std::uint32_t>(i));
      if (record_spots_) {
        spots_.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(i), overlap, best_q.x(), best_q.y(),
                          best_q.z()});
      }
    }
  }
  if (bodies.size() > 1) {  // a particle may touch several bodies; each body's are ascending already
    std::sort(touched_.begin(), touched_.end());
    touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
  }
  return energy;
}

}  // namespace demcal::solver
