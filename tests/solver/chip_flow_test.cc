// The chip's thickness and flow on the rake face (solver/scenarios/chip_flow.h): a layer of
// depth h arriving at v_c leaves as a chip of thickness lambda h at v_c / lambda (mass
// conservation); both measures must give lambda back, over time-varying flow, whatever the
// chip does beyond the window.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "solver/scenarios/chip_flow.h"

namespace demcal::solver {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Cloud {
  std::vector<double> x, z, vx, vz;
  std::vector<unsigned char> chip;
  void add(double px, double pz, double pvx, double pvz, bool in_chip) {
    x.push_back(px), z.push_back(pz), vx.push_back(pvx), vz.push_back(pvz), chip.push_back(in_chip ? 1 : 0);
  }
  void sample(ChipFlowTally& t, const RakeFaceFrame& f, const ChipFlowWindow& w, double tvx, double tvz) const {
    t.add(f, w, x, z, vx, vz, chip, tvx, tvz);
  }
};

// A tool with rake angle alpha, its edge at the origin: the face rises at alpha from +z.
RakeFaceFrame face_of(double alpha) {
  return {0, 0, -std::sin(alpha), std::cos(alpha), std::cos(alpha), std::sin(alpha)};
}

// A chip lambda h thick on the face: spheres on a square grid of spacing s (each stands for
// s^2 of the cut's plane), moving at the tool's velocity plus `along(n)` up the face.
template <typename Speed>
Cloud straight_chip(const RakeFaceFrame& f, double lambda_h, double length, double s, double tool_vx, Speed along) {
  Cloud c;
  for (double a = 0.5 * s; a < length; a += s) {
    for (double n = 0.5 * s; n < lambda_h; n += s) {
      const double v = along(n);
      c.add(a * f.up_x + n * f.normal_x, a * f.up_z + n * f.normal_z, tool_vx + v * f.up_x, v * f.up_z, true);
    }
  }
  return c;
}

TEST(ChipFlow, AStraightChipOfThicknessLambdaHGivesLambdaByBothMeasures) {
  const double alpha = 8 * kDeg, vc = 1.667, h = 0.3e-3, s = 0.01e-3;
  for (const double lambda : {1.0, 2.2, 2.7, 3.5}) {
    const RakeFaceFrame f = face_of(alpha);
    Cloud c = straight_chip(f, lambda * h, 8 * h, s, vc, [&](double) { return vc / lambda; });
    // The uncut workpiece below the cutting plane, at rest in the lab: not in the chip.
    for (double xx = 0; xx < 4 * h; xx += s) c.add(xx, -2 * s, 0, 0, false);
    const ChipFlowWindow w{2 * h, 6 * h, 6 * h};
    ChipFlowTally t;
    c.sample(t, f, w, vc, 0);
    ASSERT_TRUE(t.thickness(w, s * s).has_value());
    // The grid fills whole rows of s: the thickness is lambda h to within a row.
    EXPECT_NEAR(*t.thickness(w, s * s) / h, lambda, s / h);
    ASSERT_TRUE(t.flow_compression(vc).has_value());
    EXPECT_NEAR(*t.flow_compression(vc), lambda, 1e-12 * lambda);
  }
}

TEST(ChipFlow, ABurstingChipGivesItsTimeMeanFlowNotOneSample) {
  // The chip stalls (0.1 of its mean speed) and bursts (1.9 of it) in turn: the flux over the
  // two samples is that of the mean speed, which a single sample does not give.
  const double vc = 20, h = 0.3e-3, s = 0.01e-3, lambda = 2.0, vch = vc / lambda;
  const RakeFaceFrame f = face_of(0.0);
  const ChipFlowWindow w{2 * h, 6 * h, 6 * h};
  ChipFlowTally t;
  straight_chip(f, lambda * h, 8 * h, s, vc, [&](double) { return 0.1 * vch; }).sample(t, f, w, vc, 0);
  straight_chip(f, lambda * h, 8 * h, s, vc, [&](double) { return 1.9 * vch; }).sample(t, f, w, vc, 0);
  EXPECT_NEAR(*t.flow_compression(vc), lambda, 1e-12);
}

TEST(ChipFlow, ACurlingChipGivesItsMeanSpeedAndTheCurlBeyondTheWindowIsNotRead) {
  // A chip turning as a rigid body: its speed up the face varies linearly across the
  // thickness; the mean over the thickness is the flux over the thickness.
  const double alpha = 8 * kDeg, vc = 1.0, h = 0.2e-3, s = 0.01e-3, lambda = 2.5, hc = lambda * h;
  const RakeFaceFrame f = face_of(alpha);
  const double vmid = vc / lambda, omega = 0.3 * vmid / hc;  // slower on the outside
  Cloud c = straight_chip(f, hc, 6 * h, s, 0, [&](double n) { return vmid - omega * (n - 0.5 * hc); });
  // The curl: chip spheres that came round and lie far out from the face, moving down it.
  for (double a = 2.5 * h; a < 4 * h; a += s) {
    c.add(a * f.up_x + 6 * h * f.normal_x, a * f.up_z + 6 * h * f.normal_z, -vmid * f.up_x, -vmid * f.up_z, true);
  }
  const ChipFlowWindow w{2 * h, 4 * h, 4 * h};
  ChipFlowTally t;
  c.sample(t, f, w, 0, 0);
  EXPECT_NEAR(*t.flow_compression(vc), lambda, 1e-9 * lambda);
  EXPECT_NEAR(*t.thickness(w, s * s) / h, lambda, s / h);
}

TEST(ChipFlow, NoChipInTheWindowGivesNoMeasure) {
  const RakeFaceFrame f = face_of(0.0);
  Cloud c;
  c.add(1e-3, 1e-3, 1, 0, false);    // beside the face, not in the chip
  c.add(-1e-3, 0.5e-3, 1, 0, true);  // behind the face
  c.add(1e-4, 1e-6, 1, 0, true);     // below the window (in the shear zone)
  const ChipFlowWindow w{0.5e-3, 2e-3, 2e-3};
  ChipFlowTally t;
  EXPECT_FALSE(t.thickness(w, 1e-10).has_value());  // no sample yet
  c.sample(t, f, w, 0, 0);
  EXPECT_EQ(*t.thickness(w, 1e-10), 0.0);
  EXPECT_FALSE(t.flow_compression(1.0).has_value());
}

}  // namespace
}  // namespace demcal::solver
