#include "solver/mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace demcal::solver {

int Mesh::add_vertex(const Eigen::Vector3d& v) {
  vertices.push_back(v);
  return static_cast<int>(vertices.size()) - 1;
}

void Mesh::add_triangle(int a, int b, int c) { triangles.push_back({a, b, c}); }

void Mesh::finalize() {
  normals.clear();
  normals.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const int i = static_cast<int>(t);
    const Eigen::Vector3d n = (vertex(i, 1) - vertex(i, 0)).cross(vertex(i, 2) - vertex(i, 0));
    const double len = n.norm();
    normals.push_back(len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero());
  }
  lo_ = hi_ = vertices.empty() ? Eigen::Vector3d::Zero() : vertices.front();
  for (const auto& v : vertices) lo_ = lo_.cwiseMin(v), hi_ = hi_.cwiseMax(v);

  // Cell size: about one triangle per cell for a mesh filling its box, and never thinner
  // than 1/64 of the box diagonal so a flat mesh does not get a degenerate grid.
  const Eigen::Vector3d ext = hi_ - lo_;
  const double diag = std::max(ext.norm(), 1e-300);
  const double n_tri = std::max<double>(1.0, static_cast<double>(triangles.size()));
  const double floor_size = diag / 64.0;
  const double vol = std::max(ext.x(), floor_size) * std::max(ext.y(), floor_size) * std::max(ext.z(), floor_size);
  cell_ = std::max(std::cbrt(vol / n_tri), floor_size);
  for (int d = 0; d < 3; ++d) cells_[d] = std::max(1, static_cast<int>(std::ceil(ext[d] / cell_)));

  const auto cell_range = [this](const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::array<int, 3>& i0,
                                 std::array<int, 3>& i1) {
    for (int d = 0; d < 3; ++d) {
      i0[d] = std::clamp(static_cast<int>(std::floor((a[d] - lo_[d]) / cell_)), 0, cells_[d] - 1);
      i1[d] = std::clamp(static_cast<int>(std::floor((b[d] - lo_[d]) / cell_)), 0, cells_[d] - 1);
    }
  };
  const std::size_t n_cells = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  cell_start_.assign(n_cells + 1, 0);
  // Two passes (count, then fill): a compressed cell list with no per-cell vectors.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_items_.assign(static_cast<std::size_t>(cell_start_[n_cells]), 0);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const int i = static_cast<int>(t);
      const Eigen::Vector3d a = vertex(i, 0).cwiseMin(vertex(i, 1)).cwiseMin(vertex(i, 2));
      const Eigen::Vector3d b = vertex(i, 0).cwiseMax(vertex(i, 1)).cwiseMax(vertex(i, 2));
      std::array<int, 3> i0, i1;
      cell_range(a, b, i0, i1);
      for (int z = i0[2]; z <= i1[2]; ++z)
        for (int y = i0[1]; y <= i1[1]; ++y)
          for (int x = i0[0]; x <= i1[0]; ++x) {
            const std::size_t c = (static_cast<std::size_t>(z) * cells_[1] + y) * cells_[0] + x;
            if (pass == 0) ++cell_start_[c + 1];
            else cell_items_[static_cast<std::size_t>(fill[c]++)] = i;
          }
    }
  }
}

void Mesh::candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<int>& out) const {
  out.clear();
  for (int d = 0; d < 3; ++d) {
    if (hi[d] < lo_[d] || lo[d] > hi_[d]) return;
  }
  std::array<int, 3> i0, i1;
  for (int d = 0; d < 3; ++d) {
    i0[d] = std::clamp(static_cast<int>(std::floor((lo[d] - lo_[d]) / cell_)), 0, cells_[d] - 1);
    i1[d] = std::clamp(static_cast<int>(std::floor((hi[d] - lo_[d]) / cell_)), 0, cells_[d] - 1);
  }
  for (int z = i0[2]; z <= i1[2]; ++z)
    for (int y = i0[1]; y <= i1[1]; ++y)
      for (int x = i0[0]; x <= i1[0]; ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * cells_[1] + y) * cells_[0] + x;
        out.insert(out.end(), cell_items_.begin() + cell_start_[c], cell_items_.begin() + cell_start_[c + 1]);
      }
  if (i0 != i1) {
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
}

// ---- builders ----------------------------------------------------------------------------

Mesh make_box(const Eigen::Vector3d& h) {
  Mesh m;
  for (int k = 0; k < 8; ++k) {
    m.add_vertex({(k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()});
  }
  // Each face as two triangles wound outward (vertex k has bit 0 = +x, bit 1 = +y, bit 2 = +z).
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.add_triangle(f[0], f[1], f[2]);
    m.add_triangle(f[0], f[2], f[3]);
  }
  m.finalize();
  return m;
}

Mesh make_rectangle(double half_x, double half_y) {
  Mesh m;
  const int a = m.add_vertex({-half_x, -half_y, 0}), b = m.add_vertex({half_x, -half_y, 0});
  const int c = m.add_vertex({half_x, half_y, 0}), d = m.add_vertex({-half_x, half_y, 0});
  m.add_triangle(a, b, c);
  m.add_triangle(a, c, d);
  m.finalize();
  return m;
}

Result<Mesh, ParameterError> make_prism(const std::vector<Eigen::Vector2d>& profile, double half_width) {
  if (!(half_width > 0)) {
    return ParameterError{{"half_width"}, "half_width = " + std::to_string(half_width) + " must be > 0"};
  }
  const std::size_t n = profile.size();
  if (n < 3) return ParameterError{{"profile"}, "a prism profile needs at least 3 points, got " + std::to_string(n)};
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e1 = profile[(i + 1) % n] - profile[i], e2 = profile[(i + 2) % n] - profile[(i + 1) % n];
    const double turn = e1.x() * e2.y() - e1.y() * e2.x();  // > 0: a left (counter-clockwise) turn
    if (!(turn > 1e-14 * e1.squaredNorm() + 1e-300)) {
      return ParameterError{{"profile"}, "profile point " + std::to_string((i + 1) % n) +
                                             " breaks strict convexity or counter-clockwise order"};
    }
  }
  Mesh m;
  // Body (x, y, z) with the profile in (x, z): x right, z up is counter-clockwise seen from
  // -y, so the y = -half_width cap keeps the profile order and the +y cap reverses it.
  for (const auto& p : profile) m.add_vertex({p.x(), -half_width, p.y()});
  for (const auto& p : profile) m.add_vertex({p.x(), half_width, p.y()});
  const int nn = static_cast<int>(n);
  for (int i = 1; i + 1 < nn; ++i) {
    m.add_triangle(0, i, i + 1);
    m.add_triangle(nn, nn + i + 1, nn + i);
  }
  for (int i = 0; i < nn; ++i) {
    const int j = (i + 1) % nn;
    m.add_triangle(i, nn + i, nn + j);
    m.add_triangle(i, nn + j, j);
  }
  m.finalize();
  // The winding argument above is easy to get backwards: check against the centroid.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : m.vertices) centre += v;
  centre /= static_cast<double>(m.vertices.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.normals[t].dot(m.vertex(static_cast<int>(t), 0) - centre) < 0) {
      std::swap(m.triangles[t][1], m.triangles[t][2]);
    }
  }
  m.finalize();
  return m;
}

Result<Mesh, ParameterError> make_cylinder(double radius, double half_length, int segments) {
  if (!(radius > 0)) return ParameterError{{"radius"}, "radius = " + std::to_string(radius) + " must be > 0"};
  if (segments < 3) {
    return ParameterError{{"segments"}, "segments = " + std::to_string(segments) + " must be at least 3"};
  }
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k < segments; ++k) {
    const double phi = 2 * std::numbers::pi * k / segments;
    profile.emplace_back(radius * std::cos(phi), radius * std::sin(phi));
  }
  auto prism = make_prism(profile, half_length);
  if (prism) return prism;
  ParameterError e = std::move(prism).error();
  if (e.names == std::vector<std::string>{"half_width"}) e.names = {"half_length"};
  return e;
}

Result<Mesh, ParameterError> make_rounded_wedge(double tip_radius, double included_angle, double height,
                                                double half_width, int segments) {
  if (!(tip_radius > 0)) {
    return ParameterError{{"tip_radius"}, "tip_radius = " + std::to_string(tip_radius) + " m must be > 0"};
  }
  if (!(included_angle > 0 && included_angle < 180)) {
    return ParameterError{{"included_angle"},
                          "included_angle = " + std::to_string(included_angle) + " deg must lie in (0, 180)"};
  }
  if (segments < 1) return ParameterError{{"segments"}, "segments = " + std::to_string(segments) + " must be >= 1"};
  const double half = 0.5 * included_angle * std::numbers::pi / 180.0;
  const Eigen::Vector2d centre(0.0, tip_radius);
  // Outward normals of the left and right faces; the arc runs between them through -z.
  const double phi_left = std::atan2(-std::sin(half), -std::cos(half)), phi_right = std::atan2(-std::sin(half), std::cos(half));
  const double tangent_z = tip_radius * (1 - std::sin(half));
  if (!(height > tangent_z * (1 + 1e-9))) {
    return ParameterError{{"height", "tip_radius"}, "height = " + std::to_string(height) +
                                                        " m must exceed the edge's tangent points at " +
                                                        std::to_string(tangent_z) + " m"};
  }
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k <= segments; ++k) {
    const double phi = phi_left + (phi_right - phi_left) * k / segments;
    profile.push_back(centre + tip_radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  }
  // Faces rise from the tangent points along (+-sin(half), cos(half)) to z = height.
  const double rise = (height - tangent_z) / std::cos(half);
  profile.push_back(profile.back() + rise * Eigen::Vector2d(std::sin(half), std::cos(half)));
  profile.push_back(profile.front() + rise * Eigen::Vector2d(-std::sin(half), std::cos(half)));
  return make_prism(profile, half_width);
}

std::optional<ParameterError> CuttingToolSpec::validate() const {
  if (!(rake_angle > -90 && rake_angle < 90)) {
    return ParameterError{{"rake_angle"}, "rake_angle = " + std::to_string(rake_angle) + " deg must lie in (-90, 90)"};
  }
  if (!(clearance_angle >= 0 && clearance_angle < 90)) {
    return ParameterError{{"clearance_angle"},
                          "clearance_angle = " + std::to_string(clearance_angle) + " deg must lie in [0, 90)"};
  }
  if (!(rake_angle + clearance_angle < 90)) {
    return ParameterError{{"rake_angle", "clearance_angle"},
                          "rake_angle + clearance_angle = " + std::to_string(rake_angle + clearance_angle) +
                              " deg must be below 90 (the wedge angle 90 - rake - clearance must be positive)"};
  }
  if (!(edge_radius >= 0)) {
    return ParameterError{{"edge_radius"}, "edge_radius = " + std::to_string(edge_radius) + " must be >= 0"};
  }
  if (!(rake_face_length > 0) || !(flank_face_length > 0) || !(half_width > 0)) {
    return ParameterError{{"rake_face_length", "flank_face_length", "half_width"}, "tool sizes must all be > 0"};
  }
  if (edge_radius > 0 && edge_segments < 1) {
    return ParameterError{{"edge_segments"}, "edge_segments = " + std::to_string(edge_segments) + " must be >= 1"};
  }
  // The rounding consumes edge_radius / tan(wedge/2) of each face.
  const double wedge = (90.0 - rake_angle - clearance_angle) * std::numbers::pi / 180.0;
  const double eaten = edge_radius / std::tan(wedge / 2);
  if (!(eaten < 0.5 * std::min(rake_face_length, flank_face_length))) {
    return ParameterError{{"edge_radius", "rake_face_length", "flank_face_length"},
                          "edge_radius = " + std::to_string(edge_radius) + " m rounds off " + std::to_string(eaten) +
                              " m of each face, which must stay below half of the shorter face"};
  }
  return std::nullopt;
}

namespace {

struct ToolFrame {
  Eigen::Vector2d u_rake, u_flank, n_rake, n_flank, centre;  // (x, z)
  double tangent_distance;  // from the virtual tip to each tangent point
};

ToolFrame tool_frame(const CuttingToolSpec& s) {
  const double a = s.rake_angle * std::numbers::pi / 180.0, g = s.clearance_angle * std::numbers::pi / 180.0;
  ToolFrame f;
  f.u_rake = {-std::sin(a), std::cos(a)};
  f.u_flank = {-std::cos(g), std::sin(g)};
  f.n_rake = {std::cos(a), std::sin(a)};      // outward: towards the chip
  f.n_flank = {-std::sin(g), -std::cos(g)};   // outward: towards the machined surface
  const double half_wedge = 0.5 * (std::numbers::pi / 2 - a - g);
  f.tangent_distance = s.edge_radius / std::tan(half_wedge);
  f.centre = (f.u_rake + f.u_flank).normalized() * (s.edge_radius / std::sin(half_wedge));
  return f;
}

}  // namespace

Result<Mesh, ParameterError> make_cutting_tool(const CuttingToolSpec& spec) {
  if (auto e = spec.validate()) return std::move(*e);
  const ToolFrame f = tool_frame(spec);
  std::vector<Eigen::Vector2d> profile;
  const Eigen::Vector2d flank_end = f.u_flank * spec.flank_face_length, rake_end = f.u_rake * spec.rake_face_length;
  profile.push_back(flank_end);
  if (spec.edge_radius > 0) {
    // Arc from the flank's outward normal to the rake's, counter-clockwise round the edge.
    const double phi0 = std::atan2(f.n_flank.y(), f.n_flank.x()), phi1 = std::atan2(f.n_rake.y(), f.n_rake.x());
    for (int k = 0; k <= spec.edge_segments; ++k) {
      const double phi = phi0 + (phi1 - phi0) * k / spec.edge_segments;
      profile.push_back(f.centre + spec.edge_radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
    }
  } else {
    profile.emplace_back(0.0, 0.0);
  }
  profile.push_back(rake_end);
  // Close the back with a horizontal top and a vertical back face through the outermost point.
  const Eigen::Vector2d corner(std::min(rake_end.x(), flank_end.x()), std::max(rake_end.y(), flank_end.y()));
  if ((corner - rake_end).norm() > 1e-12 * spec.rake_face_length &&
      (corner - flank_end).norm() > 1e-12 * spec.flank_face_length) {
    profile.push_back(corner);
  }
  return make_prism(profile, spec.half_width);
}

Eigen::Vector3d cutting_tool_lowest_point(const CuttingToolSpec& spec) {
  if (spec.edge_radius <= 0) return Eigen::Vector3d::Zero();
  const ToolFrame f = tool_frame(spec);
  // The arc spans outward directions from n_flank (below -z by the clearance angle) to n_rake,
  // so it always contains -z: its lowest point lies straight below the centre.
  return {f.centre.x(), 0.0, f.centre.y() - spec.edge_radius};
}

}  // namespace demcal::solver
