// Verification 3: two-sphere Hertz impact (shared/reference/verification.md test vector:
// steel, R = 1 mm, E = 210 GPa, nu = 0.3, rho = 7850, relative speed 1 m/s).
#include "solver/hertz_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3, kE = 210e9, kNu = 0.3, kRho = 7850;

struct Impact {
  double contact_time;
  double restitution;
  double max_force;
};

// Two spheres of the test vector on the x axis, approaching each other at `speed`.
Particles steel_pair(double speed) {
  Particles p;
  const double gap = 0.02 * kR;  // apart: above the rod gap tolerance, so no rod joins them
  p.add(0, 0, 0, kR, 1, 0, 0);
  p.add(2 * kR + gap, 0, 0, kR, 1, 0, 0);
  p.vx[0] = 0.5 * speed, p.vx[1] = -0.5 * speed;
  return p;
}

// Steel contacts of the test vector, no heat, a fixed step dt [s].
SimulationOptions steel_options(double dt) {
  SimulationOptions o;
  o.material.density = kRho;
  o.packing_fraction = 1;  // the spheres themselves are steel
  o.contact.contact_modulus = kE;
  o.contact.poisson_ratio = kNu;
  o.heat.enabled = false;
  o.time_step = dt;
  return o;
}

Impact collide(double speed, double restitution, double dt) {
  Particles p = steel_pair(speed);
  SimulationOptions o = steel_options(dt);
  o.contact.restitution = restitution;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (!sim) return {};
  EXPECT_EQ(sim->rods().size(), 0u);
  const Particles& q = sim->particles();
  const auto overlap = [&] { return 2 * kR - (q.x[1] - q.x[0]); };
  // Approach: the first step with overlap starts the contact.
  while (overlap() <= 0) sim->step();
  // Linear interpolation of the overlap's zero crossings at both ends of the contact.
  double o_prev = overlap() - (q.vx[0] - q.vx[1]) * dt;  // overlap one step earlier
  const double start = sim->time() - dt * overlap() / (overlap() - o_prev);
  double fmax = 0;
  while (overlap() > 0) {
    o_prev = overlap();
    sim->step();
    fmax = std::max(fmax, std::abs(q.fx[0]));
  }
  const double end = sim->time() - dt + dt * o_prev / (o_prev - overlap());
  return {end - start, (q.vx[1] - q.vx[0]) / speed, fmax};
}

double e_star() { return kE / (2 * (1 - kNu * kNu)); }
double m_star() { return 0.5 * kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR; }
double r_star() { return 0.5 * kR; }
double hertz_contact_time(double v) {
  return 2.8683 * std::pow(m_star() * m_star() / (r_star() * e_star() * e_star() * v), 0.2);
}

TEST(HertzContact, TestVectorOfTheReference) {
  EXPECT_NEAR(e_star(), 115.4e9, 0.1e9);
  EXPECT_NEAR(m_star(), 1.644e-5, 0.001e-5);
  EXPECT_NEAR(hertz_contact_time(1.0), 6.016e-6, 0.002e-6);
}

TEST(HertzContact, ElasticImpactHasHertzDurationAndRestitutionOne) {
  const Impact r = collide(1.0, 1.0, 1e-9);
  std::printf("elastic impact: t_c %.4e s (Hertz %.4e s), restitution %.6f, F_max %.4f N\n", r.contact_time,
              hertz_contact_time(1.0), r.restitution, r.max_force);
  EXPECT_NEAR(r.contact_time / hertz_contact_time(1.0), 1.0, 0.01) << r.contact_time;
  EXPECT_NEAR(r.restitution, 1.0, 0.01);
  // Peak force (4/3) E* sqrt(R*) delta_max^(3/2), delta_max = (15 m* v^2 / (16 E* sqrt R*))^(2/5).
  const double dmax = std::pow(15 * m_star() / (16 * e_star() * std::sqrt(r_star())), 0.4);
  const double fmax = 4.0 / 3.0 * e_star() * std::sqrt(r_star()) * std::pow(dmax, 1.5);
  EXPECT_NEAR(r.max_force / fmax, 1.0, 0.01);
  EXPECT_NEAR(fmax, 10.05, 0.01);
}

TEST(HertzContact, ContactTimeScalesWithSpeedToTheMinusOneFifth) {
  const Impact r = collide(0.1, 1.0, 2e-9);
  EXPECT_NEAR(r.contact_time / hertz_contact_time(0.1), 1.0, 0.01);
}

TEST(HertzContact, DampedImpactReboundsWithConfiguredRestitution) {
  for (double e : {0.9, 0.5, 0.2}) {
    for (double v : {1.0, 0.1}) {
      const Impact r = collide(v, e, 1e-9);
      std::printf("damped impact: e %.2f at %.1f m/s rebounds with %.5f\n", e, v, r.restitution);
      EXPECT_NEAR(r.restitution / e, 1.0, 0.02) << "e = " << e << ", v = " << v;
    }
  }
}

TEST(HertzContact, DampingForRestitutionInvertsRestitutionForDamping) {
  for (double e : {0.95, 0.6, 0.3}) {
    EXPECT_NEAR(hertz_restitution_for_damping(hertz_damping_for_restitution(e)), e, 1e-9);
  }
  EXPECT_EQ(hertz_damping_for_restitution(1.0), 0.0);
}

TEST(HertzContact, CoulombCapsTheTangentialForceAndBooksTheSlip) {
  double sx = 1e-6, sy = 0, sz = 0;
  const TangentialUpdate u = coulomb_tangential(1e7, 0.3, 10.0, sx, sy, sz);
  EXPECT_DOUBLE_EQ(u.fx, 3.0);  // mu F_n, not k_t s = 10 N
  EXPECT_DOUBLE_EQ(sx, 3e-7);
  EXPECT_DOUBLE_EQ(u.slip_work, 3.0 * (1e-6 - 3e-7));
}

// Rolling resistance between spheres (sphere_rolling_friction, simulation_options.h). In a
// head-on elastic impact the normal impulse is J = m v (m* = m/2, e = 1). When the spheres
// spin against each other fast enough that the rolling spring slips at its cap mu_r R* F_n
// nearly all the contact long, each sphere's spin changes by mu_r R* J / I = 1.25 mu_r v / R
// (R* = R/2, I = 2/5 m R^2); the couple leaves the linear motion as it is without it, and
// the rotational energy it takes is booked as friction work.
struct SpinningImpact {
  double spin1;         // |w| of each sphere after [rad/s]
  double speed_ratio;   // rebound over approach speed
  double rotational_loss, friction_work, balance_error;
};

SpinningImpact spinning_impact(double mu_r, double spin) {
  Particles p = steel_pair(1.0);
  p.wz[0] = spin, p.wz[1] = -spin;
  SimulationOptions o = steel_options(1e-9);
  o.contact.sphere_rolling_friction = mu_r;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (!sim) return {};
  const Particles& q = sim->particles();
  const double rotational0 = sim->energy().rotational;
  while (q.x[1] - q.x[0] > 2 * kR - 1e-12) sim->step();  // approach
  while (q.x[1] - q.x[0] < 2 * kR) sim->step();          // the contact
  for (int k = 0; k < 10; ++k) sim->step();
  const EnergyBook book = sim->energy();
  return {std::abs(q.wz[0]), (q.vx[1] - q.vx[0]) / 1.0, rotational0 - book.rotational, book.friction,
          book.balance_error()};
}

TEST(HertzContact, RollingResistanceSlowsTheSpinByMuRTimesTheImpulse) {
  // 20,000 rad/s: a rolling speed R* 2 w = 20 m/s against 1 m/s of approach, so the spring's
  // elastic loading (about 0.8 mu_r delta) is a fraction of a percent of the rolling path.
  const double mu_r = 0.2, spin = 20000;
  const SpinningImpact r = spinning_impact(mu_r, spin);
  const double loss = 1.25 * mu_r * 1.0 / kR;  // 250 rad/s
  std::printf("[ figure ] spin lost / closed form = %.6f\n", (spin - r.spin1) / loss);
  EXPECT_NEAR((spin - r.spin1) / loss, 1.0, 0.01);
  EXPECT_NEAR(r.speed_ratio, 1.0, 1e-3) << "a couple: the normal impact is unchanged";
  EXPECT_NEAR(r.friction_work / r.rotational_loss, 1.0, 1e-3) << "the spin's energy goes to the book as friction";
  EXPECT_LT(std::abs(r.balance_error), 1e-3);
  const SpinningImpact free = spinning_impact(0.0, spin);
  EXPECT_EQ(free.spin1, spin) << "without it nothing touches the spin";
}

TEST(HertzContact, RollingResistanceNeverCreatesEnergyWhenItCouldStopTheSpin) {
  // mu_r 2 could take 2,500 rad/s of a 1,000 rad/s spin: the spring holds the spheres'
  // relative rolling elastically instead, and gives back what it stored as they part.
  const SpinningImpact r = spinning_impact(2.0, 1000);
  EXPECT_LT(r.spin1, 1000.0);
  EXPECT_GE(r.friction_work, 0.0);
  EXPECT_LT(std::abs(r.balance_error), 1e-3);
}

}  // namespace
}  // namespace demcal::solver
