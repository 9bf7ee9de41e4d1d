// The beam bond (bond_model = beam, solver/beam_bonds.h) against results nobody here wrote:
//  - Euler-Bernoulli: a chain of bonded spheres clamped at one end whose other end is moved
//    across, its rotation held (a fixed-guided beam), pushes back with F = 12 E I delta / L^3;
//    a chain of the chapter's rods is a mechanism and pushes back with nothing;
//  - the linear two-degree-of-freedom oscillator: one sphere bonded to a clamped one rings in
//    its coupled shear-bending mode at the root of det(K - omega^2 M) = 0, and in twist at
//    sqrt(k_t / I);
//  - eq. (3)-(5) for a bond pulled along its axis: the same forces and the same breaking step
//    as the rod;
//  - the energy book closes in a run that yields and breaks beam bonds, on 1 and 2 threads alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "solver/beam_bonds.h"
#include "solver/packing_fcc.h"
#include "solver/rods.h"
#include "solver/simulation.h"

namespace demcal::solver {
namespace {

constexpr double kR = 1e-3, kRho = 2700, kE = 5.31e10;
const double kG = kE / (2 * (1 + kBeamPoissonRatio));

SimulationOptions elastic_options(BondModel model) {
  SimulationOptions o;
  o.material.density = kRho;
  o.packing_fraction = 1;
  o.rods.rod_modulus = kE;
  o.rods.yield_strain = 0.05;  // elastic throughout
  o.rods.max_strain = 0.5;
  o.rods.bond_model = model;
  o.heat.enabled = false;
  o.time_step_safety = 0.5;
  return o;
}

// A straight chain of n + 1 touching spheres along x, sphere 0 at the origin.
Particles chain(int bonds) {
  Particles p;
  for (int k = 0; k <= bonds; ++k) p.add(2 * kR * k, 0, 0, kR, 1, 0, 0);
  return p;
}

// The mean force [N] the chain's tip takes to be held at a sideways offset delta [m], its
// rotation held, the root clamped: the tip is moved over ten periods of the first mode (so
// that little vibration is left) and held, the reaction averaged over twenty more.
double fixed_guided_reaction(BondModel model, int bonds, double delta) {
  auto created = Simulation::create(chain(bonds), elastic_options(model));
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (!sim) return NAN;
  const ParticleGroup root{0}, tip{static_cast<std::uint32_t>(bonds)};
  sim->fix(root);
  const double length = 2 * kR * bonds;
  const double second_moment = std::numbers::pi * std::pow(kR, 4) / 4;
  const double mass_per_length = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3) / (2 * kR);
  // First mode of a clamped-guided beam: omega = (2.365)^2 sqrt(E I / (mu L^4)).
  const double omega = 2.365 * 2.365 * std::sqrt(kE * second_moment / (mass_per_length * std::pow(length, 4)));
  const double period = 2 * std::numbers::pi / omega;
  const double ramp = 10 * period, hold = 20 * period, dt = sim->time_step();
  sim->prescribe_velocity(tip, {0, 0, delta / ramp});
  sim->advance(static_cast<std::uint64_t>(std::llround(ramp / dt)));
  sim->prescribe_velocity(tip, {0, 0, 0});
  const auto steps = static_cast<std::uint64_t>(std::llround(hold / dt));
  double sum = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim->step();
    sum += sim->resultant_force(tip)[2];
  }
  return -sum / static_cast<double>(steps);  // the force the tip must be pushed with
}

TEST(BeamBonds, ChainClampedAtOneEndAndMovedAcrossAtTheOtherPushesBackAsAnEulerBernoulliBeam) {
  const int bonds = 20;
  const double delta = 1e-4;  // L / 400: small deflection, elastic
  const double length = 2 * kR * bonds;
  const double ei = kE * std::numbers::pi * std::pow(kR, 4) / 4;
  const double euler_bernoulli = 12 * ei * delta / std::pow(length, 3);
  // The chain's own departures from the slender beam are a shear compliance L / (G A) and the
  // midpoint sum of the bending (1 - 1/N^2): together 0.7 % softer at N = 20, inside the
  // tolerance; a wrong bending spring (k_b off by 2), or no coupling of shear and rotation,
  // misses by tens of percent.
  const double force = fixed_guided_reaction(BondModel::kBeam, bonds, delta);
  EXPECT_NEAR(force / euler_bernoulli, 1.0, 0.02) << "F = " << force << " N, Euler-Bernoulli " << euler_bernoulli;
}

TEST(BeamBonds, ChainOfTheChaptersRodsIsAMechanismThatCarriesNoSidewaysLoad) {
  const int bonds = 20;
  const double delta = 1e-4, length = 2 * kR * bonds;
  const double euler_bernoulli = 12 * kE * std::numbers::pi * std::pow(kR, 4) / 4 * delta / std::pow(length, 3);
  const double force = fixed_guided_reaction(BondModel::kRod, bonds, delta);
  // What is left is the inertia of the chain dragged along: under 1 % of the beam's load.
  EXPECT_LT(std::abs(force), 1e-2 * euler_bernoulli) << "F = " << force << " N";
}

// One sphere bonded to a clamped one; returns the first period [s] of the free sphere's spin
// about `axis`, measured between the first two sign changes, started in the given velocities.
double ringing_period(const Vec3& velocity, const Vec3& spin, int axis, double* energy_drift) {
  Particles p = chain(1);
  p.vx[1] = velocity[0], p.vy[1] = velocity[1], p.vz[1] = velocity[2];
  p.wx[1] = spin[0], p.wy[1] = spin[1], p.wz[1] = spin[2];
  SimulationOptions o = elastic_options(BondModel::kBeam);
  // Verlet's energy error oscillates with (omega dt)^2 / 8 of the stiffest mode: at 0.02 of
  // the stable limit that is below 2e-4, so a drift above 1e-3 would be the bond's.
  o.time_step_safety = 0.02;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  if (!sim) return NAN;
  sim->fix(ParticleGroup{0});
  const std::vector<double>* w[] = {&sim->particles().wx, &sim->particles().wy, &sim->particles().wz};
  const auto total = [&] {
    const EnergyBook b = sim->energy();
    return b.kinetic + b.rotational + b.rod_elastic;
  };
  const double e0 = total();
  *energy_drift = 0;
  double previous = (*w[axis])[1], first = -1;
  for (int k = 0; k < 200000; ++k) {
    sim->step();
    *energy_drift = std::max(*energy_drift, std::abs(total() - e0) / e0);
    const double now = (*w[axis])[1];
    if ((now < 0) != (previous < 0)) {
      // linear interpolation of the crossing
      const double t = sim->time() - sim->time_step() * now / (now - previous);
      if (first < 0) {
        first = t;
      } else {
        return 2 * (t - first);
      }
    }
    previous = now;
  }
  return NAN;
}

TEST(BeamBonds, SphereOnAClampedSphereRingsInBothModesOfTheBeamElementAtTheirClosedFormFrequencies) {
  // DOFs: sideways displacement w (z) and rotation theta (about y) of the free sphere at the
  // tip of one Euler-Bernoulli element of length L clamped at the other sphere. The textbook
  // element stiffness of the free end, with the slope dw/dx = -theta (a rotation about +y
  // turns x towards -z): K = E I / L^3 [[12, 6 L], [6 L, 4 L^2]], M = diag(m, I). Started in
  // one mode's shape, the sphere rings at that mode's frequency (a wrong sign of the coupling
  // would start it in a mix of both and the period would be off).
  const double l0 = 2 * kR, ei = kE * std::numbers::pi * std::pow(kR, 4) / 4;
  const double k11 = 12 * ei / std::pow(l0, 3), k12 = 6 * ei / (l0 * l0), k22 = 4 * ei / l0;
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3), inertia = 0.4 * m * kR * kR;
  // det(K - l M) = 0: m I l^2 - (k11 I + k22 m) l + (k11 k22 - k12^2) = 0.
  const double qa = m * inertia, qb = -(k11 * inertia + k22 * m), qc = k11 * k22 - k12 * k12;
  for (const double sign : {-1.0, 1.0}) {
    const double lambda = (-qb + sign * std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
    // Mode shape from the first row: (k11 - lambda m) w + k12 theta = 0.
    const double theta_dot = 1.0, w_dot = -k12 / (k11 - lambda * m) * theta_dot;
    double drift = 0;
    const double period = ringing_period({0, 0, w_dot}, {0, theta_dot, 0}, 1, &drift);
    const double expected = 2 * std::numbers::pi / std::sqrt(lambda);
    EXPECT_NEAR(period / expected, 1.0, 2e-3) << (sign < 0 ? "low" : "high") << " mode";
    EXPECT_LT(drift, 1e-3) << "elastic energy + kinetic energy must stay constant";
  }
}

// A free pair of bonded spheres thrown spinning about all three axes: the beam bond is
// conservative (its loads are the gradients of its energy), so Verlet keeps the energy to
// its usual O(dt^2) oscillation, without drift, however the pair tumbles.
TEST(BeamBonds, FreePairTumblingInThreeDimensionsKeepsItsEnergy) {
  Particles p = chain(1);
  const double w = 5000;  // rad/s: several turns over the run
  p.wx[0] = 0.3 * w, p.wy[0] = -0.7 * w, p.wz[0] = 0.2 * w;
  p.wx[1] = -0.5 * w, p.wy[1] = 0.1 * w, p.wz[1] = 0.9 * w;
  p.vz[1] = 1.5;
  SimulationOptions o = elastic_options(BondModel::kBeam);
  o.time_step_safety = 0.2;
  auto created = Simulation::create(std::move(p), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  const EnergyBook b0 = sim->energy();
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    sim->advance(10000);
    const EnergyBook b = sim->energy();
    EXPECT_EQ(b.plastic, 0.0);
    worst = std::max(worst, std::abs(b.balance_residual()) / b0.stored());
  }
  EXPECT_LT(worst, 1e-2) << "an elastic bond's energy drifting means a non-conservative force";
}

TEST(BeamBonds, SphereOnAClampedSphereTwistsAtSqrtOfTheTorsionSpringOverItsInertia) {
  const double kt = kG * std::numbers::pi * std::pow(kR, 4) / 2 / (2 * kR);
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3), inertia = 0.4 * m * kR * kR;
  double drift = 0;
  const double period = ringing_period({0, 0, 0}, {1.0, 0, 0}, 0, &drift);
  EXPECT_NEAR(period / (2 * std::numbers::pi * std::sqrt(inertia / kt)), 1.0, 2e-3);
  EXPECT_LT(drift, 1e-3);
}

// Two spheres pulled apart along their axis at a constant speed until the bond breaks:
// the pulled sphere's reaction at every step, and the step of the break.
struct Pull {
  std::vector<double> force;
  std::size_t broken_at = 0;
};

Pull pull_apart(BondModel model) {
  SimulationOptions o = elastic_options(model);
  o.rods.yield_strain = 0.003, o.rods.hardening_ratio = 0.01, o.rods.max_strain = 0.02;
  auto created = Simulation::create(chain(1), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  Pull out;
  if (!sim) return out;
  sim->fix(ParticleGroup{0});
  sim->prescribe_velocity(ParticleGroup{1}, {1.0, 0, 0});
  for (std::size_t k = 0; k < 100000 && sim->broken_rods() == 0; ++k) {
    sim->step();
    out.force.push_back(sim->resultant_force(ParticleGroup{1})[0]);
    out.broken_at = k;
  }
  return out;
}

TEST(BeamBonds, BondPulledAlongItsAxisFollowsTheRodLawAndBreaksAtMaxStrainAsTheRodDoes) {
  const Pull rod = pull_apart(BondModel::kRod), beam = pull_apart(BondModel::kBeam);
  ASSERT_GT(rod.force.size(), 100u);
  // The beam's stable step is shorter (its spin springs), so compare at equal strain: the
  // force at the break, and the hardening-line stress just before it.
  const double area = std::numbers::pi * kR * kR;
  const double sigma_max = kE * (0.003 + 0.01 * (0.02 - 0.003));
  const auto last_loaded = [](const Pull& p) { return p.force[p.force.size() - 2]; };
  EXPECT_NEAR(-last_loaded(rod) / (sigma_max * area), 1.0, 2e-3);
  EXPECT_NEAR(-last_loaded(beam) / (sigma_max * area), 1.0, 2e-3);
  EXPECT_EQ(rod.force.back(), 0.0) << "a broken rod pulls no more";
  EXPECT_EQ(beam.force.back(), 0.0) << "a broken beam bond pulls no more";
}

// A small fcc bar of beam bonds, clamped at one end and swept sideways at the other until
// its bonds yield and break; the energy book, and the agreement of 1 and 2 threads.
struct Sweep {
  EnergyBook book;
  std::size_t broken = 0;
  double tip_force = 0;
};

Sweep sweep_bar(int threads) {
  const double r = 0.5e-3;
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 12e-3, .size_y = 3e-3, .size_z = 3e-3});
  SimulationOptions o = elastic_options(BondModel::kBeam);
  o.rods.yield_strain = 0.003, o.rods.hardening_ratio = 0.01, o.rods.max_strain = 0.03;
  o.packing_fraction = kFccPackingFraction;
  o.heat.enabled = true;  // plastic heating booked; no conduction (its sub-steps would dominate the cost)
  o.material.conductivity = 0;
  o.threads = threads;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  Sweep out;
  if (!sim) return out;
  const ParticleGroup root = sim->select([](double x, double, double) { return x < 1e-3; });
  const ParticleGroup tip = sim->select([](double x, double, double) { return x > 11e-3; });
  sim->fix(root);
  sim->prescribe_velocity(tip, {0, 0, 5.0});
  sim->advance(6000);
  out.book = sim->energy();
  out.broken = sim->broken_rods();
  out.tip_force = sim->resultant_force(tip)[2];
  return out;
}

// Three threads as well: a thread's gather waits for every lower thread's pass (flags, not a
// barrier), and the middle one's rows are both read by the lower one's bonds and reached by
// the higher one's.
TEST(BeamBonds, BarSweptUntilItsBondsYieldAndBreakClosesItsEnergyBookOnOneTwoAndThreeThreads) {
  const Sweep one = sweep_bar(1), two = sweep_bar(2), three = sweep_bar(3);
  ASSERT_GT(one.broken, 0u) << "the sweep must break bonds for this test to mean anything";
  EXPECT_GT(one.book.plastic, 0.0);
  EXPECT_LT(std::abs(one.book.balance_error()), 1e-3);
  EXPECT_LT(std::abs(two.book.balance_error()), 1e-3);
  EXPECT_LT(std::abs(one.book.heat - one.book.heat_generated), 1e-9 * one.book.heat_generated + 1e-15);
  EXPECT_EQ(one.broken, two.broken);
  EXPECT_NEAR(one.book.plastic, two.book.plastic, 1e-9 * one.book.plastic);
  EXPECT_NEAR(one.tip_force, two.tip_force, 1e-6 * std::abs(one.tip_force) + 1e-9);
  EXPECT_LT(std::abs(three.book.balance_error()), 1e-3);
  EXPECT_EQ(one.broken, three.broken);
  EXPECT_NEAR(one.book.plastic, three.book.plastic, 1e-9 * one.book.plastic);
  EXPECT_NEAR(one.tip_force, three.tip_force, 1e-6 * std::abs(one.tip_force) + 1e-9);
}

// The sweep's bar, stopped half-way into a checkpoint and resumed: the orientations and the
// bonds' tangents travel with it, so the rest of the run is bit-identical.
TEST(BeamBonds, ResumedRunWithBeamBondsIsBitIdenticalToTheUninterruptedOne) {
  const double r = 0.5e-3;
  SimulationOptions o = elastic_options(BondModel::kBeam);
  o.rods.yield_strain = 0.003, o.rods.hardening_ratio = 0.01, o.rods.max_strain = 0.03;
  o.packing_fraction = kFccPackingFraction;
  const auto make = [&] {
    Particles p;
    add_fcc_block(p, {.radius = r, .size_x = 12e-3, .size_y = 3e-3, .size_z = 3e-3});
    auto created = Simulation::create(std::move(p), o);
    EXPECT_TRUE(created.ok()) << created.error().message();
    auto sim = created ? std::move(created).value() : nullptr;
    sim->fix(sim->select([](double x, double, double) { return x < 1e-3; }));
    sim->prescribe_velocity(sim->select([](double x, double, double) { return x > 11e-3; }), {0, 0, 5.0});
    return sim;
  };
  auto whole = make(), first = make();
  whole->advance(3000), first->advance(3000);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("demcal_beam_checkpoint_" + std::to_string(::getpid()))).string();
  ASSERT_FALSE(first->save_checkpoint(path).has_value());
  first.reset();
  auto resumption = Simulation::resume(path, o);
  ASSERT_TRUE(resumption.ok()) << resumption.error().message();
  auto resumed = std::move(resumption).value();
  SimulationOptions rods_only = o;
  rods_only.rods.bond_model = BondModel::kRod;
  EXPECT_FALSE(Simulation::resume(path, rods_only).ok()) << "a beam checkpoint resumed as rods";
  std::filesystem::remove(path);
  whole->advance(3000), resumed->advance(3000);
  EXPECT_GT(whole->broken_rods(), 0u);
  EXPECT_EQ(resumed->particles().x, whole->particles().x);
  EXPECT_EQ(resumed->particles().wy, whole->particles().wy);
  EXPECT_EQ(resumed->rods().broken, whole->rods().broken);
  const EnergyBook a = whole->energy(), b = resumed->energy();
  EXPECT_EQ(a.rod_elastic, b.rod_elastic);
  EXPECT_EQ(a.plastic, b.plastic);
  EXPECT_EQ(a.balance_residual(), b.balance_residual());
}

// Eq. (5) at the extreme fibre: a free sphere spun about y at a fixed place on a clamped one
// turns its bond end by phi against the chord, theta_j = sin(phi); the element's end
// curvature 4 sin(phi) / L0 gives the fibre strain 2 sin(phi) (r_b = L0 / 2), so with the axis
// unstretched the bond breaks at sin(phi) = max_strain / 2.
TEST(BeamBonds, BondTurnedAtOneEndBreaksWhereItsExtremeFibreReachesMaxStrain) {
  SimulationOptions o = elastic_options(BondModel::kBeam);
  o.rods.yield_strain = 0.003, o.rods.max_strain = 0.02;
  auto created = Simulation::create(chain(1), o);
  ASSERT_TRUE(created.ok()) << created.error().message();
  auto sim = std::move(created).value();
  sim->fix(ParticleGroup{0});
  const double spin = 100.0;  // rad/s, held
  sim->mutable_particles().wy[1] = spin;
  sim->prescribe_velocity(ParticleGroup{1}, {0, 0, 0});
  while (sim->broken_rods() == 0 && sim->time() < 1e-3) sim->step();
  ASSERT_EQ(sim->broken_rods(), 1u);
  const double expected = std::asin(0.5 * o.rods.max_strain) / spin;  // the time of the break [s]
  EXPECT_NEAR(sim->time() / expected, 1.0, 0.01) << "broke at " << sim->time() << " s";
}

// The rod pass's mirror of the positions (RodPass::pos), which compute() reads as the
// simulation's drift leaves it.
std::vector<Quad> position_mirror(const Particles& p) {
  std::vector<Quad> m(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) m[i] = Quad{{p.x[i], p.y[i], p.z[i], 0.0}};
  return m;
}

// Five separate pairs along y, 10 radii apart so that no pair touches another (their bonds one
// group of four lanes and a tail of one): roots fixed, tips held in place, tip k turned at its
// own rate spin[k] about y when set_spins asks.
constexpr int kPairs = 5;
struct SideBySidePairs {
  std::unique_ptr<Simulation> sim;
  ParticleGroup roots, tips;
  double spin[kPairs];  // rad/s

  explicit SideBySidePairs(const SimulationOptions& o) {
    Particles p;
    for (int k = 0; k < kPairs; ++k) {
      p.add(0, 10 * kR * k, 0, kR, 1, 0, 0);
      p.add(2 * kR, 10 * kR * k, 0, kR, 1, 0, 0);
      roots.push_back(static_cast<std::uint32_t>(2 * k)), tips.push_back(static_cast<std::uint32_t>(2 * k + 1));
      spin[k] = 100.0 * (1.0 + 0.1 * k);
    }
    auto created = Simulation::create(std::move(p), o);
    EXPECT_TRUE(created.ok()) << created.error().message();
    if (!created) return;
    sim = std::move(created).value();
    sim->fix(roots);
    sim->prescribe_velocity(tips, {0, 0, 0});
  }
  // Every tip held at sign times its own spin.
  void set_spins(double sign) {
    for (int k = 0; k < kPairs; ++k) sim->mutable_particles().wy[2 * k + 1] = sign * spin[k];
  }
  // Steps until every bond broke or `limit` s passed from now; each bond's breaking time (0
  // where it did not break).
  std::array<double, kPairs> step_until_all_break(double limit) {
    std::array<double, kPairs> broke_at{};
    const double from = sim->time();
    while (sim->broken_rods() < static_cast<std::size_t>(kPairs) && sim->time() - from < limit) {
      sim->step();
      for (int k = 0; k < kPairs; ++k) {
        if (broke_at[k] == 0 && sim->rods().broken[static_cast<std::size_t>(k)] != 0) broke_at[k] = sim->time();
      }
    }
    return broke_at;
  }
};

// The same through the four-bond lanes: five separate pairs, each turned at its own rate, each
// break where its own extreme fibre reaches max_strain. Elastic to the end (yield far above the
// break), so the bonds stay pristine and the lanes' quiet test, a cheaper bound than the full
// path's, decides when the full path looks at them: a bond it let through as quiet at the
// limit would break late or never.
TEST(BeamBonds, BondsTurnedSideBySideEachBreakWhereTheirExtremeFibreReachesMaxStrain) {
  SimulationOptions o = elastic_options(BondModel::kBeam);
  // The end moment reaches M_y at sin(turn) = 8 eps_y / (3 pi) = 0.0127, after the break at
  // sin(turn) = max_strain / 2 = 0.01.
  o.rods.yield_strain = 0.015, o.rods.max_strain = 0.02;
  SideBySidePairs pairs(o);
  ASSERT_NE(pairs.sim, nullptr);
  Simulation& sim = *pairs.sim;
  ASSERT_EQ(sim.rods().size(), static_cast<std::size_t>(kPairs));
  pairs.set_spins(1.0);
  const std::array<double, kPairs> broke_at = pairs.step_until_all_break(1e-3);
  ASSERT_EQ(sim.broken_rods(), static_cast<std::size_t>(kPairs));
  EXPECT_EQ(sim.energy().plastic, 0.0) << "the bonds must break elastic, pristine";
  for (int k = 0; k < kPairs; ++k) {
    const double expected = std::asin(0.5 * o.rods.max_strain) / pairs.spin[k];
    EXPECT_NEAR(broke_at[k] / expected, 1.0, 0.01) << "pair " << k << " broke at " << broke_at[k] << " s";
  }
}

// The lanes' quiet test for bonds that have turned plastically: five pairs, each tip spun about
// y past the yield moment (its bond end turns in the sphere), turned back a little (the bond
// unloads and is elastic, so quiet by its loads), and then pulled along the axis. The fibre
// strain counts the end's total turn phi_t from its original tangent, plastic part included:
// theta_j = sin(phi_t), the element's end curvature 4 sin(phi_t) / L0, so eps_f = eps_axial +
// 2 sin(phi_t) (r_b = L0 / 2), and each bond breaks at eps_axial = max_strain - 2 sin(phi_t).
// A quiet test that read the present tangents (the elastic part, about a third of the turn
// here) would let the bonds through late.
TEST(BeamBonds, BondsTurnedPlasticallyThenPulledBreakWhereTheirTotalTurnAndStretchReachMaxStrain) {
  SimulationOptions o = elastic_options(BondModel::kBeam);
  // The end moment reaches M_y at sin(turn) = 8 eps_y / (3 pi) = 0.00255.
  o.rods.yield_strain = 0.003, o.rods.max_strain = 0.02;
  SideBySidePairs pairs(o);
  ASSERT_NE(pairs.sim, nullptr);
  Simulation& sim = *pairs.sim;
  ASSERT_EQ(sim.rods().size(), static_cast<std::size_t>(kPairs));
  const double dt = sim.time_step();
  // Out to sin(turn) 0.005-0.007, then back by 0.0010-0.0014 rad (a turn of one step is spin dt).
  const auto forward = static_cast<std::uint64_t>(std::llround(std::asin(0.005) / 100.0 / dt));
  const auto back = static_cast<std::uint64_t>(std::llround(0.001 / 100.0 / dt));
  pairs.set_spins(1.0);
  sim.advance(forward);
  pairs.set_spins(-1.0);
  sim.advance(back);
  pairs.set_spins(0.0);
  ASSERT_EQ(sim.broken_rods(), 0u);
  ASSERT_GT(sim.energy().plastic, 0.0) << "the bonds must have turned plastically";
  const double pull = 0.1;  // m/s
  sim.prescribe_velocity(pairs.tips, {pull, 0, 0});
  const double pulled_from = sim.time();
  const std::array<double, kPairs> broke_at = pairs.step_until_all_break(1e-3);
  ASSERT_EQ(sim.broken_rods(), static_cast<std::size_t>(kPairs));
  const double rest_length = 2 * kR;
  for (int k = 0; k < kPairs; ++k) {
    const double spin = pairs.spin[k];
    const double turn = spin * dt * static_cast<double>(forward) - spin * dt * static_cast<double>(back);
    const double expected = (o.rods.max_strain - 2.0 * std::sin(turn)) * rest_length / pull;  // after the pull began [s]
    EXPECT_NEAR((broke_at[k] - pulled_from) / expected, 1.0, 0.01)
        << "pair " << k << " (total turn " << turn << " rad) broke " << broke_at[k] - pulled_from << " s into the pull";
  }
}

// The pass runs on every thread over its own rows (beam_bonds.h): a particle's loads come from
// bonds that other threads computed, so the split must not change a bit. A block of bonds in
// every state (quiet, yielding in bending and twist, breaking, turned plastically before)
// computed and gathered in one piece, and again cut at an odd row into two pieces taken in
// the other order, gives the same forces, torques, heat and sums to the last bit.
// Each particle's incoming bonds (those whose second end it is), in bond order: the CSR lists
// that gather() takes, as the simulation builds them.
struct IncomingBonds {
  std::vector<std::uint32_t> start, rod;
  IncomingBonds(const Rods& rods, std::uint32_t n) : start(n + 1, 0), rod(rods.size()) {
    for (std::uint32_t q = 0; q < rods.size(); ++q) ++start[rods.second[q] + 1];
    for (std::uint32_t i = 0; i < n; ++i) start[i + 1] += start[i];
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::uint32_t q = 0; q < rods.size(); ++q) rod[next[rods.second[q]]++] = q;
  }
};

TEST(BeamBonds, BondsComputedAndGatheredInPiecesGiveTheSameBitsAsInOnePiece) {
  const double r = 0.5e-3;
  Particles p0;
  add_fcc_block(p0, {.radius = r, .size_x = 4e-3, .size_y = 3e-3, .size_z = 3e-3});
  Rods rods0 = connect_touching_particles(p0, 1e-3);
  const std::uint32_t n = static_cast<std::uint32_t>(p0.size());
  ASSERT_GT(rods0.size(), 200u);
  const RodLawCoefficients law = RodLawCoefficients::from(kE, 0.003, 0.01, 0.03);
  BeamBonds beams0;
  beams0.set_up(p0, rods0, law, PeriodicY{});
  // Random displacements and spins large enough that some bonds yield and break.
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 1.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    p0.x[i] += 0.01 * r * jitter(rng), p0.y[i] += 0.01 * r * jitter(rng), p0.z[i] += 0.01 * r * jitter(rng);
    p0.wx[i] = 30 * jitter(rng), p0.wy[i] = 30 * jitter(rng), p0.wz[i] = 30 * jitter(rng);
  }
  const double dt = 1e-4;
  std::vector<Quad> g(rods0.size(), Quad{{1e-3, -2e-3, 3e-3, 0}});  // the rod pass's axial forces
  // Two turns: the first plastic returns leave bonds no longer pristine for the second.
  for (int k = 0; k < 2; ++k) {
    beams0.turn_orientations(p0, dt, 0, n);
    const BeamPassSums warm = beams0.compute(p0, position_mirror(p0).data(), rods0, g.data(), law, PeriodicY{}, dt, 0.45, 0.0, 0, n);
    EXPECT_GT(warm.plastic, 0.0);
  }
  // Then every fifth sphere turned ten times as far, so that some of its bonds break.
  for (std::uint32_t i = 0; i < n; i += 5) p0.wx[i] *= 10, p0.wy[i] *= 10, p0.wz[i] *= 10;
  beams0.turn_orientations(p0, dt, 0, n);
  const IncomingBonds incoming(rods0, n);
  const std::vector<std::uint32_t>&in_start = incoming.start, &in_rod = incoming.rod;

  Particles whole = p0, pieces = p0;
  Rods rods_whole = rods0, rods_pieces = rods0;
  BeamBonds beams_whole = beams0, beams_pieces = beams0;
  std::vector<double> heat_whole(n, 1e-9), heat_pieces(n, 1e-9);
  for (Particles* q : {&whole, &pieces}) {
    for (std::uint32_t i = 0; i < n; ++i) q->fx[i] = 1e-3 * i, q->tz[i] = -1e-6 * i;
  }
  const std::vector<Quad> mirror = position_mirror(whole);  // whole and pieces are at the same place
  const BeamPassSums one = beams_whole.compute(whole, mirror.data(), rods_whole, g.data(), law, PeriodicY{}, dt, 0.45, 0.0, 0, n);
  beams_whole.gather(whole, rods_whole, in_start.data(), in_rod.data(), heat_whole.data(), 0, n);
  const std::uint32_t cut = n / 2 + 1;
  const BeamPassSums high = beams_pieces.compute(pieces, mirror.data(), rods_pieces, g.data(), law, PeriodicY{}, dt, 0.45, 0.0, cut, n);
  const BeamPassSums low = beams_pieces.compute(pieces, mirror.data(), rods_pieces, g.data(), law, PeriodicY{}, dt, 0.45, 0.0, 0, cut);
  beams_pieces.gather(pieces, rods_pieces, in_start.data(), in_rod.data(), heat_pieces.data(), cut, n);
  beams_pieces.gather(pieces, rods_pieces, in_start.data(), in_rod.data(), heat_pieces.data(), 0, cut);

  ASSERT_GT(one.broken_count, 0u) << "the test needs breaking bonds";
  EXPECT_GT(one.plastic, 0.0);
  EXPECT_EQ(low.broken_count + high.broken_count, one.broken_count);
  EXPECT_NEAR(low.plastic + high.plastic, one.plastic, 1e-12 * one.plastic);
  EXPECT_EQ(pieces.fx, whole.fx);
  EXPECT_EQ(pieces.fy, whole.fy);
  EXPECT_EQ(pieces.fz, whole.fz);
  EXPECT_EQ(pieces.tx, whole.tx);
  EXPECT_EQ(pieces.ty, whole.ty);
  EXPECT_EQ(pieces.tz, whole.tz);
  EXPECT_EQ(heat_pieces, heat_whole);
  EXPECT_EQ(rods_pieces.broken, rods_whole.broken);
  EXPECT_EQ(rods_pieces.plastic_work, rods_whole.plastic_work);
  // Every joule of plastic heat the bonds booked reached a particle, once.
  double heat_gathered = 0;
  for (std::uint32_t i = 0; i < n; ++i) heat_gathered += heat_whole[i] - 1e-9;
  EXPECT_GT(one.heat, 0.0);
  EXPECT_NEAR(heat_gathered, one.heat, 1e-9 * one.heat);
  // Newton's third law: the bonds' loads (less the forces the particles started with) sum
  // to nothing.
  double sum_fx = 0, scale = 0;
  for (std::uint32_t i = 0; i < n; ++i) sum_fx += whole.fx[i] - 1e-3 * i, scale += std::abs(whole.fx[i]);
  EXPECT_LT(std::abs(sum_fx), 1e-9 * scale);
}

TEST(BeamBonds, NewmarkRefusesBeamBondsByName) {
  SimulationOptions o = elastic_options(BondModel::kBeam);
  o.integrator = Integrator::kNewmark;
  const auto e = validate(o);
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("bond_model"), std::string::npos) << e->message();
}

// The bonds take the minimum image across the periodic boundary in y (PeriodicY): a turned
// and shaken block with every third sphere moved one period up gives the loads it gives
// unmoved, through the four-bond lanes and the one-bond tail. (A lane that folded wrongly
// would see its bond stretched by a period, past max_strain, and hand it to the full path,
// which folds it again: so this pins the loads, not which path gave them.)
TEST(BeamBonds, BondsAcrossThePeriodicBoundaryCarryTheLoadsTheyCarryInside) {
  const double r = 0.5e-3, period = 40e-3;  // far longer than the block: no false images
  Particles p0;
  add_fcc_block(p0, {.radius = r, .size_x = 3e-3, .size_y = 3e-3, .size_z = 3e-3});
  const Rods rods0 = connect_touching_particles(p0, 1e-3);
  const std::uint32_t n = static_cast<std::uint32_t>(p0.size());
  // The rows in two pieces cut where a piece's bonds are not a multiple of four, so both the
  // four-bond lanes and the one-bond tail run.
  std::uint32_t cut = n / 2;
  while (cut < n && rods0.row_start[cut] % 4 == 0) ++cut;
  ASSERT_LT(cut, n);
  const RodLawCoefficients law = RodLawCoefficients::from(kE, 0.003, 0.01, 0.03);
  const PeriodicY periodic{period, -period / 2};
  BeamBonds beams0;
  beams0.set_up(p0, rods0, law, periodic);
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 1.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    p0.x[i] += 1e-3 * r * jitter(rng), p0.y[i] += 1e-3 * r * jitter(rng), p0.z[i] += 1e-3 * r * jitter(rng);
    p0.wx[i] = 3 * jitter(rng), p0.wy[i] = 3 * jitter(rng), p0.wz[i] = 3 * jitter(rng);
  }
  beams0.turn_orientations(p0, 1e-4, 0, n);
  const IncomingBonds incoming(rods0, n);
  const std::vector<std::uint32_t>&in_start = incoming.start, &in_rod = incoming.rod;
  const std::vector<Quad> g(rods0.size(), Quad{});

  Particles inside = p0, moved = p0;
  for (std::uint32_t i = 0; i < n; i += 3) moved.y[i] += period;
  Rods rods_inside = rods0, rods_moved = rods0;
  BeamBonds beams_inside = beams0, beams_moved = beams0;
  std::vector<double> heat_inside(n, 0.0), heat_moved(n, 0.0);
  const std::vector<Quad> mirror_inside = position_mirror(inside), mirror_moved = position_mirror(moved);
  for (std::uint32_t from : {0u, cut}) {
    const std::uint32_t to = from == 0 ? cut : n;
    const BeamPassSums a = beams_inside.compute(inside, mirror_inside.data(), rods_inside, g.data(), law, periodic, 1e-9, 0.45, 0.0, from, to);
    const BeamPassSums b = beams_moved.compute(moved, mirror_moved.data(), rods_moved, g.data(), law, periodic, 1e-9, 0.45, 0.0, from, to);
    EXPECT_EQ(a.broken_count, 0u);
    EXPECT_EQ(b.broken_count, 0u);
  }
  beams_inside.gather(inside, rods_inside, in_start.data(), in_rod.data(), heat_inside.data(), 0, n);
  beams_moved.gather(moved, rods_moved, in_start.data(), in_rod.data(), heat_moved.data(), 0, n);
  double force_scale = 0, torque_scale = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    force_scale = std::max({force_scale, std::abs(inside.fx[i]), std::abs(inside.fy[i]), std::abs(inside.fz[i])});
    torque_scale = std::max({torque_scale, std::abs(inside.tx[i]), std::abs(inside.ty[i]), std::abs(inside.tz[i])});
  }
  ASSERT_GT(force_scale, 0.0) << "the shake must load the bonds";
  ASSERT_GT(torque_scale, 0.0);
  // The moved spheres' differences are rounded once more (y + L - y' - L): round-off, far
  // below a bond's load; a bond that took the wrong image would be off by its whole load.
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_NEAR(moved.fx[i], inside.fx[i], 1e-6 * force_scale) << "sphere " << i;
    EXPECT_NEAR(moved.fy[i], inside.fy[i], 1e-6 * force_scale) << "sphere " << i;
    EXPECT_NEAR(moved.fz[i], inside.fz[i], 1e-6 * force_scale) << "sphere " << i;
    EXPECT_NEAR(moved.tx[i], inside.tx[i], 1e-6 * torque_scale) << "sphere " << i;
    EXPECT_NEAR(moved.ty[i], inside.ty[i], 1e-6 * torque_scale) << "sphere " << i;
    EXPECT_NEAR(moved.tz[i], inside.tz[i], 1e-6 * torque_scale) << "sphere " << i;
  }
}

}  // namespace
}  // namespace demcal::solver
