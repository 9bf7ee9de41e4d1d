#pragma once
// The rods' force pass (eq. 3-5), the solver's hottest loop, as the first of two halves:
// each rod's force on its first end goes into a per-rod buffer g, and the particles then sum
// their own rods' g and subtract their incoming rods' g (Simulation::gather_rod_forces).
//
// Why two halves: a loop that scatters both ends' forces into the particles is bound by the
// chain of loads and stores on the same particles (each j receives from up to six rows in a
// short time) and by the out-of-order window, at about 21 cycles per rod on this project's
// machines. Without the scatter the rods are independent, so four of them go through one
// AVX2 instruction stream: a rod end's position and velocity come in as one 32-byte load
// each from the Quad mirrors (cheaper than gathers, which cost about a cycle per element on
// the machines measured) and four of them are transposed in registers (bench/bonded_block,
// docs/scaling.md for the figures).
//
// The AVX2 kernel does the elastic line of every rod, with the bonded Hertz push of a rod
// whose spheres overlap; a rod that yields or breaks goes through the scalar full law, which
// is the same code as the scalar kernel. Both evaluate the same operations in the same order with no
// contraction into FMA (this file is compiled with -ffp-contract=off), so the kernels agree
// bit for bit on forces and plastic state (tests/solver/rod_pass_test.cc); only the viscous
// power is summed in four lanes.
#include <cstddef>
#include <cstdint>

#include "solver/periodic.h"
#include "solver/rod_law.h"

namespace demcal::solver {

// A particle's position or velocity as four doubles (the fourth unused), 32-byte aligned so
// that one load brings a rod end's three components: the pass's mirror of the SoA arrays,
// refreshed by the drift before every force evaluation.
struct alignas(32) Quad {
  double v[4];
};

struct RodPassSums {
  double plastic = 0;        // plastic work of the step [J]
  double viscous_power = 0;  // sum c vn^2 [W]
  double broken = 0;         // elastic energy of the rods broken in the step [J]
  double heat = 0;           // plastic heat booked in the step [J]
  std::size_t broken_count = 0;
  bool halo_written = false;  // some heat went to halo_heat
};

struct RodPass {
  const Quad* pos = nullptr;           // mirror of x, y, z
  const Quad* vel = nullptr;           // mirror of vx, vy, vz
  const std::uint32_t* first = nullptr;   // i of each rod
  const std::uint32_t* second = nullptr;  // j of each rod (> i)
  const double* inv_rest_length = nullptr;
  const double* area = nullptr;
  const double* damping = nullptr;
  const double* radius = nullptr;      // for the bonded Hertz term
  double* plastic_strain = nullptr;
  double* plastic_work = nullptr;
  std::uint8_t* broken = nullptr;
  Quad* g = nullptr;                   // force of each rod on its first end (x, y, z, 0) [N], at g[r & g_mask]
  // All ones: one slot per rod. Else a ring of g_mask + 1 slots (a power of two, at least 4)
  // that the gather reads before the pass comes round again (RodForceView).
  std::uint32_t g_mask = ~0u;
  double* pending_heat = nullptr;      // particles below own_end [J]
  double* halo_heat = nullptr;         // particles from own_end on (the thread's halo) [J]
  std::uint32_t own_end = 0;
  RodLawCoefficients law;
  PeriodicY periodic;
  bool bonded_hertz = false;           // ContactParameters::bonded_pairs
  double hertz_modulus = 0;            // 4/3 E* of the bonded Hertz term [Pa]
  double taylor_quinney_half = 0;      // half the heated fraction of the plastic work (0: heat off)
  // Nonzero: the AVX2 kernel asks for the per-rod arrays kRodPrefetchAhead rods ahead of the
  // rod it computes, up to rod prefetch_end (the arrays' length). Worth it only for rods that
  // do not fit the caches (kRodPrefetchMinRods); changes no result.
  std::uint32_t prefetch_end = 0;
};

// Software prefetch of the per-rod arrays (RodPass::prefetch_end). Measured (bench/bonded_block
// --sizes, one thread, docs/scaling.md): the largest blocks' rod pass streams eight arrays
// from memory, more than the core's own prefetchers keep ahead of; 128 rods ahead (1 kB of
// each double array) took 975,434 particles from 39.5-39.7 to 37.2 ns per particle-step and
// 98,010 from 31.6-31.9 to 29.5-29.9, and cost 1-2 % at 1,248 and 10,752 particles, whose rods
// are in cache anyway: hence the threshold, between the two (562,368 and 58,740 rods).
inline constexpr std::uint32_t kRodPrefetchAhead = 128;
inline constexpr std::size_t kRodPrefetchMinRods = 250000;

// Rods [r0, r1): the force of each on its first end into g, the plastic state and the
// broken flags updated, the step's sums added into `sums`. The fastest kernel this CPU runs.
// Into a ring, the AVX2 kernel takes rods four at a time from a multiple of four, so that no
// four slots wrap (one slot per rod: four at a time from r0, as always).
void rod_forces(const RodPass& pass, std::uint32_t r0, std::uint32_t r1, RodPassSums& sums);
// The portable kernel, and the AVX2 one (false, doing nothing, where the CPU lacks AVX2).
void rod_forces_scalar(const RodPass& pass, std::uint32_t r0, std::uint32_t r1, RodPassSums& sums);
bool rod_forces_avx2(const RodPass& pass, std::uint32_t r0, std::uint32_t r1, RodPassSums& sums);
// The second half: for particles [a, b), f = (sum of g over the own rows [row[i], row[i+1]))
// - (sum of g over the incoming rods in_rod[in_start[i] .. in_start[i+1])), each sum in rod
// order, component by component (the AVX2 and scalar versions round alike). It sets f, so it
// must be a step's first force on its particles: the drift then need not zero f (one store
// stream fewer: the benchmark block 4-8 % faster, docs/scaling.md), and x = 0 + x exactly.
void gather_rod_forces(const std::uint32_t* row, const std::uint32_t* in_start, const std::uint32_t* in_rod,
                       const Quad* g, std::uint32_t a, std::uint32_t b, double* fx, double* fy, double* fz);
// Where rod r's g is when some rods went into a ring: ring[r & ring_mask] for ring_lo <= r <
// ring_lo + ring_span, else whole[r]. A ring of some thousands of slots stays in cache between
// the pass writing a rod and the gather reading it, where one slot per rod goes to memory and
// back every step once the rods outgrow the caches (docs/scaling.md, "Problem size").
struct RodForceView {
  const Quad* whole = nullptr;
  const Quad* ring = nullptr;
  std::uint32_t ring_lo = 0, ring_span = 0, ring_mask = 0;  // span 0: no ring
  [[nodiscard]] const Quad& operator[](std::uint32_t r) const noexcept {
    return r - ring_lo < ring_span ? ring[r & ring_mask] : whole[r];
  }
};
// The same sums, each rod's g where the view says.
void gather_rod_forces(const std::uint32_t* row, const std::uint32_t* in_start, const std::uint32_t* in_rod,
                       const RodForceView& g, std::uint32_t a, std::uint32_t b, double* fx, double* fy,
                       double* fz);
// "avx2" or "scalar": what rod_forces runs here (the benchmark prints it).
const char* rod_kernel_name();

}  // namespace demcal::solver
