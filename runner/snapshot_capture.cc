#include "runner/snapshot_capture.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "solver/simulation.h"

namespace demcal::runner {

std::optional<solver::SnapshotSchedule> parse_snapshot_schedule(const std::string& text) {
  solver::SnapshotSchedule s;
  const auto eq = text.find('=');
  if (eq == std::string::npos) return std::nullopt;
  const std::string kind = text.substr(0, eq);
  if (kind == "every") s.kind = solver::SnapshotSchedule::Kind::kEvery;
  else if (kind == "frames") s.kind = solver::SnapshotSchedule::Kind::kFrames;
  else return std::nullopt;
  const char* first = text.data() + eq + 1;
  const char* last = text.data() + text.size();
  auto [end, ec] = std::from_chars(first, last, s.n);
  if (ec != std::errc() || end != last || s.n == 0) return std::nullopt;
  if (s.kind == solver::SnapshotSchedule::Kind::kFrames && s.n < 2) return std::nullopt;
  return s;
}

std::string to_string(const solver::SnapshotSchedule& s) {
  switch (s.kind) {
    case solver::SnapshotSchedule::Kind::kEvery: return "every=" + std::to_string(s.n);
    case solver::SnapshotSchedule::Kind::kFrames: return "frames=" + std::to_string(s.n);
    case solver::SnapshotSchedule::Kind::kOff: break;
  }
  return "";
}

std::string SnapshotCapture::capture(const solver::Simulation& sim) {
  const solver::Particles& p = sim.particles();
  const solver::Rods& rods = sim.rods();
  const std::size_t n = p.size(), m = rods.size();
  const auto& bodies = sim.bodies();
  if (!have_constants_) {
    constants_.schedule = schedule_;
    constants_.radius = p.radius;
    constants_.rod_cells.resize(2 * m);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
        constants_.rod_cells[2 * r] = static_cast<std::uint32_t>(i);
        constants_.rod_cells[2 * r + 1] = rods.second[r];
      }
    }
    for (const auto& body : bodies) {
      std::vector<std::int32_t> t;
      t.reserve(3 * body.mesh().triangles.size());
      for (const auto& tri : body.mesh().triangles) t.insert(t.end(), tri.begin(), tri.end());
      constants_.body_triangles.push_back(std::move(t));
    }
    frame_.position.resize(3 * n);
    frame_.velocity.resize(3 * n);
    frame_.displacement.resize(3 * n);
    frame_.temperature.resize(n);
    frame_.plastic_strain.resize(n);
    frame_.broken_rods.resize(n);
    frame_.held.resize(n);
    frame_.rod_broken.resize(m);
    frame_.rod_plastic_strain.resize(m);
    frame_.body_vertices.resize(bodies.size());
    have_constants_ = true;
  }
  if (constants_.radius.size() != n || constants_.rod_cells.size() != 2 * m ||
      constants_.body_triangles.size() != bodies.size()) {
    return "the particle, rod or body count changed during the run";
  }
  frame_.time = sim.time();
  frame_.step = static_cast<std::int64_t>(sim.steps());
  for (std::size_t i = 0; i < n; ++i) {
    frame_.position[3 * i] = p.x[i];
    frame_.position[3 * i + 1] = p.y[i];
    frame_.position[3 * i + 2] = p.z[i];
    frame_.velocity[3 * i] = p.vx[i];
    frame_.velocity[3 * i + 1] = p.vy[i];
    frame_.velocity[3 * i + 2] = p.vz[i];
    frame_.displacement[3 * i] = p.x[i] - p.x0[i];
    frame_.displacement[3 * i + 1] = p.y[i] - p.y0[i];
    frame_.displacement[3 * i + 2] = p.z[i] - p.z0[i];
  }
  std::copy(p.temperature.begin(), p.temperature.end(), frame_.temperature.begin());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t f = p.flags[i];
    frame_.held[i] = (f & solver::kParticlePrescribed) != 0 ? 2 : (f & solver::kParticleFixed) != 0 ? 1 : 0;
  }
  std::fill(frame_.plastic_strain.begin(), frame_.plastic_strain.end(), 0.0);
  std::fill(frame_.broken_rods.begin(), frame_.broken_rods.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t r = rods.row_start[i]; r < rods.row_start[i + 1]; ++r) {
      const std::uint32_t j = rods.second[r];
      const double eps = std::abs(rods.plastic_strain[r]);
      frame_.rod_plastic_strain[r] = rods.plastic_strain[r];
      frame_.rod_broken[r] = rods.broken[r];
      if (rods.broken[r] != 0) {
        ++frame_.broken_rods[i];
        ++frame_.broken_rods[j];
      }
      frame_.plastic_strain[i] = std::max(frame_.plastic_strain[i], eps);
      frame_.plastic_strain[j] = std::max(frame_.plastic_strain[j], eps);
    }
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& vertices = bodies[b].mesh().vertices;
    auto& out = frame_.body_vertices[b];
    out.resize(3 * vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) {
      const Eigen::Vector3d w = bodies[b].to_world(vertices[v]);
      out[3 * v] = w.x();
      out[3 * v + 1] = w.y();
      out[3 * v + 2] = w.z();
    }
  }
  if (db::Status s = writer_.append(constants_, frame_); !s) return s.error().message;
  return "";
}

}  // namespace demcal::runner
