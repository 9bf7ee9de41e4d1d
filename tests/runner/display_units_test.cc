// Engineering units for plots (runner/display_units.h): each family picks the unit in which the
// largest value reads at least 1 (lengths 0.1), forces per width read in N/mm, and unknown units
// stay.
#include "runner/display_units.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::runner {
namespace {

void expect_unit(const std::string& si, double max_abs, const std::string& unit, double factor) {
  const DisplayUnit d = display_unit(si, max_abs);
  EXPECT_EQ(d.unit, unit) << si << " " << max_abs;
  EXPECT_DOUBLE_EQ(d.factor, factor) << si << " " << max_abs;
}

TEST(DisplayUnits, EachFamilyReadsInTheUnitWhereItsLargestValueIsAtLeastOne) {
  expect_unit("m", 0.004, "mm", 1e3);       // a 4 mm cut
  expect_unit("m", 0.001, "mm", 1e3);       // exactly 1 mm
  expect_unit("m", 0.0004, "mm", 1e3);      // depths of cut of 0.1-0.4 mm read in mm
  expect_unit("m", 5e-5, "um", 1e6);        // a 50 um probe depth
  expect_unit("m", 2.0, "m", 1.0);
  expect_unit("m", 0.5, "m", 1.0);
  expect_unit("s", 0.0024, "ms", 1e3);
  expect_unit("s", 3e-6, "us", 1e6);
  expect_unit("Pa", 5.31e10, "GPa", 1e-9);
  expect_unit("Pa", 2.5e8, "MPa", 1e-6);
  expect_unit("J", 6.99, "J", 1.0);
  expect_unit("J", 0.0054, "mJ", 1e3);
  expect_unit("N", 7700, "kN", 1e-3);
  expect_unit("N", 519, "N", 1.0);
}

TEST(DisplayUnits, ForcesPerWidthReadInNewtonPerMillimetre) {
  expect_unit("N/m", 4.2e5, "N/mm", 1e-3);
  expect_unit("N/m", 10, "N/mm", 1e-3);
}

TEST(DisplayUnits, UnknownUnitsAndEmptyRangesKeepTheBase) {
  expect_unit("K", 450, "K", 1.0);
  expect_unit("", 0.3, "", 1.0);
  expect_unit("m", 0, "m", 1.0);
  expect_unit("m", std::nan(""), "m", 1.0);
}

}  // namespace
}  // namespace demcal::runner
