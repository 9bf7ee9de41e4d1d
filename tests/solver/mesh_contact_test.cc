#include "solver/mesh_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

namespace demcal::solver {
namespace {

using Eigen::Vector3d;

// Steel, the verification.md test vector: R = 1 mm, E = 210 GPa, nu = 0.3, rho = 7850.
constexpr double kR = 1e-3, kE = 210e9, kNu = 0.3, kRho = 7850;

struct World {
  Particles p;
  std::vector<RigidBody> bodies;
  MeshContacts contacts;
  MeshContactLaw law{kE, kNu, 1.0, 0.0, 0.0};
  Vector3d gravity = Vector3d::Zero();
  bool rotate = true;
  Vector3d applied = Vector3d::Zero();  // extra force on particle 0 [N]
  MeshContactStepEnergy last;

  void forces(double dt) {
    p.clear_forces();
    for (auto& b : bodies) b.clear_loads();
    last = contacts.accumulate(p, bodies, law, dt);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.fx[i] += p.mass[i] * gravity.x(), p.fy[i] += p.mass[i] * gravity.y(), p.fz[i] += p.mass[i] * gravity.z();
    }
    p.fx[0] += applied.x(), p.fy[0] += applied.y(), p.fz[0] += applied.z();
  }
  void kick(double h) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] += p.fx[i] / p.mass[i] * h, p.vy[i] += p.fy[i] / p.mass[i] * h, p.vz[i] += p.fz[i] / p.mass[i] * h;
      if (rotate) {
        p.wx[i] += p.tx[i] / p.inertia[i] * h, p.wy[i] += p.ty[i] / p.inertia[i] * h;
        p.wz[i] += p.tz[i] / p.inertia[i] * h;
      }
    }
  }
  // Velocity Verlet, the test's own integrator.
  void step(double dt) {
    kick(0.5 * dt);
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += p.vx[i] * dt, p.y[i] += p.vy[i] * dt, p.z[i] += p.vz[i] * dt;
    forces(dt);
    kick(0.5 * dt);
    for (auto& b : bodies) b.advance(dt);  // leapfrog on the loads just summed
  }
};

RigidBody StaticBody(Mesh mesh, const Vector3d& at = Vector3d::Zero(),
                     const Eigen::Matrix3d& rot = Eigen::Matrix3d::Identity()) {
  return RigidBody::kinematic(std::move(mesh), at, rot, KinematicMotion{});
}

double WallEStar() { return kE / (1 - kNu * kNu); }

// Drops the sphere on the plane z = 0 at speed v: returns {contact time, restitution}.
std::pair<double, double> DropOnPlane(double restitution, Vector3d landing = Vector3d::Zero()) {
  World w;
  w.law.restitution = restitution;
  w.bodies.push_back(StaticBody(make_rectangle(0.01, 0.01)));
  const double v = 1.0;
  w.p.add(landing.x(), landing.y(), kR + 1e-9, kR, kRho, 0, 0);
  w.p.vz[0] = -v;
  const double m = w.p.mass[0];
  const double tc = 2.8683 * std::pow(m * m / (kR * WallEStar() * WallEStar() * v), 0.2);
  const double dt = tc / 4000;
  w.forces(dt);
  double t = 0, t_in = -1, t_out = -1;
  for (int n = 0; n < 20000 && t_out < 0; ++n) {
    const bool before = w.last.contacts > 0;
    w.step(dt);
    t += dt;
    const bool now = w.last.contacts > 0;
    if (!before && now) t_in = t;
    if (before && !now) t_out = t;
  }
  EXPECT_GT(t_in, 0);
  EXPECT_GT(t_out, 0);
  return {(t_out - t_in) / tc, w.p.vz[0] / v};
}

TEST(MeshContacts, ElasticDropOnPlaneLastsHertzContactTimeAndRebounds) {
  const auto [tc_ratio, e] = DropOnPlane(1.0);
  std::cout.precision(6);
  std::cout << "[ figure ] elastic drop: t_c/t_Hertz - 1 = " << tc_ratio - 1 << ", restitution - 1 = " << e - 1 << "\n";
  EXPECT_NEAR(tc_ratio, 1.0, 0.01);
  EXPECT_NEAR(e, 1.0, 0.01);
}

TEST(MeshContacts, DampedDropReboundsWithConfiguredRestitution) {
  for (const double want : {0.5, 0.8}) {
    const double e = DropOnPlane(want).second;
    std::cout << "[ figure ] configured e = " << want << ", measured " << e << "\n";
    EXPECT_NEAR(e / want, 1.0, 0.02);
  }
}

TEST(MeshContacts, SphereOnSharedDiagonalIsCountedOnce) {
  // The rectangle's two triangles share the diagonal through the origin: landing on it must
  // give the same impact as landing in a face's interior.
  const auto on_edge = DropOnPlane(1.0, {0.0, 0.0, 0.0});
  const auto on_face = DropOnPlane(1.0, {0.004, -0.003, 0.0});
  EXPECT_NEAR(on_edge.first, on_face.first, 1e-9);
  EXPECT_NEAR(on_edge.second, on_face.second, 1e-9);
}

// A sphere resting against a box edge (or vertex) at overlap delta: the force is Hertz's
// K delta^(3/2) along the direction from the edge (vertex) to the centre.
void ExpectFeatureForce(const Vector3d& direction) {
  World w;
  w.bodies.push_back(StaticBody(make_box({0.01, 0.01, 0.01})));
  const Vector3d corner(0.01, direction.y() != 0 ? 0.01 : 0.0, 0.01);
  const double delta = 1e-6;
  const Vector3d c = corner + direction.normalized() * (kR - delta);
  w.p.add(c.x(), c.y(), c.z(), kR, kRho, 0, 0);
  w.forces(1e-9);
  ASSERT_EQ(w.last.contacts, 1u);
  const Vector3d f(w.p.fx[0], w.p.fy[0], w.p.fz[0]);
  const double want = 4.0 / 3.0 * WallEStar() * std::sqrt(kR) * std::pow(delta, 1.5);
  EXPECT_NEAR(f.norm() / want, 1.0, 1e-9);
  EXPECT_NEAR(f.normalized().dot(direction.normalized()), 1.0, 1e-12);
}

TEST(MeshContacts, SphereOnAnEdgeIsPushedAlongTheEdgeNormal) { ExpectFeatureForce({1, 0, 1}); }
TEST(MeshContacts, SphereOnAVertexIsPushedAlongTheVertexNormal) { ExpectFeatureForce({1, 1, 1}); }
TEST(MeshContacts, SphereOnAnEdgeOffTheBisectorIsStillPushedFromTheEdge) { ExpectFeatureForce({1, 0, 2.5}); }

// A free striker (a box of mass M, axis-restricted) hits a resting sphere head-on: an elastic
// collision of two free masses, u = 2 M v0 / (M + m) for the sphere and (M - m) v0 / (M + m)
// for the striker, momentum kept throughout, and the striker's kinetic energy loss equal to
// minus the work of the contact loads on it (the Charpy absorbed-energy identity).
TEST(MeshContacts, FreeStrikerHitsSphereLikeTwoMassesCollide) {
  World w;
  w.p.add(0, 0, 0, kR, kRho, 0, 0);
  const double m = w.p.mass[0], M = 20 * m, v0 = 1.0;
  TranslatingMotion t;
  t.mass = M, t.velocity = {0, 0, -v0}, t.axis = {0, 0, 1};
  // Box bottom face at z = kR + 1e-9 above the sphere's top.
  w.bodies.push_back(RigidBody::translating(make_box({0.005, 0.005, 0.005}), {0, 0, kR + 0.005 + 1e-9},
                                            Eigen::Matrix3d::Identity(), t));
  const double dt = 2e-9;
  w.forces(dt);
  const double ke0 = w.bodies[0].kinetic_energy();
  bool touched = false;
  for (int n = 0; n < 200000; ++n) {
    w.step(dt);
    touched |= w.last.contacts > 0;
    if (touched && w.last.contacts == 0) break;
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(w.last.contacts, 0u);
  const double u = -w.p.vz[0], v1 = -w.bodies[0].velocity().z();
  EXPECT_NEAR(u / (2 * M * v0 / (M + m)), 1.0, 0.01);
  EXPECT_NEAR(v1 / ((M - m) * v0 / (M + m)), 1.0, 0.01);
  EXPECT_NEAR((m * u + M * v1) / (M * v0), 1.0, 1e-6);
  const double lost = ke0 - w.bodies[0].kinetic_energy();
  EXPECT_NEAR(lost, -w.bodies[0].load_work(), 1e-9 * ke0);
  EXPECT_NEAR(0.5 * m * u * u / lost, 1.0, 0.01);
}

// The cutting tool's rake face pushes a sphere along its outward normal (cos a, 0, sin a).
TEST(MeshContacts, RakeFacePushesAlongItsNormal) {
  CuttingToolSpec spec;
  spec.rake_angle = 8, spec.clearance_angle = 4, spec.edge_radius = 20e-6;
  spec.rake_face_length = spec.flank_face_length = 5e-3, spec.half_width = 5e-3;
  auto made = make_cutting_tool(spec);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh tool = std::move(made).value();
  World w;
  w.bodies.push_back(StaticBody(std::move(tool)));
  const double a = 8 * std::numbers::pi / 180;
  const Vector3d on_face = 2e-3 * Vector3d(-std::sin(a), 0, std::cos(a)), n(std::cos(a), 0, std::sin(a));
  const Vector3d c = on_face + n * (kR - 1e-6);
  w.p.add(c.x(), c.y(), c.z(), kR, kRho, 0, 0);
  w.forces(1e-9);
  ASSERT_EQ(w.last.contacts, 1u);
  const Vector3d f(w.p.fx[0], w.p.fy[0], w.p.fz[0]);
  EXPECT_NEAR(f.normalized().dot(n), 1.0, 1e-12);
  EXPECT_NEAR(f.norm() / (4.0 / 3.0 * WallEStar() * std::sqrt(kR) * std::pow(1e-6, 1.5)), 1.0, 1e-9);
}

// A sphere thrown at an elastically supported tool (undamped pivot, co-simulated every 10
// steps, elastic contact): the sphere's and the tool's energies add up to the sphere's initial
// kinetic energy once they have separated, up to the coupling's O(dt) error.
TEST(MeshContacts, SphereOnSpringSupportedToolKeepsTotalEnergy) {
  World w;
  PivotMotion m;
  m.pivot = {-0.02, 0.0, 0.04};  // behind and above the tip (the chapter's w_e, b_e)
  m.axis = {0, 1, 0}, m.stiffness = 50.0, m.inertia = 2e-7, m.coupling_steps = 10;
  CuttingToolSpec spec;
  spec.rake_face_length = spec.flank_face_length = 5e-3, spec.half_width = 5e-3;
  auto made = make_cutting_tool(spec);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh tool = std::move(made).value();
  w.bodies.push_back(RigidBody::pivoting(std::move(tool), Vector3d::Zero(), Eigen::Matrix3d::Identity(), m));
  ASSERT_FALSE(w.bodies[0].validate().has_value());
  const double a = 8 * std::numbers::pi / 180;
  const Vector3d n(std::cos(a), 0, std::sin(a));
  const Vector3d c = 2e-3 * Vector3d(-std::sin(a), 0, std::cos(a)) + n * (kR + 1e-8);
  w.p.add(c.x(), c.y(), c.z(), kR, kRho, 0, 0);
  const double v0 = 1.0;
  w.p.vx[0] = -v0 * n.x(), w.p.vz[0] = -v0 * n.z();
  const double e0 = 0.5 * w.p.mass[0] * v0 * v0;
  const double dt = 2e-9;
  w.forces(dt);
  bool touched = false;
  int n_steps = 0;
  for (; n_steps < 100000; ++n_steps) {
    w.step(dt);
    touched |= w.last.contacts > 0;
    if (touched && w.last.contacts == 0) break;
  }
  ASSERT_TRUE(touched);
  const RigidBody& b = w.bodies[0];
  const double sphere = 0.5 * w.p.mass[0] * (w.p.vx[0] * w.p.vx[0] + w.p.vy[0] * w.p.vy[0] + w.p.vz[0] * w.p.vz[0]) +
                        0.5 * w.p.inertia[0] * (w.p.wx[0] * w.p.wx[0] + w.p.wy[0] * w.p.wy[0] + w.p.wz[0] * w.p.wz[0]);
  const double tool_energy = b.kinetic_energy() + b.spring_energy();
  std::cout << "[ figure ] sphere on spring tool: tool share " << tool_energy / e0 << ", total/initial - 1 = "
            << (sphere + tool_energy) / e0 - 1 << "\n";
  EXPECT_GT(tool_energy, 0.05 * e0);  // the tool really took part
  EXPECT_NEAR((sphere + tool_energy) / e0, 1.0, 0.01);
  EXPECT_NEAR(b.load_work(), tool_energy, 1e-9 * e0);  // the tool's own book closes exactly
}

TEST(MeshContacts, ReactionOnTheBodyIsMinusTheForceOnTheParticles) {
  World w;
  w.law.friction = 0.4;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  w.bodies.push_back(StaticBody(make_box({0.01, 0.01, 0.01}), {0.001, 0.002, 0.003}, rot));
  auto made = make_cylinder(0.005, 0.01, 24);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh cyl = std::move(made).value();
  w.bodies.push_back(StaticBody(std::move(cyl), {0.0, 0.0, 0.03}));
  // Particles sprinkled over the box's surface and the cylinder, moving and spinning.
  unsigned state = 7;
  auto u = [&state] { state = state * 1664525u + 1013904223u; return (state >> 8) / double(1 << 24) - 0.5; };
  for (int k = 0; k < 400; ++k) {
    const Vector3d x = (k % 2 ? Vector3d(0, 0, 0.03) : Vector3d(0.001, 0.002, 0.003)) +
                       Vector3d(u(), u(), u()).normalized() * (0.0105 + 0.002 * u());
    const std::size_t i = w.p.add(x.x(), x.y(), x.z(), kR, kRho, 0, 0);
    w.p.vx[i] = u(), w.p.vy[i] = u(), w.p.vz[i] = u(), w.p.wz[i] = 100 * u();
  }
  w.forces(1e-7);
  ASSERT_GT(w.last.contacts, 20u);
  Vector3d f_sum = Vector3d::Zero(), moment = Vector3d::Zero(), body_f = Vector3d::Zero(), body_m = Vector3d::Zero();
  for (std::size_t i = 0; i < w.p.size(); ++i) {
    const Vector3d f(w.p.fx[i], w.p.fy[i], w.p.fz[i]), x(w.p.x[i], w.p.y[i], w.p.z[i]);
    f_sum += f;
    moment += x.cross(f) + Vector3d(w.p.tx[i], w.p.ty[i], w.p.tz[i]);  // about the world origin
  }
  for (const auto& b : w.bodies) body_f += b.force, body_m += b.torque + b.position().cross(b.force);
  EXPECT_LT((f_sum + body_f).norm(), 1e-12 * f_sum.norm() + 1e-15);
  EXPECT_LT((moment + body_m).norm(), 1e-12 * moment.norm() + 1e-15);
}

TEST(MeshContacts, ContactLoadsSplitByFaceAddUpToTheBodysForce) {
  // The split (normal + friction, by triangle or on an edge) of the body's loads, which
  // results use to name the force on one face of a tool, loses nothing: it sums to body.force.
  World w;
  w.law.friction = 0.4;
  auto made = make_cylinder(0.005, 0.01, 24);
  ASSERT_TRUE(made.ok()) << made.error().message();
  Mesh cyl = std::move(made).value();
  w.bodies.push_back(StaticBody(std::move(cyl)));
  unsigned state = 11;
  auto u = [&state] { state = state * 1664525u + 1013904223u; return (state >> 8) / double(1 << 24) - 0.5; };
  for (int k = 0; k < 200; ++k) {
    const Vector3d x = Vector3d(u(), u(), u()).normalized() * (0.0055 + 0.001 * u());
    const std::size_t i = w.p.add(x.x(), x.y(), x.z(), kR, kRho, 0, 0);
    w.p.vx[i] = u(), w.p.vy[i] = u(), w.p.vz[i] = u(), w.p.wx[i] = 100 * u();
  }
  w.forces(1e-7);
  w.forces(1e-7);  // a second step, so the tangential springs have a stretch
  ASSERT_GT(w.last.contacts, 20u);
  const RigidBody& b = w.bodies.front();
  ASSERT_EQ(b.triangle_normal_load.size(), b.mesh().size());
  Vector3d sum = b.edge_normal_load + b.edge_friction_load, friction = b.edge_friction_load;
  for (std::size_t t = 0; t < b.mesh().size(); ++t) sum += b.triangle_normal_load[t] + b.triangle_friction_load[t];
  for (const Vector3d& f : b.triangle_friction_load) friction += f;
  EXPECT_LT((sum - b.force).norm(), 1e-12 * b.force.norm());
  EXPECT_GT(friction.norm(), 0.0);
  EXPECT_GT(b.edge_normal_load.norm(), 0.0) << "the cylinder's facets meet at edges some spheres touch";
  w.bodies.front().clear_loads();
  for (const Vector3d& f : w.bodies.front().triangle_normal_load) EXPECT_EQ(f.norm(), 0.0);
}

// Softer spheres for the friction tests, so a resting contact needs few steps.
World FrictionWorld(double mu) {
  World w;
  w.law = {1e8, 0.3, 0.3, mu, 0.0};
  w.gravity = {0, 0, -9.81};
  w.bodies.push_back(StaticBody(make_rectangle(1.0, 0.1)));
  w.p.add(0, 0, kR, kR, kRho, 0, 0);
  // Start at the static overlap (m g / K)^(2/3) so that the sphere sits still.
  const double k = 4.0 / 3.0 * 1e8 / (1 - 0.09) * std::sqrt(kR);
  w.p.z[0] = kR - std::pow(w.p.mass[0] * 9.81 / k, 2.0 / 3.0);
  return w;
}

TEST(MeshContacts, SlidingSphereDeceleratesAtMuG) {
  const double mu = 0.3, v0 = 0.05, dt = 2e-6;
  World w = FrictionWorld(mu);
  w.p.vx[0] = v0;
  w.forces(dt);
  // Slipping lasts 2 v0/(7 mu g) (then it rolls at 5/7 v0); measure over its middle half.
  const double t_slip = 2 * v0 / (7 * mu * 9.81);
  double t = 0, v_a = 0, t_a = 0, v_b = 0, t_b = 0;
  while (t < 0.75 * t_slip) {
    w.step(dt);
    t += dt;
    if (t_a == 0 && t >= 0.25 * t_slip) t_a = t, v_a = w.p.vx[0];
  }
  t_b = t, v_b = w.p.vx[0];
  const double decel = (v_a - v_b) / (t_b - t_a);
  std::cout.precision(6);
  std::cout << "[ figure ] sliding deceleration / (mu g) = " << decel / (mu * 9.81) - 1 << " (ratio - 1)\n";
  EXPECT_NEAR(decel / (mu * 9.81), 1.0, 0.02);
  // While it slips, the plane's friction load is mu times its normal load, along the slip.
  const RigidBody& plane = w.bodies.front();
  Vector3d normal = plane.edge_normal_load, friction = plane.edge_friction_load;
  for (std::size_t t = 0; t < plane.mesh().size(); ++t) normal += plane.triangle_normal_load[t], friction += plane.triangle_friction_load[t];
  EXPECT_NEAR(friction.x() / -normal.z(), mu, 1e-9) << "the sphere drags the plane along +x";
  for (int n = 0; n < static_cast<int>(t_slip / dt); ++n) w.step(dt);  // past the end of slip
  std::cout << "[ figure ] final rolling speed / v0 = " << w.p.vx[0] / v0 << " (5/7 = 0.714)\n";
  EXPECT_NEAR(w.p.vx[0] / v0, 5.0 / 7.0, 0.02);
  EXPECT_NEAR(w.p.wy[0] * kR / w.p.vx[0], 1.0, 0.02);  // rolling: w r = v
}

TEST(MeshContacts, RollingSphereDeceleratesAtFiveSeventhsOfMuRGAndStopsWithoutRollingBack) {
  // A rolling resistance torque M = mu_r R m g on a sphere that rolls without slipping:
  // m a = -F_t, I a / R = F_t R - M with I = 2/5 m R^2 give a = -(5/7) mu_r g, so it stops
  // after v0 / a, and all of its kinetic energy 7/10 m v0^2 goes into the contact's
  // dissipation. After that it stays at rest (the torque never reverses the spin).
  const double mu = 0.3, mu_r = 0.05, v0 = 0.02, dt = 2e-6;
  World w = FrictionWorld(mu);
  w.law.rolling_friction = mu_r;
  w.p.vx[0] = v0, w.p.wy[0] = v0 / kR;
  w.forces(dt);
  const double a = 5.0 / 7.0 * mu_r * 9.81, t_stop = v0 / a;
  const double kinetic0 = 0.7 * w.p.mass[0] * v0 * v0;
  double t = 0, dissipated = 0, v_a = 0, t_a = 0;
  while (t < 0.75 * t_stop) {
    w.step(dt);
    t += dt;
    dissipated += w.last.friction_work + w.last.damping_work;
    if (t_a == 0 && t >= 0.25 * t_stop) t_a = t, v_a = w.p.vx[0];
  }
  const double decel = (v_a - w.p.vx[0]) / (t - t_a);
  std::cout << "[ figure ] rolling deceleration / (5/7 mu_r g) = " << decel / a << "\n";
  EXPECT_NEAR(decel / a, 1.0, 0.02);
  EXPECT_NEAR(w.p.wy[0] * kR / w.p.vx[0], 1.0, 0.02) << "it rolls: the Coulomb limit holds the contact";
  while (t < 1.5 * t_stop) {
    w.step(dt);
    t += dt;
    dissipated += w.last.friction_work + w.last.damping_work;
  }
  EXPECT_LT(std::abs(w.p.vx[0]), 1e-3 * v0) << "at rest, not rolling back";
  EXPECT_LT(std::abs(w.p.wy[0]) * kR, 1e-3 * v0);
  // The energy it had went into the contact's dissipation (the normal spring's small ringing aside).
  EXPECT_NEAR(dissipated / kinetic0, 1.0, 0.02);
  // The rolling torque's reaction on the plane: a couple, so force and moment still balance.
  w.forces(dt);
  const Vector3d x(w.p.x[0], w.p.y[0], w.p.z[0]), f(w.p.fx[0], w.p.fy[0], w.p.fz[0]);
  const Vector3d moment = x.cross(f - w.p.mass[0] * w.gravity) + Vector3d(w.p.tx[0], w.p.ty[0], w.p.tz[0]);
  const RigidBody& plane = w.bodies.front();
  EXPECT_LT((moment + plane.torque + plane.position().cross(plane.force)).norm(), 1e-12 * moment.norm() + 1e-15);
}

TEST(MeshContacts, WithoutRollingResistanceARollingSphereKeepsRolling) {
  // The chapter's spheres: no torque resists a spin, so a sphere rolling on the plane keeps
  // its speed (what lets a chip's spheres roll on the rake face instead of sliding).
  const double v0 = 0.02, dt = 2e-6;
  World w = FrictionWorld(0.3);
  w.p.vx[0] = v0, w.p.wy[0] = v0 / kR;
  w.forces(dt);
  for (int n = 0; n < 20000; ++n) w.step(dt);
  EXPECT_NEAR(w.p.vx[0] / v0, 1.0, 1e-3);
}

TEST(MeshContacts, SphereSticksBelowTheCoulombLimitAndSlidesAbove) {
  const double mu = 0.5, dt = 2e-6;
  for (const double fraction : {0.4, 1.4}) {
    World w = FrictionWorld(mu);
    w.rotate = false;  // a block-like sphere: only sliding can relieve the pull
    const double weight = w.p.mass[0] * 9.81;
    w.applied = {fraction * mu * weight, 0, 0};
    w.forces(dt);
    const int steps = 10000;
    double friction_work = 0;
    for (int n = 0; n < steps; ++n) {
      w.step(dt);
      friction_work += w.last.friction_work;
    }
    const double t = steps * dt;
    if (fraction < 1) {
      // Held by the tangential spring alone: its stretch stays ~ F/k_t (nanometres), no slip.
      // (The undamped spring overshoots a suddenly applied pull to twice its value, so the
      // pull stays below half the limit.)
      const double k_t = 2 * 0.7 / 1.7 * 2 * 1e8 / 0.91 * std::sqrt(kR * (kR - w.p.z[0]));
      EXPECT_LT(std::abs(w.p.x[0]), 2.5 * fraction * mu * weight / k_t);
      EXPECT_EQ(friction_work, 0.0);
    } else {
      const double a = (fraction - 1) * mu * 9.81;
      EXPECT_NEAR(w.p.vx[0] / (a * t), 1.0, 0.02);
      // The slip work is mu m g times the distance slid.
      EXPECT_NEAR(friction_work / (mu * weight * w.p.x[0]), 1.0, 0.02);
    }
  }
}

TEST(MeshContacts, RefusesLawOutsideItsRanges) {
  MeshContactLaw law{7e10, 0.3, 0.0, 0.2, 0.0};
  auto e = validate(law);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, std::vector<std::string>{"restitution"});
  law.restitution = 0.5, law.poisson_ratio = 0.5;
  e = validate(law);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, std::vector<std::string>{"poisson_ratio"});
  law.poisson_ratio = 0.3;
  EXPECT_FALSE(validate(law).has_value());
  law.rolling_friction = -0.1;
  e = validate(law);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->names, std::vector<std::string>{"rolling_friction"});
}

}  // namespace
}  // namespace demcal::solver
