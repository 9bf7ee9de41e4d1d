// A body's thermal surface (surface_heat.h): the conduction column against the half-space under
// a uniform flux (Carslaw & Jaeger, Conduction of Heat in Solids, 2nd ed., sec. 2.9:
// T - T0 = (2 q / k) sqrt(alpha t) ierfc(x / (2 sqrt(alpha t)))), heat conservation, and the
// spheres' exchange with it in the time loop against two lumped capacities' exponential.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "solver/mesh.h"
#include "solver/rigid_body.h"
#include "solver/simulation.h"
#include "solver/surface_heat.h"

namespace demcal::solver {
namespace {

double ierfc(double u) { return std::exp(-u * u) / std::sqrt(std::numbers::pi) - u * std::erfc(u); }

SurfaceHeat make_surface(std::vector<SurfacePatch> patches, const SurfaceColumnGrid& grid, double t0 = 300) {
  auto made = SurfaceHeat::create(std::move(patches), SurfaceHeatMaterial{}, grid, t0);
  EXPECT_TRUE(made.ok()) << made.error().message();
  return made ? std::move(made).value() : SurfaceHeat{};
}

TEST(SurfaceHeat, AHalfSpaceUnderAUniformFluxWarmsAsCarslawAndJaeger) {
  const SurfaceHeatMaterial m;  // carbide's order: k 50 W/(m K), rho 14500, c 220
  const double area = 1e-8, q = 5e7;  // a flux of 50 MW/m^2, a rake face's order
  SurfaceHeat s = make_surface({{Eigen::Vector3d::Zero(), area}}, {.depth = 5e-3, .first_cell = 2e-6, .growth = 1.1});
  const double h = 2e-7, t_end = 2e-3;
  const int steps = static_cast<int>(std::lround(t_end / h));
  for (int k = 0; k < steps; ++k) {
    s.deposit(0, q * area * h);
    s.conduct(h);
  }
  const double alpha = m.conductivity / (m.density * m.specific_heat);
  const double root = std::sqrt(alpha * t_end);  // ~0.12 mm
  const double surface_exact = 2 * q / m.conductivity * root / std::sqrt(std::numbers::pi);
  double worst = 0;
  for (std::size_t j = 0; j < s.cells_per_column() && s.cell_depth(j) < 3 * root; ++j) {
    const double x = s.cell_depth(j);
    const double exact = 2 * q / m.conductivity * root * ierfc(x / (2 * root));
    worst = std::max(worst, std::abs(s.cell_temperature(0, j) - 300 - exact) / surface_exact);
  }
  std::printf("half-space: surface rise %.1f K (exact at the surface %.1f K), worst deviation %.3f %%\n",
              s.surface_temperature(0) - 300, surface_exact, 100 * worst);
  EXPECT_LT(worst, 0.01);
}

TEST(SurfaceHeat, ConductionKeepsEveryJouleThatWasDeposited) {
  SurfaceHeat s = make_surface({{Eigen::Vector3d::Zero(), 1e-8}, {Eigen::Vector3d(1e-4, 0, 0), 2e-8}},
                               {.depth = 1e-3, .first_cell = 5e-6, .growth = 1.3});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> joules(-1e-6, 3e-6);
  double deposited = 0;
  for (int k = 0; k < 500; ++k) {
    for (std::size_t patch = 0; patch < 2; ++patch) {
      const double q = joules(rng);
      s.deposit(patch, q);
      deposited += q;
    }
    s.conduct(1e-6 * (1 + k % 3));
  }
  EXPECT_NEAR(s.stored_heat() / deposited, 1.0, 1e-12);
}

TEST(SurfaceHeat, AContactPointBelongsToTheNearestPatch) {
  SurfaceHeat s = make_surface({{Eigen::Vector3d(0, 0, 0), 1e-8}, {Eigen::Vector3d(1e-4, 0, 0), 1e-8},
                                {Eigen::Vector3d(2e-4, 0, 0), 1e-8}},
                               {.depth = 1e-4, .first_cell = 1e-5, .growth = 1});
  EXPECT_EQ(s.nearest_patch(Eigen::Vector3d(0.4e-4, 3e-5, 0)), 0u);
  EXPECT_EQ(s.nearest_patch(Eigen::Vector3d(0.6e-4, -3e-5, 0)), 1u);
  EXPECT_EQ(s.nearest_patch(Eigen::Vector3d(5e-4, 0, 0)), 2u);
}

TEST(SurfaceHeat, ABadMaterialOrGridIsRefusedNamingTheField) {
  const auto conductivity = SurfaceHeat::create({{Eigen::Vector3d::Zero(), 1e-8}}, {.conductivity = 0}, {}, 300);
  ASSERT_FALSE(conductivity.ok());
  EXPECT_EQ(conductivity.error().names.front(), "tool_conductivity");
  const auto grid = SurfaceHeat::create({{Eigen::Vector3d::Zero(), 1e-8}}, {}, {.depth = 1e-6, .first_cell = 5e-6}, 300);
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().rule.find("first_cell"), std::string::npos) << grid.error().rule;
  EXPECT_FALSE(SurfaceHeat::create({}, {}, {}, 300).ok());
}

// A sphere pressed into a plane by a fixed overlap, the plane's surface one lumped cell.
constexpr double kR = 40e-6;

std::unique_ptr<Simulation> hot_sphere_on_plane(double overlap, double sphere_temperature, SurfaceHeat surface) {
  Particles p;
  p.add(0, 0, kR - overlap, kR, 1, 0, 0);
  SimulationOptions o;
  o.material.density = 7850;
  o.material.specific_heat = 470;
  o.material.conductivity = 50;
  o.packing_fraction = 1;
  o.contact.contact_modulus = 2.1e11;
  o.heat.initial_temperature = 300;
  auto created = Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  sim->fix(ParticleGroup{0});
  const auto added = sim->add_body(RigidBody::kinematic(make_rectangle(10 * kR, 10 * kR), Eigen::Vector3d::Zero(),
                                                        Eigen::Matrix3d::Identity(), KinematicMotion{}));
  EXPECT_TRUE(added.ok()) << added.error().message();
  const auto e = sim->set_surface_heat(0, std::move(surface));
  EXPECT_FALSE(e.has_value()) << e->message();
  sim->mutable_particles().temperature[0] = sphere_temperature;
  return sim;
}

TEST(SimulationSurfaceHeat, AHotSphereAndALumpedSurfaceRelaxAsTwoCapacitiesThroughTheContact) {
  // G from surface_heat.h (SurfaceContact): the sphere's eq. 7 path in series with the body's
  // constriction, for the Hertz spot and for the full face.
  const double overlap = 0.01 * kR, lambda = 50.0 / kFccConductivityFactor, k_body = SurfaceHeatMaterial{}.conductivity;
  struct Case {
    SurfaceContact contact;
    double g_sphere, g_body;
  };
  for (const Case& c : {Case{SurfaceContact::kSpot, lambda * std::numbers::pi * kR * overlap / (kR - overlap),
                             2 * std::sqrt(kR * overlap) * k_body},
                        Case{SurfaceContact::kFace, lambda * std::numbers::pi * kR, 2 * kR * k_body}}) {
    auto lumped = SurfaceHeat::create({{Eigen::Vector3d::Zero(), 1e-9}}, SurfaceHeatMaterial{},
                                      {.depth = 1e-5, .first_cell = 1e-5}, 300, c.contact);
    ASSERT_TRUE(lumped.ok());
    auto sim = hot_sphere_on_plane(overlap, 500, std::move(lumped).value());
    const SurfaceHeat& s = *sim->surface_heat(0);
    ASSERT_EQ(s.cells_per_column(), 1u);
    const double ci = sim->particles().heat_capacity[0], cs = s.surface_heat_capacity(0);
    const double g = 1 / (1 / c.g_sphere + 1 / c.g_body);
    const double c_star = 1 / (1 / ci + 1 / cs);
    const double total0 = ci * 500 + cs * 300;
    RunControl control;
    control.end_time = 0.5 * c_star / g;
    sim->run(control);
    const double ti = sim->particles().temperature[0], ts = s.surface_temperature(0);
    // Conduction runs every heat_interval() steps: the temperatures are those of the last pass.
    const auto passes = sim->steps() / static_cast<std::uint64_t>(sim->heat_interval());
    const double t_heat = static_cast<double>(passes) * sim->heat_interval() * sim->time_step();
    const double expected = 200 * std::exp(-g * t_heat / c_star);
    std::printf("lumped (%s): T_i - T_s = %.4f K, two capacities' exponential %.4f K after %.3g s\n",
                c.contact == SurfaceContact::kFace ? "face" : "spot", ti - ts, expected, t_heat);
    EXPECT_NEAR((ti - ts) / expected, 1.0, 1e-9);  // exact at every pass, whatever its length
    EXPECT_NEAR((ci * ti + cs * ts) / total0, 1.0, 1e-12);
    const EnergyBook book = sim->energy();
    EXPECT_NEAR(book.heat_in_bodies, cs * (ts - 300), 1e-9 * cs * (ts - 300));
  }
}

TEST(SimulationSurfaceHeat, ARunWithAThermalSurfaceResumesBitIdentically) {
  const auto surface = [] {
    return make_surface({{Eigen::Vector3d(-2e-5, 0, 0), 1e-9}, {Eigen::Vector3d(2e-5, 0, 0), 1e-9}},
                        {.depth = 2e-4, .first_cell = 2e-6, .growth = 1.2});
  };
  auto whole = hot_sphere_on_plane(0.01 * kR, 600, surface());
  auto first = hot_sphere_on_plane(0.01 * kR, 600, surface());
  for (int k = 0; k < 3000; ++k) whole->step(), first->step();
  const std::string path = (std::filesystem::temp_directory_path() / "demcal_surface_heat_checkpoint").string();
  ASSERT_FALSE(first->save_checkpoint(path).has_value());
  auto resumption = Simulation::resume(path, first->options());
  std::filesystem::remove(path);
  ASSERT_TRUE(resumption.ok()) << resumption.error().message();
  auto resumed = std::move(resumption).value();
  for (int k = 0; k < 3000; ++k) whole->step(), resumed->step();
  ASSERT_NE(resumed->surface_heat(0), nullptr);
  EXPECT_EQ(resumed->particles().temperature, whole->particles().temperature);
  EXPECT_EQ(resumed->surface_heat(0)->surface_temperature(0), whole->surface_heat(0)->surface_temperature(0));
  EXPECT_GT(whole->surface_heat(0)->surface_temperature(0), 300.0);
}

}  // namespace
}  // namespace demcal::solver
