#include "solver/triangle_geometry.h"

#include <gtest/gtest.h>

namespace demcal::solver {
namespace {

using Eigen::Vector3d;
using F = TriangleFeature;

// The right triangle a = (0,0,0), b = (1,0,0), c = (0,1,0) in the plane z = 0: every region's
// answer can be worked out by hand.
const Vector3d kA(0, 0, 0), kB(1, 0, 0), kC(0, 1, 0);

void ExpectClosest(const Vector3d& p, const Vector3d& want, F feature) {
  const ClosestPoint got = closest_point_on_triangle(p, kA, kB, kC);
  EXPECT_NEAR((got.point - want).norm(), 0.0, 1e-15) << "p = " << p.transpose();
  EXPECT_EQ(got.feature, feature) << "p = " << p.transpose();
}

TEST(ClosestPointOnTriangle, PointAboveTheInteriorProjectsOntoTheFace) {
  ExpectClosest({0.25, 0.25, 2.0}, {0.25, 0.25, 0.0}, F::kFace);
  ExpectClosest({0.1, 0.7, -0.5}, {0.1, 0.7, 0.0}, F::kFace);
}

TEST(ClosestPointOnTriangle, PointBeyondAnEdgeProjectsOntoThatEdge) {
  ExpectClosest({0.5, -1.0, 1.0}, {0.5, 0.0, 0.0}, F::kEdgeAB);
  ExpectClosest({-2.0, 0.3, 0.0}, {0.0, 0.3, 0.0}, F::kEdgeCA);
  // Beyond the hypotenuse x + y = 1: the foot of the perpendicular from (1,1,0) is (0.5,0.5,0).
  ExpectClosest({1.0, 1.0, 3.0}, {0.5, 0.5, 0.0}, F::kEdgeBC);
}

TEST(ClosestPointOnTriangle, PointInAVertexRegionReturnsTheVertex) {
  ExpectClosest({-1.0, -1.0, 0.5}, kA, F::kVertexA);
  ExpectClosest({2.0, -0.5, 0.0}, kB, F::kVertexB);
  ExpectClosest({-0.5, 3.0, -1.0}, kC, F::kVertexC);
}

TEST(ClosestPointOnTriangle, PointOnTheTriangleIsItsOwnClosestPoint) {
  const ClosestPoint got = closest_point_on_triangle({0.2, 0.3, 0.0}, kA, kB, kC);
  EXPECT_NEAR((got.point - Vector3d(0.2, 0.3, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(got.feature, F::kFace);
}

TEST(ClosestPointOnTriangle, ResultDoesNotDependOnVertexOrderBeyondNaming) {
  const Vector3d p(0.9, 0.8, 0.4);
  const ClosestPoint abc = closest_point_on_triangle(p, kA, kB, kC);
  const ClosestPoint bca = closest_point_on_triangle(p, kB, kC, kA);
  EXPECT_NEAR((abc.point - bca.point).norm(), 0.0, 1e-15);
  EXPECT_EQ(abc.feature, F::kEdgeBC);
  EXPECT_EQ(bca.feature, F::kEdgeAB);  // edge b-c is the first edge of (b, c, a)
}

TEST(ClosestPointOnTriangle, CollinearTriangleFallsBackToItsLongestEdge) {
  // c lies between a and b: the triangle is the segment [a, b].
  const Vector3d a(0, 0, 0), b(2, 0, 0), c(1, 0, 0);
  ClosestPoint got = closest_point_on_triangle({1.5, 1.0, 0.0}, a, b, c);
  EXPECT_NEAR((got.point - Vector3d(1.5, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(got.feature, F::kEdgeAB);
  got = closest_point_on_triangle({3.0, 1.0, 0.0}, a, b, c);
  EXPECT_NEAR((got.point - b).norm(), 0.0, 1e-15);
  EXPECT_EQ(got.feature, F::kVertexB);
}

TEST(ClosestPointOnTriangle, TriangleCollapsedToAPointReturnsThatPoint) {
  const Vector3d a(1, 2, 3);
  const ClosestPoint got = closest_point_on_triangle({4, 5, 6}, a, a, a);
  EXPECT_EQ(got.point, a);
  EXPECT_TRUE(is_vertex(got.feature));
}

TEST(ClosestPointOnTriangle, SliverTriangleStaysFinite) {
  // Area ~1e-13 against unit edges: the degenerate path must not divide by ~0.
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0.5, 1e-13, 0);
  const ClosestPoint got = closest_point_on_triangle({0.5, 1.0, 0.0}, a, b, c);
  EXPECT_TRUE(got.point.allFinite());
  EXPECT_NEAR(got.point.x(), 0.5, 1e-12);
  EXPECT_NEAR(got.point.y(), 0.0, 1e-12);
}

TEST(ClosestPointOnTriangle, RandomPointsNeverBeatenBySampledTrianglePoints) {
  // The returned point must be at least as close as any sampled point of the triangle.
  const Vector3d a(0.3, -0.2, 0.1), b(1.7, 0.4, -0.3), c(0.2, 1.1, 0.9);
  unsigned state = 12345;
  auto uniform = [&state] { state = state * 1664525u + 1013904223u; return (state >> 8) / double(1 << 24); };
  for (int n = 0; n < 200; ++n) {
    const Vector3d p(3 * uniform() - 1, 3 * uniform() - 1, 3 * uniform() - 1);
    const double best = (closest_point_on_triangle(p, a, b, c).point - p).norm();
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; i + j <= 20; ++j) {
        const Vector3d q = a + (b - a) * (i / 20.0) + (c - a) * (j / 20.0);
        ASSERT_LE(best, (q - p).norm() + 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace demcal::solver
