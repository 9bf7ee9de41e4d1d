#pragma once
// Quads (rod_pass.h) in and out of AVX2 registers, four at a time, for the kernels that read
// or write the rod pass's mirrors and force buffer (rod_pass.cc, drift_kernel.cc). x86 only:
// include it inside an x86 guard.
#include <cstdint>

#include <immintrin.h>

#include "solver/rod_pass.h"

namespace demcal::solver {

// Whether this CPU runs the AVX2 kernels (asked once).
inline bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// The first three components of four Quads as three vectors (a 4x4 transpose, less a row).
__attribute__((target("avx2"))) inline void load_three(const Quad* q, std::uint32_t a, std::uint32_t b,
                                                        std::uint32_t c, std::uint32_t d, __m256d& x, __m256d& y,
                                                        __m256d& z) {
  const __m256d ra = _mm256_load_pd(q[a].v), rb = _mm256_load_pd(q[b].v);
  const __m256d rc = _mm256_load_pd(q[c].v), rd = _mm256_load_pd(q[d].v);
  const __m256d ab_lo = _mm256_unpacklo_pd(ra, rb);  // xa xb za zb
  const __m256d ab_hi = _mm256_unpackhi_pd(ra, rb);  // ya yb .. ..
  const __m256d cd_lo = _mm256_unpacklo_pd(rc, rd);
  const __m256d cd_hi = _mm256_unpackhi_pd(rc, rd);
  x = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20);
  z = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31);
  y = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20);
}

// The inverse: four Quads (x, y, z, 0) from three vectors.
__attribute__((target("avx2"))) inline void store_four(Quad* q, __m256d x, __m256d y, __m256d z) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d xy_lo = _mm256_unpacklo_pd(x, y);  // x0 y0 x2 y2
  const __m256d xy_hi = _mm256_unpackhi_pd(x, y);  // x1 y1 x3 y3
  const __m256d z0_lo = _mm256_unpacklo_pd(z, zero);  // z0 0 z2 0
  const __m256d z0_hi = _mm256_unpackhi_pd(z, zero);  // z1 0 z3 0
  _mm256_store_pd(q[0].v, _mm256_permute2f128_pd(xy_lo, z0_lo, 0x20));
  _mm256_store_pd(q[1].v, _mm256_permute2f128_pd(xy_hi, z0_hi, 0x20));
  _mm256_store_pd(q[2].v, _mm256_permute2f128_pd(xy_lo, z0_lo, 0x31));
  _mm256_store_pd(q[3].v, _mm256_permute2f128_pd(xy_hi, z0_hi, 0x31));
}

}  // namespace demcal::solver
