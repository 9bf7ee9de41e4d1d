#include "solver/packing_fcc.h"

#include <array>
#include <cmath>

namespace demcal::solver {

double fcc_lattice_constant(double radius) { return 2.0 * std::sqrt(2.0) * radius; }

std::size_t add_fcc_block(Particles& particles, const FccBlock& block) {
  const double a = fcc_lattice_constant(block.radius);
  // A site on the box's far face must count as inside although a * n rounds either way.
  const double tol = 1e-9 * a;
  const auto cells = [&](double size) { return static_cast<long>(std::floor(size / a + 1e-9)) + 1; };
  const long nx = cells(block.size_x), ny = cells(block.size_y), nz = cells(block.size_z);
  // The four basis sites of the cubic cell; listed so that each z half-layer comes together.
  static constexpr std::array<std::array<double, 3>, 4> kBasis{
      {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}}};
  const std::size_t before = particles.size();
  for (long k = 0; k < nz; ++k) {
    for (int half = 0; half < 2; ++half) {
      for (long j = 0; j < ny; ++j) {
        for (long i = 0; i < nx; ++i) {
          for (int b = 0; b < 4; ++b) {
            if ((kBasis[b][2] > 0) != (half == 1)) continue;
            const double x = (i + kBasis[b][0]) * a, y = (j + kBasis[b][1]) * a, z = (k + kBasis[b][2]) * a;
            if (x > block.size_x + tol || y > block.size_y + tol || z > block.size_z + tol) continue;
            particles.add(block.origin_x + x, block.origin_y + y, block.origin_z + z, block.radius, 1.0, 0.0, 0.0);
          }
        }
      }
    }
  }
  return particles.size() - before;
}

}  // namespace demcal::solver
