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
// A few particles that moved more than half the skin are listed again on their own
// (relist_movers): each particle keeps the position it was last listed at, and a pair is
// listed when those positions are closer than the cut, so a pair left off cannot touch while
// neither of its particles has moved half the skin from its own.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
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

  // The particles that moved more than skin / 2 from the positions they were last listed
  // at, if there are at most max_movers of them: their pairs found again at their present
  // positions (against every other particle's listed position, one by one: far cheaper than a
  // build for a few), their listed positions moved there, the pairs of the others kept. The
  // list is then the one a build at the listed positions gives; the history of the pairs that
  // stay listed is carried, as a build carries it. A paper Charpy point built its list 720
  // times in 0.31 ms for one sphere squeezed out at 139 m/s. Gives max_displacement() as it
  // is after the relisting (from the same pass over the particles), or nothing, changing
  // nothing, where more moved: a build is due.
  std::optional<double> relist_movers(const Particles& p, const Rods& rods, std::size_t max_movers,
                                      const PeriodicY& periodic = {});

  // Largest distance a particle has moved since it was last listed (a build, or
  // relist_movers) [m].
  [[nodiscard]] double max_displacement(const Particles& p) const;

  [[nodiscard]] double skin() const noexcept { return skin_; }
  [[nodiscard]] std::size_t size() const noexcept { return second.size(); }
  [[nodiscard]] std::uint64_t builds() const noexcept { return builds_; }
  // Changes whenever the list does (a build, list_broken_pairs, relist_movers).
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
  std::uint64_t listings_ = 0;  // list_broken_pairs and relist_movers calls that changed the list (not saved: revision() only has to change)
  std::vector<double> x_built_, y_built_, z_built_;  // where each particle was last listed
  // the previous list, kept to carry the contact history over
  std::vector<std::uint32_t> old_row_start_, old_second_;
  std::vector<double> old_sx_, old_sy_, old_sz_, old_rx_, old_ry_, old_rz_;
  // list_broken_pairs' pairs to list, (row, j) in row order and ascending j within a row
  std::vector<std::uint32_t> pending_row_, pending_second_;
  // relist_movers' particles and their marks (1 for a mover, else 0; sized on first use)
  std::vector<std::uint32_t> movers_, sifted_;
  std::vector<std::uint64_t> pairs_;  // (row << 32 | j), to sort
  std::vector<std::uint8_t> moving_;
  // Merges pending_row_ / pending_second_ (sorted by row, then j) into the list, leaving out
  // the listed pairs with a marked particle (moving_, when drop_marked); a pair both listed
  // and pending keeps its history, a new one starts at zero.
  void merge_pending(std::size_t particles, bool drop_marked);
};

}  // namespace demcal::solver
