#include "solver/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

namespace demcal::solver {
namespace {

using Eigen::Vector3d;

// Divergence theorem: V = 1/6 sum over triangles of a . (b x c); positive only when every
// triangle is wound outward and the surface is closed.
double EnclosedVolume(const Mesh& m) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(m.size()); ++t) v += m.vertex(t, 0).dot(m.vertex(t, 1).cross(m.vertex(t, 2)));
  return v / 6;
}

// Closed and consistently wound: every directed edge appears once, and its reverse once.
bool IsClosedAndConsistent(const Mesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    auto rev = directed.find({edge.second, edge.first});
    if (rev == directed.end() || rev->second != 1) return false;
  }
  return true;
}

bool NormalsPointAwayFromCentroid(const Mesh& m) {
  Vector3d c = Vector3d::Zero();
  for (const auto& v : m.vertices) c += v;
  c /= static_cast<double>(m.vertices.size());
  for (int t = 0; t < static_cast<int>(m.size()); ++t) {
    if (m.normals[static_cast<std::size_t>(t)].dot(m.vertex(t, 0) - c) <= 0) return false;
  }
  return true;
}

TEST(Mesh, BoxIsClosedOutwardAndHasItsVolume) {
  const Mesh box = make_box({1.0, 2.0, 3.0});
  EXPECT_EQ(box.size(), 12u);
  EXPECT_TRUE(IsClosedAndConsistent(box));
  EXPECT_TRUE(NormalsPointAwayFromCentroid(box));
  EXPECT_NEAR(EnclosedVolume(box), 48.0, 1e-12);
  EXPECT_EQ(box.lower(), Vector3d(-1, -2, -3));
  EXPECT_EQ(box.upper(), Vector3d(1, 2, 3));
}

TEST(Mesh, RectangleFacesPlusZ) {
  const Mesh r = make_rectangle(0.5, 0.25);
  ASSERT_EQ(r.size(), 2u);
  for (const auto& n : r.normals) EXPECT_NEAR((n - Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
}

TEST(Mesh, CylinderPrismHasTheInscribedPolygonsVolume) {
  auto made = make_cylinder(2e-3, 5e-3, 32);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh c = std::move(made).value();
  EXPECT_TRUE(IsClosedAndConsistent(c));
  EXPECT_TRUE(NormalsPointAwayFromCentroid(c));
  const double polygon_area = 0.5 * 32 * 4e-6 * std::sin(2 * std::numbers::pi / 32);
  EXPECT_NEAR(EnclosedVolume(c), polygon_area * 10e-3, 1e-12 * polygon_area * 10e-3);
  EXPECT_NEAR(c.upper().y(), 5e-3, 1e-18);
}

TEST(Mesh, RefusesBadCylinderAndNonConvexProfile) {
  const auto negative = make_cylinder(-1.0, 1.0, 16);
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.error().names, std::vector<std::string>{"radius"});
  const auto dented = make_prism({{0, 0}, {1, 0}, {0.2, 0.2}, {0, 1}}, 1.0);  // dent at (0.2, 0.2)
  ASSERT_FALSE(dented.ok());
  EXPECT_EQ(dented.error().names, std::vector<std::string>{"profile"});
  EXPECT_FALSE(make_prism({{0, 0}, {0, 1}, {1, 0}}, 1.0).ok());  // clockwise
}

// The rake face's outward normal is (cos a, 0, sin a) and the flank's (-sin g, 0, -cos g):
// both must be among the tool's triangle normals.
TEST(Mesh, CuttingToolFacesCarryTheRakeAndClearanceAngles) {
  CuttingToolSpec spec;
  spec.rake_angle = 8, spec.clearance_angle = 4;
  auto made = make_cutting_tool(spec);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh tool = std::move(made).value();
  EXPECT_TRUE(IsClosedAndConsistent(tool));
  EXPECT_TRUE(NormalsPointAwayFromCentroid(tool));
  const double a = 8 * std::numbers::pi / 180, g = 4 * std::numbers::pi / 180;
  const Vector3d rake(std::cos(a), 0, std::sin(a)), flank(-std::sin(g), 0, -std::cos(g));
  int n_rake = 0, n_flank = 0;
  for (const auto& n : tool.normals) {
    n_rake += (n - rake).norm() < 1e-12;
    n_flank += (n - flank).norm() < 1e-12;
  }
  EXPECT_EQ(n_rake, 2);
  EXPECT_EQ(n_flank, 2);
  // Sharp: the tip is the origin and the lowest point of the tool.
  EXPECT_NEAR(tool.lower().z(), 0.0, 1e-18);
  EXPECT_NEAR(tool.upper().x(), 0.0, 1e-18);
  // Profile area: triangle tip-rake_end-flank_end plus the back corner triangle.
  const double lr = spec.rake_face_length, lf = spec.flank_face_length;
  const Eigen::Vector2d r(-lr * std::sin(a), lr * std::cos(a)), f(-lf * std::cos(g), lf * std::sin(g));
  const Eigen::Vector2d corner(f.x(), r.y());
  auto tri = [](Eigen::Vector2d p, Eigen::Vector2d q, Eigen::Vector2d s) {
    return 0.5 * std::abs((q - p).x() * (s - p).y() - (q - p).y() * (s - p).x());
  };
  const double area = tri({0, 0}, r, f) + tri(r, corner, f);
  EXPECT_NEAR(EnclosedVolume(tool), area * 2 * spec.half_width, 1e-12 * area * 2 * spec.half_width);
}

TEST(Mesh, RoundedCuttingEdgeIsTangentToBothFaces) {
  CuttingToolSpec spec;
  spec.edge_radius = 20e-6;
  spec.edge_segments = 64;
  auto made = make_cutting_tool(spec);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh tool = std::move(made).value();
  EXPECT_TRUE(IsClosedAndConsistent(tool));
  // The lowest vertex lies on the arc, at most r(1 - cos(dphi/2)) above the true lowest point.
  const Vector3d low = cutting_tool_lowest_point(spec);
  const double dphi = (180.0 - (90.0 - 8 - 4)) * std::numbers::pi / 180 / 64;
  EXPECT_GE(tool.lower().z(), low.z() - 1e-15);
  EXPECT_LE(tool.lower().z(), low.z() + 20e-6 * (1 - std::cos(dphi)) + 1e-15);
  // Distance from the arc centre to the rake and flank planes (through the origin) = radius.
  const double a = 8 * std::numbers::pi / 180, g = 4 * std::numbers::pi / 180;
  const Vector3d centre = low + Vector3d(0, 0, 20e-6);
  EXPECT_NEAR(-centre.dot(Vector3d(std::cos(a), 0, std::sin(a))), 20e-6, 1e-15);
  EXPECT_NEAR(-centre.dot(Vector3d(-std::sin(g), 0, -std::cos(g))), 20e-6, 1e-15);
}

TEST(Mesh, StrikerWedgeHasItsEdgeAtTheOriginAndFacesAtTheIncludedAngle) {
  auto made = make_rounded_wedge(2e-3, 30.0, 10e-3, 5e-3, 16);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh w = std::move(made).value();
  EXPECT_TRUE(IsClosedAndConsistent(w));
  EXPECT_TRUE(NormalsPointAwayFromCentroid(w));
  EXPECT_NEAR(w.lower().z(), 0.0, 1e-18);  // 16 facets: a vertex sits at the bottom of the arc
  EXPECT_NEAR(w.upper().z(), 10e-3, 1e-15);
  const double h = 15 * std::numbers::pi / 180;
  int faces = 0;
  for (const auto& n : w.normals) {
    faces += (n - Vector3d(std::cos(h), 0, -std::sin(h))).norm() < 1e-12;
    faces += (n - Vector3d(-std::cos(h), 0, -std::sin(h))).norm() < 1e-12;
  }
  EXPECT_EQ(faces, 4);
  EXPECT_FALSE(make_rounded_wedge(2e-3, 30.0, 1e-5, 5e-3, 16).ok());  // height inside the arc
}

TEST(Mesh, CuttingToolRefusesRakeOfNinetyDegrees) {
  CuttingToolSpec spec;
  spec.rake_angle = 90;
  const auto ninety = make_cutting_tool(spec);
  ASSERT_FALSE(ninety.ok());
  EXPECT_EQ(ninety.error().names, std::vector<std::string>{"rake_angle"});
  spec.rake_angle = 60, spec.clearance_angle = 35;
  const auto no_wedge = make_cutting_tool(spec);
  ASSERT_FALSE(no_wedge.ok());
  EXPECT_EQ(no_wedge.error().names, (std::vector<std::string>{"rake_angle", "clearance_angle"}));
}

TEST(Mesh, CandidatesIncludeEveryTriangleWhoseBoxOverlapsTheQuery) {
  auto made = make_cylinder(1.0, 3.0, 48);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh c = std::move(made).value();
  std::vector<int> got;
  for (int q = 0; q < 50; ++q) {
    const Vector3d centre(std::cos(q) * 1.1, 0.13 * q - 3.2, std::sin(1.7 * q) * 0.9);
    const Vector3d lo = centre.array() - 0.2, hi = centre.array() + 0.2;
    c.candidates(lo, hi, got);
    for (int t = 0; t < static_cast<int>(c.size()); ++t) {
      const Vector3d a = c.vertex(t, 0).cwiseMin(c.vertex(t, 1)).cwiseMin(c.vertex(t, 2));
      const Vector3d b = c.vertex(t, 0).cwiseMax(c.vertex(t, 1)).cwiseMax(c.vertex(t, 2));
      const bool overlaps = (a.array() <= hi.array()).all() && (b.array() >= lo.array()).all();
      if (overlaps) {
        EXPECT_TRUE(std::binary_search(got.begin(), got.end(), t)) << "query " << q << " tri " << t;
      }
    }
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
    EXPECT_EQ(std::adjacent_find(got.begin(), got.end()), got.end());
  }
}

}  // namespace
}  // namespace demcal::solver
