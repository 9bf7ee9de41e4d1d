#pragma once
// The velocity-Verlet drift over a block of rows, the time loop's second loop after the rods:
// half kick (the last step's second half first, when it was left to this pass), drift, the
// rod pass's Quad mirrors refreshed, the largest squared speed; and the spins' half kicks with
// the torques zeroed for the next evaluation. An AVX2 kernel beside the portable one: both do
// the same operations in the same order with no contraction into FMA (this file is compiled
// with -ffp-contract=off), so they agree bit for bit (tests/solver/drift_kernel_test.cc).
//
// Why a kernel of its own: compiled for the baseline x86-64, the drift ran two doubles at a time
// with shuffles to build each mirror, 14 % of the benchmark block's step and 15 % of the paper
// cutting slice's with the spins (docs/scaling.md, stop 32).
#include <cstdint>

#include "solver/rod_pass.h"  // Quad

namespace demcal::solver {

struct DriftRows {
  double* x = nullptr;
  double* y = nullptr;
  double* z = nullptr;
  double* vx = nullptr;
  double* vy = nullptr;
  double* vz = nullptr;
  const double* fx = nullptr;
  const double* fy = nullptr;
  const double* fz = nullptr;
  const double* inv_mass = nullptr;  // 0 for held particles: no branch
  Quad* pos = nullptr;               // mirrors, written
  Quad* vel = nullptr;
  double half_dt = 0, dt = 0;
};

// Rows [a, b): v += dt/2 F/m (twice with kick_first), x += dt v, the mirrors written; returns
// the largest |v|^2 of the rows (0 for none).
double drift_rows(const DriftRows& d, std::uint32_t a, std::uint32_t b, bool kick_first);
double drift_rows_scalar(const DriftRows& d, std::uint32_t a, std::uint32_t b, bool kick_first);
// false, doing nothing, where the CPU lacks AVX2.
bool drift_rows_avx2(const DriftRows& d, std::uint32_t a, std::uint32_t b, bool kick_first, double* v2max);

struct SpinRows {
  double* wx = nullptr;
  double* wy = nullptr;
  double* wz = nullptr;
  double* tx = nullptr;  // zeroed
  double* ty = nullptr;
  double* tz = nullptr;
  const double* inv_inertia = nullptr;
  double half_dt = 0;
};

// Rows [a, b): w += dt/2 t/I (twice with kick_first), then t = 0.
void spin_rows(const SpinRows& s, std::uint32_t a, std::uint32_t b, bool kick_first);
void spin_rows_scalar(const SpinRows& s, std::uint32_t a, std::uint32_t b, bool kick_first);
bool spin_rows_avx2(const SpinRows& s, std::uint32_t a, std::uint32_t b, bool kick_first);

}  // namespace demcal::solver
