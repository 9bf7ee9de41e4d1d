// The ranges a preset implies (runner/preset_ranges.h), against the rules the scenarios state:
// the quick Charpy bar's 2 mm notch takes spheres of at most 1 mm and, with 1 mm spheres, a
// notch of at least one diameter; the quick cutting slice's deepest temperature probe (1 mm)
// above three radii of held layers bounds the radius at (1.3 - 1) / 3 mm.
#include "runner/preset_ranges.h"

#include <gtest/gtest.h>

#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {
namespace {

const ImpliedRange* find(const std::vector<ImpliedRange>& ranges, const std::string& name) {
  for (const ImpliedRange& r : ranges) {
    if (r.parameter == name) return &r;
  }
  return nullptr;
}

TEST(PresetRanges, TheQuickCharpyNotchBoundsTheRadiusAndTheRadiusTheNotch) {
  const auto charpy = solver::ScenarioRegistry::builtin().find("charpy")->factory();
  const auto ranges = implied_ranges(*charpy, "quick");
  const ImpliedRange* radius = find(ranges, "particle_radius");
  ASSERT_NE(radius, nullptr);
  EXPECT_NEAR(radius->high, 1e-3, 1e-12);  // 2 r <= notch_depth = 2 mm
  const ImpliedRange* notch = find(ranges, "notch_depth");
  ASSERT_NE(notch, nullptr);
  EXPECT_NEAR(notch->low, 2e-3, 1e-12) << "a notch above 0 but below a 1 mm sphere's diameter is refused";
  EXPECT_NEAR(notch->high, 5e-3, 5e-12);  // below half the 10 mm height (to the 1e-9 the bisection keeps)
}

TEST(PresetRanges, TheQuickCuttingSlicesProbeBoundsTheRadius) {
  const auto cutting = solver::ScenarioRegistry::builtin().find("cutting")->factory();
  const auto ranges = implied_ranges(*cutting, "quick");
  const ImpliedRange* radius = find(ranges, "particle_radius");
  ASSERT_NE(radius, nullptr);
  EXPECT_NEAR(radius->high, (1.3e-3 - 1e-3) / 3, 1e-12);
  EXPECT_EQ(find(ranges, "cutting_speed"), nullptr) << "a parameter the checks never refuse is not listed";
}

}  // namespace
}  // namespace demcal::runner
