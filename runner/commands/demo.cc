// demcal demo [--steps N] [--threads N]: a tiny built-in solver problem -- a small fcc block
// of bonded spheres hit by a moving cluster of spheres -- run in a fraction of a second, then
// its RunReport (particles, rods, steps, dt, energy balance error, stop reason). A smoke test
// of the embedded solver that needs no database and no study file.
#include <iostream>

#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "solver/packing_fcc.h"
#include "solver/simulation.h"

namespace demcal::runner {
namespace {

struct DemoOptions {
  unsigned long long steps = 4000;
  int threads = 1;
};

int run_demo(const DemoOptions& o) {
  using namespace demcal::solver;
  const double r = 0.4e-3, a = fcc_lattice_constant(r);
  Particles p;
  // The target: 4 x 4 x 3 cells; the impactor: a 1 x 1 x 1 cell cluster above its centre,
  // two radii clear of it, so it is a separate bonded body.
  add_fcc_block(p, {.radius = r, .size_x = 4 * a, .size_y = 4 * a, .size_z = 3 * a});
  const std::size_t target = p.size();
  add_fcc_block(p, {.radius = r, .size_x = a, .size_y = a, .size_z = a,
                    .origin_x = 1.5 * a, .origin_y = 1.5 * a, .origin_z = 3 * a + 2.5 * r});
  SimulationOptions options;
  options.rods.rod_damping = 0.02;
  options.contact.restitution = 0.8;
  options.contact.friction = 0.3;
  options.threads = o.threads;
  auto created = Simulation::create(std::move(p), options);
  if (!created) {
    std::cerr << "demcal demo: " << created.error().message() << "\n";
    return kExitUsage;
  }
  std::unique_ptr<Simulation> sim = std::move(created).value();
  const ParticleGroup base = sim->select([](double, double, double z) { return z < 0.1e-3; });
  sim->fix(base);
  ParticleGroup impactor;
  for (std::uint32_t i = static_cast<std::uint32_t>(target); i < sim->particles().size(); ++i) impactor.push_back(i);
  sim->set_velocity(impactor, {0, 0, -20.0});
  RunControl control;
  control.max_steps = o.steps;
  const RunReport report = sim->run(control);
  std::cout << "demcal demo: a 4 x 4 x 3 cell fcc block (base fixed) hit at 20 m/s by a bonded cluster of "
            << impactor.size() << " spheres\n"
            << report.summary();
  return report.ok() ? kExitOk : kExitPointsFailed;
}

}  // namespace

void add_demo_command(CLI::App& sub, CommandResult& result) {
  auto options = std::make_shared<DemoOptions>();
  sub.add_option("--steps", options->steps, "time steps to run")->check(CLI::Range(1ULL, 10000000ULL));
  sub.add_option("--threads", options->threads, "OpenMP threads of the force loops")->check(CLI::Range(1, 256));
  sub.footer("Example: demcal demo --steps 4000");
  sub.callback([options, &result] { result.exit_status = run_demo(*options); });
}

}  // namespace demcal::runner
