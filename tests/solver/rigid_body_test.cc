#include "solver/rigid_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

namespace demcal::solver {
namespace {

using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

RigidBody Tool(PivotMotion motion) {
  return RigidBody::pivoting(make_box({0.01, 0.005, 0.02}), {0.0, 0.0, 0.05}, Eigen::Matrix3d::Identity(), motion);
}

// Times at which the angle crosses zero downwards, by linear interpolation between steps.
std::vector<double> DownCrossings(RigidBody& body, double dt, int steps) {
  std::vector<double> out;
  double prev = body.angle(), t_prev = body.time();
  for (int n = 0; n < steps; ++n) {
    body.clear_loads();
    body.advance(dt);
    if (!body.exchanged()) continue;
    const double now = body.angle();
    if (prev > 0 && now <= 0) out.push_back(t_prev + (body.time() - t_prev) * prev / (prev - now));
    prev = now, t_prev = body.time();
  }
  return out;
}

TEST(RigidBody, PivotFreeVibrationHasFrequencySqrtKOverJ) {
  PivotMotion m;
  m.stiffness = 2.5e3, m.inertia = 4e-4, m.angle = 1e-3;  // f = 397.9 Hz
  m.coupling_steps = 10, m.substeps = 2;
  RigidBody body = Tool(m);
  ASSERT_FALSE(body.validate().has_value());
  const double f = std::sqrt(m.stiffness / m.inertia) / (2 * kPi);
  const double period = 1 / f, dt = period / 400;  // coupling interval period/40
  const auto crossings = DownCrossings(body, dt, 400 * 20);
  ASSERT_GE(crossings.size(), 18u);
  const double measured = (crossings.size() - 1) / (crossings.back() - crossings.front());
  std::cout << "[ figure ] pivot frequency measured/expected = " << measured / f << "\n";
  EXPECT_NEAR(measured / f, 1.0, 0.01) << "measured " << measured << " Hz, expected " << f;
}

TEST(RigidBody, UndampedPivotKeepsItsEnergy) {
  PivotMotion m;
  m.stiffness = 10, m.inertia = 1e-3, m.angle = 0.02, m.angular_rate = 3.0, m.coupling_steps = 7;
  RigidBody body = Tool(m);
  const double e0 = body.kinetic_energy() + body.spring_energy();
  for (int n = 0; n < 100000; ++n) {
    body.clear_loads();
    body.advance(1e-4);
  }
  std::cout << "[ figure ] undamped energy drift after 1e5 steps = "
            << (body.kinetic_energy() + body.spring_energy()) / e0 - 1 << "\n";
  EXPECT_NEAR((body.kinetic_energy() + body.spring_energy()) / e0, 1.0, 1e-10);
}

TEST(RigidBody, DampedPivotDecaysAtZetaOmega) {
  // theta ~ exp(-zeta w t): the ratio of successive peaks is exp(-zeta w T_d), T_d = 2 pi/w_d.
  PivotMotion m;
  m.stiffness = 50, m.inertia = 2e-3;
  const double w = std::sqrt(m.stiffness / m.inertia), zeta = 0.05;
  m.damping = 2 * zeta * std::sqrt(m.stiffness * m.inertia);
  m.angle = 0.01, m.coupling_steps = 5;
  RigidBody body = Tool(m);
  const double dt = 2 * kPi / w / 1000;
  std::vector<double> peaks;
  double a0 = body.angle(), a1 = a0;
  for (int n = 0; n < 8000; ++n) {
    body.clear_loads();
    body.advance(dt);
    if (!body.exchanged()) continue;
    const double a2 = body.angle();
    if (a1 > a0 && a1 >= a2) peaks.push_back(a1);
    a0 = a1, a1 = a2;
  }
  ASSERT_GE(peaks.size(), 5u);
  const double wd = w * std::sqrt(1 - zeta * zeta);
  const double expected = zeta * w * 2 * kPi / wd;  // log decrement
  const double measured = std::log(peaks[0] / peaks[4]) / 4;
  std::cout << "[ figure ] log decrement measured/expected = " << measured / expected << "\n";
  EXPECT_NEAR(measured / expected, 1.0, 0.01);
}

TEST(RigidBody, PivotEnergyBookCloses) {
  // A load on the tool, a damper and a spring: load work = kinetic + spring + damping.
  PivotMotion m;
  m.stiffness = 40, m.damping = 0.02, m.inertia = 1e-3, m.coupling_steps = 4, m.substeps = 3;
  m.carrier_velocity = {-2.0, 0, 0};
  RigidBody body = Tool(m);
  for (int n = 0; n < 20000; ++n) {
    body.clear_loads();
    const Vector3d tip = body.to_world({0.01, 0, -0.02});
    body.add_load({-30.0 * std::sin(n * 1e-3), 0, 15.0}, tip);
    body.advance(5e-5);
  }
  EXPECT_GT(body.damping_work(), 0.0);
  EXPECT_NE(body.carrier_work(), 0.0);
  const double body_energy = body.kinetic_energy() + body.spring_energy() + body.damping_work();
  EXPECT_NEAR(body.load_work() - body.carrier_work(), body_energy, 1e-10 * body_energy);
}

TEST(RigidBody, PivotStaticDeflectionUnderConstantTorqueIsTOverK) {
  PivotMotion m;
  m.stiffness = 200, m.damping = 1.0, m.inertia = 1e-3, m.coupling_steps = 3;
  RigidBody body = Tool(m);
  // Force (0, 0, F) applied at lever arm x = 0.1 m from the pivot (origin): torque about +y is
  // (r x F).y = z F_x - x F_z = -0.1 F.
  const double F = 5.0;
  for (int n = 0; n < 200000; ++n) {
    body.clear_loads();
    body.add_load({0, 0, F}, body.pivot() + Vector3d(0.1, 0, 0));
    body.advance(1e-5);
  }
  EXPECT_NEAR(body.angle(), -0.1 * F / m.stiffness, 1e-6 * 0.1 * F / m.stiffness);
  EXPECT_NEAR(body.load_work(), body.kinetic_energy() + body.spring_energy() + body.damping_work(),
              1e-10 * body.spring_energy());
}

TEST(RigidBody, KinematicBodyMovesExactlyAsPrescribed) {
  KinematicMotion k;
  k.velocity = {-1.5, 0.25, 0.0};
  k.angular_velocity = {0.0, 0.0, 2.0};
  const Vector3d p0(0.1, 0.2, 0.3);
  RigidBody body = RigidBody::kinematic(make_box({1, 1, 1}), p0, Eigen::Matrix3d::Identity(), k);
  const double dt = 1e-4;
  for (int n = 0; n < 12345; ++n) {
    body.add_load({1.0, 2.0, 3.0}, body.position());
    body.advance(dt);
    body.clear_loads();
  }
  const double t = body.time();
  EXPECT_NEAR(t, 12345 * dt, 1e-12);
  EXPECT_LT((body.position() - (p0 + k.velocity * t)).norm(), 1e-14);
  const Eigen::Matrix3d want = Eigen::AngleAxisd(2.0 * t, Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((body.rotation() - want).norm(), 1e-13);
  // Work of a constant force (1, 2, 3) N over the prescribed path.
  EXPECT_NEAR(body.load_work(), Vector3d(1, 2, 3).dot(k.velocity) * t, 1e-12);
  EXPECT_LT((body.velocity_at(body.position() + Vector3d(1, 0, 0)) - (k.velocity + Vector3d(0, 2, 0))).norm(),
            1e-15);
}

TEST(RigidBody, AxisRestrictedStrikerIgnoresSideLoadsAndFollowsNewton) {
  TranslatingMotion t;
  t.mass = 2.0, t.velocity = {0, 0, -5.0}, t.axis = {0, 0, 1};
  RigidBody body = RigidBody::translating(make_box({0.01, 0.01, 0.01}), {0, 0, 0.1}, Eigen::Matrix3d::Identity(), t);
  ASSERT_FALSE(body.validate().has_value());
  const double dt = 1e-6;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    body.clear_loads();
    body.add_load({7.0, -3.0, 40.0}, body.position());  // only the 40 N along z counts
    body.advance(dt);
  }
  const double time = n * dt, a = 40.0 / 2.0;
  // Leapfrog is exact for a constant force: z = z0 + v0 t + a t^2/2.
  EXPECT_NEAR(body.position().z(), 0.1 - 5.0 * time + 0.5 * a * time * time, 1e-13);
  EXPECT_EQ(body.position().x(), 0.0);
  EXPECT_EQ(body.position().y(), 0.0);
  // Kinetic energy changed by exactly the load work (the Charpy absorbed-energy identity).
  // Exact up to round-off of the 25 J of kinetic energy summed over 5000 kicks.
  EXPECT_NEAR(body.kinetic_energy() - 0.5 * 2.0 * 25.0, body.load_work(), 1e-10 * 25.0);
}

TEST(RigidBody, ValidateNamesTheBadField) {
  PivotMotion m;
  m.inertia = 0;
  auto e = Tool(m).validate();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, std::vector<std::string>{"inertia"});
  m.inertia = 1, m.coupling_steps = 0;
  e = Tool(m).validate();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, std::vector<std::string>{"coupling_steps"});
  TranslatingMotion t;
  t.mass = -1;
  e = RigidBody::translating(make_box({1, 1, 1}), Vector3d::Zero(), Eigen::Matrix3d::Identity(), t).validate();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, std::vector<std::string>{"mass"});
}

}  // namespace
}  // namespace demcal::solver
