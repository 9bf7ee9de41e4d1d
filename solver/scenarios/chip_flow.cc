#include "solver/scenarios/chip_flow.h"

namespace demcal::solver {

void ChipFlowTally::add(const RakeFaceFrame& face, const ChipFlowWindow& window, std::span<const double> x,
                        std::span<const double> z, std::span<const double> vx, std::span<const double> vz,
                        std::span<const unsigned char> in_chip, double tool_vx, double tool_vz) {
  ++samples;
  for (std::size_t i = 0; i < in_chip.size(); ++i) {
    if (in_chip[i] == 0) continue;
    const double ex = x[i] - face.edge_x, ez = z[i] - face.edge_z;
    const double along = ex * face.up_x + ez * face.up_z, normal = ex * face.normal_x + ez * face.normal_z;
    if (along < window.along_min || along > window.along_max || normal <= 0 || normal > window.normal_max) continue;
    spheres += 1;
    along_speed += (vx[i] - tool_vx) * face.up_x + (vz[i] - tool_vz) * face.up_z;
  }
}

std::optional<double> ChipFlowTally::thickness(const ChipFlowWindow& window, double area_per_sphere) const {
  if (samples == 0 || !(window.along_max > window.along_min)) return std::nullopt;
  return spheres / static_cast<double>(samples) * area_per_sphere / (window.along_max - window.along_min);
}

std::optional<double> ChipFlowTally::flow_compression(double cutting_speed) const {
  if (!(along_speed > 0)) return std::nullopt;
  return cutting_speed * spheres / along_speed;
}

}  // namespace demcal::solver
