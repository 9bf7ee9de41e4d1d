#pragma once
// The chip's thickness and speed on the rake face, averaged over time (cutting_rig.h).
//
// A chip forms in bursts (measured: the speed of the quick preset's chip up the face swings
// between 0.07 and 1.3 v_c from one sample to the next), so one look at it says little; the
// tally adds up, at every sample of the steady window, the spheres that lie in a window of the
// face past the shear zone and their speeds up the face relative to the tool.
//
// - Thickness by the material's amount (as a chip is weighed): the mean number of spheres in
//   the window times the area each stands for in the cut's plane (its volume over the slice's
//   width), over the window's length along the face. Voids count as no material, and a chip
//   that curls away beyond the window is not read as thick.
// - Compression by the flow: in the tool's frame a layer of depth h arriving at v_c leaves as
//   a chip of thickness h_c flowing up the face at v_ch, and the bonded solid keeps its
//   density, so h v_c = h_c v_ch and h_c / h = v_c / v_ch. With v_ch the tally's mean speed
//   this is the compression of the layer that actually flows into the chip; it equals the
//   thickness measure's only when that layer is depth_of_cut deep (material from below the
//   cutting plane that passes over the edge into the chip makes it smaller).
#include <cstddef>
#include <optional>
#include <span>

namespace demcal::solver {

// The rake face in the x-z plane of the cut: the edge at (edge_x, edge_z), `up` the unit
// direction up the face, `normal` the unit normal out of the face into the chip.
struct RakeFaceFrame {
  double edge_x = 0, edge_z = 0;
  double up_x = 0, up_z = 1;
  double normal_x = 1, normal_z = 0;
};

// The window of the face the chip is read in: distances up the face from the edge and out of
// it.
struct ChipFlowWindow {
  double along_min = 0, along_max = 0;
  double normal_max = 0;
};

struct ChipFlowTally {
  double spheres = 0;      // summed over the samples
  double along_speed = 0;  // summed over the samples' spheres [m/s]
  long samples = 0;

  // One sample: the spheres i with in_chip[i] whose centres lie in the window, and their
  // velocities relative to the tool (tool_vx, tool_vz: its velocity at the face).
  void add(const RakeFaceFrame& face, const ChipFlowWindow& window, std::span<const double> x,
           std::span<const double> z, std::span<const double> vx, std::span<const double> vz,
           std::span<const unsigned char> in_chip, double tool_vx, double tool_vz);

  // The chip's thickness [m]: `area_per_sphere` is a sphere's volume over the slice's width
  // (the packing's volume per sphere, 4/3 pi r^3 / packing fraction, per metre of width).
  // nullopt before the first sample.
  [[nodiscard]] std::optional<double> thickness(const ChipFlowWindow& window, double area_per_sphere) const;
  // h_c / h by the flow, v_c / mean speed up the face; nullopt without a chip moving up it.
  [[nodiscard]] std::optional<double> flow_compression(double cutting_speed) const;
};

}  // namespace demcal::solver
