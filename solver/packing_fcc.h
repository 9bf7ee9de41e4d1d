#pragma once
// The chapter's deterministic packing (section 14.3.2.3): mono-disperse spheres on a
// face-centred cubic lattice, touching their 12 nearest neighbours. A lattice site sits at
// the box's corner (origin), cube axes along x, y, z, lattice constant a = 2 sqrt(2) r, and
// every site with 0 <= x <= size_x (and likewise y, z) is kept -- the same sites as LAMMPS's
// `lattice fcc a` + `create_atoms` in that box (shared/bench/bonded-block.md).
// Packing fraction pi / (3 sqrt 2) = 0.7405; a^3 / 4 of volume per particle.
#include <cstddef>

#include "solver/particles.h"

namespace demcal::solver {

struct FccBlock {
  double radius = 0.4e-3;                       // [m]
  double size_x = 10e-3, size_y = 10e-3, size_z = 55e-3;  // box from the origin [m]
  double origin_x = 0, origin_y = 0, origin_z = 0;         // shifts the whole block [m]
};

inline constexpr double kFccPackingFraction = 0.74048048969306104;  // pi / (3 sqrt 2)
// Bulk conductivity of an fcc lattice over the per-contact lambda of eq. (7): kappa = 4 G / a
// with G = lambda pi r^2 / (2 r), a = 2 sqrt 2 r, i.e. pi / sqrt 2 (verification.md, Heat).
inline constexpr double kFccConductivityFactor = 2.2214414690791831;

[[nodiscard]] double fcc_lattice_constant(double radius);

// Appends the block's spheres to `particles` (unit density, zero heat capacity: the
// Simulation gives them the material's mass and heat capacity). Sites are ordered z-major
// (then y, then x), so bonded neighbours have nearby indices and the rod loops stream.
// Returns the number of particles added.
std::size_t add_fcc_block(Particles& particles, const FccBlock& block);

}  // namespace demcal::solver
