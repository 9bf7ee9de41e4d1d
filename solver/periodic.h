#pragma once
// A periodic boundary along y (issue 4: the cutting slice's sides). Positions are never
// wrapped: a particle may drift past the period, and every pair vector takes the minimum
// image, dy - L round(dy / L); the cell grid bins y modulo L. So the motion, the bounds of the
// neighbour list's displacement test and the meshes (which span the period plus a margin) are
// unchanged, and a particle that crosses the boundary keeps its rods and contacts.
// Valid while no pair interacts across more than half the period: Simulation::create refuses
// a period below twice the neighbour cut-off (2 r_max + skin).
#include <cmath>

namespace demcal::solver {

struct PeriodicY {
  double length = 0;  // period L [m]; 0: no periodic boundary
  double origin = 0;  // the period covers [origin, origin + L) [m]

  [[nodiscard]] bool on() const noexcept { return length > 0; }
  // Minimum image of a y separation.
  [[nodiscard]] double image(double dy) const noexcept { return length > 0 ? dy - length * std::nearbyint(dy / length) : dy; }
  // y folded into [origin, origin + L).
  [[nodiscard]] double fold(double y) const noexcept {
    if (length <= 0) return y;
    const double u = y - origin;
    return origin + (u - length * std::floor(u / length));
  }
};

}  // namespace demcal::solver
