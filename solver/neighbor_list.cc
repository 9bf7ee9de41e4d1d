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
  // Merge into the list: the present one becomes the old, and each row is copied with its
  // new pairs in their places.
  old_row_start_.swap(row_start), old_second_.swap(second);
  old_sx_.swap(sx), old_sy_.swap(sy), old_sz_.swap(sz);
  old_rx_.swap(rx), old_ry_.swap(ry), old_rz_.swap(rz);
  const std::size_t total = old_second_.size() + added;
  row_start.resize(std::size_t{n} + 1);
  for (auto* v : {&sx, &sy, &sz, &rx, &ry, &rz}) v->resize(total);
  second.resize(total);
  std::size_t out = 0, next = 0;
  row_start[0] = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t o = old_row_start_[i];
    const std::uint32_t o_end = old_row_start_[i + 1];
    while (o < o_end || (next < added && pending_row_[next] == i)) {
      const bool take_new = next < added && pending_row_[next] == i && (o == o_end || pending_second_[next] < old_second_[o]);
      if (take_new) {
        second[out] = pending_second_[next++];
        sx[out] = sy[out] = sz[out] = rx[out] = ry[out] = rz[out] = 0;
      } else {
        second[out] = old_second_[o];
        sx[out] = old_sx_[o], sy[out] = old_sy_[o], sz[out] = old_sz_[o];
        rx[out] = old_rx_[o], ry[out] = old_ry_[o], rz[out] = old_rz_[o];
        ++o;
      }
      ++out;
    }
    row_start[i + 1] = static_cast<std::uint32_t>(out);
  }
  return added;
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
