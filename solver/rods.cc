#include "solver/rods.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/cell_grid.h"

namespace demcal::solver {

std::size_t Rods::find(std::uint32_t i, std::uint32_t j) const noexcept {
  if (i > j) std::swap(i, j);
  if (i + 1 >= row_start.size()) return size();
  for (std::uint32_t r = row_start[i]; r < row_start[i + 1]; ++r) {
    if (second[r] == j) return r;
  }
  return size();
}

Rods connect_touching_particles(const Particles& p, double gap_tolerance, const PeriodicY& periodic) {
  const std::size_t n = p.size();
  Rods rods;
  rods.row_start.assign(n + 1, 0);
  if (n == 0) return rods;
  double r_max = 0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  CellGrid grid;
  grid.build(p, 2.0 * r_max * (1.0 + gap_tolerance), periodic);
  std::vector<std::uint32_t> row;
  for (std::uint32_t i = 0; i < n; ++i) {
    row.clear();
    grid.for_each_candidate_of(i, p, [&](std::uint32_t a, std::uint32_t b) {
      const double dx = p.x[b] - p.x[a], dy = periodic.image(p.y[b] - p.y[a]), dz = p.z[b] - p.z[a];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double sum = p.radius[a] + p.radius[b];
      if (d - sum < gap_tolerance * sum && d > 0) row.push_back(b);
    });
    std::sort(row.begin(), row.end());  // j ascending within a row: the j gathers stream
    for (std::uint32_t j : row) {
      const double dx = p.x[j] - p.x[i], dy = periodic.image(p.y[j] - p.y[i]), dz = p.z[j] - p.z[i];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double mean_r = 0.5 * (p.radius[i] + p.radius[j]);
      rods.second.push_back(j);
      rods.inv_rest_length.push_back(1.0 / d);
      rods.area.push_back(std::numbers::pi * mean_r * mean_r);
    }
    rods.row_start[i + 1] = static_cast<std::uint32_t>(rods.second.size());
  }
  const std::size_t m = rods.second.size();
  rods.damping.assign(m, 0.0);
  rods.plastic_strain.assign(m, 0.0);
  rods.plastic_work.assign(m, 0.0);
  rods.broken.assign(m, 0);
  return rods;
}

}  // namespace demcal::solver
