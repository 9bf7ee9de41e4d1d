// When does the implicit Newmark integrator pay off? A quasi-static tensile pull of an fcc
// column (2 x 2 x 40 cells, 800 spheres, bottom fixed, top layer pulled at `speed`), run to
// the same end time by velocity Verlet at its default step and by Newmark at several
// multiples of Verlet's stable limit. Prints, per run, the step, the steps taken, the CPU
// seconds (getrusage-free: std::clock, so a loaded machine does not distort the ratio), the
// Newton iterations, and the top reaction force at the end against Verlet's.
//
//   newmark_vs_verlet [--speed 0.05] [--strain 0.002] [--factors 10,50,200]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "solver/packing_fcc.h"
#include "solver/simulation.h"

using namespace demcal::solver;

namespace {

struct Outcome {
  double time_step = 0, cpu_seconds = 0, force = 0;
  std::uint64_t steps = 0;
  int max_iterations = 0;
  std::uint64_t factorizations = 0;
  bool ok = false;
};

Outcome pull(Integrator integrator, double factor, double speed, double strain) {
  constexpr double r = 0.4e-3;
  const double a = fcc_lattice_constant(r);
  Particles p;
  add_fcc_block(p, {.radius = r, .size_x = 2 * a, .size_y = 2 * a, .size_z = 40 * a});
  SimulationOptions o;
  o.integrator = integrator;
  o.newmark.step_factor = factor;
  o.rods.rod_damping = 0.05;
  o.heat.enabled = false;
  auto created = Simulation::create(std::move(p), o);
  if (!created) {
    std::fprintf(stderr, "newmark_vs_verlet: %s\n", created.error().message().c_str());
    std::exit(2);
  }
  std::unique_ptr<Simulation> sim = std::move(created).value();
  double z_max = 0;
  for (double z : sim->particles().z) z_max = std::max(z_max, z);
  sim->fix(sim->select([](double, double, double z) { return z < 0.1 * r; }));
  const ParticleGroup top = sim->select([&](double, double, double z) { return z > z_max - 0.1 * r; });
  sim->prescribe_velocity(top, {0, 0, speed});
  RunControl control;
  control.end_time = strain * z_max / speed;
  const std::clock_t c0 = std::clock();
  const RunReport report = sim->run(control);
  Outcome out;
  out.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  out.ok = report.ok();
  out.time_step = sim->time_step();
  out.steps = report.steps_run;
  out.max_iterations = sim->max_newton_iterations();
  out.factorizations = sim->factorizations();
  out.force = -sim->resultant_force(top)[2];
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double speed = 0.05, strain = 0.002;
  std::vector<double> factors = {10, 50, 200};
  for (int k = 1; k + 1 < argc; k += 2) {
    if (std::strcmp(argv[k], "--speed") == 0) speed = std::atof(argv[k + 1]);
    if (std::strcmp(argv[k], "--strain") == 0) strain = std::atof(argv[k + 1]);
    if (std::strcmp(argv[k], "--factors") == 0) {
      factors.clear();
      for (char* s = argv[k + 1]; *s != 0;) {
        factors.push_back(std::strtod(s, &s));
        if (*s == ',') ++s;
      }
    }
  }
  const Outcome verlet = pull(Integrator::kVelocityVerlet, 1, speed, strain);
  std::printf("integrator   step[s]      steps   cpu[s]   newton  factorisations  force[N]     force/verlet\n");
  std::printf("verlet       %.3e  %7llu  %7.2f  %6s  %14s  %.5e  1\n", verlet.time_step,
              static_cast<unsigned long long>(verlet.steps), verlet.cpu_seconds, "-", "-", verlet.force);
  for (double f : factors) {
    const Outcome n = pull(Integrator::kNewmark, f, speed, strain);
    std::printf("newmark x%-3g  %.3e  %7llu  %7.2f  %6d  %14llu  %.5e  %.5f%s\n", f, n.time_step,
                static_cast<unsigned long long>(n.steps), n.cpu_seconds, n.max_iterations,
                static_cast<unsigned long long>(n.factorizations), n.force,
                n.force / verlet.force, n.ok ? "" : "  (stopped: diverged)");
  }
  return 0;
}
