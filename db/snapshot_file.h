#pragma once
// Particle snapshots in a point's HDF5 file (issue 8), and the XDMF file that lets ParaView
// (or VisIt) open them as a time series with no plug-in. Layout (docs/schema.md):
//
//   /snapshots                     group; attributes schedule ("every=200", "frames=50"),
//                                  particles, rods, bodies, frames (counts)
//   /snapshots/time [F], step [F]  the frames' simulated time [s] and step number
//   /snapshots/radius [N]          particle radii [m] (constant over a run)
//   /snapshots/rod_cells [M,2]     rod end particles (uint32), the line cells
//   /snapshots/body_<b>_triangles [T,3]  triangle vertex indices (int32) of rigid body b
//   /snapshots/frame_<k>/          one group per frame k = 000000, 000001, ...
//       position, velocity, displacement [N,3]  [m], [m/s], [m]
//       temperature [N] [K], plastic_strain [N] (largest |eps_p| of its rods),
//       broken_rods [N] (int32, broken rods at the particle), held [N] (uint8: 0 free,
//       1 fixed, 2 moved at a prescribed velocity: tools, strikers and clamps built of spheres)
//       rod_broken [M] (uint8), rod_plastic_strain [M]
//       body_<b>_vertices [V,3]  the body's mesh vertices in the world [m]
//
// SnapshotWriter creates the file; write_series_file (series_file.h) may then take it over as
// the base of the point's series file, so both live in one file. The solver knows nothing of
// this: runner/ copies each captured Simulation frame into a SnapshotFrame.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "db/result.h"

namespace demcal::db {

// What is constant over the run, written with the first frame.
struct SnapshotStatic {
  std::string schedule;                       // "every=200" or "frames=50"
  std::vector<double> radius;                 // [N]
  std::vector<std::uint32_t> rod_cells;       // [2 M]: i0 j0 i1 j1 ...
  std::vector<std::vector<std::int32_t>> body_triangles;  // per body [3 T]
};

struct SnapshotFrame {
  double time = 0;
  std::int64_t step = 0;
  std::vector<double> position, velocity, displacement;  // [3 N] xyz xyz ...
  std::vector<double> temperature, plastic_strain;       // [N]
  std::vector<std::int32_t> broken_rods;                 // [N]
  std::vector<std::uint8_t> held;                        // [N] 0 free, 1 fixed, 2 prescribed (a tool)
  std::vector<std::uint8_t> rod_broken;                  // [M]
  std::vector<double> rod_plastic_strain;                // [M]
  std::vector<std::vector<double>> body_vertices;        // per body [3 V]
};

class SnapshotWriter {
 public:
  // Creates (truncates) the file at `path`, in the format series files use.
  static Result<SnapshotWriter> create(const std::string& path);
  SnapshotWriter(SnapshotWriter&&) noexcept;
  SnapshotWriter& operator=(SnapshotWriter&&) noexcept;
  ~SnapshotWriter();

  // The first call also writes `constants` (later calls ignore it). Sizes must match.
  Status append(const SnapshotStatic& constants, const SnapshotFrame& frame);
  // Writes the time and step arrays and the counts, and closes the file.
  Status finish();
  [[nodiscard]] std::size_t frames() const noexcept;
  [[nodiscard]] const std::string& path() const noexcept;

 private:
  struct Impl;
  explicit SnapshotWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct SnapshotIndex {
  std::string schedule;
  std::size_t particles = 0, rods = 0;
  std::vector<double> time;
  std::vector<std::int64_t> step;
  std::vector<std::size_t> body_triangles, body_vertices;  // per body
};

// True when the file has a /snapshots group (an unreadable file is an error).
Result<bool> has_snapshots(const std::string& path);
Result<SnapshotIndex> read_snapshot_index(const std::string& path);
Result<SnapshotStatic> read_snapshot_static(const std::string& path);
Result<SnapshotFrame> read_snapshot_frame(const std::string& path, std::size_t frame);

// Writes the XDMF 3 file for the snapshots of `h5_path` at `xdmf_path` (atomically), with
// HDF5 references relative to the XDMF file's folder: a temporal collection of frames, each a
// spatial collection of grids "particles" (Polyvertex), "rods" (Polyline, 2 nodes per cell,
// on the particles' positions) and "body_<b>" (Triangle).
Status write_xdmf(const std::string& h5_path, const std::string& xdmf_path);

}  // namespace demcal::db
