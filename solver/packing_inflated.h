#pragma once
// The chapter's random packing (section 14.3.2.3, second random approach): "a containment
// holding an aggregate of particles, which is sufficiently smaller in volume than the
// containment. In the course of the simulation, the particles are inflated and move randomly
// within the box. Increasing particle radii cause increasing pressure on the box walls, which
// is used as a trigger to stop the simulation as soon as a pre-defined pressure threshold is
// reached."
//
// Here: particles are placed uniformly at random (seeded std::mt19937_64, drawn from its raw
// 64-bit stream, so a seed gives the same packing bit for bit on the same build) at radii
// filling 30% of the box, then inflated by a common factor in stages under a frictionless
// linear repulsion k delta between spheres and against the six walls. After each inflation the
// spheres move by FIRE, a damped dynamics that stops when the forces balance (O'Hern et al.,
// Phys. Rev. E 68 (2003) 011306, the quasi-static limit of "inflated while they move"), so the
// wall pressure read is static, free of the collision and drag pressures a fast-moving packing
// shows. Stages grow by 2% while loose, 0.5% once contacts form and 0.1% once they carry load;
// if a stage overshoots, the scale is bracketed. The packing is frozen at the first stage whose
// wall pressure lies in [threshold, 3 threshold].
// The pressure is dimensionless, P / E_rep with E_rep = k / mean_radius: a threshold of 1e-4
// leaves overlaps of a few 1e-3 of the radius whatever the material.
//
// Units: SI (metres) for the box and the radii; the growth loop runs in units of the mean
// radius internally.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "solver/parameter_error.h"
#include "solver/result.h"

namespace demcal::solver {

struct InflatedPackingOptions {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();        // box corner [m]
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(1e-2);  // opposite corner [m]
  double mean_radius = 4e-4;        // [m], mean of the radius distribution the particles grow towards
  double radius_spread = 0.0;       // [1] in [0, 0.5]: radii uniform in mean * [1 - spread, 1 + spread]
  std::size_t count = 0;            // particles; 0 = box volume * target_fraction / mean sphere volume
  double target_fraction = 0.59;    // [1], only to derive `count` when it is 0 (0.59: what a mono-disperse
                                    // packing reaches in a box 25 diameters wide, so radii end near mean_radius)
  double pressure_threshold = 1e-4; // [1], wall pressure / E_rep at which growth stops, in (0, 0.01]
  std::uint64_t seed = 1;
  std::size_t max_steps = 200000;   // force evaluations; a run that has not settled by then is refused

  [[nodiscard]] std::optional<ParameterError> validate() const;
};

struct InflatedPacking {
  std::vector<double> x, y, z, radius;  // [m]
  double packing_fraction = 0;   // [1], sphere volume / box volume
  double coordination = 0;       // [1], mean number of touching neighbours (overlap > 0) per particle
  double rattler_fraction = 0;   // [1], particles with fewer than 4 contacts (walls included)
  double wall_pressure = 0;      // [1], P / E_rep of the frozen packing, in [threshold, 3 threshold]
  double max_overlap = 0;        // [1], largest sphere-sphere overlap / mean radius
  double radius_scale = 0;       // [1], final radii / the drawn target radii
  std::size_t steps = 0;         // force evaluations taken
};

// Refuses invalid options (naming the field) and a run that does not reach the threshold
// within max_steps.
[[nodiscard]] Result<InflatedPacking, ParameterError> make_inflated_packing(const InflatedPackingOptions& options);

}  // namespace demcal::solver
