#include "solver/surface_heat.h"

#include <cmath>
#include <cstdint>
#include <numbers>

#include "solver/checkpoint_io.h"

namespace demcal::solver {

Result<SurfaceHeat, ParameterError> SurfaceHeat::create(std::vector<SurfacePatch> patches,
                                                        const SurfaceHeatMaterial& material,
                                                        const SurfaceColumnGrid& grid, double initial_temperature,
                                                        SurfaceContact contact) {
  const auto refuse = [](const char* name, const std::string& rule) { return ParameterError{{name}, rule}; };
  if (patches.empty()) return refuse("surface_patches", "a body's thermal surface needs at least one patch");
  for (const SurfacePatch& p : patches) {
    if (!(p.area > 0) || !std::isfinite(p.area)) {
      return refuse("surface_patches", "patch area = " + num(p.area) + " must be positive");
    }
  }
  if (!(material.conductivity > 0)) {
    return refuse("tool_conductivity", "tool_conductivity = " + num(material.conductivity) + " must be positive");
  }
  if (!(material.density > 0)) return refuse("tool_density", "tool_density = " + num(material.density) + " must be positive");
  if (!(material.specific_heat > 0)) {
    return refuse("tool_specific_heat", "tool_specific_heat = " + num(material.specific_heat) + " must be positive");
  }
  if (!(grid.first_cell > 0) || !(grid.depth >= grid.first_cell) || !(grid.growth >= 1) || grid.growth > 3) {
    return refuse("surface_grid", "the column needs 0 < first_cell = " + num(grid.first_cell) + " <= depth = " +
                                      num(grid.depth) + " and growth = " + num(grid.growth) + " in [1, 3]");
  }
  if (!(initial_temperature > 0)) {
    return refuse("initial_temperature", "initial_temperature = " + num(initial_temperature) + " must be positive");
  }
  SurfaceHeat s;
  s.patches_ = std::move(patches);
  s.initial_temperature_ = initial_temperature;
  s.conductivity_ = material.conductivity;
  s.contact_ = contact;
  // Cells from the surface down until the column reaches `depth` (the last one cut to fit).
  double top = 0, thickness = grid.first_cell;
  while (top < grid.depth * (1 - 1e-12)) {
    const double t = std::min(thickness, grid.depth - top);
    s.thickness_.push_back(t);
    s.centre_depth_.push_back(top + 0.5 * t);
    top += t, thickness *= grid.growth;
    if (s.thickness_.size() > 100000) return refuse("surface_grid", "the column would need more than 100000 cells");
  }
  s.cells_ = s.thickness_.size();
  const std::size_t n = s.patches_.size() * s.cells_;
  s.capacity_.resize(n), s.conductance_.resize(n), s.temperature_.assign(n, initial_temperature);
  const double rho_c = material.density * material.specific_heat;
  for (std::size_t k = 0; k < s.patches_.size(); ++k) {
    const double area = s.patches_[k].area;
    for (std::size_t j = 0; j < s.cells_; ++j) {
      s.capacity_[k * s.cells_ + j] = rho_c * area * s.thickness_[j];
      // Between the centres of cell j and j+1; the last cell's is 0 (the adiabatic far end).
      s.conductance_[k * s.cells_ + j] =
          j + 1 < s.cells_ ? material.conductivity * area / (0.5 * (s.thickness_[j] + s.thickness_[j + 1])) : 0.0;
    }
  }
  s.pending_.assign(s.patches_.size(), 0.0);
  s.a_.resize(s.cells_), s.b_.resize(s.cells_), s.c_.resize(s.cells_), s.d_.resize(s.cells_);
  return s;
}

double SurfaceHeat::contact_conductance(double lambda, double r, double delta) const {
  double g_sphere = 0, g_body = 0;
  if (contact_ == SurfaceContact::kFace) {
    g_sphere = lambda * std::numbers::pi * r;
    g_body = 2.0 * r * conductivity_;
  } else {
    delta = std::min(delta, 0.5 * r);
    g_sphere = lambda * std::numbers::pi * r * delta / (r - delta);
    g_body = 2.0 * std::sqrt(r * delta) * conductivity_;
  }
  return 1.0 / (1.0 / g_sphere + 1.0 / g_body);
}

std::size_t SurfaceHeat::nearest_patch(const Eigen::Vector3d& body_point) const {
  std::size_t best = 0;
  double best_d2 = (patches_[0].centre - body_point).squaredNorm();
  for (std::size_t k = 1; k < patches_.size(); ++k) {
    const double d2 = (patches_[k].centre - body_point).squaredNorm();
    if (d2 < best_d2) best = k, best_d2 = d2;
  }
  return best;
}

void SurfaceHeat::conduct(double h) {
  // Per column: (C_j / h + G_{j-1} + G_j) T_j' - G_{j-1} T_{j-1}' - G_j T_{j+1}' = C_j T_j / h (+ Q / h
  // at the surface), a tridiagonal system solved by the Thomas algorithm.
  const std::size_t m = cells_;
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    double* t = &temperature_[k * m];
    const double* cap = &capacity_[k * m];
    const double* g = &conductance_[k * m];
    for (std::size_t j = 0; j < m; ++j) {
      const double g_up = j > 0 ? g[j - 1] : 0.0;
      a_[j] = -g_up, c_[j] = -g[j];
      b_[j] = cap[j] / h + g_up + g[j];
      d_[j] = cap[j] / h * t[j];
    }
    d_[0] += pending_[k] / h;
    pending_[k] = 0;
    for (std::size_t j = 1; j < m; ++j) {
      const double w = a_[j] / b_[j - 1];
      b_[j] -= w * c_[j - 1];
      d_[j] -= w * d_[j - 1];
    }
    t[m - 1] = d_[m - 1] / b_[m - 1];
    for (std::size_t j = m - 1; j-- > 0;) t[j] = (d_[j] - c_[j] * t[j + 1]) / b_[j];
  }
}

double SurfaceHeat::stored_heat() const {
  double q = 0;
  for (std::size_t i = 0; i < temperature_.size(); ++i) q += capacity_[i] * (temperature_[i] - initial_temperature_);
  for (double p : pending_) q += p;
  return q;
}

void SurfaceHeat::save(std::ostream& out) const {
  using checkpoint::put;
  put<std::uint64_t>(out, patches_.size());
  for (const SurfacePatch& p : patches_) put(out, p.centre.x()), put(out, p.centre.y()), put(out, p.centre.z()), put(out, p.area);
  put<std::uint64_t>(out, cells_);
  put(out, initial_temperature_), put(out, conductivity_), put(out, static_cast<std::uint8_t>(contact_)), put(out, centre_depth_), put(out, thickness_), put(out, capacity_);
  put(out, conductance_), put(out, temperature_), put(out, pending_);
}

bool SurfaceHeat::load(std::istream& in) {
  using checkpoint::get;
  std::uint64_t n = 0, cells = 0;
  if (!get(in, n) || n > (std::uint64_t{1} << 24)) return false;
  patches_.assign(n, {});
  for (SurfacePatch& p : patches_) {
    double x = 0, y = 0, z = 0;
    if (!(get(in, x) && get(in, y) && get(in, z) && get(in, p.area))) return false;
    p.centre = {x, y, z};
  }
  std::uint8_t contact = 0;
  if (!(get(in, cells) && get(in, initial_temperature_) && get(in, conductivity_) && get(in, contact) && contact <= 1 && get(in, centre_depth_) && get(in, thickness_) &&
        get(in, capacity_) && get(in, conductance_) && get(in, temperature_) && get(in, pending_))) {
    return false;
  }
  cells_ = cells;
  contact_ = static_cast<SurfaceContact>(contact);
  const std::size_t all = patches_.size() * cells_;
  if (centre_depth_.size() != cells_ || thickness_.size() != cells_ || capacity_.size() != all ||
      conductance_.size() != all || temperature_.size() != all || pending_.size() != patches_.size()) {
    return false;
  }
  a_.resize(cells_), b_.resize(cells_), c_.resize(cells_), d_.resize(cells_);
  return true;
}

}  // namespace demcal::solver
