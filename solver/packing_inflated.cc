#include "solver/packing_inflated.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace demcal::solver {

std::optional<ParameterError> InflatedPackingOptions::validate() const {
  const Eigen::Vector3d ext = upper - lower;
  if (!lower.allFinite() || !upper.allFinite() || !(ext.minCoeff() > 0)) {
    return ParameterError{{"lower", "upper"}, "the packing box must have upper > lower along every axis"};
  }
  if (!(mean_radius > 0)) {
    return ParameterError{{"mean_radius"}, "mean_radius = " + std::to_string(mean_radius) + " m must be > 0"};
  }
  if (!(radius_spread >= 0 && radius_spread <= 0.5)) {
    return ParameterError{{"radius_spread"}, "radius_spread = " + std::to_string(radius_spread) +
                                                 " must lie in [0, 0.5]"};
  }
  if (!(2 * mean_radius * (1 + radius_spread) < ext.minCoeff())) {
    return ParameterError{{"mean_radius", "lower", "upper"},
                          "the largest particle (diameter " + std::to_string(2 * mean_radius * (1 + radius_spread)) +
                              " m) must fit in the box's smallest side " + std::to_string(ext.minCoeff()) + " m"};
  }
  if (count == 0 && !(target_fraction > 0 && target_fraction < 0.74)) {
    return ParameterError{{"target_fraction"}, "target_fraction = " + std::to_string(target_fraction) +
                                                   " must lie in (0, 0.74) when count is 0"};
  }
  if (!(pressure_threshold > 0 && pressure_threshold <= 1e-2)) {
    return ParameterError{{"pressure_threshold"}, "pressure_threshold = " + std::to_string(pressure_threshold) +
                                                      " must lie in (0, 0.01] (a fraction of the repulsion modulus)"};
  }
  return std::nullopt;
}

namespace {

// The growth loop's state in units of the mean radius, stiffness k = 1 and unit masses.
struct Loop {
  std::size_t n = 0;
  Eigen::Vector3d box;  // extents
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, r0;
  double scale = 1;  // current radius = scale * r0
  // cell list
  double cell = 1;
  std::array<int, 3> dims{1, 1, 1};
  std::vector<int> cell_of, cell_start, items;

  void bin(double margin = 0.0) {
    const double r_max = scale * *std::max_element(r0.begin(), r0.end());
    cell = 2 * r_max + margin;
    for (int d = 0; d < 3; ++d) dims[d] = std::max(1, static_cast<int>(box[d] / cell));
    const std::size_t cells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
    cell_start.assign(cells + 1, 0);
    cell_of.resize(n);
    items.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double p[3] = {x[i], y[i], z[i]};
      int c[3];
      for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(p[d] / box[d] * dims[d]), 0, dims[d] - 1);
      cell_of[i] = (c[2] * dims[1] + c[1]) * dims[0] + c[0];
      ++cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
    std::vector<int>& fill = scratch;
    fill.assign(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<int>(i);
  }
  std::vector<int> scratch;

  // Visits every pair (i < j) of spheres whose centres are closer than the sum of radii.
  template <class F>
  void for_each_contact(F&& visit, double margin = 0.0) const {
    for (std::size_t i = 0; i < n; ++i) {
      const int ci = cell_of[i];
      const int cx = ci % dims[0], cy = (ci / dims[0]) % dims[1], cz = ci / (dims[0] * dims[1]);
      for (int dz = -1; dz <= 1; ++dz) {
        const int z2 = cz + dz;
        if (z2 < 0 || z2 >= dims[2]) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y2 = cy + dy;
          if (y2 < 0 || y2 >= dims[1]) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int x2 = cx + dx;
            if (x2 < 0 || x2 >= dims[0]) continue;
            const std::size_t c = static_cast<std::size_t>((z2 * dims[1] + y2) * dims[0] + x2);
            for (int k = cell_start[c]; k < cell_start[c + 1]; ++k) {
              const std::size_t j = static_cast<std::size_t>(items[static_cast<std::size_t>(k)]);
              if (j <= i) continue;
              const double ex = x[j] - x[i], ey = y[j] - y[i], ez = z[j] - z[i];
              const double reach = scale * (r0[i] + r0[j]), within = reach + margin;
              const double d2 = ex * ex + ey * ey + ez * ez;
              if (d2 < within * within) visit(i, j, ex, ey, ez, std::sqrt(d2), reach);
            }
          }
        }
      }
    }
  }
};

}  // namespace

Result<InflatedPacking, ParameterError> make_inflated_packing(const InflatedPackingOptions& o) {
  if (auto e = o.validate()) return std::move(*e);
  const double unit = o.mean_radius;
  Loop s;
  s.box = (o.upper - o.lower) / unit;
  const double box_volume = s.box.prod();
  // Mean sphere volume of radii uniform in [1 - w, 1 + w]: (4/3) pi E[r^3], E[r^3] = 1 + w^2.
  const double w = o.radius_spread;
  const double mean_volume = 4.0 / 3.0 * std::numbers::pi * (1 + w * w);
  s.n = o.count > 0 ? o.count : static_cast<std::size_t>(std::llround(o.target_fraction * box_volume / mean_volume));
  if (s.n < 2) return ParameterError{{"count"}, "the packing needs at least 2 particles"};

  std::mt19937_64 rng(o.seed);
  // Draw by hand from the raw 64-bit stream: std::uniform_real_distribution's algorithm is
  // not fixed by the standard, and the packing must not change with the library.
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  s.r0.resize(s.n);
  for (auto& r : s.r0) r = 1 + w * (2 * uniform() - 1);
  double solid = 0;
  for (const double r : s.r0) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // Start loose, at 0.3 of the box filled.
  s.scale = std::min(1.0, std::cbrt(0.3 * box_volume / solid));
  for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz}) v->assign(s.n, 0.0);
  for (std::size_t i = 0; i < s.n; ++i) {
    const double r = s.scale * s.r0[i];
    s.x[i] = r + (s.box.x() - 2 * r) * uniform();
    s.y[i] = r + (s.box.y() - 2 * r) * uniform();
    s.z[i] = r + (s.box.z() - 2 * r) * uniform();
  }
  // Growth with energy minimisation (the quasi-static limit of "inflated while they move":
  // O'Hern, Silbert, Liu & Nagel, Phys. Rev. E 68 (2003) 011306). Each stage sets the radii
  // and lets the spheres move by FIRE (Bitzek et al., Phys. Rev. Lett. 97 (2006) 170201: damped
  // dynamics that keeps the velocity along the force) until the forces balance; the wall
  // pressure read then is static, free of the collision and drag pressures a moving packing
  // shows. Masses are all 1 here: only the end state matters.
  const double p_th = o.pressure_threshold;
  const double area = 2 * (s.box.x() * s.box.y() + s.box.y() * s.box.z() + s.box.z() * s.box.x());
  std::size_t step = 0, pairs_touching = 0;
  double pressure = 0;
  // Elastic forces k delta (k = 1) between spheres and against the walls; returns the largest
  // force on a particle; sets the wall pressure and the energy.
  double energy = 0;
  // Verlet list: pairs within reach + skin, rebuilt when a sphere has moved skin/2 since the
  // last build or the radii changed (near jamming FIRE moves the spheres very little).
  const double skin = 0.2;
  std::vector<std::uint32_t> list_i, list_j;
  std::vector<double> x_ref, y_ref, z_ref;
  double scale_ref = -1;
  const auto rebuild_if_needed = [&] {
    bool rebuild = s.scale != scale_ref;
    for (std::size_t i = 0; i < s.n && !rebuild; ++i) {
      const double dx = s.x[i] - x_ref[i], dy = s.y[i] - y_ref[i], dz = s.z[i] - z_ref[i];
      rebuild = dx * dx + dy * dy + dz * dz > 0.25 * skin * skin;
    }
    if (!rebuild) return;
    s.bin(skin);
    list_i.clear(), list_j.clear();
    s.for_each_contact([&](std::size_t i, std::size_t j, double, double, double, double, double) {
      list_i.push_back(static_cast<std::uint32_t>(i)), list_j.push_back(static_cast<std::uint32_t>(j));
    }, skin);
    x_ref = s.x, y_ref = s.y, z_ref = s.z, scale_ref = s.scale;
  };
  const auto forces = [&] {
    std::fill(s.fx.begin(), s.fx.end(), 0.0), std::fill(s.fy.begin(), s.fy.end(), 0.0);
    std::fill(s.fz.begin(), s.fz.end(), 0.0);
    rebuild_if_needed();
    pairs_touching = 0;
    energy = 0;
    for (std::size_t k = 0; k < list_i.size(); ++k) {
      const std::size_t i = list_i[k], j = list_j[k];
      const double ex = s.x[j] - s.x[i], ey = s.y[j] - s.y[i], ez = s.z[j] - s.z[i];
      const double reach = s.scale * (s.r0[i] + s.r0[j]);
      const double d2 = ex * ex + ey * ey + ez * ez;
      if (d2 >= reach * reach) continue;
      ++pairs_touching;
      const double d = std::sqrt(d2), overlap = reach - d, f = overlap / d;
      energy += 0.5 * overlap * overlap;
      s.fx[i] -= f * ex, s.fy[i] -= f * ey, s.fz[i] -= f * ez;
      s.fx[j] += f * ex, s.fy[j] += f * ey, s.fz[j] += f * ez;
    }
    double wall = 0, f_max2 = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
      const double r = s.scale * s.r0[i];
      double* pos[3] = {&s.x[i], &s.y[i], &s.z[i]};
      double* frc[3] = {&s.fx[i], &s.fy[i], &s.fz[i]};
      for (int d = 0; d < 3; ++d) {
        const double low = r - *pos[d], high = *pos[d] + r - s.box[d];
        if (low > 0) *frc[d] += low, wall += low, energy += 0.5 * low * low;
        if (high > 0) *frc[d] -= high, wall += high, energy += 0.5 * high * high;
      }
      f_max2 = std::max(f_max2, s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i] + s.fz[i] * s.fz[i]);
    }
    pressure = wall / area;
    return std::sqrt(f_max2);
  };
  // FIRE until the largest force is below a tenth of the pressure (contact forces are ~4
  // pressure), or the packing is loose (no energy left), or `budget` force evaluations (states
  // just at jamming converge slowly; their pressure is then good enough to steer the stages).
  const auto minimise = [&](std::size_t budget) {
    std::fill(s.vx.begin(), s.vx.end(), 0.0), std::fill(s.vy.begin(), s.vy.end(), 0.0);
    std::fill(s.vz.begin(), s.vz.end(), 0.0);
    double dt = 0.1, alpha = 0.1;
    int positive = 0;
    double f_max = forces();
    for (std::size_t k = 0; k < budget && step < o.max_steps; ++k, ++step) {
      if (f_max < 0.1 * std::max(pressure, p_th) || energy < 1e-6 * p_th * p_th * static_cast<double>(s.n)) return;
      double power = 0, v2 = 0, f2 = 0;
      for (std::size_t i = 0; i < s.n; ++i) {
        power += s.fx[i] * s.vx[i] + s.fy[i] * s.vy[i] + s.fz[i] * s.vz[i];
        v2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
        f2 += s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i] + s.fz[i] * s.fz[i];
      }
      if (power > 0) {
        const double mix = f2 > 0 ? alpha * std::sqrt(v2 / f2) : 0.0;
        for (std::size_t i = 0; i < s.n; ++i) {
          s.vx[i] = (1 - alpha) * s.vx[i] + mix * s.fx[i];
          s.vy[i] = (1 - alpha) * s.vy[i] + mix * s.fy[i];
          s.vz[i] = (1 - alpha) * s.vz[i] + mix * s.fz[i];
        }
        if (++positive > 5) dt = std::min(1.1 * dt, 0.3), alpha *= 0.99;
      } else {
        std::fill(s.vx.begin(), s.vx.end(), 0.0), std::fill(s.vy.begin(), s.vy.end(), 0.0);
        std::fill(s.vz.begin(), s.vz.end(), 0.0);
        positive = 0, dt *= 0.5, alpha = 0.1;
      }
      // Semi-implicit Euler: kick with the current forces, then drift.
      for (std::size_t i = 0; i < s.n; ++i) {
        s.vx[i] += s.fx[i] * dt, s.vy[i] += s.fy[i] * dt, s.vz[i] += s.fz[i] * dt;
        s.x[i] += s.vx[i] * dt, s.y[i] += s.vy[i] * dt, s.z[i] += s.vz[i] * dt;
      }
      f_max = forces();
    }
  };

  // Stages: 1% of the radius while the packing is loose; once the pressure brackets the
  // threshold, regula falsi between the last loose (or under-pressed) scale and the last
  // over-pressed one, aiming at 2 threshold, until the pressure lies in [threshold, 3 threshold].
  double lo_scale = -1, lo_p = 0, hi_scale = -1, hi_p = 0;
  bool done = false;
  for (int stage = 0; stage < 1000 && step < o.max_steps; ++stage) {
    minimise(4000);
    if (pressure >= p_th && pressure <= 3 * p_th) {
      done = true;
      break;
    }
    if (pressure < p_th) {
      lo_scale = s.scale, lo_p = pressure;
      if (hi_scale <= lo_scale) hi_scale = -1;
    } else {
      hi_scale = s.scale, hi_p = pressure;
      if (lo_scale >= hi_scale) lo_scale = -1;
    }
    // An over-pressed end that relaxed below the threshold at a scale next to the under-pressed
    // one was an unconverged state: drop it.
    if (lo_scale > 0 && hi_scale > 0 && hi_scale - lo_scale < 1e-6 * hi_scale) hi_scale = -1;
    const double z = 2.0 * static_cast<double>(pairs_touching) / static_cast<double>(s.n);
    if (hi_scale < 0) {
      // 2% while loose, 0.5% once contacts form, 0.1% once they carry load (4 per sphere):
      // there the pressure rises by about 1e-4 per 0.1%, so the band is not jumped over.
      s.scale *= z >= 4 ? 1.001 : z >= 1 ? 1.005 : 1.02;
    } else if (lo_scale < 0) {
      s.scale *= 0.99;
    } else {
      const double t = std::clamp((2 * p_th - lo_p) / (hi_p - lo_p), 0.1, 0.9);
      s.scale = lo_scale + t * (hi_scale - lo_scale);
    }
  }
  if (!done) {
    return ParameterError{{"max_steps", "pressure_threshold"},
                          "the wall pressure did not settle in [1, 3] x pressure_threshold = " + std::to_string(p_th) +
                              " within max_steps = " + std::to_string(o.max_steps) + " (reached " +
                              std::to_string(pressure) + ")"};
  }

  // ---- the frozen packing, in metres ----
  InflatedPacking result;
  result.steps = step;
  result.radius_scale = s.scale;
  result.wall_pressure = pressure;
  (void)pairs_touching;
  std::vector<int> contacts(s.n, 0);
  double max_overlap = 0;
  std::size_t pairs = 0;
  s.bin();
  s.for_each_contact([&](std::size_t i, std::size_t j, double, double, double, double d, double reach) {
    ++contacts[i], ++contacts[j], ++pairs;
    max_overlap = std::max(max_overlap, reach - d);
  });
  std::size_t rattlers = 0;
  double volume = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double r = s.scale * s.r0[i];
    int total = contacts[i];
    const double p[3] = {s.x[i], s.y[i], s.z[i]};
    for (int d = 0; d < 3; ++d) total += (p[d] < r) + (p[d] > s.box[d] - r);
    rattlers += total < 4;
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    result.x.push_back(o.lower.x() + unit * s.x[i]);
    result.y.push_back(o.lower.y() + unit * s.y[i]);
    result.z.push_back(o.lower.z() + unit * s.z[i]);
    result.radius.push_back(unit * r);
  }
  result.packing_fraction = volume / box_volume;
  result.coordination = 2.0 * static_cast<double>(pairs) / static_cast<double>(s.n);
  result.rattler_fraction = static_cast<double>(rattlers) / static_cast<double>(s.n);
  result.max_overlap = max_overlap;
  return result;
}

}  // namespace demcal::solver



