#include "solver/neighbor_list.h"

#include "solver/checkpoint_io.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace demcal::solver {

void NeighborList::build(const Particles& p, const Rods& rods, double skin, const PeriodicY& periodic) {
  const std::size_t n = p.size();
  skin_ = skin;
  ++builds_;
  old_row_start_.swap(row_start), old_second_.swap(second);
  old_sx_.swap(sx), old_sy_.swap(sy), old_sz_.swap(sz);
  old_rx_.swap(rx), old_ry_.swap(ry), old_rz_.swap(rz);
  const bool have_old = old_row_start_.size() == n + 1;
  row_start.assign(n + 1, 0);
  second.clear(), sx.clear(), sy.clear(), sz.clear(), rx.clear(), ry.clear(), rz.clear();
  double r_max = 0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  grid_.build(p, 2.0 * r_max + skin, periodic);
  std::size_t row_begin = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    grid_.for_each_candidate_of(i, p, [&](std::uint32_t a, std::uint32_t b) {
      const double dx = p.x[b] - p.x[a], dy = periodic.image(p.y[b] - p.y[a]), dz = p.z[b] - p.z[a];
      const double cut = p.radius[a] + p.radius[b] + skin;
      if (dx * dx + dy * dy + dz * dz >= cut * cut) return;
      const std::size_t r = rods.find(a, b);
      if (r < rods.size() && rods.broken[r] == 0) return;  // bonded: the rod acts instead
      second.push_back(b);
    });
    // Cells are visited in a fixed order but not sorted by j; sorting makes the list (and
    // the force summation order) independent of the grid's shape.
    std::sort(second.begin() + static_cast<std::ptrdiff_t>(row_begin), second.end());
    for (std::size_t s = row_begin; s < second.size(); ++s) {
      double hx = 0, hy = 0, hz = 0, gx = 0, gy = 0, gz = 0;
      if (have_old) {
        for (std::uint32_t o = old_row_start_[i]; o < old_row_start_[i + 1]; ++o) {
          if (old_second_[o] == second[s]) {
            hx = old_sx_[o], hy = old_sy_[o], hz = old_sz_[o];
            gx = old_rx_[o], gy = old_ry_[o], gz = old_rz_[o];
            break;
          }
        }
      }
      sx.push_back(hx), sy.push_back(hy), sz.push_back(hz);
      rx.push_back(gx), ry.push_back(gy), rz.push_back(gz);
    }
    row_begin = second.size();
    row_start[i + 1] = static_cast<std::uint32_t>(row_begin);
  }
  x_built_.assign(p.x.begin(), p.x.end());
  y_built_.assign(p.y.begin(), p.y.end());
  z_built_.assign(p.z.begin(), p.z.end());
}

std::size_t NeighborList::list_broken_pairs(const Particles& p, const Rods& rods, const PeriodicY& periodic) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  if (row_start.size() != std::size_t{n} + 1 || x_built_.size() != n) return 0;
  pending_row_.clear(), pending_second_.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      if (rods.broken[r] == 0) continue;
      const std::uint32_t j = rods.second[r];  // j > i, ascending within the row
      const auto first = second.begin() + row_start[i], last = second.begin() + row_start[i + 1];
      if (std::binary_search(first, last, j)) continue;  // listed already
      // build()'s test, on the positions it would have read.
      const double dx = x_built_[j] - x_built_[i], dy = periodic.image(y_built_[j] - y_built_[i]);
      const double dz = z_built_[j] - z_built_[i];
      const double cut = p.radius[i] + p.radius[j] + skin_;
      if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
      pending_row_.push_back(i), pending_second_.push_back(j);
    }
  }
  const std::size_t added = pending_row_.size();
  if (added == 0) return 0;
  ++listings_;
  merge_pending(n, false);
  return added;
}

std::optional<double> NeighborList::relist_movers(const Particles& p, const Rods& rods, std::size_t max_movers,
                                                  const PeriodicY& periodic) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  if (row_start.size() != std::size_t{n} + 1 || x_built_.size() != n) return std::nullopt;
  // max_displacement's test, particle by particle, and its largest move of the others (a
  // mover's is zero once relisted).
  movers_.clear();
  double worst = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - x_built_[i], dy = p.y[i] - y_built_[i], dz = p.z[i] - z_built_[i];
    const double moved2 = dx * dx + dy * dy + dz * dz;
    if (std::sqrt(moved2) > 0.5 * skin_) {
      if (movers_.size() == max_movers) return std::nullopt;
      movers_.push_back(i);
    } else {
      worst = std::max(worst, moved2);
    }
  }
  if (movers_.empty()) return std::sqrt(worst);
  moving_.resize(n, 0);
  for (std::uint32_t m : movers_) {
    moving_[m] = 1;
    x_built_[m] = p.x[m], y_built_[m] = p.y[m], z_built_[m] = p.z[m];
  }
  // Every pair with a mover, as build() finds it at the listed positions; a pair of two
  // movers once, from the lower one. The particles are first sifted by a cut no smaller
  // than any pair's (the largest radius), in a loop without branches to mispredict.
  double r_max = 0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  pairs_.clear();
  const double* const xb = x_built_.data();
  const double* const yb = y_built_.data();
  const double* const zb = z_built_.data();
  for (std::uint32_t m : movers_) {
    const double xm = xb[m], ym = yb[m], zm = zb[m];
    const double sift = p.radius[m] + r_max + skin_, sift2 = sift * sift;
    sifted_.clear();
    for (std::uint32_t j = 0; j < n; ++j) {
      const double dx = xb[j] - xm, dy = periodic.image(yb[j] - ym), dz = zb[j] - zm;
      if (dx * dx + dy * dy + dz * dz < sift2) [[unlikely]] sifted_.push_back(j);
    }
    for (std::uint32_t j : sifted_) {
      if (j == m || (moving_[j] != 0 && j < m)) continue;
      const std::uint32_t a = std::min(m, j), b = std::max(m, j);
      const double dx = x_built_[b] - x_built_[a], dy = periodic.image(y_built_[b] - y_built_[a]);
      const double dz = z_built_[b] - z_built_[a];
      const double cut = p.radius[a] + p.radius[b] + skin_;
      if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
      const std::size_t r = rods.find(a, b);
      if (r < rods.size() && rods.broken[r] == 0) continue;  // bonded: the rod acts instead
      pairs_.push_back(std::uint64_t{a} << 32 | b);
    }
  }
  // In row order, ascending j within a row (the order build() leaves the rows in).
  std::sort(pairs_.begin(), pairs_.end());
  pending_row_.clear(), pending_second_.clear();
  for (const std::uint64_t pair : pairs_) {
    pending_row_.push_back(static_cast<std::uint32_t>(pair >> 32));
    pending_second_.push_back(static_cast<std::uint32_t>(pair));
  }
  ++listings_;
  merge_pending(n, true);
  for (std::uint32_t m : movers_) moving_[m] = 0;
  return std::sqrt(worst);
}

void NeighborList::merge_pending(std::size_t particles, bool drop_marked) {
  // The present list becomes the old, and each row is copied with the pending pairs in
  // their places.
  const std::uint32_t n = static_cast<std::uint32_t>(particles);
  const std::size_t added = pending_row_.size();
  old_row_start_.swap(row_start), old_second_.swap(second);
  old_sx_.swap(sx), old_sy_.swap(sy), old_sz_.swap(sz);
  old_rx_.swap(rx), old_ry_.swap(ry), old_rz_.swap(rz);
  const std::size_t most = old_second_.size() + added;
  row_start.resize(std::size_t{n} + 1);
  for (auto* v : {&sx, &sy, &sz, &rx, &ry, &rz}) v->resize(most);
  second.resize(most);
  std::size_t out = 0, next = 0;
  row_start[0] = 0;
  const auto copy_old = [&](std::uint32_t o) {
    sx[out] = old_sx_[o], sy[out] = old_sy_[o], sz[out] = old_sz_[o];
    rx[out] = old_rx_[o], ry[out] = old_ry_[o], rz[out] = old_rz_[o];
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t o = old_row_start_[i];
    const std::uint32_t o_end = old_row_start_[i + 1];
    while (o < o_end || (next < added && pending_row_[next] == i)) {
      const bool pending_here = next < added && pending_row_[next] == i;
      if (pending_here && (o == o_end || pending_second_[next] <= old_second_[o])) {
        const std::uint32_t j = pending_second_[next++];
        second[out] = j;
        if (o < o_end && old_second_[o] == j) {
          copy_old(o++);  // listed before: its history goes on
        } else {
          sx[out] = sy[out] = sz[out] = rx[out] = ry[out] = rz[out] = 0;
        }
        ++out;
      } else {
        if (!(drop_marked && (moving_[i] != 0 || moving_[old_second_[o]] != 0))) {
          second[out] = old_second_[o];
          copy_old(o);
          ++out;
        }
        ++o;
      }
    }
    row_start[i + 1] = static_cast<std::uint32_t>(out);
  }
  second.resize(out);
  for (auto* v : {&sx, &sy, &sz, &rx, &ry, &rz}) v->resize(out);
}

void NeighborList::save(std::ostream& out) const {
  using checkpoint::put;
  put(out, skin_), put(out, builds_);
  put(out, row_start), put(out, second), put(out, sx), put(out, sy), put(out, sz);
  put(out, rx), put(out, ry), put(out, rz);
  put(out, x_built_), put(out, y_built_), put(out, z_built_);
}

bool NeighborList::load(std::istream& in) {
  using checkpoint::get;
  return get(in, skin_) && get(in, builds_) && get(in, row_start) && get(in, second) && get(in, sx) && get(in, sy) &&
         get(in, sz) && get(in, rx) && get(in, ry) && get(in, rz) && get(in, x_built_) && get(in, y_built_) && get(in, z_built_);
}

double NeighborList::max_displacement(const Particles& p) const {
  const std::size_t n = p.size();
  if (x_built_.size() != n) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - x_built_[i], dy = p.y[i] - y_built_[i], dz = p.z[i] - z_built_[i];
    worst = std::max(worst, dx * dx + dy * dy + dz * dz);
  }
  return std::sqrt(worst);
}

}  // namespace demcal::solver
