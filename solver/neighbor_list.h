#pragma once
// Verlet list of the non-bonded sphere pairs that may touch: cells plus a skin. A pair
// (i < j) is listed when |x_j - x_i| < r_i + r_j + skin and no intact rod joins it; the list
// is rebuilt only when some particle has moved more than half the skin since the last build
// (then no unlisted pair can have come into contact), so a step costs O(N).
// Each listed pair carries its contact history (the tangential spring's stretch), which a
// rebuild carries over for the pairs that stay listed.
// Rods that break between builds put their pairs on the list without a build
// (list_broken_pairs): the list is then the one a build at the last build's positions gives
// with those rods broken, so the Verlet argument of that build holds for every pair.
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

  // Lists the pairs of broken rods that are not listed yet, each at its place in its row
  // (rows ascend by j), where a build at the last build's positions would list them: their
  // centres closer there than r_i + r_j + skin. Their contact history starts at zero, as a
  // build gives to a pair that was bonded; no other entry changes. Far cheaper than a build
  // (a pass over the rods' broken flags and a merge of the list): a paper Charpy point took
  // 1,141 builds when every step that broke a bond took one, and takes 721 builds and 531 of
  // these (2026-12-25). Gives the number of pairs listed.
  std::size_t list_broken_pairs(const Particles& p, const Rods& rods, const PeriodicY& periodic = {});

  // True when some particle moved more than skin / 2 since the last build.
  [[nodiscard]] bool needs_rebuild(const Particles& p) const { return max_displacement(p) > 0.5 * skin_; }
  // Largest distance a particle has moved since the last build [m].
  [[nodiscard]] double max_displacement(const Particles& p) const;

  [[nodiscard]] double skin() const noexcept { return skin_; }
  [[nodiscard]] std::size_t size() const noexcept { return second.size(); }
  [[nodiscard]] std::uint64_t builds() const noexcept { return builds_; }
  // Changes whenever the list does (a build, or pairs listed by list_broken_pairs).
  [[nodiscard]] std::uint64_t revision() const noexcept { return builds_ + listings_; }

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
  std::uint64_t listings_ = 0;  // list_broken_pairs calls that listed a pair (not saved: revision() only has to change)
  std::vector<double> x_built_, y_built_, z_built_;
  // the previous list, kept to carry the contact history over
  std::vector<std::uint32_t> old_row_start_, old_second_;
  std::vector<double> old_sx_, old_sy_, old_sz_, old_rx_, old_ry_, old_rz_;
  // list_broken_pairs' pairs to list, (row, j) in row order and ascending j within a row
  std::vector<std::uint32_t> pending_row_, pending_second_;
};

}  // namespace demcal::solver
