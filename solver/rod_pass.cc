#include "solver/rod_pass.h"

#include <cmath>
#include <cstring>

#include "solver/hertz_contact.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#include "solver/quad_lanes.h"
#define DEMCAL_ROD_PASS_X86 1
#endif

namespace demcal::solver {

namespace {

// One rod through the whole law: the scalar kernel's body, the AVX2 kernel's tail and the
// path of its rare rods (yielding, breaking).
inline void rod_full(const RodPass& p, std::uint32_t r, RodPassSums& s) {
  if (p.broken[r]) {
    p.g[r & p.g_mask] = Quad{};
    return;
  }
  const RodLawCoefficients& law = p.law;
  const std::uint32_t i = p.first[r], j = p.second[r];
  const double* const xi = p.pos[i].v;
  const double* const xj = p.pos[j].v;
  const double dx = xj[0] - xi[0], dy = p.periodic.image(xj[1] - xi[1]), dz = xj[2] - xi[2];
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double inv_l0 = p.inv_rest_length[r];
  const double strain = d * inv_l0 - 1.0;
  const double area = p.area[r];
  const double ep = p.plastic_strain[r];
  double stress = law.modulus * (strain - ep);
  if (std::abs(stress - law.plastic_modulus * ep) > law.yield_stress || strain >= law.max_strain) [[unlikely]] {
    if (rod_breaks(law, strain)) {
      p.broken[r] = 1;
      ++s.broken_count;
      s.broken += rod_elastic_energy_density(law, strain, ep) * area / inv_l0;
      p.g[r & p.g_mask] = Quad{};
      return;
    }
    const RodStressUpdate u = rod_stress(law, strain, ep);
    stress = u.stress;
    p.plastic_strain[r] = u.plastic_strain;
    const double w = u.plastic_work * area / inv_l0;
    p.plastic_work[r] += w;
    s.plastic += w;
    const double q = p.taylor_quinney_half * w;
    s.heat += 2.0 * q;
    p.pending_heat[i] += q;
    if (j < p.own_end) {
      p.pending_heat[j] += q;
    } else {
      p.halo_heat[j] += q;
      s.halo_written = true;
    }
  }
  const double inv_d = 1.0 / d;
  const double c = p.damping[r];
  const double* const vi = p.vel[i].v;
  const double* const vj = p.vel[j].v;
  const double vn = ((vj[0] - vi[0]) * dx + (vj[1] - vi[1]) * dy + (vj[2] - vi[2]) * dz) * inv_d;
  s.viscous_power += c * vn * vn;
  double push = 0;  // Hertz between the bonded spheres (ContactParameters::bonded_pairs)
  if (p.bonded_hertz) {
    const double overlap = p.radius[i] + p.radius[j] - d;
    if (overlap > 0) push = bonded_hertz_force(p.hertz_modulus, p.radius[i], p.radius[j], overlap);
  }
  const double f = (stress * area + c * vn - push) * inv_d;
  p.g[r & p.g_mask] = Quad{{f * dx, f * dy, f * dz, 0.0}};
}

#ifdef DEMCAL_ROD_PASS_X86
// kRing: g is a ring (RodPass::g_mask), so the groups of four start at a multiple of four.
// kBondedHertz: RodPass::bonded_hertz, a parameter so that the runs without it (the block, the
// cutting presets) run the kernel they ran before it had the push. kPrefetch:
// RodPass::prefetch_end > 0.
template <bool kRing, bool kBondedHertz, bool kPrefetch>
__attribute__((target("avx2"))) void avx2_kernel(const RodPass& p, std::uint32_t r0, std::uint32_t r1,
                                                 RodPassSums& s) {
  const RodLawCoefficients& law = p.law;
  const __m256d modulus = _mm256_set1_pd(law.modulus), hardening = _mm256_set1_pd(law.plastic_modulus);
  const __m256d yield = _mm256_set1_pd(law.yield_stress), max_strain = _mm256_set1_pd(law.max_strain);
  const __m256d one = _mm256_set1_pd(1.0), hertz = _mm256_set1_pd(p.hertz_modulus);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  const bool periodic = p.periodic.on();
  const __m256d period = _mm256_set1_pd(p.periodic.length);
  __m256d viscous = _mm256_setzero_pd();
  std::uint32_t r = r0;
  if constexpr (kRing) {
    for (; r < r1 && (r & 3u) != 0; ++r) rod_full(p, r, s);
  }
  for (; r + 4 <= r1; r += 4) {
    // One line of each double array every eight rods, of the index arrays every sixteen, of
    // the broken flags every sixty-four.
    if (kPrefetch && (r & 7u) == 0 && r + kRodPrefetchAhead < p.prefetch_end) {
      const std::uint32_t ahead = r + kRodPrefetchAhead;
      __builtin_prefetch(p.inv_rest_length + ahead), __builtin_prefetch(p.area + ahead);
      __builtin_prefetch(p.damping + ahead), __builtin_prefetch(p.plastic_strain + ahead);
      if ((r & 15u) == 0) __builtin_prefetch(p.first + ahead), __builtin_prefetch(p.second + ahead);
      if ((r & 63u) == 0) __builtin_prefetch(p.broken + ahead);
    }
    const std::uint32_t i0 = p.first[r], i1 = p.first[r + 1], i2 = p.first[r + 2], i3 = p.first[r + 3];
    const std::uint32_t j0 = p.second[r], j1 = p.second[r + 1], j2 = p.second[r + 2], j3 = p.second[r + 3];
    __m256d xi, yi, zi, xj, yj, zj;
    load_three(p.pos, i0, i1, i2, i3, xi, yi, zi);
    load_three(p.pos, j0, j1, j2, j3, xj, yj, zj);
    const __m256d dx = _mm256_sub_pd(xj, xi), dz = _mm256_sub_pd(zj, zi);
    __m256d dy = _mm256_sub_pd(yj, yi);
    if (periodic) {
      const __m256d images = _mm256_round_pd(_mm256_div_pd(dy, period), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
      dy = _mm256_sub_pd(dy, _mm256_mul_pd(period, images));
    }
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
    const __m256d d = _mm256_sqrt_pd(d2);
    const __m256d strain = _mm256_sub_pd(_mm256_mul_pd(d, _mm256_loadu_pd(p.inv_rest_length + r)), one);
    const __m256d ep = _mm256_loadu_pd(p.plastic_strain + r);
    const __m256d stress = _mm256_mul_pd(modulus, _mm256_sub_pd(strain, ep));
    const __m256d excess = _mm256_and_pd(_mm256_sub_pd(stress, _mm256_mul_pd(hardening, ep)), abs_mask);
    __m256d rare = _mm256_or_pd(_mm256_cmp_pd(excess, yield, _CMP_GT_OQ), _mm256_cmp_pd(strain, max_strain, _CMP_GE_OQ));
    // Hertz between bonded spheres in overlap, lane by lane as rod_full's bonded_hertz_force
    // (the same operations, so the same bits; 0 where they do not overlap, and x - 0 is x):
    // a Charpy bar's compressed half is in overlap, and these rods took the rare path, 13 %
    // of a paper Charpy step (docs/scaling.md).
    __m256d push = _mm256_setzero_pd();
    if constexpr (kBondedHertz) {
      const __m256d ri = _mm256_set_pd(p.radius[i3], p.radius[i2], p.radius[i1], p.radius[i0]);
      const __m256d rj = _mm256_set_pd(p.radius[j3], p.radius[j2], p.radius[j1], p.radius[j0]);
      const __m256d contact = _mm256_add_pd(ri, rj);
      const __m256d overlap = _mm256_sub_pd(contact, d);
      const __m256d touching = _mm256_cmp_pd(overlap, _mm256_setzero_pd(), _CMP_GT_OQ);
      if (_mm256_movemask_pd(touching) != 0) {
        const __m256d reduced = _mm256_div_pd(_mm256_mul_pd(ri, rj), contact);
        const __m256d force = _mm256_mul_pd(
            _mm256_mul_pd(hertz, _mm256_sqrt_pd(_mm256_mul_pd(reduced, overlap))), overlap);
        push = _mm256_and_pd(touching, force);
      }
    }
    std::uint32_t flags;  // the four broken bytes, each 0 or 1
    std::memcpy(&flags, p.broken + r, sizeof flags);
    const __m256d broken = _mm256_castsi256_pd(
        _mm256_cmpgt_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(static_cast<int>(flags))), _mm256_setzero_si256()));
    const __m256d skip = _mm256_or_pd(rare, broken);  // lanes whose force is not the elastic line's
    const __m256d inv_d = _mm256_div_pd(one, d);
    __m256d vxi, vyi, vzi, vxj, vyj, vzj;
    load_three(p.vel, i0, i1, i2, i3, vxi, vyi, vzi);
    load_three(p.vel, j0, j1, j2, j3, vxj, vyj, vzj);
    const __m256d c = _mm256_loadu_pd(p.damping + r);
    const __m256d dot = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(vxj, vxi), dx), _mm256_mul_pd(_mm256_sub_pd(vyj, vyi), dy)),
        _mm256_mul_pd(_mm256_sub_pd(vzj, vzi), dz));
    const __m256d vn = _mm256_mul_pd(dot, inv_d);
    const __m256d cvn = _mm256_mul_pd(c, vn);
    viscous = _mm256_add_pd(viscous, _mm256_andnot_pd(skip, _mm256_mul_pd(cvn, vn)));
    __m256d axial = _mm256_add_pd(_mm256_mul_pd(stress, _mm256_loadu_pd(p.area + r)), cvn);
    if constexpr (kBondedHertz) axial = _mm256_sub_pd(axial, push);
    const __m256d f = _mm256_mul_pd(axial, inv_d);
    store_four(p.g + (kRing ? r & p.g_mask : r), _mm256_andnot_pd(broken, _mm256_mul_pd(f, dx)),
               _mm256_andnot_pd(broken, _mm256_mul_pd(f, dy)), _mm256_andnot_pd(broken, _mm256_mul_pd(f, dz)));
    const int rare_lanes = _mm256_movemask_pd(_mm256_andnot_pd(broken, rare));
    if (rare_lanes != 0) [[unlikely]] {
      for (int lane = 0; lane < 4; ++lane) {
        if (rare_lanes & (1 << lane)) rod_full(p, r + static_cast<std::uint32_t>(lane), s);
      }
    }
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, viscous);
  s.viscous_power += (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  for (; r < r1; ++r) rod_full(p, r, s);
}

// G: const Quad* (one slot per rod) or RodForceView.
template <class G>
__attribute__((target("avx2"))) void avx2_gather(const std::uint32_t* __restrict row,
                                                 const std::uint32_t* __restrict in_start,
                                                 const std::uint32_t* __restrict in_rod, const G& g, std::uint32_t a,
                                                 std::uint32_t b, double* __restrict fx, double* __restrict fy,
                                                 double* __restrict fz) {
  for (std::uint32_t i = a; i < b; ++i) {
    __m256d own = _mm256_setzero_pd(), in = _mm256_setzero_pd();
    for (std::uint32_t r = row[i]; r < row[i + 1]; ++r) own = _mm256_add_pd(own, _mm256_load_pd(g[r].v));
    for (std::uint32_t k = in_start[i]; k < in_start[i + 1]; ++k) in = _mm256_add_pd(in, _mm256_load_pd(g[in_rod[k]].v));
    alignas(32) double sum[4];
    _mm256_store_pd(sum, _mm256_sub_pd(own, in));
    fx[i] = sum[0], fy[i] = sum[1], fz[i] = sum[2];
  }
}
#endif

}  // namespace

void rod_forces_scalar(const RodPass& pass, std::uint32_t r0, std::uint32_t r1, RodPassSums& sums) {
  for (std::uint32_t r = r0; r < r1; ++r) rod_full(pass, r, sums);
}

bool rod_forces_avx2(const RodPass& pass, std::uint32_t r0, std::uint32_t r1, RodPassSums& sums) {
#ifdef DEMCAL_ROD_PASS_X86
  if (!cpu_has_avx2()) return false;
  const bool ring = pass.g_mask != ~0u;
  // The prefetch a parameter too, so that the runs without it (all but the largest) keep the
  // loop they had: its test, one branch per four rods, cost the paper cutting slice 1-2 %.
  if (pass.prefetch_end > 0) {
    if (pass.bonded_hertz) {
      ring ? avx2_kernel<true, true, true>(pass, r0, r1, sums) : avx2_kernel<false, true, true>(pass, r0, r1, sums);
    } else {
      ring ? avx2_kernel<true, false, true>(pass, r0, r1, sums) : avx2_kernel<false, false, true>(pass, r0, r1, sums);
    }
  } else if (pass.bonded_hertz) {
    ring ? avx2_kernel<true, true, false>(pass, r0, r1, sums) : avx2_kernel<false, true, false>(pass, r0, r1, sums);
  } else {
    ring ? avx2_kernel<true, false, false>(pass, r0, r1, sums) : avx2_kernel<false, false, false>(pass, r0, r1, sums);
  }
  return true;
#else
  (void)pass, (void)r0, (void)r1, (void)sums;
  return false;
#endif
}

void rod_forces(const RodPass& pass, std::uint32_t r0, std::uint32_t r1, RodPassSums& sums) {
  if (!rod_forces_avx2(pass, r0, r1, sums)) rod_forces_scalar(pass, r0, r1, sums);
}

namespace {

template <class G>
void scalar_gather(const std::uint32_t* row, const std::uint32_t* in_start, const std::uint32_t* in_rod, const G& g,
                   std::uint32_t a, std::uint32_t b, double* fx, double* fy, double* fz) {
  for (std::uint32_t i = a; i < b; ++i) {
    double ox = 0, oy = 0, oz = 0, ix = 0, iy = 0, iz = 0;
    for (std::uint32_t r = row[i]; r < row[i + 1]; ++r) ox += g[r].v[0], oy += g[r].v[1], oz += g[r].v[2];
    for (std::uint32_t k = in_start[i]; k < in_start[i + 1]; ++k) {
      const Quad& q = g[in_rod[k]];
      ix += q.v[0], iy += q.v[1], iz += q.v[2];
    }
    fx[i] = ox - ix, fy[i] = oy - iy, fz[i] = oz - iz;
  }
}

}  // namespace

void gather_rod_forces(const std::uint32_t* row, const std::uint32_t* in_start, const std::uint32_t* in_rod,
                       const Quad* g, std::uint32_t a, std::uint32_t b, double* fx, double* fy, double* fz) {
#ifdef DEMCAL_ROD_PASS_X86
  if (cpu_has_avx2()) return avx2_gather(row, in_start, in_rod, g, a, b, fx, fy, fz);
#endif
  scalar_gather(row, in_start, in_rod, g, a, b, fx, fy, fz);
}

void gather_rod_forces(const std::uint32_t* row, const std::uint32_t* in_start, const std::uint32_t* in_rod,
                       const RodForceView& g, std::uint32_t a, std::uint32_t b, double* fx, double* fy,
                       double* fz) {
#ifdef DEMCAL_ROD_PASS_X86
  if (cpu_has_avx2()) return avx2_gather(row, in_start, in_rod, g, a, b, fx, fy, fz);
#endif
  scalar_gather(row, in_start, in_rod, g, a, b, fx, fy, fz);
}

const char* rod_kernel_name() {
#ifdef DEMCAL_ROD_PASS_X86
  if (cpu_has_avx2()) return "avx2";
#endif
  return "scalar";
}

}  // namespace demcal::solver
