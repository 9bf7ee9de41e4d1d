#pragma once
// Verlet list of the non-bonded sphere pairs that may touch: cells plus a skin. A pair
// (i < j) is listed when |x_j - x_i| < r_i + r_j + skin and no intact rod joins it; the list
// is rebuilt only when some particle has moved more than half the skin since the last build
// (then no unlisted pair can have come into contact), so a step costs O(N).
// Each listed pair carries its contact history (the tangential spring's stretch), which a
// rebuild carries over for the pairs that stay listed.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "solver/cell_grid.h"
#include "solver/particles.h"
#include "solver/rods.h"

namespace demcal::solver {

class NeighborList {
 public:
  // skin [m] > 0. With a periodic y (periodic.h) pairs are found and measured by their
  // minimum image.
  void build(const Particles& p, const Rods& rods, double skin, const PeriodicY& periodic = {});

  // True when some particle moved more than skin / 2 since the last build.
  [[nodiscard]] bool needs_rebuild(const Particles& p) const { return max_displacement(p) > 0.5 * skin_; }
  // Largest distance a particle has moved since the last build [m].
  [[nodiscard]] double max_displacement(const Particles& p) const;

  [[nodiscard]] double skin() const noexcept { return skin_; }
  [[nodiscard]] std::size_t size() const noexcept { return second.size(); }
  [[nodiscard]] std::uint64_t builds() const noexcept { return builds_; }

  std::vector<std::uint32_t> row_start;  // CSR by first particle, size particles + 1
  std::vector<std::uint32_t> second;     // j > i
  std::vector<double> sx, sy, sz;        // tangential spring stretch per pair [m]
  std::vector<double> rx, ry, rz;        // rolling spring per pair, sqrt(k) xi [J^(1/2)] (simulation_passes.cc)

  // Checkpoint: the list, its history and the positions it was built at.
  void save(std::ostream& out) const;
  bool load(std::istream& in);

 private:
  CellGrid grid_;
  double skin_ = 0;
  std::uint64_t builds_ = 0;
  std::vector<double> x_built_, y_built_, z_built_;
  // the previous list, kept to carry the contact history over
  std::vector<std::uint32_t> old_row_start_, old_second_;
  std::vector<double> old_sx_, old_sy_, old_sz_, old_rx_, old_ry_, old_rz_;
};

}  // namespace demcal::solver
