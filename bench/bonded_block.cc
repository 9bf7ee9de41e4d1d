// The bonded-block benchmark of shared/bench/bonded-block.md: 15,876 spheres on an fcc
// lattice in a 10 x 10 x 55 mm box, 87,686 rods, an impactor of 78 spheres at 5 m/s, 12,000
// steps of dt = 0.1 sqrt(m/k). Prints `particle-steps/s: <number>` per thread count and the
// time split by phase; checks that it ran the same problem as LAMMPS (counts, no rod
// broken, energy within 1 % of its start).
//
//   bonded_block [--threads 1,2] [--steps 12000] [--lean] [--beam] [--sizes N,N,...]
//                [--balance work|measured]
//   --lean also times the run with plasticity, heat and the energy checks switched off.
//   --sizes runs the same problem scaled to about N particles each (the box's three sides by
//   (N / 15,876)^(1/3), spheres, impactor and time step unchanged), for the cost per
//   particle-step and the memory per particle against size (issue 19, docs/scaling.md); the
//   steps per size are 2e8 / N (at least 200, at most --steps), so that each run takes seconds.
//   --beam joins the spheres by beam bonds (bond_model = beam, solver/beam_bonds.h) instead of
//   rods: the same problem with the beam pass (its two halves on every thread) in every step.
//   --balance deals the threads' rows by the work model (default) or by their measured busy
//   times (SimulationOptions::row_balance); the run then prints the threads' final shares.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "solver/packing_fcc.h"
#include "solver/rod_pass.h"
#include "solver/simulation.h"

using namespace demcal::solver;

namespace {

struct Timing {  // one run_once: its step rate, and whether the run passed the benchmark's checks
  double rate = 0;
  bool same_problem = false;
};

// scale: the box's sides over the benchmark's (1: the benchmark problem itself).
Timing run_once(int threads, std::uint64_t steps, bool lean, bool beam, RowBalance balance, double scale = 1.0) {
  Particles p;
  FccBlock block;
  block.size_x *= scale, block.size_y *= scale, block.size_z *= scale;
  const std::size_t n = add_fcc_block(p, block);
  const double cx = 0.5 * block.size_x, top = block.size_z;
  SimulationOptions o;
  o.material.density = 2700;
  o.packing_fraction = 1;  // LAMMPS's spheres have density 2700 themselves: m = 7.2382e-7 kg
  o.rods.rod_modulus = 5.31e10;
  o.rods.yield_strain = lean ? 1.0 : 0.00285;  // lean: the plastic branch is never taken
  o.rods.hardening_ratio = 0.01;
  o.rods.max_strain = lean ? 2.0 : 0.08;
  o.rods.rod_damping = 0;
  o.rods.bond_model = beam ? BondModel::kBeam : BondModel::kRod;
  o.contact.contact_modulus = 7e10;
  o.contact.poisson_ratio = 0.3;
  o.heat.enabled = !lean;
  o.threads = threads;
  o.row_balance = balance;
  const double r = 0.4e-3;
  const double m = 2700 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double k = 5.31e10 * std::numbers::pi * r * r / (2 * r);
  o.time_step = 0.1 * std::sqrt(m / k);
  auto created = Simulation::create(std::move(p), o);
  if (!created) {
    std::fprintf(stderr, "refused: %s\n", created.error().message().c_str());
    std::exit(1);
  }
  std::unique_ptr<Simulation> sim = std::move(created).value();
  const ParticleGroup impactor = sim->select([&](double x, double y, double z) {
    return std::hypot(x - cx, y - cx) <= 2e-3 && z >= top - 2e-3 && z <= top + 1e-3;
  });
  sim->set_velocity(impactor, {0, 0, -5.0});
  const bool counts = n == 15876 && sim->rods().size() == 87686 && impactor.size() == 78;
  if (scale == 1.0 && !counts) {
    std::fprintf(stderr, "not the benchmark problem: %zu particles, %zu rods, %zu impactor spheres\n", n,
                 sim->rods().size(), impactor.size());
    std::exit(1);
  }
  RunControl c;
  c.max_steps = steps;
  c.check_interval = lean ? steps : 200;
  // Process CPU time beside the wall time: on a shared, overloaded machine the CPU-time rate
  // (divided by the thread count) is what compares with LAMMPS's "Loop time / CPU use".
  const std::clock_t cpu0 = std::clock();
  const RunReport rep = sim->run(c);
  const double cpu_seconds = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double e0 = rep.energy.initial;
  const double e1 = rep.energy.stored() + rep.energy.dissipated();
  const double rate = static_cast<double>(n) * static_cast<double>(rep.steps_run) / rep.wall_seconds;
  const PhaseTimes& ph = rep.phases;
  std::fflush(stdout);
  std::printf("== %s%s, %d thread%s, %llu steps, dt %.4e s\n", lean ? "lean (no plasticity, no heat)" : "full rod law",
              beam ? ", beam bonds" : "", threads, threads > 1 ? "s" : "", static_cast<unsigned long long>(rep.steps_run), rep.time_step);
  if (lean) {
    std::printf("lean particle-steps/s: %.4e\n", rate);
  } else {
    std::printf("particle-steps/s: %.4e\n", rate);
  }
  std::printf("cpu %.3f s (%.0f %% of %d thread%s): %.4e particle-steps per CPU-second\n", cpu_seconds,
              100 * cpu_seconds / (rep.wall_seconds * threads), threads, threads > 1 ? "s" : "",
              static_cast<double>(n) * static_cast<double>(rep.steps_run) / cpu_seconds);
  std::printf("wall %.3f s; phases: neighbour %.3f, rods %.3f, contacts %.3f, meshes %.3f, integration %.3f, heat %.3f, other %.3f\n",
              rep.wall_seconds, ph.neighbor, ph.rods, ph.contacts, ph.meshes, ph.integration, ph.heat,
              rep.wall_seconds - ph.total());
  std::printf("energy: start %.5e J, end %.5e J (%+.3f %%), plastic %.3e J, broken rods %zu, neighbour builds %llu, stop %s\n",
              e0, e1, 100 * (e1 / e0 - 1), rep.energy.plastic, rep.broken_rods,
              static_cast<unsigned long long>(rep.neighbor_builds), std::string(to_string(rep.reason)).c_str());
  std::printf("memory: %.1f bytes per particle, %.1f bytes per rod; rod kernel %s\n", sim->bytes_per_particle(),
              sim->bytes_per_rod(), rod_kernel_name());
  if (!sim->row_shares().empty()) {
    std::printf("measured balance: %llu deals, shares", static_cast<unsigned long long>(sim->row_balance_deals()));
    for (const double share : sim->row_shares()) std::printf(" %.3f", share);
    std::printf("\n");
  }
  if (scale != 1.0) {
    std::printf("size %zu particles, %zu rods: %.2f ns per particle-step, %.1f bytes per particle with its rods\n", n,
                sim->rods().size(), 1e9 / rate,
                sim->bytes_per_particle() + sim->bytes_per_rod() * static_cast<double>(sim->rods().size()) / static_cast<double>(n));
  }
  std::fflush(stdout);
  Timing res;
  res.rate = rate;
  res.same_problem = rep.broken_rods == 0 && std::abs(e1 / e0 - 1) < 0.01 && rep.ok();
  if (!res.same_problem) std::printf("WARNING: the run does not pass the benchmark's checks\n");
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> threads{1, 2};
  std::uint64_t steps = 12000;
  bool lean = false, beam = false;
  RowBalance balance = RowBalance::kWork;
  std::vector<double> sizes;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc) {
      threads.clear();
      std::string list = argv[++a];
      for (std::size_t pos = 0; pos <= list.size();) {
        const std::size_t comma = std::min(list.find(',', pos), list.size());
        threads.push_back(std::atoi(list.substr(pos, comma - pos).c_str()));
        pos = comma + 1;
      }
    } else if (std::strcmp(argv[a], "--steps") == 0 && a + 1 < argc) {
      steps = std::strtoull(argv[++a], nullptr, 10);
    } else if (std::strcmp(argv[a], "--lean") == 0) {
      lean = true;
    } else if (std::strcmp(argv[a], "--beam") == 0) {
      beam = true;
    } else if (std::strcmp(argv[a], "--balance") == 0 && a + 1 < argc &&
               (std::strcmp(argv[a + 1], "work") == 0 || std::strcmp(argv[a + 1], "measured") == 0)) {
      balance = std::strcmp(argv[++a], "measured") == 0 ? RowBalance::kMeasured : RowBalance::kWork;
    } else if (std::strcmp(argv[a], "--sizes") == 0 && a + 1 < argc) {
      std::string list = argv[++a];
      for (std::size_t pos = 0; pos <= list.size();) {
        const std::size_t comma = std::min(list.find(',', pos), list.size());
        sizes.push_back(std::strtod(list.substr(pos, comma - pos).c_str(), nullptr));
        pos = comma + 1;
      }
    } else {
      std::fprintf(stderr,
                   "usage: bonded_block [--threads 1,2] [--steps 12000] [--lean] [--beam] [--sizes N,N,...] "
                   "[--balance work|measured]\n");
      return 2;
    }
  }
  if (!sizes.empty()) {
    bool ok = true;
    for (const double size : sizes) {
      if (!(size >= 100 && size <= 1e7)) {
        std::fprintf(stderr, "--sizes: %g must lie in [100, 1e7] particles\n", size);
        return 2;
      }
      const auto size_steps = static_cast<std::uint64_t>(std::clamp(2e8 / size, 200.0, static_cast<double>(steps)));
      for (int t : threads) ok = run_once(t, size_steps, false, beam, balance, std::cbrt(size / 15876.0)).same_problem && ok;
    }
    return ok ? 0 : 1;
  }
  bool ok = true;
  std::vector<double> rates;
  for (int t : threads) {
    const Timing r = run_once(t, steps, false, beam, balance);
    ok = ok && r.same_problem;
    rates.push_back(r.rate);
    if (lean) run_once(t, steps, true, beam, balance);
  }
  if (rates.size() > 1) std::printf("speed-up %d vs %d threads: %.2f\n", threads.back(), threads.front(), rates.back() / rates.front());
  return ok ? 0 : 1;
}
