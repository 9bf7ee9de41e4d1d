#pragma once
// A uniform grid of cubic cells over the particles' bounding box, filled by a counting sort:
// the O(N) step behind the rod set-up and the neighbour list. Reused between builds, so a
// rebuild allocates nothing once the buffers have grown to the run's size.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/particles.h"
#include "solver/periodic.h"

namespace demcal::solver {

class CellGrid {
 public:
  // Bins every particle into cells of edge >= min_cell [m]. The cell count is capped at
  // about 2 cells per particle (the edge grows instead) so that a fragment flying far away
  // cannot blow the grid up; and when the particles' box would need more, the grid spans the
  // bulk of them only (the central 95 % along each axis, widened by half that span each way)
  // and the few outside fall into its border cells, so that the cells stay near min_cell and
  // the rest are not all crowded into a handful of cells.
  // With a periodic y (periodic.h) the cells tile [origin, origin + L) exactly along y and the
  // candidates wrap around it (each neighbouring cell visited once, also when there are fewer
  // than 3 cells across the period).
  void build(const Particles& p, double min_cell, const PeriodicY& periodic = {});

  // Calls f(i, j) once for each unordered pair i < j in the same or adjacent cells.
  template <class F>
  void for_each_candidate_of(std::uint32_t i, const Particles& p, F&& f) const;

  [[nodiscard]] std::size_t cell_of(double x, double y, double z) const;

  long nx = 0, ny = 0, nz = 0;
  double x0 = 0, y0 = 0, z0 = 0, inv_edge = 0, inv_edge_y = 0;
  PeriodicY periodic;
  std::vector<std::uint32_t> cell_start;  // size cells + 1
  std::vector<std::uint32_t> cell_items;  // particle ids grouped by cell, ascending in a cell

 private:
  std::vector<std::uint32_t> scratch_;
  std::vector<double> coordinate_scratch_;  // the trimmed extent's quantiles
};

template <class F>
void CellGrid::for_each_candidate_of(std::uint32_t i, const Particles& p, F&& f) const {
  const auto coord = [&](double v, double origin, long n) {
    long c = static_cast<long>((v - origin) * inv_edge);
    return c < 0 ? 0 : (c >= n ? n - 1 : c);
  };
  const long ci = coord(p.x[i], x0, nx), ck = coord(p.z[i], z0, nz);
  long cj = static_cast<long>((periodic.fold(p.y[i]) - y0) * inv_edge_y);
  cj = cj < 0 ? 0 : (cj >= ny ? ny - 1 : cj);
  const bool wrap = periodic.on();
  for (long k = ck - 1; k <= ck + 1; ++k) {
    if (k < 0 || k >= nz) continue;
    for (long jj = cj - 1; jj <= cj + 1; ++jj) {
      long j = jj;
      if (wrap) {
        j = (jj + ny) % ny;
        // Fewer than 3 cells across the period: cj - 1 and cj + 1 (or all three) coincide.
        if ((jj == cj + 1 && ((cj - 1 + ny) % ny) == j) || (jj != cj && j == cj)) continue;
      } else if (j < 0 || j >= ny) {
        continue;
      }
      for (long c = ci - 1; c <= ci + 1; ++c) {
        if (c < 0 || c >= nx) continue;
        const std::size_t cell = static_cast<std::size_t>((k * ny + j) * nx + c);
        for (std::uint32_t s = cell_start[cell]; s < cell_start[cell + 1]; ++s) {
          const std::uint32_t other = cell_items[s];
          if (other > i) f(i, other);
        }
      }
    }
  }
}

}  // namespace demcal::solver
