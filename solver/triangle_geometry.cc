#include "solver/triangle_geometry.h"

#include <algorithm>

namespace demcal::solver {

bool is_edge(TriangleFeature f) noexcept {
  return f == TriangleFeature::kEdgeAB || f == TriangleFeature::kEdgeBC || f == TriangleFeature::kEdgeCA;
}

bool is_vertex(TriangleFeature f) noexcept {
  return f == TriangleFeature::kVertexA || f == TriangleFeature::kVertexB || f == TriangleFeature::kVertexC;
}

namespace {

// Closest point on segment [a, b]; the features name which end (or the interior) it is.
ClosestPoint closest_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                TriangleFeature at_a, TriangleFeature interior, TriangleFeature at_b) noexcept {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return {a, at_a};
  const double t = (p - a).dot(ab) / len2;
  if (t <= 0.0) return {a, at_a};
  if (t >= 1.0) return {b, at_b};
  return {a + t * ab, interior};
}

// A triangle whose area is negligible against its edge lengths: Ericson's barycentric
// divisions would be by ~0, so fall back to the longest edge (which contains the third
// vertex when the three are collinear).
ClosestPoint closest_on_degenerate(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c) noexcept {
  using F = TriangleFeature;
  const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
  if (ab >= bc && ab >= ca) return closest_on_segment(p, a, b, F::kVertexA, F::kEdgeAB, F::kVertexB);
  if (bc >= ca) return closest_on_segment(p, b, c, F::kVertexB, F::kEdgeBC, F::kVertexC);
  return closest_on_segment(p, c, a, F::kVertexC, F::kEdgeCA, F::kVertexA);
}

}  // namespace

ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) noexcept {
  using F = TriangleFeature;
  const Eigen::Vector3d ab = b - a, ac = c - a;
  // |ab x ac|^2 against (|ab|^2 |ac|^2): the squared sine of the angle at a. Below 1e-20 the
  // barycentric denominators lose all their digits.
  const double cross2 = ab.cross(ac).squaredNorm();
  const double scale = std::max({ab.squaredNorm() * ac.squaredNorm(), (c - b).squaredNorm() * ab.squaredNorm(),
                                 (c - b).squaredNorm() * ac.squaredNorm()});
  if (!(cross2 > 1e-20 * scale)) return closest_on_degenerate(p, a, b, c);

  // Vertex region A.
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, F::kVertexA};
  // Vertex region B.
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, F::kVertexB};
  // Edge region AB.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, F::kEdgeAB};
  // Vertex region C.
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, F::kVertexC};
  // Edge region CA.
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, F::kEdgeCA};
  // Edge region BC.
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), F::kEdgeBC};
  }
  // Face region: barycentric coordinates (u, v, w) = (va, vb, vc) / (va + vb + vc).
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), F::kFace};
}

}  // namespace demcal::solver
