// ContactParameters::bonded_pairs: Hertz's normal force also between bonded spheres once they
// overlap, in parallel with the rod. Checked against the energy integral of the two-sphere
// oscillator (nobody's code): a bonded pair closing at speed v turns at the overlap delta_max
// where 1/2 m* v^2 = 1/2 k delta^2 + 2/5 K delta^(5/2) (k = E_rod A / L0 of the elastic rod,
// K = 4/3 E* sqrt(R*) of Hertz), and without the option at 1/2 m* v^2 = 1/2 k delta^2; the
// energy book (kinetic + rod elastic + contact elastic) stays constant through the bounce.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3, kRho = 2700, kRodModulus = 5.31e10, kContactModulus = 7e10, kNu = 0.3;

struct Bounce {
  double max_overlap = 0;       // the smallest centre distance's overlap 2r - d [m]
  double rebound_ratio = 0;     // closing speed after / before
  double energy_drift = 0;      // max |E(t) - E(0)| / E(0)
};

Bounce bounce(bool bonded_pairs, double speed) {
  Particles p;
  p.add(0, 0, 0, kR, 1, 0, 0);
  p.add(2 * kR, 0, 0, kR, 1, 0, 0);  // touching: the rod's rest length is 2r
  p.vx[0] = 0.5 * speed, p.vx[1] = -0.5 * speed;
  SimulationOptions o;
  o.material.density = kRho;
  o.packing_fraction = 1;
  o.rods.rod_modulus = kRodModulus;
  o.rods.yield_strain = 0.09;  // elastic through the bounce (5 % strain at most)
  o.rods.max_strain = 0.5;
  o.contact.contact_modulus = kContactModulus;
  o.contact.poisson_ratio = kNu;
  o.contact.bonded_pairs = bonded_pairs;
  o.heat.enabled = false;
  // The pair's period is 2 pi sqrt(m*/k) = 1.6 us: 1 ns steps resolve it 1,600 times, so
  // Verlet's energy error (dt^2) stays far below the tolerances.
  o.time_step = 1e-9;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (!sim) return {};
  EXPECT_EQ(sim->rods().size(), 1u);
  const Particles& q = sim->particles();
  const auto total = [&] {
    const EnergyBook b = sim->energy();
    return b.kinetic + b.rod_elastic + b.contact_elastic;
  };
  const double e0 = total();
  Bounce out;
  // One half period: compressed, then apart again to the rest length.
  do {
    sim->step();
    out.max_overlap = std::max(out.max_overlap, 2 * kR - (q.x[1] - q.x[0]));
    out.energy_drift = std::max(out.energy_drift, std::abs(total() - e0) / e0);
  } while (q.x[1] - q.x[0] < 2 * kR);
  out.rebound_ratio = (q.vx[1] - q.vx[0]) / speed;
  return out;
}

double mass() { return kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR; }
double rod_stiffness() { return kRodModulus * std::numbers::pi * kR * kR / (2 * kR); }
double hertz_k() { return 4.0 / 3.0 * kContactModulus / (2 * (1 - kNu * kNu)) * std::sqrt(0.5 * kR); }

// The turning overlap of 1/2 m* v^2 = 1/2 k d^2 + hertz 2/5 K d^(5/2), by bisection.
double turning_overlap(double speed, bool hertz) {
  const double energy = 0.5 * (0.5 * mass()) * speed * speed;
  double lo = 0, hi = kR;
  for (int i = 0; i < 200; ++i) {
    const double d = 0.5 * (lo + hi);
    const double e = 0.5 * rod_stiffness() * d * d + (hertz ? 0.4 * hertz_k() * d * d * std::sqrt(d) : 0.0);
    (e < energy ? lo : hi) = d;
  }
  return 0.5 * (lo + hi);
}

TEST(BondedContact, ABondedPairTurnsWhereTheRodAndHertzTogetherHaveTakenItsKineticEnergy) {
  const double v = 384;  // about 5 % rod strain at the turn
  const Bounce on = bounce(true, v);
  const double expected = turning_overlap(v, true);
  EXPECT_NEAR(on.max_overlap / expected, 1.0, 2e-3) << on.max_overlap << " vs " << expected;
  // The Hertz term is not negligible here: it shortens the stroke by several per cent.
  EXPECT_LT(expected / turning_overlap(v, false), 0.97);
  EXPECT_LT(on.energy_drift, 1e-4);       // the book holds the bonded Hertz energy
  EXPECT_NEAR(on.rebound_ratio, 1.0, 1e-3);  // elastic: no loss
}

TEST(BondedContact, WithoutTheOptionABondedPairFeelsItsRodOnly) {
  const double v = 384;
  const Bounce off = bounce(false, v);
  const double expected = turning_overlap(v, false);
  EXPECT_NEAR(off.max_overlap / expected, 1.0, 2e-3) << off.max_overlap << " vs " << expected;
  EXPECT_LT(off.energy_drift, 1e-4);
}

TEST(BondedContact, TheImplicitIntegratorRefusesItNamingBoth) {
  Particles p;
  p.add(0, 0, 0, kR, 1, 0, 0);
  p.add(2 * kR, 0, 0, kR, 1, 0, 0);
  SimulationOptions o;
  o.contact.bonded_pairs = true;
  o.integrator = Integrator::kNewmark;
  const auto created = Simulation::create(std::move(p), o);
  ASSERT_FALSE(created.ok());
  const ParameterError& error = created.error();
  EXPECT_NE(error.message().find("bonded_contact"), std::string::npos) << error.message();
  EXPECT_NE(error.message().find("integrator"), std::string::npos) << error.message();
}

}  // namespace
}  // namespace demcal::solver
