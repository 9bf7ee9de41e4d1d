#include "studies/units.h"

#include <gtest/gtest.h>

namespace demcal::studies {
namespace {

double si(const char* text) {
  std::string error;
  auto v = parse_unit_value(text, &error);
  EXPECT_TRUE(v.has_value()) << text << ": " << error;
  return v ? v->value : 0.0;
}

TEST(Units, ConvertsTheBriefsExamplesToSi) {
  EXPECT_DOUBLE_EQ(si("0.2 mm"), 2e-4);
  EXPECT_DOUBLE_EQ(si("8 deg"), 8.0);
  EXPECT_DOUBLE_EQ(si("53.1 GPa"), 53.1e9);
  EXPECT_DOUBLE_EQ(si("100 m/min"), 100.0 / 60.0);
}

TEST(Units, BareNumberHasNoDimension) {
  auto v = parse_unit_value("4e-4");
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(v->value, 4e-4);
  EXPECT_EQ(v->dimension, "");
}

TEST(Units, RadiansBecomeDegrees) { EXPECT_NEAR(si("3.141592653589793 rad"), 180.0, 1e-12); }

TEST(Units, WhitespaceAndPlusSignAreAccepted) { EXPECT_DOUBLE_EQ(si("  +5 m/s "), 5.0); }

TEST(Units, UnknownUnitIsRefusedWithTheKnownOnesListed) {
  std::string error;
  EXPECT_FALSE(parse_unit_value("3 furlongs", &error));
  EXPECT_NE(error.find("unknown unit 'furlongs'"), std::string::npos) << error;
  EXPECT_NE(error.find("mm"), std::string::npos) << error;
}

// Issue 21: "0.2 mn" listed all 50 symbols of every dimension.
TEST(Units, UnknownUnitSuggestsTheNearestOfTheExpectedDimension) {
  std::string error;
  EXPECT_FALSE(parse_unit_value("0.2 mn", &error, "length"));
  EXPECT_EQ(error, "unknown unit 'mn' in '0.2 mn' (did you mean 'mm'?)");
  EXPECT_FALSE(parse_unit_value("5 mn", &error, "time"));
  EXPECT_EQ(error, "unknown unit 'mn' in '5 mn' (did you mean 'ms'?)");
  EXPECT_FALSE(parse_unit_value("53.1 Gpa", &error, "pressure"));
  EXPECT_EQ(error, "unknown unit 'Gpa' in '53.1 Gpa' (did you mean 'GPa'?)");
}

TEST(Units, UnknownUnitFarFromAnyListsOnlyTheExpectedDimension) {
  std::string error;
  EXPECT_FALSE(parse_unit_value("0.4 inch", &error, "length"));
  EXPECT_EQ(error, "unknown unit 'inch' in '0.4 inch' (length units: m, cm, mm, um, µm, nm)");
}

TEST(Units, TextWithoutANumberIsRefused) {
  std::string error;
  EXPECT_FALSE(parse_unit_value("mm", &error));
  EXPECT_NE(error.find("does not start with a number"), std::string::npos) << error;
  EXPECT_FALSE(parse_unit_value("", &error));
}

TEST(Units, NonFiniteNumbersAreRefused) {
  EXPECT_FALSE(parse_unit_value("inf m"));
  EXPECT_FALSE(parse_unit_value("nan"));
}

}  // namespace
}  // namespace demcal::studies

namespace demcal::studies {
namespace {

// "0.9 mm" must be the very double 9e-4 (0.9 * 0.001 is one ulp off it),
// or the same point written two ways would hash differently.
TEST(Units, PrefixedValuesAreTheSameDoubleAsTheirSiSpelling) {
  EXPECT_EQ(si("0.2 mm"), 2e-4);
  EXPECT_EQ(si("53.1 GPa"), 5.31e10);
  EXPECT_EQ(si("0.4 mm"), 4e-4);
  EXPECT_EQ(si("1.5e2 mm"), 0.15);
  EXPECT_EQ(si("-3 um"), -3e-6);
  EXPECT_EQ(si("8 %"), 0.08);
  EXPECT_EQ(si("0.9 mm"), 9e-4);
  EXPECT_EQ(si("0.07 mm"), 7e-5);
  EXPECT_NE(0.9 * 1e-3, 9e-4);  // the trap the decimal shift avoids
}

TEST(Units, DivisorUnitsRoundOnce) { EXPECT_EQ(si("100 m/min"), 100.0 / 60.0); }

TEST(Units, FindUnitGivesDimensionAndFactor) {
  auto gpa = find_unit("GPa");
  ASSERT_TRUE(gpa);
  EXPECT_EQ(gpa->dimension, "pressure");
  EXPECT_DOUBLE_EQ(gpa->factor, 1e9);
  ASSERT_TRUE(find_unit(""));
  EXPECT_EQ(find_unit("")->dimension, "");
  EXPECT_EQ(find_unit("1")->dimension, "");
  EXPECT_FALSE(find_unit("furlong"));
  EXPECT_DOUBLE_EQ(find_unit("m/min")->factor, 1.0 / 60.0);
}

TEST(Units, OverflowingExponentIsRefused) {
  std::string error;
  EXPECT_FALSE(parse_unit_value("1e308 GPa", &error));
  EXPECT_NE(error.find("out of the range"), std::string::npos) << error;
}

}  // namespace
}  // namespace demcal::studies
