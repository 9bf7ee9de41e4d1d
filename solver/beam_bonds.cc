#include "solver/beam_bonds.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <istream>
#include <limits>
#include <numbers>
#include <ostream>

#include "solver/checkpoint_io.h"
#include "solver/hertz_contact.h"

namespace demcal::solver {
namespace {

// Three components of T: double for one bond, Lanes for four bonds side by side (the batch
// loop of compute()). One template for both, so a bond's loads are the same operations in the
// same order whichever path computes them, and so the same bits.
template <class T>
struct Vec3 {
  T x{}, y{}, z{};
};
using V3 = Vec3<double>;
template <class T>
inline Vec3<T> operator+(Vec3<T> a, Vec3<T> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
inline Vec3<T> operator-(Vec3<T> a, Vec3<T> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S, class T>
inline Vec3<T> operator*(S s, Vec3<T> a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
inline T dot(Vec3<T> a, Vec3<T> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
inline Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(V3 a) { return std::sqrt(dot(a, a)); }

// v rotated by the unit quaternion (w, q): v + 2 w (q x v) + 2 q x (q x v); conj: by its inverse.
template <class T>
inline Vec3<T> rotate(T w, Vec3<T> q, Vec3<T> v, bool conj = false) {
  if (conj) q = -1.0 * q;
  const Vec3<T> c = cross(q, v);
  return v + 2.0 * w * c + 2.0 * cross(q, c);
}

// Four bonds' values side by side (GCC's and clang's vector extension: the compiler emits
// each clone's own instructions, two SSE2 halves in the baseline one), and their lane masks
// (all bits set where a comparison holds). The lane-wise operations below mirror the scalar
// ones they stand for (std::sqrt, std::abs, std::max, std::nearbyint, !), so a lane rounds as
// the scalar path does.
using Lanes = double __attribute__((vector_size(32)));
using LaneMask = decltype(Lanes{} < Lanes{});  // what a comparison of Lanes gives
constexpr int kLanes = 4;
inline Lanes lane_sqrt(Lanes v) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l) r[l] = std::sqrt(v[l]);
  return r;
}
inline double lane_sqrt(double v) { return std::sqrt(v); }
inline Lanes lane_nearbyint(Lanes v) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l) r[l] = std::nearbyint(v[l]);
  return r;
}
inline double lane_nearbyint(double v) { return std::nearbyint(v); }
inline Lanes lane_select(LaneMask m, Lanes a, Lanes b) {  // m ? a : b, lane by lane
  return (Lanes)(((LaneMask)a & m) | ((LaneMask)b & ~m));
}
inline Lanes lane_abs(Lanes v) {
  constexpr long long kMagnitude = 0x7fffffffffffffffLL;  // every bit but the sign
  return (Lanes)((LaneMask)v & LaneMask{kMagnitude, kMagnitude, kMagnitude, kMagnitude});
}
inline double lane_abs(double v) { return std::abs(v); }
inline Lanes lane_max(Lanes a, Lanes b) { return lane_select(a < b, b, a); }  // std::max's (a < b) ? b : a
inline double lane_max(double a, double b) { return std::max(a, b); }
inline LaneMask lane_not(LaneMask m) { return ~m; }
inline bool lane_not(bool m) { return !m; }
// Lane l of a mask as a bool (a bool is its own only lane).
inline bool lane_of(LaneMask m, int l) { return m[l] != 0; }
inline bool lane_of(bool m, int) { return m; }
inline void set_lane(Lanes& v, int l, double x) { v[l] = x; }
inline void set_lane(double& v, int, double x) { v = x; }
// A 4x4 transpose: lane l of out[k] is lane k of in[l] (eight shuffles).
inline void transpose(const Lanes in[4], Lanes out[4]) {
  const Lanes even01 = __builtin_shufflevector(in[0], in[1], 0, 4, 2, 6);
  const Lanes odd01 = __builtin_shufflevector(in[0], in[1], 1, 5, 3, 7);
  const Lanes even23 = __builtin_shufflevector(in[2], in[3], 0, 4, 2, 6);
  const Lanes odd23 = __builtin_shufflevector(in[2], in[3], 1, 5, 3, 7);
  out[0] = __builtin_shufflevector(even01, even23, 0, 1, 4, 5), out[1] = __builtin_shufflevector(odd01, odd23, 0, 1, 4, 5);
  out[2] = __builtin_shufflevector(even01, even23, 2, 3, 6, 7), out[3] = __builtin_shufflevector(odd01, odd23, 2, 3, 6, 7);
}
// Four Quads as four Lanes: lane l of c[k] is q_l's component k. One 32-byte load a Quad and a
// transpose, where building the four Lanes a lane at a time takes sixteen loads and as many
// inserts (the batch loop's positions and orientations, two ends a bond).
inline void quads_to_lanes(const Quad& q0, const Quad& q1, const Quad& q2, const Quad& q3, Lanes c[4]) {
  Lanes rows[4];
  std::memcpy(&rows[0], q0.v, sizeof rows[0]), std::memcpy(&rows[1], q1.v, sizeof rows[1]);
  std::memcpy(&rows[2], q2.v, sizeof rows[2]), std::memcpy(&rows[3], q3.v, sizeof rows[3]);
  transpose(rows, c);
}
// The inverse, into four runs of four doubles anywhere (the per-bond load records): run l gets
// lane l of c[0..3]. Four 32-byte stores where storing lane by lane takes sixteen.
inline void lanes_to_runs(const Lanes c[4], void* to0, void* to1, void* to2, void* to3) {
  Lanes rows[4];
  transpose(c, rows);
  std::memcpy(to0, &rows[0], sizeof rows[0]), std::memcpy(to1, &rows[1], sizeof rows[1]);
  std::memcpy(to2, &rows[2], sizeof rows[2]), std::memcpy(to3, &rows[3], sizeof rows[3]);
}

inline V3 get3(const std::vector<double>* a, std::size_t r) { return {a[0][r], a[1][r], a[2][r]}; }
// |g| > limit, without the square root where |g|^2 is clearly below limit^2 (2 % margin,
// far above rounding): the same decision, as sqrt is monotone.
inline bool exceeds(V3 g, double limit) { return dot(g, g) > 0.98 * limit * limit && norm(g) > limit; }
inline bool same(V3 a, V3 b) { return (a.x == b.x) & (a.y == b.y) & (a.z == b.z); }  // no branch
inline void put3(std::vector<double>* a, std::size_t r, V3 v) { a[0][r] = v.x, a[1][r] = v.y, a[2][r] = v.z; }
inline void put_load(double* to, V3 v) { to[0] = v.x, to[1] = v.y, to[2] = v.z; }

}  // namespace

struct BeamBonds::Ends {
  V3 n;            // bond axis, i to j
  double length;   // present centre distance [m]
  V3 ei, ej;       // the ends' tangents, world frame
  V3 ti, tj;       // the ends' twist references, world frame
  V3 qi, qj;       // vector parts of the spheres' orientations
  double wi, wj;   // scalar parts
};

// Inlined: called once per bond per step, and its result is better kept in registers.
[[gnu::always_inline]] inline BeamBonds::Ends BeamBonds::ends(const Particles& p, const PeriodicY& periodic, std::uint32_t i,
                                std::uint32_t j, std::size_t r) const {
  Ends e;
  const V3 d{p.x[j] - p.x[i], periodic.image(p.y[j] - p.y[i]), p.z[j] - p.z[i]};
  e.length = norm(d);
  e.n = (1.0 / e.length) * d;
  const double *const oi = orientation_[i].v, *const oj = orientation_[j].v;
  e.wi = oi[0], e.qi = {oi[1], oi[2], oi[3]};
  e.wj = oj[0], e.qj = {oj[1], oj[2], oj[3]};
  e.ei = rotate(e.wi, e.qi, get3(ei_, r));
  e.ej = rotate(e.wj, e.qj, get3(ej_, r));
  e.ti = rotate(e.wi, e.qi, get3(ti_, r));
  e.tj = rotate(e.wj, e.qj, get3(tj_, r));
  return e;
}

void BeamBonds::set_up(const Particles& p, const Rods& rods, const RodLawCoefficients& law, const PeriodicY& periodic) {
  on_ = true;
  const std::size_t n = p.size(), m = rods.size();
  orientation_.assign(n, Quad{{1.0, 0.0, 0.0, 0.0}});
  for (auto* v : {&bend_, &twist_, &moment_yield_, &twist_yield_, &radius_}) v->assign(m, 0.0);
  for (int a = 0; a < 3; ++a) {
    for (auto* v : {&n0_[a], &t0_[a], &ei_[a], &ej_[a], &ti_[a], &tj_[a]}) v->assign(m, 0.0);
  }
  alive_.assign(m, 1);
  pristine_.assign(m, 1);
  loads_.assign(m, BondLoad{});
  load_kind_.assign(m, 0);
  const double e = law.modulus, g = e / (2.0 * (1.0 + kBeamPoissonRatio));
  const double sigma_y = law.yield_stress, tau_y = sigma_y / std::sqrt(3.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods.second[r];
      const double rb = 0.5 * (p.radius[i] + p.radius[j]), inv_l0 = rods.inv_rest_length[r];
      const double second_moment = 0.25 * std::numbers::pi * rb * rb * rb * rb;
      radius_[r] = rb;
      bend_[r] = 2.0 * e * second_moment * inv_l0;
      twist_[r] = g * 2.0 * second_moment * inv_l0;
      // The section's limit loads (the plastic hinge of structural analysis): bending
      // sigma_y Z_p, Z_p = 4 r^3 / 3 for a solid circle; twist tau_y 2 pi r^3 / 3.
      moment_yield_[r] = sigma_y * 4.0 / 3.0 * rb * rb * rb;
      twist_yield_[r] = tau_y * 2.0 / 3.0 * std::numbers::pi * rb * rb * rb;
      const V3 d{p.x[j] - p.x[i], periodic.image(p.y[j] - p.y[i]), p.z[j] - p.z[i]};
      const V3 axis = (1.0 / norm(d)) * d;
      // A twist reference across the axis: the unit axis least aligned with it, made normal.
      V3 pick{1, 0, 0};
      if (std::abs(axis.y) <= std::abs(axis.x) && std::abs(axis.y) <= std::abs(axis.z)) pick = {0, 1, 0};
      if (std::abs(axis.z) < std::abs(axis.x) && std::abs(axis.z) < std::abs(axis.y)) pick = {0, 0, 1};
      const V3 across = pick - dot(pick, axis) * axis;
      const V3 t = (1.0 / norm(across)) * across;
      put3(n0_, r, axis), put3(t0_, r, t);
      put3(ei_, r, axis), put3(ej_, r, -1.0 * axis);
      put3(ti_, r, t), put3(tj_, r, t);
    }
  }
}

void BeamBonds::add_stiffness_bounds(const Particles& p, const Rods& rods, const PeriodicY& periodic,
                                     std::vector<double>& row, std::vector<double>& rotational,
                                     std::vector<double>& coupling) const {
  // The element's stiffness in each bending plane, for (w_i, theta_i, w_j, theta_j):
  // E I / L^3 [[12, 6L, -12, 6L], [6L, 4L^2, -6L, 2L^2], ...]: a translational block 12 E I /
  // L^3 across the axis, rotational blocks 4 E I / L (own) and 2 E I / L (other end) across the
  // axis and G J / L along it (both ends), and translation-rotation blocks 6 E I / L^2.
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods.second[r];
      const V3 d{p.x[j] - p.x[i], periodic.image(p.y[j] - p.y[i]), p.z[j] - p.z[i]};
      const double l = norm(d);
      const double u[3] = {d.x / l, d.y / l, d.z / l};
      const double l0 = 1.0 / rods.inv_rest_length[r];
      const double ei = 0.5 * bend_[r] * l0;  // E I
      double across = 0, along = 0;  // largest row sums of |I - n n^T| and |n n^T|
      for (int a = 0; a < 3; ++a) {
        double sa = 0, pa = 0;
        for (int b = 0; b < 3; ++b) {
          sa += std::abs((a == b ? 1.0 : 0.0) - u[a] * u[b]);
          pa += std::abs(u[a] * u[b]);
        }
        across = std::max(across, sa), along = std::max(along, pa);
        const double k = 12.0 * ei / (l0 * l0 * l0) * sa;
        row[3 * i + a] += k, row[3 * j + a] += k;
      }
      const double rot = 6.0 * ei / l0 * across + 2.0 * twist_[r] * along;
      rotational[i] += rot, rotational[j] += rot;
      const double c = 12.0 * ei / (l0 * l0) * across;
      coupling[i] += c, coupling[j] += c;
    }
  }
}

// AVX-512 (x86-64-v4) and AVX2 clones beside the baseline one, picked at load time, of the
// turns and of the bonds' compute. The four bonds' Lanes are one AVX2 register each in the first two and two SSE2 halves in the
// baseline; the x86-64-v4 clone has AVX512VL, so those registers are 32 rather than 16, and the
// loop's many live vectors spill less (compute's time against the rod kernel's 3.7 against 4.2
// on the beam block, perf, stop 29; "avx512f" alone gives no 256-bit instruction the upper
// sixteen). No FMA contraction in any clone (-ffp-contract=off), so all round alike: the four
// quick presets give the same 17 digits with each.
// GCC only: clang 14 emits a multiversioned function's dispatcher only in the translation
// units that call it, so the call in simulation_passes.cc would not link (the TSan and fuzz
// builds use clang); there the baseline pass is built alone.
#if defined(__GNUC__) && !defined(__clang__)
#define DEMCAL_BEAM_PASS_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define DEMCAL_BEAM_PASS_CLONES
#endif

namespace {

// One sphere's turn, q <- dq (x) q, dq = (cos(a / 2), sin(a / 2) phi / a), a = |phi|, phi its
// angular velocity times dt, then renormalised. T: double for one sphere, Lanes for four side
// by side (the same operations in the same order, so the same bits). The four spheres' square
// roots and divisions overlap in the lanes, and their sines and cosines are four independent
// calls instead of one chain a sphere (the pass was 14 % of a paper Charpy step with sincos,
// perf). Where a = 0 the sphere keeps its orientation (the caller's select).
template <class T>
[[gnu::always_inline]] inline void turn(Vec3<T> phi, T angle, T cosine, T sine, T& w, Vec3<T>& q) {
  const T c = cosine, s = sine / angle;
  const Vec3<T> dq = s * phi;
  T nw = c * w - dot(dq, q);
  Vec3<T> nq = w * dq + c * q + cross(dq, q);
  const T inv = 1.0 / lane_sqrt(nw * nw + dot(nq, nq));
  w = nw * inv, q = inv * nq;
}

}  // namespace

DEMCAL_BEAM_PASS_CLONES void BeamBonds::turn_orientations(const Particles& p, double dt, std::uint32_t a,
                                                          std::uint32_t b) {
  std::uint32_t i = a;
  for (; i + kLanes <= b; i += kLanes) {
    Lanes wx, wy, wz;
    std::memcpy(&wx, p.wx.data() + i, sizeof wx), std::memcpy(&wy, p.wy.data() + i, sizeof wy);
    std::memcpy(&wz, p.wz.data() + i, sizeof wz);
    const Vec3<Lanes> phi{wx * dt, wy * dt, wz * dt};
    const Lanes angle = lane_sqrt(dot(phi, phi));
    const LaneMask turns = angle != 0.0;
    Lanes cosine{}, sine{};
    for (int l = 0; l < kLanes; ++l) {
      const double half = 0.5 * angle[l];
      cosine[l] = std::cos(half), sine[l] = std::sin(half);
    }
    Quad* const o = orientation_.data() + i;
    Lanes c[4];
    quads_to_lanes(o[0], o[1], o[2], o[3], c);
    Lanes w = c[0];
    Vec3<Lanes> q{c[1], c[2], c[3]};
    turn(phi, angle, cosine, sine, w, q);
    const Lanes out[4] = {lane_select(turns, w, c[0]), lane_select(turns, q.x, c[1]), lane_select(turns, q.y, c[2]),
                          lane_select(turns, q.z, c[3])};
    lanes_to_runs(out, o[0].v, o[1].v, o[2].v, o[3].v);
  }
  for (; i < b; ++i) {
    const V3 phi{p.wx[i] * dt, p.wy[i] * dt, p.wz[i] * dt};
    const double angle = norm(phi);
    if (angle == 0) continue;
    double* const o = orientation_[i].v;
    double w = o[0];
    V3 q{o[1], o[2], o[3]};
    turn(phi, angle, std::cos(0.5 * angle), std::sin(0.5 * angle), w, q);
    o[0] = w, o[1] = q.x, o[2] = q.y, o[3] = q.z;
  }
}

namespace {

// The bond's elastic energy from its ends' rotations relative to the chord and its twist.
inline double beam_energy(double bend, double twist, V3 theta_i, V3 theta_j, double s) {
  return bend * (dot(theta_i, theta_i) + dot(theta_i, theta_j) + dot(theta_j, theta_j)) + 0.5 * twist * s * s;
}

// The bond's loads, the exact gradients of U (beam_bonds.h), from its world vectors, the
// bending gradients g = dU/dtheta, the twist moment k_t s and the length: the force on i (-f
// on j) and the torques on both ends. One definition for the batch loop and the full path,
// so both give the same bits.
template <class T>
struct BeamLoads {
  Vec3<T> f, torque_i, torque_j;
};
template <class T>
[[gnu::always_inline]] inline BeamLoads<T> beam_loads(Vec3<T> nn, Vec3<T> ei, Vec3<T> ej, Vec3<T> ti, Vec3<T> tj,
                                                      Vec3<T> gi, Vec3<T> gj, T ts, T length) {
  BeamLoads<T> l;
  // (b - a) for -(a - b): the same bits (rounding to nearest is symmetric), a multiply fewer.
  l.torque_i = (dot(gi, ei) * nn - dot(nn, ei) * gi) - ts * (dot(nn, ti) * tj - dot(ti, tj) * nn);
  l.torque_j = (dot(ej, nn) * gj - dot(gj, ej) * nn) - ts * (dot(ti, tj) * nn - dot(nn, tj) * ti);
  const Vec3<T> du_dn = cross(ei, gi) + cross(gj, ej) + ts * cross(ti, tj);
  l.f = (1.0 / length) * (du_dn - dot(du_dn, nn) * nn);
  return l;
}

// A bond's loads from its world vectors (axis nn, length; the ends' tangents and twist
// references ei, ej, ti, tj as they are, and n0_i, n0_j, t0_i, t0_j as they were at the
// start: the original n0, -n0, t0, t0 turned with the spheres), and whether it is quiet by its
// state: below its yield loads and clear of max_strain (that it is intact is the caller's
// test). The same operations, in the same order, as the full path (compute()'s bond()) on such
// a bond, so the same bits. T: double or Lanes; M: bool or LaneMask.
template <class T, class M>
[[gnu::always_inline]] inline M quiet_bond(Vec3<T> nn, T length, Vec3<T> ei, Vec3<T> ej, Vec3<T> ti, Vec3<T> tj,
                                           Vec3<T> n0_i, Vec3<T> n0_j, Vec3<T> t0_i, Vec3<T> t0_j, T c, T kt, T my,
                                           T twist_yield, T inv_l0, T radius, double clear_strain,
                                           BeamLoads<T>& loads) {
  // bond(): no return, the failure check from the original vectors
  const Vec3<T> theta_i = cross(nn, ei), theta_j = cross(ej, nn);
  const T s = dot(nn, cross(ti, tj));
  const Vec3<T> gi = c * (2.0 * theta_i + theta_j), gj = c * (2.0 * theta_j + theta_i);
  // Clear of max_strain: the full path's test (eps_f + |eps_f| + gamma) / 2 < clear_strain,
  // that is max(eps_f, 0) + gamma / 2 < clear_strain (the bound on eps_1 there), with eps_f =
  // eps_axial + a sqrt(K), a = 2 r_b / L0, K the larger |2 total_end + total_other|^2 (the
  // rotations from the original vectors), decided here without the square root and with
  // margins: room = clear_strain - gamma / 2 - eps_axial above a hundredth of clear_strain,
  // a^2 K below 0.98 room^2 (so the bound stays a ten-thousandth of clear_strain below it, far
  // above rounding), gamma / 2 below 0.99 clear_strain. Stricter than the full path's test, so
  // a bond quiet here is quiet there too
  // (BeamBonds.BondsTurnedSideBySideEachBreakWhereTheirExtremeFibreReachesMaxStrain); the few
  // within a percent of the limit take the full path, which gives the same loads (the same
  // operations) and decides the break. The square root it saves was the batch loop's longest
  // wait (perf, paper Charpy: 11 % of the pass's samples on the instruction after it).
  const Vec3<T> total_i = cross(nn, n0_i), total_j = cross(n0_j, nn);
  const Vec3<T> ki = 2.0 * total_i + total_j, kj = 2.0 * total_j + total_i;
  const T bend_squared = lane_max(dot(ki, ki), dot(kj, kj));
  const T strain = length * inv_l0 - 1.0;
  const T half_shear = 0.5 * (lane_abs(dot(nn, cross(t0_i, t0_j))) * radius * inv_l0);
  // clear_strain is -inf without max_strain: then room is too, and nothing is clear of it.
  const T room = clear_strain - half_shear - strain;
  const T reach = 2.0 * radius * inv_l0;
  const M quiet = lane_not(dot(gi, gi) > 0.98 * my * my) & lane_not(dot(gj, gj) > 0.98 * my * my) &
                  lane_not(kt * lane_abs(s) > twist_yield) & (room > 0.01 * clear_strain) &
                  (reach * reach * bend_squared < 0.98 * (room * room)) & (half_shear < 0.99 * clear_strain);
  const T ts = kt * s;
  loads = beam_loads(nn, ei, ej, ti, tj, gi, gj, ts, length);
  return quiet;
}

// A pristine bond (its vectors in the spheres still n0, -n0, t0, t0, so they are not read)
// from its spheres' centres' difference d (i to j, periodic image taken) and orientations:
// quiet_bond() with the present vectors the original ones. Most bonds in a step.
template <class T, class M>
[[gnu::always_inline]] inline M pristine_bond(Vec3<T> d, Vec3<T> n0, Vec3<T> t0, T wi, Vec3<T> qi, T wj,
                                              Vec3<T> qj, T c, T kt, T my, T twist_yield, T inv_l0, T radius,
                                              double clear_strain, BeamLoads<T>& loads) {
  // ends()
  const T length = lane_sqrt(dot(d, d));
  const Vec3<T> nn = (1.0 / length) * d;
  const Vec3<T> ei = rotate(wi, qi, n0), ej = rotate(wj, qj, -1.0 * n0);
  const Vec3<T> ti = rotate(wi, qi, t0), tj = rotate(wj, qj, t0);
  return quiet_bond<T, M>(nn, length, ei, ej, ti, tj, ei, ej, ti, tj, c, kt, my, twist_yield, inv_l0, radius,
                          clear_strain, loads);
}

// A bond that has turned plastically before (its vectors in the spheres ei_body, ej_body,
// ti_body, tj_body no longer the original ones): both sets rotated into the world, as ends()
// and the full path's failure check rotate them (the original ones always, where the full
// path takes an end's present vector in their place while it still is the original: the same
// bits). After its first return a bond unloads and reloads elastically in most steps
// (instrumented paper Charpy point: 5 % of its bond-steps took the full path, 97 % of them
// such bonds), and then gets its loads here, four at a time, instead of in the full path.
template <class T, class M>
[[gnu::always_inline]] inline M turned_bond(Vec3<T> d, Vec3<T> n0, Vec3<T> t0, Vec3<T> ei_body, Vec3<T> ej_body,
                                            Vec3<T> ti_body, Vec3<T> tj_body, T wi, Vec3<T> qi, T wj, Vec3<T> qj,
                                            T c, T kt, T my, T twist_yield, T inv_l0, T radius,
                                            double clear_strain, BeamLoads<T>& loads) {
  const T length = lane_sqrt(dot(d, d));
  const Vec3<T> nn = (1.0 / length) * d;
  const Vec3<T> ei = rotate(wi, qi, ei_body), ej = rotate(wj, qj, ej_body);
  const Vec3<T> ti = rotate(wi, qi, ti_body), tj = rotate(wj, qj, tj_body);
  const Vec3<T> n0_i = rotate(wi, qi, n0), n0_j = rotate(wj, qj, -1.0 * n0);
  const Vec3<T> t0_i = rotate(wi, qi, t0), t0_j = rotate(wj, qj, t0);
  return quiet_bond<T, M>(nn, length, ei, ej, ti, tj, n0_i, n0_j, t0_i, t0_j, c, kt, my, twist_yield, inv_l0,
                          radius, clear_strain, loads);
}

}  // namespace

DEMCAL_BEAM_PASS_CLONES BeamPassSums BeamBonds::compute(const Particles& p, const Quad* positions, Rods& rods,
                                                         const Quad* g,
                                                         const RodLawCoefficients& law, const PeriodicY& periodic,
                                                         double dt, double taylor_quinney_half,
                                                         double bonded_hertz_modulus, std::uint32_t row_a,
                                                         std::uint32_t row_b) {
  // The batch loop stores a record's force and torques as nine consecutive doubles.
  static_assert(offsetof(BondLoad, f) == 0 && offsetof(BondLoad, torque_j) == 3 * sizeof(double) &&
                offsetof(BondLoad, torque_i) == 6 * sizeof(double));
  BeamPassSums sums;
  // Below this bound on eps_1 a bond cannot break (0.1 % margin for the bound's rounding).
  const double clear_strain = law.max_strain > 0 ? 0.999 * law.max_strain : -std::numeric_limits<double>::infinity();
  // One bond, whatever its state: plastic returns, breaks, then its loads into loads_[r].
  const auto bond = [&](std::uint32_t i, std::uint32_t j, std::uint32_t r) {
    {
      std::uint8_t kind = 0;
      Ends e = ends(p, periodic, i, j, r);
      const V3 nn = e.n;
      const double c = bend_[r], kt = twist_[r];
      V3 theta_i = cross(nn, e.ei), theta_j = cross(e.ej, nn);
      double s = dot(nn, cross(e.ti, e.tj));
      // The failure check below rotates the original tangents and twist references n0, -n0,
      // t0, t0 into the world; an end that has never turned plastically still holds them in
      // its sphere, so their rotations are those ends() just made (the same operations on the
      // same numbers), taken before a return below replaces them.
      const V3 n0 = get3(n0_, r), t0 = get3(t0_, r);
      const V3 ei_body = get3(ei_, r), ej_body = get3(ej_, r), ti_body = get3(ti_, r), tj_body = get3(tj_, r);
      const V3 n0_i = same(ei_body, n0) ? e.ei : rotate(e.wi, e.qi, n0);
      const V3 n0_j = same(ej_body, -1.0 * n0) ? e.ej : rotate(e.wj, e.qj, -1.0 * n0);
      const V3 t0_i = same(ti_body, t0) ? e.ti : rotate(e.wi, e.qi, t0);
      const V3 t0_j = same(tj_body, t0) ? e.tj : rotate(e.wj, e.qj, t0);
      // Broken by the rod pass in this step (eq. 5 in tension): the beam part goes with it.
      const bool broken_by_rod = rods.broken[r] != 0;
      double work = 0;  // the yield load times the plastic increment, as along the path (rod_law.h)
      if (!broken_by_rod) {
        // Perfectly plastic bending: an end over the yield moment turns its tangent towards
        // the chord (in its sphere) until its moment is the limit moment; the other end's then follows.
        const double my = moment_yield_[r];
        bool returned = false;
        const V3 gi = c * (2.0 * theta_i + theta_j);
        if (exceeds(gi, my)) {
          const double m = norm(gi);
          const V3 before = theta_i;
          theta_i = 0.5 * ((my / (m * c)) * gi - theta_j);
          work += my * norm(before - theta_i);
          e.ei = std::sqrt(std::max(0.0, 1.0 - dot(theta_i, theta_i))) * nn + cross(theta_i, nn);
          put3(ei_, r, rotate(e.wi, e.qi, e.ei, true));
          pristine_[r] = 0;
          returned = true;
        }
        const V3 gj = c * (2.0 * theta_j + theta_i);
        if (exceeds(gj, my)) {
          const double m = norm(gj);
          const V3 before = theta_j;
          theta_j = 0.5 * ((my / (m * c)) * gj - theta_i);
          work += my * norm(before - theta_j);
          e.ej = -std::sqrt(std::max(0.0, 1.0 - dot(theta_j, theta_j))) * nn + cross(nn, theta_j);
          put3(ej_, r, rotate(e.wj, e.qj, e.ej, true));
          pristine_[r] = 0;
          returned = true;
        }
        // Perfectly plastic twist: i's reference turns about the axis until |k_t s| = T_y.
        if (kt * std::abs(s) > twist_yield_[r]) {
          const double target = std::copysign(twist_yield_[r] / kt, s);
          const double alpha = std::asin(std::clamp(s, -1.0, 1.0)) - std::asin(target);
          work += twist_yield_[r] * std::abs(alpha);
          const double ca = std::cos(alpha), sa = std::sin(alpha);
          e.ti = ca * e.ti + sa * cross(nn, e.ti) + ((1.0 - ca) * dot(nn, e.ti)) * nn;
          put3(ti_, r, rotate(e.wi, e.qi, e.ti, true));
          pristine_[r] = 0;
          s = dot(nn, cross(e.ti, e.tj));
          returned = true;
        }
        if (returned) {
          sums.plastic += work;
          rods.plastic_work[r] += work;  // the bond's record holds both parts' plastic work
          const double q = taylor_quinney_half * work;
          sums.heat += 2.0 * q;
          loads_[r].heat = q;  // to each end
          kind |= kLoadHeat;
        }
      }
      // Eq. (5) at the extreme fibre, from the original tangents and twist references.
      const V3 total_i = cross(nn, n0_i), total_j = cross(n0_j, nn);
      const double inv_l0 = rods.inv_rest_length[r];
      // max(|a|, |b|) as sqrt(max(a.a, b.b)): a correctly rounded sqrt is monotone, so the same bits.
      const V3 ki = 2.0 * total_i + total_j, kj = 2.0 * total_j + total_i;
      const double curvature = 2.0 * inv_l0 * std::sqrt(std::max(dot(ki, ki), dot(kj, kj)));
      const double s_total = dot(nn, cross(t0_i, t0_j));
      const double strain = e.length * inv_l0 - 1.0;
      const double fibre = strain + radius_[r] * curvature;
      const double shear = std::abs(s_total) * radius_[r] * inv_l0;
      // eps_1 <= (eps_f + |eps_f| + gamma) / 2; well below max_strain (rounding included) the
      // square root cannot decide the break and is not taken.
      const bool over_strain = !(0.5 * fibre + 0.5 * std::abs(fibre) + 0.5 * shear < clear_strain) &&
                               0.5 * fibre + std::sqrt(0.25 * fibre * fibre + 0.25 * shear * shear) >= law.max_strain;
      // Loads: the exact gradients of U (beam_bonds.h).
      const V3 gi = c * (2.0 * theta_i + theta_j), gj = c * (2.0 * theta_j + theta_i);
      const double ts = kt * s;
      const auto [f, torque_i, torque_j] = beam_loads(nn, e.ei, e.ej, e.ti, e.tj, gi, gj, ts, e.length);
      // A broken pair meets the Hertz law of unbonded spheres: handed over at an overlap it
      // would get elastic energy from nowhere, unless that law acts on it already (bonded
      // Hertz). So without bonded Hertz a bond bent while crushed waits until it opens.
      const double overlap = p.radius[i] + p.radius[j] - e.length;
      const bool breaks = !broken_by_rod && over_strain && (overlap <= 0 || bonded_hertz_modulus > 0);
      if (broken_by_rod || breaks) {
        // No load this step, as the rod pass applies none to a rod it breaks. The axial force
        // left out: the one the rod pass would have applied (broken by it), or the one it
        // applied, taken back here less its bonded Hertz push, which goes on as the pair's
        // contact (broken here).
        V3 axial{};  // on i
        if (broken_by_rod) {
          const double stress = rod_stress(law, strain, rods.plastic_strain[r]).stress;
          const double vn = (p.vx[j] - p.vx[i]) * nn.x + (p.vy[j] - p.vy[i]) * nn.y + (p.vz[j] - p.vz[i]) * nn.z;
          axial = (stress * rods.area[r] + rods.damping[r] * vn) * nn;
        } else {
          axial = V3{g[r].v[0], g[r].v[1], g[r].v[2]};
          if (overlap > 0) axial = axial + bonded_hertz_force(bonded_hertz_modulus, p.radius[i], p.radius[j], overlap) * nn;
          put_load(loads_[r].f, -1.0 * axial);  // taken back from i, given back to j
          kind |= kLoadForce;
        }
        // The bond's energy at the break, less the work its loads would have done in the
        // half kick they are left out of (the velocities are the half step's): the bond goes
        // at the half step, so the book does not carry the first-order error of removing a
        // loaded spring at a step's end (the rod pass books the axial energy of its own).
        const V3 vi{p.vx[i], p.vy[i], p.vz[i]}, vj{p.vx[j], p.vy[j], p.vz[j]};
        const V3 wi{p.wx[i], p.wy[i], p.wz[i]}, wj{p.wx[j], p.wy[j], p.wz[j]};
        const double power = dot(axial + f, vi - vj) + dot(torque_i, wi) + dot(torque_j, wj);
        sums.broken += beam_energy(c, kt, theta_i, theta_j, s) + 0.5 * dt * power;
        if (breaks) {
          sums.broken += rod_elastic_energy_density(law, strain, rods.plastic_strain[r]) * rods.area[r] / inv_l0;
          rods.broken[r] = 1;
          ++sums.broken_count;
        }
        alive_[r] = 0;
        load_kind_[r] = kind;
        return;
      }
      put_load(loads_[r].f, f), put_load(loads_[r].torque_i, torque_i), put_load(loads_[r].torque_j, torque_j);
      load_kind_[r] = kind | kLoadForce | kLoadTorques;
    }
  };
  // Most bonds in a step neither yield nor come near max_strain, and most of them have never
  // turned plastically (their vectors in the spheres are still n0, -n0, t0, t0, so these are
  // read in place of the four per-bond vectors). Their loads come from pristine_bond() on four
  // bonds at once (Lanes): no branch, no store into the particles, no dependence between
  // bonds, so the core overlaps their latencies (square root, division), and the loop body
  // stays small enough for the core's decoded-instruction cache (the auto-vectorised loop it
  // replaces took 43 KB of code and ran a paper Charpy's bonds at 26 ns each;
  // docs/scaling.md). A group of four with a bond that has turned plastically takes
  // turned_bond() instead, which reads the bonds' vectors. The same operations in the same
  // order as in bond(), so the same bits. A bond that fails any of the tests goes through
  // bond(), which decides as before; bonds go through bond() in bond order either way, so the
  // sums add in the same order.
  constexpr std::uint32_t kBatch = 64;
  std::uint32_t owner[kBatch], other[kBatch];  // i and j of the batch's bonds
  const std::uint32_t* const row_start = rods.row_start.data();
  const std::uint32_t* const second = rods.second.data();
  const std::uint8_t* const rod_broken = rods.broken.data();
  const double* const inv_rest_length = rods.inv_rest_length.data();
  const double *const x = p.x.data(), *const y = p.y.data(), *const z = p.z.data();
  const Quad* const orientation = orientation_.data();
  const double *const bend = bend_.data(), *const twist = twist_.data(), *const radius = radius_.data();
  const double *const moment_yield = moment_yield_.data(), *const twist_yield = twist_yield_.data();
  const std::uint8_t* const pristine = pristine_.data();
  const std::uint8_t* const alive = alive_.data();
  std::uint8_t* const kinds = load_kind_.data();
  const double *const n0x = n0_[0].data(), *const n0y = n0_[1].data(), *const n0z = n0_[2].data();
  const double *const t0x = t0_[0].data(), *const t0y = t0_[1].data(), *const t0z = t0_[2].data();
  const double *const eix = ei_[0].data(), *const eiy = ei_[1].data(), *const eiz = ei_[2].data();
  const double *const ejx = ej_[0].data(), *const ejy = ej_[1].data(), *const ejz = ej_[2].data();
  const double *const tix = ti_[0].data(), *const tiy = ti_[1].data(), *const tiz = ti_[2].data();
  const double *const tjx = tj_[0].data(), *const tjy = tj_[1].data(), *const tjz = tj_[2].data();
  BondLoad* const loads = loads_.data();
  const bool periodic_on = periodic.on();
  const double period = periodic.length;
  // The bonds [r, r + width) of the batch, from its k-th: T = Lanes (four) or double (one).
  const auto bond_group = [&](auto lanes, std::uint32_t k, std::uint32_t r) __attribute__((always_inline)) {
    using T = decltype(lanes);
    using M = decltype(T{} < T{});  // bool or LaneMask
    constexpr int width = sizeof(T) / sizeof(double);
    const std::uint32_t *const ii = owner + k, *const jj = other + k;
    const auto at = [ii, jj](const double* a, bool second_end) __attribute__((always_inline)) {
      const std::uint32_t* const idx = second_end ? jj : ii;
      T v;
      for (int l = 0; l < width; ++l) set_lane(v, l, a[idx[l]]);
      return v;
    };
    const auto run = [r](const double* a) __attribute__((always_inline)) {
      T v;
      std::memcpy(&v, a + r, sizeof v);
      return v;
    };
    // Both ends' positions (x, y, z) and orientations (w, x, y, z): from the Quad mirrors,
    // four bonds' ends a transpose each, else one at a time (the same values either way).
    T xi, yi, zi, xj, yj, zj, wi, qix, qiy, qiz, wj, qjx, qjy, qjz;
    if constexpr (width == kLanes) {
      Lanes c[4];
      quads_to_lanes(positions[ii[0]], positions[ii[1]], positions[ii[2]], positions[ii[3]], c);
      xi = c[0], yi = c[1], zi = c[2];
      quads_to_lanes(positions[jj[0]], positions[jj[1]], positions[jj[2]], positions[jj[3]], c);
      xj = c[0], yj = c[1], zj = c[2];
      quads_to_lanes(orientation[ii[0]], orientation[ii[1]], orientation[ii[2]], orientation[ii[3]], c);
      wi = c[0], qix = c[1], qiy = c[2], qiz = c[3];
      quads_to_lanes(orientation[jj[0]], orientation[jj[1]], orientation[jj[2]], orientation[jj[3]], c);
      wj = c[0], qjx = c[1], qjy = c[2], qjz = c[3];
    } else {
      xi = at(x, false), yi = at(y, false), zi = at(z, false);
      xj = at(x, true), yj = at(y, true), zj = at(z, true);
      const double *const oi = orientation[ii[0]].v, *const oj = orientation[jj[0]].v;
      wi = oi[0], qix = oi[1], qiy = oi[2], qiz = oi[3];
      wj = oj[0], qjx = oj[1], qjy = oj[2], qjz = oj[3];
    }
    T dy = yj - yi;  // PeriodicY::image
    if (periodic_on) dy = dy - period * lane_nearbyint(dy / period);
    const Vec3<T> d{xj - xi, dy, zj - zi};
    BeamLoads<T> l;
    bool all_pristine;
    if constexpr (width == kLanes) {
      std::uint32_t p4;
      std::memcpy(&p4, pristine + r, 4);
      all_pristine = p4 == 0x01010101u;
    } else {
      all_pristine = pristine[r] != 0;
    }
    M state_quiet;
    if (all_pristine) [[likely]] {
      state_quiet = pristine_bond<T, M>(d, {run(n0x), run(n0y), run(n0z)}, {run(t0x), run(t0y), run(t0z)}, wi,
                                        {qix, qiy, qiz}, wj, {qjx, qjy, qjz}, run(bend), run(twist),
                                        run(moment_yield), run(twist_yield), run(inv_rest_length), run(radius),
                                        clear_strain, l);
    } else {
      state_quiet = turned_bond<T, M>(d, {run(n0x), run(n0y), run(n0z)}, {run(t0x), run(t0y), run(t0z)},
                                      {run(eix), run(eiy), run(eiz)}, {run(ejx), run(ejy), run(ejz)},
                                      {run(tix), run(tiy), run(tiz)}, {run(tjx), run(tjy), run(tjz)}, wi,
                                      {qix, qiy, qiz}, wj, {qjx, qjy, qjz}, run(bend), run(twist),
                                      run(moment_yield), run(twist_yield), run(inv_rest_length), run(radius),
                                      clear_strain, l);
    }
    // BondLoad's order: the force, the second end's torque, the first end's. Stored for every
    // lane: those of a bond that bond() then takes are written again as far as its kind says,
    // and the rest are not read (gather() reads what the kind says).
    if constexpr (width == kLanes) {
      // A record's first eight doubles in two runs of four, its ninth alone.
      char* const to[kLanes] = {reinterpret_cast<char*>(loads + r), reinterpret_cast<char*>(loads + r + 1),
                                reinterpret_cast<char*>(loads + r + 2), reinterpret_cast<char*>(loads + r + 3)};
      const Lanes head[4] = {l.f.x, l.f.y, l.f.z, l.torque_j.x};
      const Lanes middle[4] = {l.torque_j.y, l.torque_j.z, l.torque_i.x, l.torque_i.y};
      constexpr std::size_t kMiddle = 4 * sizeof(double);
      lanes_to_runs(head, to[0], to[1], to[2], to[3]);
      lanes_to_runs(middle, to[0] + kMiddle, to[1] + kMiddle, to[2] + kMiddle, to[3] + kMiddle);
      for (int lane = 0; lane < kLanes; ++lane) loads[r + static_cast<std::uint32_t>(lane)].torque_i[2] = l.torque_i.z[lane];
    } else {
      const double out[9] = {l.f.x, l.f.y, l.f.z, l.torque_j.x, l.torque_j.y, l.torque_j.z,
                             l.torque_i.x, l.torque_i.y, l.torque_i.z};
      std::memcpy(loads + r, out, sizeof out);
    }
    // Most groups: all four bonds intact and quiet, their kinds in one store (2 % of the beam
    // block's step against the lane-by-lane test below, six alternating rounds).
    if constexpr (width == kLanes) {
      std::uint32_t a4, b4;
      std::memcpy(&a4, alive + r, 4), std::memcpy(&b4, rod_broken + r, 4);
      constexpr std::uint32_t kOnes = 0x01010101u;
      const bool all_quiet = lane_of(state_quiet, 0) && lane_of(state_quiet, 1) && lane_of(state_quiet, 2) &&
                             lane_of(state_quiet, 3);
      if (a4 == kOnes && b4 == 0 && all_quiet) {
        constexpr std::uint32_t kKinds = kOnes * (kLoadForce | kLoadTorques);
        std::memcpy(kinds + r, &kKinds, 4);
        return;
      }
    }
    for (int lane = 0; lane < width; ++lane) {
      const std::uint32_t q = r + static_cast<std::uint32_t>(lane);
      if (!alive[q]) {
        kinds[q] = 0;
      } else if (lane_of(state_quiet, lane) && rod_broken[q] == 0) {
        kinds[q] = kLoadForce | kLoadTorques;
      } else {
        bond(ii[lane], jj[lane], q);
      }
    }
  };
  std::uint32_t row = row_a;
  for (std::uint32_t r0 = row_start[row_a]; r0 < row_start[row_b]; r0 += kBatch) {
    const std::uint32_t count = std::min(kBatch, row_start[row_b] - r0);
    for (std::uint32_t k = 0; k < count; ++k) {
      while (r0 + k >= row_start[row + 1]) ++row;
      owner[k] = row, other[k] = second[r0 + k];
    }
    std::uint32_t k = 0;
    for (; k + kLanes <= count; k += kLanes) bond_group(Lanes{}, k, r0 + k);
    for (; k < count; ++k) bond_group(0.0, k, r0 + k);
  }
  return sums;
}

DEMCAL_BEAM_PASS_CLONES void BeamBonds::gather(Particles& p, const Rods& rods, const std::uint32_t* incoming_start,
                                               const std::uint32_t* incoming_rod, double* pending_heat, std::uint32_t a,
                                               std::uint32_t b) const {
  // A serial pass over the bonds in bond order would reach particle i first through the
  // bonds whose second end it is (their first ends are lower, so their rows come first),
  // then through its own row: the same additions in the same order here. The force and the
  // torque are each one four-double vector (the fourth lane unused): a record's force, second
  // end's torque and first end's torque each start a run of four doubles (BondLoad), so a bond
  // end adds with two loads and two additions where the three components took six of each
  // (the gather was 15 % of the beam block's step, perf, stop 35). Lane by lane the same
  // additions, so the same bits; the unused lanes collect the next field's values, which are
  // not read. A row's own records are the first to be read of the pass's (its incoming ones
  // were read as own rows a little earlier, and are in cache): they are fetched 48 records
  // (about eight rows) ahead: without that, the additions of a row's own records held 44 % of
  // the gather's samples, and with it the gather's share of the beam block's step fell from
  // 11.9 % to 9.9 % (perf, stop 35).
  static_assert(offsetof(BondLoad, torque_j) == 3 * sizeof(double) && offsetof(BondLoad, torque_i) == 6 * sizeof(double) &&
                offsetof(BondLoad, heat) == 9 * sizeof(double));
  const BondLoad* const loads = loads_.data();
  const std::uint8_t* const kinds = load_kind_.data();
  const auto run = [](const double* from) __attribute__((always_inline)) {
    Lanes v;
    std::memcpy(&v, from, sizeof v);
    return v;
  };
  constexpr std::uint8_t kForceAndTorques = kLoadForce | kLoadTorques;
  constexpr std::uint32_t kAhead = 48;
  for (std::uint32_t i = a; i < b; ++i) {
    Lanes f{p.fx[i], p.fy[i], p.fz[i], 0.0}, t{p.tx[i], p.ty[i], p.tz[i], 0.0};
    double q = pending_heat[i];
    for (std::uint32_t k = incoming_start[i]; k < incoming_start[i + 1]; ++k) {
      const std::uint32_t r = incoming_rod[k];
      const std::uint8_t kind = kinds[r];
      const BondLoad& l = loads[r];
      if (kind == kForceAndTorques) [[likely]] {
        f -= run(l.f), t += run(l.torque_j);
        continue;
      }
      if (kind & kLoadForce) f -= run(l.f);
      if (kind & kLoadTorques) t += run(l.torque_j);
      if (kind & kLoadHeat) q += l.heat;
    }
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      const std::uint8_t kind = kinds[r];
      const BondLoad& l = loads[r];
      __builtin_prefetch(loads + r + kAhead);
      if (kind == kForceAndTorques) [[likely]] {
        f += run(l.f), t += run(l.torque_i);
        continue;
      }
      if (kind & kLoadForce) f += run(l.f);
      if (kind & kLoadTorques) t += run(l.torque_i);
      if (kind & kLoadHeat) q += l.heat;
    }
    p.fx[i] = f[0], p.fy[i] = f[1], p.fz[i] = f[2];
    p.tx[i] = t[0], p.ty[i] = t[1], p.tz[i] = t[2];
    pending_heat[i] = q;
  }
}

double BeamBonds::elastic_energy(const Particles& p, const Rods& rods, const PeriodicY& periodic) const {
  double u = 0;
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      if (!alive_[r]) continue;
      const Ends e = ends(p, periodic, i, rods.second[r], r);
      u += beam_energy(bend_[r], twist_[r], cross(e.n, e.ei), cross(e.ej, e.n), dot(e.n, cross(e.ti, e.tj)));
    }
  }
  return u;
}

void BeamBonds::save(std::ostream& out) const {
  using checkpoint::put;
  put(out, static_cast<std::uint8_t>(on_));
  if (!on_) return;
  // The orientations as four arrays (w, x, y, z), as checkpoints have always held them.
  std::vector<double> component(orientation_.size());
  for (int c = 0; c < 4; ++c) {
    for (std::size_t i = 0; i < orientation_.size(); ++i) component[i] = orientation_[i].v[c];
    put(out, component);
  }
  for (const auto* v : {&bend_, &twist_, &moment_yield_, &twist_yield_, &radius_}) put(out, *v);
  for (int a = 0; a < 3; ++a) {
    for (const auto* v : {&n0_[a], &t0_[a], &ei_[a], &ej_[a], &ti_[a], &tj_[a]}) put(out, *v);
  }
  put(out, alive_);
}

bool BeamBonds::load(std::istream& in, std::size_t particles, std::size_t rods) {
  using checkpoint::get;
  std::uint8_t was_on = 0;
  if (!get(in, was_on)) return false;
  on_ = was_on != 0;
  if (!on_) return true;
  bool ok = true;
  orientation_.assign(particles, Quad{});
  std::vector<double> component;
  for (int c = 0; ok && c < 4; ++c) {
    ok = get(in, component) && component.size() == particles;
    for (std::size_t i = 0; ok && i < particles; ++i) orientation_[i].v[c] = component[i];
  }
  for (auto* v : {&bend_, &twist_, &moment_yield_, &twist_yield_, &radius_}) ok = ok && get(in, *v) && v->size() == rods;
  for (int a = 0; ok && a < 3; ++a) {
    for (auto* v : {&n0_[a], &t0_[a], &ei_[a], &ej_[a], &ti_[a], &tj_[a]}) ok = ok && get(in, *v) && v->size() == rods;
  }
  ok = ok && get(in, alive_) && alive_.size() == rods;
  if (!ok) return false;
  // Not stored: a bond is pristine while its vectors in the spheres are the original ones.
  pristine_.assign(rods, 0);
  for (std::size_t r = 0; r < rods; ++r) {
    const V3 n0 = get3(n0_, r), t0 = get3(t0_, r);
    pristine_[r] = same(get3(ei_, r), n0) & same(get3(ej_, r), -1.0 * n0) & same(get3(ti_, r), t0) &
                   same(get3(tj_, r), t0);
  }
  loads_.assign(rods, BondLoad{});
  load_kind_.assign(rods, 0);
  return true;
}

}  // namespace demcal::solver
