#include "solver/carve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace demcal::solver {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// An fcc lattice of spheres of radius r filling [0, lx] x [0, ly] x [0, lz].
Particles FccBlock(double lx, double ly, double lz, double r) {
  Particles p;
  const double a = 2 * std::sqrt(2.0) * r;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int k = 0; k * a < lz; ++k)
    for (int j = 0; j * a < ly; ++j)
      for (int i = 0; i * a < lx; ++i)
        for (const auto& b : basis) {
          const double x = r + (i + b[0]) * a, y = r + (j + b[1]) * a, z = r + (k + b[2]) * a;
          if (x <= lx - r && y <= ly - r && z <= lz - r) p.add(x, y, z, r, 2700, 900, 293);
        }
  return p;
}

// Independent check: the rounded V is the set of points within rho of the sharp wedge whose
// apex is the root circle's centre (a Minkowski sum), so the distance from a point to that
// wedge, a convex cone opening towards the face, decides.
double DistanceToCone(const Vector2d& q, const Vector2d& apex, double half_angle) {
  // q = (u, s) with s the depth below the face; the cone opens towards s < apex.s.
  const Vector2d d = q - apex;
  const Vector2d left(-std::sin(half_angle), -std::cos(half_angle)), right(std::sin(half_angle), -std::cos(half_angle));
  const bool inside = d.y() <= 0 && std::abs(d.x()) <= -d.y() * std::tan(half_angle);
  if (inside) return 0;
  double best = d.norm();
  for (const Vector2d& ray : {left, right}) {
    const double t = d.dot(ray);
    if (t > 0) best = std::min(best, (d - t * ray).norm());
  }
  return best;
}

TEST(Carve, CharpyVNotchRemovesExactlyTheCentresInsideIt) {
  Particles p = FccBlock(55e-3, 10e-3, 10e-3, 0.4e-3);
  VNotch notch;  // defaults: top face z = 10 mm, at x = 27.5 mm, 2 mm deep, 45 deg, 0.25 mm root
  ASSERT_FALSE(notch.validate().has_value());
  const std::vector<std::size_t> kept = carve_kept(p, v_notch_region(notch));
  const double half = 22.5 * std::numbers::pi / 180;
  const Vector2d centre(0.0, 2e-3 - 0.25e-3);
  std::size_t inside = 0, checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vector2d q(p.x[i] - 27.5e-3, 10e-3 - p.z[i]);
    const double gap = DistanceToCone(q, centre, half) - 0.25e-3;  // < 0: inside the notch
    if (std::abs(gap) < 1e-12) continue;  // on the boundary: either answer is right
    ++checked;
    const bool is_kept = std::binary_search(kept.begin(), kept.end(), i);
    EXPECT_EQ(is_kept, gap > 0) << "particle " << i << " at x = " << p.x[i] << ", z = " << p.z[i];
    inside += gap < 0;
  }
  EXPECT_GT(checked, p.size() - 10);
  // The notch's cross-section is about 2 mm^2 (1.99 mm wide at the face, 2 mm deep); through
  // the 10 mm width at the lattice's 4/a^3 = 2.76 centres per mm^3 that is some 55 centres.
  EXPECT_NEAR(static_cast<double>(inside), 55.0, 15.0);
  EXPECT_EQ(kept.size(), p.size() - inside);
}

TEST(Carve, MarginGrowsTheNotchByThatDistance) {
  VNotch notch;
  notch.margin = 0.4e-3;
  // Below the root: 2 mm deep plus the margin is still inside, a bit deeper is not.
  EXPECT_TRUE(notch.contains({27.5e-3, 5e-3, 10e-3 - 2.39e-3}));
  EXPECT_FALSE(notch.contains({27.5e-3, 5e-3, 10e-3 - 2.41e-3}));
  notch.margin = 0;
  EXPECT_TRUE(notch.contains({27.5e-3, 5e-3, 10e-3 - 1.99e-3}));
  EXPECT_FALSE(notch.contains({27.5e-3, 5e-3, 10e-3 - 2.01e-3}));
  // At the face the notch is 2 (d - rho + rho / sin(22.5)) tan(22.5) wide.
  const double half = 22.5 * std::numbers::pi / 180;
  const double w = (1.75e-3 + 0.25e-3 / std::sin(half)) * std::tan(half);
  EXPECT_TRUE(notch.contains({27.5e-3 + 0.999 * w, 5e-3, 10e-3}));
  EXPECT_FALSE(notch.contains({27.5e-3 + 1.001 * w, 5e-3, 10e-3}));
}

TEST(Carve, NotchOnTheLowerFaceCutsUpwards) {
  VNotch notch;
  notch.face_side = -1, notch.face_position = 0.0, notch.root_radius = 0.0;
  EXPECT_TRUE(notch.contains({27.5e-3, 1.0, 1.9e-3}));
  EXPECT_FALSE(notch.contains({27.5e-3, 1.0, 2.1e-3}));
  EXPECT_FALSE(notch.contains({27.5e-3, 1.0, 10e-3 - 1e-3}));  // the top face is untouched
}

TEST(Carve, RefusesAnImpossibleNotch) {
  VNotch notch;
  notch.root_radius = 3e-3;
  auto e = notch.validate();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names.front(), "root_radius");
  notch = VNotch{};
  notch.opening_angle = 180;
  ASSERT_TRUE(notch.validate().has_value());
  notch = VNotch{};
  notch.length_axis = notch.face_axis;
  ASSERT_TRUE(notch.validate().has_value());
}

TEST(Carve, HalfSpaceAndBoxRemoveWhatTheySay) {
  Particles p = FccBlock(5e-3, 5e-3, 5e-3, 0.25e-3);
  const auto below = carve_kept(p, half_space_region({0, 0, 2e-3}, {0, 0, 2}));
  for (const std::size_t i : below) EXPECT_LE(p.z[i], 2e-3);
  std::size_t want = 0;
  for (std::size_t i = 0; i < p.size(); ++i) want += p.z[i] <= 2e-3;
  EXPECT_EQ(below.size(), want);
  const auto outside = carve_kept(p, box_region({1e-3, 1e-3, 1e-3}, {4e-3, 4e-3, 4e-3}));
  for (const std::size_t i : outside) {
    EXPECT_TRUE(p.x[i] < 1e-3 || p.x[i] > 4e-3 || p.y[i] < 1e-3 || p.y[i] > 4e-3 || p.z[i] < 1e-3 || p.z[i] > 4e-3);
  }
  EXPECT_LT(outside.size(), p.size());
}

TEST(Carve, KeepParticlesCompactsEveryFieldInOrder) {
  Particles p = FccBlock(3e-3, 3e-3, 3e-3, 0.25e-3);
  for (std::size_t i = 0; i < p.size(); ++i) p.temperature[i] = static_cast<double>(i), p.vx[i] = -1.0 * i;
  const auto kept = carve_kept(p, half_space_region({1.5e-3, 0, 0}, {1, 0, 0}));
  Particles q = p;
  keep_particles(q, kept);
  ASSERT_EQ(q.size(), kept.size());
  ASSERT_EQ(q.flags.size(), kept.size());
  ASSERT_EQ(q.z0.size(), kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    EXPECT_EQ(q.x[k], p.x[kept[k]]);
    EXPECT_EQ(q.temperature[k], p.temperature[kept[k]]);
    EXPECT_EQ(q.vx[k], p.vx[kept[k]]);
    EXPECT_EQ(q.mass[k], p.mass[kept[k]]);
  }
}

}  // namespace
}  // namespace demcal::solver
