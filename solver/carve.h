#pragma once
// Carving a packing before its rods are built (issue 3, "Packings": "geometry cut-outs (a
// V-notch, a block minus a region) by carving particles out of the packing"): a region says
// which particles go, carve_kept() returns the indices that stay, keep_particles() compacts a
// Particles store to them. Set-up code only (a std::function per particle is fine here).
//
// A particle is removed when its centre lies in the region; a region can be grown by a
// margin [m] (e.g. a particle radius) to also remove spheres that only poke into it.
// Units: metres; angles in degrees.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "solver/parameter_error.h"
#include "solver/particles.h"

namespace demcal::solver {

// true: the particle at (x, y, z) with radius r is removed.
using CarveRegion = std::function<bool(double x, double y, double z, double r)>;

// A V-notch across the specimen (the Charpy notch: ISO 148-1 / ASTM E23 give 2 mm deep, 45
// degrees, 0.25 mm root radius). It cuts into the face normal to `face_axis` at coordinate
// `face_position`, the material lying below it (face_side = +1: the face is the specimen's
// upper side along face_axis; -1: its lower side). The notch's mid-plane is normal to
// `length_axis` at `position`, and it runs through along the third axis. Its flanks open at
// `opening_angle` and meet in a circular root of `root_radius` whose bottom is `depth` below
// the face.
struct VNotch {
  int face_axis = 2;            // 0 = x, 1 = y, 2 = z
  int face_side = +1;           // +1 or -1
  double face_position = 10e-3; // [m]
  int length_axis = 0;          // 0, 1 or 2, not face_axis
  double position = 27.5e-3;    // [m] along length_axis
  double depth = 2e-3;          // [m], > 0
  double opening_angle = 45.0;  // [deg], in (0, 180)
  double root_radius = 0.25e-3; // [m], in [0, depth]
  double margin = 0.0;          // [m], >= 0: grows the notch by this much all round

  [[nodiscard]] std::optional<ParameterError> validate() const;
  // Whether a point lies in the notch (grown by margin).
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const;
};

[[nodiscard]] CarveRegion v_notch_region(const VNotch& notch);
// Removes every centre beyond the plane through `point` on the side `normal` points to
// (normal need not be unit): (c - point) . n / |n| > -margin.
[[nodiscard]] CarveRegion half_space_region(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                            double margin = 0.0);
// Removes centres inside the axis-aligned box [lower, upper] grown by margin [m].
[[nodiscard]] CarveRegion box_region(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double margin = 0.0);

// Indices (ascending) of the particles the region does not remove.
[[nodiscard]] std::vector<std::size_t> carve_kept(std::span<const double> x, std::span<const double> y,
                                                  std::span<const double> z, std::span<const double> radius,
                                                  const CarveRegion& remove);
[[nodiscard]] std::vector<std::size_t> carve_kept(const Particles& p, const CarveRegion& remove);

// Keeps only the particles at `kept` (ascending, as carve_kept returns them), in that order,
// in every field of p. Indices change: carve before rods, contacts or probes refer to them.
void keep_particles(Particles& p, const std::vector<std::size_t>& kept);

}  // namespace demcal::solver
