#include "solver/cell_grid.h"

#include <algorithm>
#include <cmath>

namespace demcal::solver {

std::size_t CellGrid::cell_of(double x, double y, double z) const {
  const auto coord = [&](double v, double origin, long n) {
    long c = static_cast<long>((v - origin) * inv_edge);
    return c < 0 ? 0 : (c >= n ? n - 1 : c);
  };
  long cy = static_cast<long>((periodic.fold(y) - y0) * inv_edge_y);
  cy = cy < 0 ? 0 : (cy >= ny ? ny - 1 : cy);
  return static_cast<std::size_t>((coord(z, z0, nz) * ny + cy) * nx + coord(x, x0, nx));
}

void CellGrid::build(const Particles& p, double min_cell, const PeriodicY& periodic_y) {
  periodic = periodic_y;
  const std::size_t n = p.size();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  if (n > 0) {
    lo[0] = hi[0] = p.x[0], lo[1] = hi[1] = p.y[0], lo[2] = hi[2] = p.z[0];
  }
  for (std::size_t i = 0; i < n; ++i) {
    lo[0] = std::min(lo[0], p.x[i]), hi[0] = std::max(hi[0], p.x[i]);
    lo[1] = std::min(lo[1], p.y[i]), hi[1] = std::max(hi[1], p.y[i]);
    lo[2] = std::min(lo[2], p.z[i]), hi[2] = std::max(hi[2], p.z[i]);
  }
  const double max_cells = 2.0 * static_cast<double>(std::max<std::size_t>(n, 1)) + 27.0;
  if (periodic.on()) lo[1] = periodic.origin, hi[1] = periodic.origin + periodic.length;
  auto cells_at = [&](double edge, double* cx, double* cy, double* cz) {
    *cy = periodic.on() ? std::max(1.0, std::floor(periodic.length / edge)) : std::floor((hi[1] - lo[1]) / edge) + 1;
    *cx = std::floor((hi[0] - lo[0]) / edge) + 1, *cz = std::floor((hi[2] - lo[2]) / edge) + 1;
    return *cx * *cy * *cz;
  };
  double cx = 0, cy = 0, cz = 0;
  if (cells_at(min_cell, &cx, &cy, &cz) > max_cells && n > 64) {
    // A few fragments far from the rest: a box over all of them would need cells far larger
    // than the cut-off, and the rest would crowd into a handful of cells, every pair of them
    // a candidate (measured: a cutting slice whose chip shed a sphere slowed 50-fold). The
    // grid spans the central 95 % of the particles along each axis, widened by half that
    // span each way, instead; the particles outside it fall into its border cells (cell_of
    // clamps), which keeps every pair within one cell of each other adjacent, so the
    // candidates are still complete.
    std::vector<double>& c = coordinate_scratch_;
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == 1 && periodic.on()) continue;
      const std::vector<double>& v = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
      c.assign(v.begin(), v.end());
      const std::size_t k = n / 40;  // 2.5 % each side
      std::nth_element(c.begin(), c.begin() + static_cast<long>(k), c.end());
      const double q_lo = c[k];
      std::nth_element(c.begin(), c.begin() + static_cast<long>(n - 1 - k), c.end());
      const double q_hi = c[n - 1 - k];
      const double margin = 0.5 * (q_hi - q_lo) + min_cell;
      lo[axis] = std::max(lo[axis], q_lo - margin), hi[axis] = std::min(hi[axis], q_hi + margin);
    }
  }
  double edge = min_cell;
  while (cells_at(edge, &cx, &cy, &cz) > max_cells) edge *= 1.26;  // doubles the volume per cell
  nx = static_cast<long>(cx), ny = static_cast<long>(cy), nz = static_cast<long>(cz);
  x0 = lo[0], y0 = lo[1], z0 = lo[2], inv_edge = 1.0 / edge;
  inv_edge_y = periodic.on() ? static_cast<double>(ny) / periodic.length : inv_edge;
  const std::size_t cells = static_cast<std::size_t>(nx * ny * nz);
  cell_start.assign(cells + 1, 0);
  cell_items.resize(n);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of(p.x[i], p.y[i], p.z[i]) + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
  // Fill in ascending particle order, so each cell lists its particles ascending: the pair
  // lists come out in the same order whatever the thread count.
  std::vector<std::uint32_t>& fill = scratch_;
  fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items[fill[cell_of(p.x[i], p.y[i], p.z[i])]++] = static_cast<std::uint32_t>(i);
}

}  // namespace demcal::solver
