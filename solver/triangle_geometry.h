#pragma once
// Closest point on a triangle to a point, with the feature (face, edge or vertex) on which
// it lies: the narrow phase of sphere-triangle contact (the chapter's tool and fixtures are
// triangles, section 14.3.2.5). Ericson's Voronoi-region method (Real-Time Collision
// Detection, 2005, section 5.1.5): no square roots, no division by a vanishing area unless
// the triangle is degenerate, in which case the closest point on its longest edge is used.
//
// Units: whatever the caller's coordinates are (SI metres in demcal).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace demcal::solver {

// Which feature of triangle (a, b, c) holds the closest point. Edges are named after their
// end points; kFace means the interior of the triangle.
enum class TriangleFeature { kFace, kEdgeAB, kEdgeBC, kEdgeCA, kVertexA, kVertexB, kVertexC };

struct ClosestPoint {
  Eigen::Vector3d point;
  TriangleFeature feature;
};

[[nodiscard]] bool is_edge(TriangleFeature f) noexcept;
[[nodiscard]] bool is_vertex(TriangleFeature f) noexcept;

// The point of triangle (a, b, c) nearest to p. A degenerate triangle (zero area: repeated
// or collinear vertices) is treated as the segment between its two farthest vertices, and
// its feature is that edge or one of its end vertices.
[[nodiscard]] ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept;

}  // namespace demcal::solver
