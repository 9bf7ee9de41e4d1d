#include "solver/carve.h"

#include <cmath>
#include <numbers>
#include <string>

namespace demcal::solver {

std::optional<ParameterError> VNotch::validate() const {
  const auto axis_ok = [](int a) { return a >= 0 && a <= 2; };
  if (!axis_ok(face_axis) || !axis_ok(length_axis) || face_axis == length_axis) {
    return ParameterError{{"face_axis", "length_axis"}, "face_axis and length_axis must be two different axes of 0, 1, 2"};
  }
  if (face_side != 1 && face_side != -1) {
    return ParameterError{{"face_side"}, "face_side = " + std::to_string(face_side) + " must be +1 or -1"};
  }
  if (!(depth > 0)) return ParameterError{{"depth"}, "notch depth = " + std::to_string(depth) + " m must be > 0"};
  if (!(opening_angle > 0 && opening_angle < 180)) {
    return ParameterError{{"opening_angle"},
                          "opening_angle = " + std::to_string(opening_angle) + " deg must lie in (0, 180)"};
  }
  if (!(root_radius >= 0 && root_radius <= depth)) {
    return ParameterError{{"root_radius", "depth"}, "root_radius = " + std::to_string(root_radius) +
                                                        " m must lie in [0, depth = " + std::to_string(depth) + " m]"};
  }
  if (!(margin >= 0)) return ParameterError{{"margin"}, "margin = " + std::to_string(margin) + " m must be >= 0"};
  return std::nullopt;
}

bool VNotch::contains(const Eigen::Vector3d& p) const {
  // In the notch's plane: u across it, s the depth below the face (> 0 in the material).
  const double u = p[length_axis] - position;
  const double s = face_side * (face_position - p[face_axis]);
  const double half = 0.5 * opening_angle * std::numbers::pi / 180.0;
  // Root circle: centre c below the face, radius rho; growing the notch by the margin grows
  // the circle about the same centre and shifts the flanks out in parallel, which is the same
  // rounded V with rho + margin.
  const double c = depth - root_radius, rho = root_radius + margin;
  // Tangent points of the flanks on the circle lie at depth c + rho sin(half), |u| = rho cos(half);
  // above that depth the notch is the wedge whose (virtual) apex is c + rho / sin(half) deep.
  if (s <= c + rho * std::sin(half)) return std::abs(u) <= (c + rho / std::sin(half) - s) * std::tan(half);
  return u * u + (s - c) * (s - c) <= rho * rho;
}

CarveRegion v_notch_region(const VNotch& notch) {
  return [notch](double x, double y, double z, double) { return notch.contains({x, y, z}); };
}

CarveRegion half_space_region(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double margin) {
  const Eigen::Vector3d n = normal.normalized();
  return [point, n, margin](double x, double y, double z, double) {
    return (Eigen::Vector3d(x, y, z) - point).dot(n) > -margin;
  };
}

CarveRegion box_region(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double margin) {
  return [lower, upper, margin](double x, double y, double z, double) {
    return x >= lower.x() - margin && x <= upper.x() + margin && y >= lower.y() - margin &&
           y <= upper.y() + margin && z >= lower.z() - margin && z <= upper.z() + margin;
  };
}

std::vector<std::size_t> carve_kept(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                                    std::span<const double> radius, const CarveRegion& remove) {
  std::vector<std::size_t> kept;
  kept.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!remove(x[i], y[i], z[i], radius[i])) kept.push_back(i);
  }
  return kept;
}

std::vector<std::size_t> carve_kept(const Particles& p, const CarveRegion& remove) {
  return carve_kept(p.x, p.y, p.z, p.radius, remove);
}

void keep_particles(Particles& p, const std::vector<std::size_t>& kept) {
  const auto compact = [&kept](auto& v) {
    for (std::size_t k = 0; k < kept.size(); ++k) v[k] = v[kept[k]];  // kept ascending: k <= kept[k]
    v.resize(kept.size());
  };
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                  &p.tz, &p.radius, &p.mass, &p.inv_mass, &p.inertia, &p.heat_capacity, &p.temperature, &p.heat_rate,
                  &p.x0, &p.y0, &p.z0}) {
    compact(*v);
  }
  compact(p.flags);
}

}  // namespace demcal::solver
