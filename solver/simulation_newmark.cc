// The implicit integrator of the chapter (section 14.3.2: "an implicit Newmark scheme"):
// Newmark's average-acceleration rule, beta = 1/4, gamma = 1/2,
//
//   x1 = x0 + h v0 + h^2/4 (a0 + a1),   v1 = v0 + h/2 (a0 + a1),   M a1 = f(x1, v1),
//
// solved for x1 by Newton's method. With a1 and v1 written in x1,
//   a1 = 4/h^2 (x1 - x0 - h v0) - a0,   v1 = 2/h (x1 - x0) - v0,
// the residual is R(x) = M a1(x) - f(x, v1(x)) and its Jacobian
//   J = 4/h^2 M - df/dx - 2/h df/dv,
// assembled pair by pair: a central pair force f_i = phi n (n from i to j, phi > 0 pulling
// i towards j) has the 3x3 block B = (dphi/dd + 2/h c) n n^T + phi/d (I - n n^T) (material,
// viscous and geometric stiffness), entering J as +B on (i, i) and (j, j) and -B on (i, j)
// and (j, i). J is symmetric; SimplicialLDLT factorises it (the pattern, which only changes
// when the neighbour list is rebuilt, is analysed once per build).
//
// Rods follow the whole law of rod_law.h in every iteration from the plastic state committed
// at the start of the step (a return mapping from the same state, so the converged step is
// the one the explicit kernel would take for that strain increment), with the tangent
// modulus E or E H / (E + H) on the plastic branch; the state, the plastic work and its heat,
// and breakage (eq. 5) are committed once, at the converged positions. Hertz contacts are
// the frictionless normal law with its dashpot.
//
// Energy: kinetic, elastic and plastic terms are exact functions of the state; the viscous
// work is the trapezoid of the viscous power over the step, as is the external work of the
// held particles (Simulation::step), which is what Newmark's kinetic-energy update does with
// the forces, so the balance closes to O(h^2).
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "solver/simulation.h"

namespace demcal::solver {

struct Simulation::NewmarkWorkspace {
  std::vector<int> dof;  // first of the three unknowns of particle i; -1 for a held particle
  int dofs = 0;
  double min_radius = 0;
  std::vector<double> x0, y0, z0, vx0, vy0, vz0, ax0, ay0, az0;  // the state at the start of the step
  std::vector<double> xb, yb, zb;  // positions before the current Newton correction
  // The Jacobian's entries arrive as a stream of (row, col, value) in a fixed order (pairs in
  // list order, then the diagonal mass terms). The first stream after a neighbour-list build
  // goes through triplets to make the sparse pattern; for it, slot[k] records where the k-th
  // entry landed, so that later streams add straight into the matrix's values.
  bool building = true;
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<int> slot;
  std::size_t cursor = 0;
  Eigen::SparseMatrix<double> jacobian;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  Eigen::VectorXd residual, correction;
  std::uint64_t analysed_for_build = std::numeric_limits<std::uint64_t>::max();
  // Modified Newton: the factorisation is kept across iterations and steps while it still
  // converges fast (the tangent of a quasi-static elastic problem hardly changes), and made
  // anew when the pattern changed or an iteration with the old one reduced the residual by
  // less than a factor of 4.
  bool factorized = false;
  bool refactor = false;

  void emit(int row, int col, double value) {
    if (building) {
      triplets.emplace_back(row, col, value);
    } else {
      jacobian.valuePtr()[slot[cursor++]] += value;
    }
  }
  void start_stream() {
    if (building) {
      triplets.clear();
    } else {
      std::fill(jacobian.valuePtr(), jacobian.valuePtr() + jacobian.nonZeros(), 0.0);
      cursor = 0;
    }
  }
  // Ends a stream: on the first one, builds the matrix and the slots, and analyses the pattern.
  void finish_stream() {
    if (!building) return;
    jacobian.resize(dofs, dofs);
    jacobian.setFromTriplets(triplets.begin(), triplets.end());
    jacobian.makeCompressed();
    slot.resize(triplets.size());
    const int* outer = jacobian.outerIndexPtr();
    const int* inner = jacobian.innerIndexPtr();
    for (std::size_t k = 0; k < triplets.size(); ++k) {
      const int c = triplets[k].col();
      slot[k] = static_cast<int>(std::lower_bound(inner + outer[c], inner + outer[c + 1], triplets[k].row()) - inner);
    }
    ldlt.analyzePattern(jacobian);
    building = false;
    factorized = false;
  }
};

Simulation::Simulation() = default;
Simulation::~Simulation() = default;

namespace {

// B = g I + (a - g) n n^T for the pair (i, j) into the Jacobian, on the unknowns that exist.
template <class Sink>
void add_pair_block(Sink& out, int di, int dj, double a, double g, const double n[3]) {
  double block[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) block[r][c] = (a - g) * n[r] * n[c] + (r == c ? g : 0.0);
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const double b = block[r][c];
      if (di >= 0) out.emit(di + r, di + c, b);
      if (dj >= 0) out.emit(dj + r, dj + c, b);
      if (di >= 0 && dj >= 0) {
        out.emit(di + r, dj + c, -b);
        out.emit(dj + r, di + c, -b);
      }
    }
  }
}

}  // namespace

double Simulation::newmark_forces(bool commit, bool assemble) {
  NewmarkWorkspace& w = *newmark_;
  Particles& p = p_;
  const std::size_t n = p.size();
  std::fill(p.fx.begin(), p.fx.end(), 0.0), std::fill(p.fy.begin(), p.fy.end(), 0.0);
  std::fill(p.fz.begin(), p.fz.end(), 0.0);
  std::fill(p.tx.begin(), p.tx.end(), 0.0), std::fill(p.ty.begin(), p.ty.end(), 0.0);
  std::fill(p.tz.begin(), p.tz.end(), 0.0);
  if (assemble) w.start_stream();
  const double c2 = 2.0 / dt_;
  const RodLawCoefficients& law = rod_law_;
  const double tangent_plastic = law.modulus * law.plastic_modulus / (law.modulus + law.plastic_modulus);
  const double beta_half = options_.heat.enabled ? 0.5 * options_.heat.taylor_quinney : 0.0;
  double viscous_power = 0;
  const double zero_n[3] = {0, 0, 0};
  const PeriodicY per = periodic_y();  // minimum image along y, as in the explicit loops

  for (std::uint32_t i = 0; i < n; ++i) {
    const int di = w.dof[i];
    for (std::uint32_t r = rods_.row_start[i]; r < rods_.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods_.second[r];
      const int dj = w.dof[j];
      if (rods_.broken[r]) {
        if (assemble) add_pair_block(w, di, dj, 0, 0, zero_n);  // keeps the pattern
        continue;
      }
      const double d[3] = {p.x[j] - p.x[i], per.image(p.y[j] - p.y[i]), p.z[j] - p.z[i]};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double inv_l0 = rods_.inv_rest_length[r];
      const double strain = len * inv_l0 - 1.0;
      const double area = rods_.area[r];
      const double ep = rods_.plastic_strain[r];
      if (commit && rod_breaks(law, strain)) {
        rods_.broken[r] = 1;
        ++rods_.broken_count;
        broken_energy_ += rod_elastic_energy_density(law, strain, ep) * area / inv_l0;
        rebuild_requested_ = true;
        continue;
      }
      const RodStressUpdate u = rod_stress(law, strain, ep);
      const double nv[3] = {d[0] / len, d[1] / len, d[2] / len};
      const double c = rods_.damping[r];
      const double vn = (p.vx[j] - p.vx[i]) * nv[0] + (p.vy[j] - p.vy[i]) * nv[1] + (p.vz[j] - p.vz[i]) * nv[2];
      const double phi = u.stress * area + c * vn;
      viscous_power += c * vn * vn;
      p.fx[i] += phi * nv[0], p.fy[i] += phi * nv[1], p.fz[i] += phi * nv[2];
      p.fx[j] -= phi * nv[0], p.fy[j] -= phi * nv[1], p.fz[j] -= phi * nv[2];
      if (assemble) {
        const double modulus = u.plastic_strain != ep ? tangent_plastic : law.modulus;
        add_pair_block(w, di, dj, modulus * area * inv_l0 + c2 * c, phi / len, nv);
      }
      if (commit && u.plastic_strain != ep) {
        rods_.plastic_strain[r] = u.plastic_strain;
        const double work = u.plastic_work * area / inv_l0;
        rods_.plastic_work[r] += work;
        plastic_ += work;
        const double q = beta_half * work;
        heat_pending_[i] += q, heat_pending_[j] += q;
        heat_generated_ += 2.0 * q;
      }
    }
    for (std::uint32_t k = nl_.row_start[i]; k < nl_.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl_.second[k];
      const int dj = w.dof[j];
      const double d[3] = {p.x[j] - p.x[i], per.image(p.y[j] - p.y[i]), p.z[j] - p.z[i]};
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double sum = p.radius[i] + p.radius[j];
      if (d2 >= sum * sum) {
        if (assemble) add_pair_block(w, di, dj, 0, 0, zero_n);
        continue;
      }
      const double len = std::sqrt(d2);
      const double nv[3] = {d[0] / len, d[1] / len, d[2] / len};
      const double overlap = sum - len;
      const HertzPair hp = hertz_.pair(p.radius[i], p.radius[j], p.inv_mass[i], p.inv_mass[j]);
      const double rate = -((p.vx[j] - p.vx[i]) * nv[0] + (p.vy[j] - p.vy[i]) * nv[1] + (p.vz[j] - p.vz[i]) * nv[2]);
      const double fn = hertz_normal_force(hp, overlap, rate);
      viscous_power += (fn - hp.stiffness * overlap * std::sqrt(overlap)) * rate;
      const double phi = -fn;  // repulsion pushes i away from j
      p.fx[i] += phi * nv[0], p.fy[i] += phi * nv[1], p.fz[i] += phi * nv[2];
      p.fx[j] -= phi * nv[0], p.fy[j] -= phi * nv[1], p.fz[j] -= phi * nv[2];
      if (assemble) {
        const bool active = fn > 0;
        const double a = active ? hertz_normal_stiffness(hp, overlap) + c2 * hp.damping * std::sqrt(std::sqrt(overlap)) : 0.0;
        add_pair_block(w, di, dj, a, active ? phi / len : 0.0, nv);
      }
    }
  }
  return viscous_power;
}

bool Simulation::newmark_step() {
  const auto clock0 = std::chrono::steady_clock::now();
  Particles& p = p_;
  const std::size_t n = p.size();
  // The unknowns are the free particles: a particle fixed or given a prescribed velocity
  // since the workspace was made (a clamp that starts to pull) must leave them, or the step
  // would move it by its forces instead of its velocity. O(n), against a factorisation.
  if (newmark_) {
    for (std::size_t i = 0; i < n; ++i) {
      if ((p.inv_mass[i] > 0) != (newmark_->dof[i] >= 0)) {
        newmark_.reset();
        break;
      }
    }
  }
  if (!newmark_) {
    newmark_ = std::make_unique<NewmarkWorkspace>();
    NewmarkWorkspace& w = *newmark_;
    w.dof.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      if (p.inv_mass[i] > 0) w.dof[i] = 3 * w.dofs++;
    }
    w.dofs *= 3;
    w.min_radius = *std::min_element(p.radius.begin(), p.radius.end());
    for (auto* v : {&w.x0, &w.y0, &w.z0, &w.vx0, &w.vy0, &w.vz0, &w.ax0, &w.ay0, &w.az0, &w.xb, &w.yb, &w.zb}) {
      v->assign(n, 0.0);
    }
    w.residual.resize(w.dofs), w.correction.resize(w.dofs);
  }
  NewmarkWorkspace& w = *newmark_;
  if (std::isnan(newmark_viscous_power_)) newmark_viscous_power_ = newmark_forces(false, false);
  const double h = dt_, c2 = 2.0 / h, c4 = 4.0 / (h * h);
  for (std::size_t i = 0; i < n; ++i) {
    w.x0[i] = p.x[i], w.y0[i] = p.y[i], w.z0[i] = p.z[i];
    w.vx0[i] = p.vx[i], w.vy0[i] = p.vy[i], w.vz0[i] = p.vz[i];
    w.ax0[i] = p.fx[i] * p.inv_mass[i], w.ay0[i] = p.fy[i] * p.inv_mass[i], w.az0[i] = p.fz[i] * p.inv_mass[i];
    // Held particles move with their own velocity; free ones start from a1 = a0.
    const double s = w.dof[i] >= 0 ? 0.5 * h * h : 0.0;
    p.x[i] += h * p.vx[i] + s * w.ax0[i], p.y[i] += h * p.vy[i] + s * w.ay0[i], p.z[i] += h * p.vz[i] + s * w.az0[i];
  }
  if (w.analysed_for_build != nl_.revision()) {
    w.building = true;  // the pair lists changed: the next stream makes a new pattern
    w.analysed_for_build = nl_.revision();
  }

  const double tol = options_.newmark.tolerance;
  // Residual R = M a1(x) - f(x, v1(x)) at the current positions (stored negated, as the
  // right-hand side of J dx = -R), the tangent's triplets with it; returns max |R| and sets
  // `scale` to the largest force or inertia term.
  double scale = 0;
  const auto evaluate = [&]() {
    for (std::size_t i = 0; i < n; ++i) {
      if (w.dof[i] < 0) continue;
      p.vx[i] = c2 * (p.x[i] - w.x0[i]) - w.vx0[i];
      p.vy[i] = c2 * (p.y[i] - w.y0[i]) - w.vy0[i];
      p.vz[i] = c2 * (p.z[i] - w.z0[i]) - w.vz0[i];
    }
    newmark_forces(false, true);
    scale = 0;
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int di = w.dof[i];
      if (di < 0) continue;
      const double m = p.mass[i];
      const double a[3] = {c4 * (p.x[i] - w.x0[i] - h * w.vx0[i]) - w.ax0[i],
                           c4 * (p.y[i] - w.y0[i] - h * w.vy0[i]) - w.ay0[i],
                           c4 * (p.z[i] - w.z0[i] - h * w.vz0[i]) - w.az0[i]};
      const double f[3] = {p.fx[i], p.fy[i], p.fz[i]};
      for (int c = 0; c < 3; ++c) {
        const double r = m * a[c] - f[c];
        w.residual[di + c] = -r;
        worst = std::max(worst, std::abs(r));
        scale = std::max({scale, std::abs(f[c]), std::abs(m * a[c])});
      }
      for (int c = 0; c < 3; ++c) w.emit(di + c, di + c, c4 * m);
    }
    w.finish_stream();
    return std::isfinite(worst) ? worst : std::numeric_limits<double>::infinity();
  };
  const auto move = [&](double alpha) {
    for (std::size_t i = 0; i < n; ++i) {
      const int di = w.dof[i];
      if (di < 0) continue;
      p.x[i] = w.xb[i] + alpha * w.correction[di], p.y[i] = w.yb[i] + alpha * w.correction[di + 1];
      p.z[i] = w.zb[i] + alpha * w.correction[di + 2];
    }
  };
  bool converged = false;
  int iteration = 0;
  double residual_max = evaluate();
  while (std::isfinite(residual_max) && iteration < options_.newmark.max_iterations) {
    if (residual_max <= tol * scale) {
      converged = true;
      break;
    }
    ++iteration;
    const bool fresh = !w.factorized || w.refactor;
    if (fresh) {
      w.ldlt.factorize(w.jacobian);
      if (w.ldlt.info() != Eigen::Success) break;
      w.factorized = true, w.refactor = false;
      ++factorizations_;
    }
    w.correction = w.ldlt.solve(w.residual);
    double correction_max = w.correction.cwiseAbs().maxCoeff();
    if (!std::isfinite(correction_max)) break;
    // Backtracking: a rod switching between its elastic and plastic branches (or a contact
    // opening) can make the full Newton step overshoot; halve it until the residual drops.
    w.xb = p.x, w.yb = p.y, w.zb = p.z;
    double alpha = 1.0, trial = 0;
    for (int halving = 0;; ++halving) {
      move(alpha);
      trial = evaluate();
      if (trial < residual_max || halving == 8) break;
      alpha *= 0.5;
    }
    if (alpha * correction_max <= tol * w.min_radius) {
      residual_max = trial;
      converged = std::isfinite(residual_max);
      break;
    }
    // Not converged yet: an old factorisation that no longer cuts the residual by 4 is renewed.
    if (!fresh && !(trial < 0.25 * residual_max)) w.refactor = true;
    residual_max = trial;
  }
  if (!converged) {
    // Leave the state of the start of the step, so what the caller sees is consistent.
    for (std::size_t i = 0; i < n; ++i) {
      p.x[i] = w.x0[i], p.y[i] = w.y0[i], p.z[i] = w.z0[i];
      p.vx[i] = w.vx0[i], p.vy[i] = w.vy0[i], p.vz[i] = w.vz0[i];
    }
    newmark_forces(false, false);
    char line[240];
    std::snprintf(line, sizeof line,
                  "implicit step did not converge at step %llu, t = %.6e s: residual force %.3e N after %d Newton "
                  "iterations (newmark.max_iterations; try a smaller time_step)",
                  static_cast<unsigned long long>(step_), time_, residual_max, iteration);
    solver_failure_ = line;
    return false;
  }
  double moved2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (w.dof[i] >= 0) {
      p.vx[i] = c2 * (p.x[i] - w.x0[i]) - w.vx0[i];
      p.vy[i] = c2 * (p.y[i] - w.y0[i]) - w.vy0[i];
      p.vz[i] = c2 * (p.z[i] - w.z0[i]) - w.vz0[i];
    }
    const double dx = p.x[i] - w.x0[i], dy = p.y[i] - w.y0[i], dz = p.z[i] - w.z0[i];
    moved2 = std::max(moved2, dx * dx + dy * dy + dz * dz);
  }
  const double power = newmark_forces(true, false);
  viscous_ += 0.5 * h * (newmark_viscous_power_ + power);
  newmark_viscous_power_ = power;
  newton_iterations_ = iteration;
  max_newton_iterations_ = std::max(max_newton_iterations_, iteration);
  phases_.integration += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  const auto clock1 = std::chrono::steady_clock::now();
  update_neighbors(std::sqrt(moved2));
  phases_.neighbor += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock1).count();
  return true;
}

}  // namespace demcal::solver
