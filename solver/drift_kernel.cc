#include "solver/drift_kernel.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#include "solver/quad_lanes.h"
#define DEMCAL_DRIFT_X86 1
#endif

namespace demcal::solver {
namespace {

// One row: the portable kernel's body and the AVX2 kernel's tail.
inline double drift_one(const DriftRows& d, std::uint32_t i, bool kick_first) {
  const double s = d.half_dt * d.inv_mass[i];
  double wx = d.vx[i], wy = d.vy[i], wz = d.vz[i];
  if (kick_first) wx += s * d.fx[i], wy += s * d.fy[i], wz += s * d.fz[i];
  const double ux = wx + s * d.fx[i], uy = wy + s * d.fy[i], uz = wz + s * d.fz[i];
  const double px = d.x[i] + d.dt * ux, py = d.y[i] + d.dt * uy, pz = d.z[i] + d.dt * uz;
  d.vx[i] = ux, d.vy[i] = uy, d.vz[i] = uz;
  d.x[i] = px, d.y[i] = py, d.z[i] = pz;
  d.pos[i] = Quad{{px, py, pz, 0.0}};
  d.vel[i] = Quad{{ux, uy, uz, 0.0}};
  return ux * ux + uy * uy + uz * uz;
}

inline void spin_one(const SpinRows& s, std::uint32_t i, bool kick_first) {
  const double u = s.half_dt * s.inv_inertia[i];
  if (kick_first) s.wx[i] += u * s.tx[i], s.wy[i] += u * s.ty[i], s.wz[i] += u * s.tz[i];
  s.wx[i] += u * s.tx[i], s.wy[i] += u * s.ty[i], s.wz[i] += u * s.tz[i];
  s.tx[i] = 0, s.ty[i] = 0, s.tz[i] = 0;
}

#ifdef DEMCAL_DRIFT_X86
// w + s f, lane by lane: each half kick's operation (no FMA, as drift_one).
__attribute__((target("avx2"))) inline __m256d add_product(__m256d w, __m256d s, __m256d f) {
  return _mm256_add_pd(w, _mm256_mul_pd(s, f));
}

template <bool kKickFirst>
__attribute__((target("avx2"))) double drift_avx2(const DriftRows& d, std::uint32_t a, std::uint32_t b) {
  double v2max = 0;
  std::uint32_t i = a;
  const auto keep = [&v2max](double v2) { v2max = v2 > v2max ? v2 : v2max; };
  const __m256d h = _mm256_set1_pd(d.half_dt), dt = _mm256_set1_pd(d.dt);
  __m256d lanes = _mm256_setzero_pd();
  for (; i + 4 <= b; i += 4) {
    const __m256d s = _mm256_mul_pd(h, _mm256_loadu_pd(d.inv_mass + i));
    const __m256d fx = _mm256_loadu_pd(d.fx + i), fy = _mm256_loadu_pd(d.fy + i), fz = _mm256_loadu_pd(d.fz + i);
    __m256d wx = _mm256_loadu_pd(d.vx + i), wy = _mm256_loadu_pd(d.vy + i), wz = _mm256_loadu_pd(d.vz + i);
    if constexpr (kKickFirst) wx = add_product(wx, s, fx), wy = add_product(wy, s, fy), wz = add_product(wz, s, fz);
    const __m256d ux = add_product(wx, s, fx), uy = add_product(wy, s, fy), uz = add_product(wz, s, fz);
    const __m256d px = add_product(_mm256_loadu_pd(d.x + i), dt, ux);
    const __m256d py = add_product(_mm256_loadu_pd(d.y + i), dt, uy);
    const __m256d pz = add_product(_mm256_loadu_pd(d.z + i), dt, uz);
    _mm256_storeu_pd(d.vx + i, ux), _mm256_storeu_pd(d.vy + i, uy), _mm256_storeu_pd(d.vz + i, uz);
    _mm256_storeu_pd(d.x + i, px), _mm256_storeu_pd(d.y + i, py), _mm256_storeu_pd(d.z + i, pz);
    store_four(d.pos + i, px, py, pz);
    store_four(d.vel + i, ux, uy, uz);
    // (ux ux + uy uy) + uz uz, as drift_one; max keeps the first operand where it is larger,
    // else the second: the scalar v2 > v2max ? v2 : v2max, lane by lane.
    const __m256d v2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ux, ux), _mm256_mul_pd(uy, uy)), _mm256_mul_pd(uz, uz));
    lanes = _mm256_max_pd(v2, lanes);
  }
  alignas(32) double lane[4];
  _mm256_store_pd(lane, lanes);
  for (const double v2 : lane) keep(v2);
  for (; i < b; ++i) keep(drift_one(d, i, kKickFirst));
  return v2max;
}

template <bool kKickFirst>
__attribute__((target("avx2"))) void spin_avx2(const SpinRows& s, std::uint32_t a, std::uint32_t b) {
  std::uint32_t i = a;
  const __m256d h = _mm256_set1_pd(s.half_dt), zero = _mm256_setzero_pd();
  for (; i + 4 <= b; i += 4) {
    const __m256d u = _mm256_mul_pd(h, _mm256_loadu_pd(s.inv_inertia + i));
    const __m256d tx = _mm256_loadu_pd(s.tx + i), ty = _mm256_loadu_pd(s.ty + i), tz = _mm256_loadu_pd(s.tz + i);
    __m256d wx = _mm256_loadu_pd(s.wx + i), wy = _mm256_loadu_pd(s.wy + i), wz = _mm256_loadu_pd(s.wz + i);
    if constexpr (kKickFirst) wx = add_product(wx, u, tx), wy = add_product(wy, u, ty), wz = add_product(wz, u, tz);
    _mm256_storeu_pd(s.wx + i, add_product(wx, u, tx));
    _mm256_storeu_pd(s.wy + i, add_product(wy, u, ty));
    _mm256_storeu_pd(s.wz + i, add_product(wz, u, tz));
    _mm256_storeu_pd(s.tx + i, zero), _mm256_storeu_pd(s.ty + i, zero), _mm256_storeu_pd(s.tz + i, zero);
  }
  for (; i < b; ++i) spin_one(s, i, kKickFirst);
}
#endif

}  // namespace

double drift_rows_scalar(const DriftRows& d, std::uint32_t a, std::uint32_t b, bool kick_first) {
  double v2max = 0;
  for (std::uint32_t i = a; i < b; ++i) {
    const double v2 = drift_one(d, i, kick_first);
    v2max = v2 > v2max ? v2 : v2max;
  }
  return v2max;
}

bool drift_rows_avx2(const DriftRows& d, std::uint32_t a, std::uint32_t b, bool kick_first, double* v2max) {
#ifdef DEMCAL_DRIFT_X86
  if (!cpu_has_avx2()) return false;
  *v2max = kick_first ? drift_avx2<true>(d, a, b) : drift_avx2<false>(d, a, b);
  return true;
#else
  (void)d, (void)a, (void)b, (void)kick_first, (void)v2max;
  return false;
#endif
}

double drift_rows(const DriftRows& d, std::uint32_t a, std::uint32_t b, bool kick_first) {
  double v2max = 0;
  if (!drift_rows_avx2(d, a, b, kick_first, &v2max)) v2max = drift_rows_scalar(d, a, b, kick_first);
  return v2max;
}

void spin_rows_scalar(const SpinRows& s, std::uint32_t a, std::uint32_t b, bool kick_first) {
  for (std::uint32_t i = a; i < b; ++i) spin_one(s, i, kick_first);
}

bool spin_rows_avx2(const SpinRows& s, std::uint32_t a, std::uint32_t b, bool kick_first) {
#ifdef DEMCAL_DRIFT_X86
  if (!cpu_has_avx2()) return false;
  kick_first ? spin_avx2<true>(s, a, b) : spin_avx2<false>(s, a, b);
  return true;
#else
  (void)s, (void)a, (void)b, (void)kick_first;
  return false;
#endif
}

void spin_rows(const SpinRows& s, std::uint32_t a, std::uint32_t b, bool kick_first) {
  if (!spin_rows_avx2(s, a, b, kick_first)) spin_rows_scalar(s, a, b, kick_first);
}

}  // namespace demcal::solver
