#include "studies/target_expression.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::studies {
namespace {

TargetExpression parsed(const std::string& text) {
  std::string error;
  auto e = TargetExpression::parse(text, &error);
  EXPECT_TRUE(e.has_value()) << text << ": " << error;
  return e.value_or(TargetExpression{});
}

std::string parse_error(const std::string& text) {
  std::string error;
  EXPECT_FALSE(TargetExpression::parse(text, &error).has_value()) << text;
  return error;
}

TEST(TargetExpression, ALoneResultNameIsTheTargetOfBefore) {
  const TargetExpression e = parsed("absorbed_energy");
  EXPECT_TRUE(e.is_single_result());
  ASSERT_EQ(e.refs().size(), 1u);
  EXPECT_EQ(e.refs()[0], (ResultRef{"absorbed_energy", ""}));
  EXPECT_EQ(e.evaluate({6.99}), 6.99);
  EXPECT_EQ(e.unit({"J"}, nullptr), "J");
}

TEST(TargetExpression, ARatioOfTwoResultsOfOneExperimentIsDimensionless) {
  const TargetExpression e = parsed("passive_force / cutting_force");
  EXPECT_FALSE(e.is_single_result());
  ASSERT_EQ(e.refs().size(), 2u);
  EXPECT_EQ(e.refs()[1].result, "cutting_force");
  EXPECT_DOUBLE_EQ(e.evaluate({383, 561}), 383.0 / 561.0);
  EXPECT_EQ(e.unit({"N/m", "N/m"}, nullptr), "");
}

TEST(TargetExpression, ResultsOfNamedExperimentsAreDistinctRefs) {
  const TargetExpression e = parsed("cutting_force@thick / cutting_force@thin");
  ASSERT_EQ(e.refs().size(), 2u);
  EXPECT_EQ(e.refs()[0], (ResultRef{"cutting_force", "thick"}));
  EXPECT_EQ(e.refs()[1], (ResultRef{"cutting_force", "thin"}));
  EXPECT_DOUBLE_EQ(e.evaluate({940, 561}), 940.0 / 561.0);
}

TEST(TargetExpression, ARepeatedResultIsReadOnce) {
  const TargetExpression e = parsed("(cutting_force - passive_force) / cutting_force");
  ASSERT_EQ(e.refs().size(), 2u);
  EXPECT_DOUBLE_EQ(e.evaluate({10, 4}), 0.6);
}

TEST(TargetExpression, PrecedenceAndUnaryMinusFollowArithmetic) {
  EXPECT_DOUBLE_EQ(parsed("1 + 2 * 3").evaluate({}), 7);
  EXPECT_DOUBLE_EQ(parsed("(1 + 2) * 3").evaluate({}), 9);
  EXPECT_DOUBLE_EQ(parsed("8 / 4 / 2").evaluate({}), 1);  // left to right
  EXPECT_DOUBLE_EQ(parsed("2 - 3 - 4").evaluate({}), -5);
  EXPECT_DOUBLE_EQ(parsed("-a * 2").evaluate({3}), -6);
  EXPECT_DOUBLE_EQ(parsed("1e3 * a").evaluate({0.5}), 500);
}

TEST(TargetExpression, DivisionByZeroAndMissingValuesGiveNaN) {
  EXPECT_TRUE(std::isnan(parsed("a / b").evaluate({1, 0})));
  EXPECT_TRUE(std::isnan(parsed("a + 1").evaluate({std::nan("")})));
}

TEST(TargetExpression, UnitsMultiplyAndDivideAndSumsNeedEqualUnits) {
  EXPECT_EQ(parsed("a * b").unit({"N/m", "m"}, nullptr), "N");
  EXPECT_EQ(parsed("a / b").unit({"J", "m"}, nullptr), "J/m");
  EXPECT_EQ(parsed("a - b").unit({"N/m", "N/m"}, nullptr), "N/m");
  EXPECT_EQ(parsed("2 * a").unit({"K"}, nullptr), "K");
  EXPECT_EQ(parsed("a@x / a@y").unit({"K", "K"}, nullptr), "");
  std::string error;
  EXPECT_FALSE(parsed("a + b").unit({"N/m", "J"}, &error).has_value());
  EXPECT_EQ(error, "a sum of unequal units: N/m + J");
  error.clear();
  EXPECT_FALSE(parsed("a - 1").unit({"K"}, &error).has_value());
  EXPECT_EQ(error, "a difference of unequal units: K - 1");
}

TEST(TargetExpression, SyntaxErrorsGiveThePosition) {
  EXPECT_EQ(parse_error(""), "at 1: the expression is empty");
  EXPECT_EQ(parse_error("a /"), "at 4: expected a result name, a number or '(', got the end");
  EXPECT_EQ(parse_error("(a + b"), "at 7: expected ')'");
  EXPECT_EQ(parse_error("a b"), "at 3: unexpected 'b'");
  EXPECT_EQ(parse_error("a@"), "at 3: expected an experiment name after '@'");
  EXPECT_EQ(parse_error("a % b"), "at 3: unexpected '%'");
}

TEST(TargetExpression, NestingIsBoundedSoThatNoTextCanExhaustTheStack) {
  EXPECT_DOUBLE_EQ(parsed(std::string(24, '(') + "a" + std::string(24, ')')).evaluate({2}), 2);
  EXPECT_EQ(parse_error(std::string(25, '(') + "a" + std::string(25, ')')), "at 25: nested more than 24 deep");
  EXPECT_EQ(parse_error(std::string(100000, '-') + "a"), "at 25: nested more than 24 deep");
  // A long flat sum keeps the evaluation stack at two values.
  std::string sum = "a";
  for (int k = 0; k < 1000; ++k) sum += " + a";
  EXPECT_DOUBLE_EQ(parsed(sum).evaluate({1}), 1001);
}

TEST(UnitPowers, ReadsTheScenariosDeclaredUnitsAndWritesThemBack) {
  EXPECT_EQ(parse_unit_powers("N/m"), (UnitPowers{{"N", 1}, {"m", -1}}));
  EXPECT_EQ(parse_unit_powers("J/(kg K)"), (UnitPowers{{"J", 1}, {"K", -1}, {"kg", -1}}));
  EXPECT_EQ(parse_unit_powers("kg/m^3"), (UnitPowers{{"kg", 1}, {"m", -3}}));
  EXPECT_EQ(parse_unit_powers("1/s"), (UnitPowers{{"s", -1}}));
  EXPECT_EQ(parse_unit_powers(""), UnitPowers{});
  EXPECT_EQ(format_unit_powers({{"N", 1}, {"m", -1}}), "N/m");
  EXPECT_EQ(format_unit_powers({{"J", 1}, {"K", -1}, {"kg", -1}}), "J/(K kg)");
  EXPECT_EQ(format_unit_powers({{"s", -1}}), "1/s");
  EXPECT_EQ(format_unit_powers({{"m", 2}, {"s", -1}}), "m^2/s");
}

}  // namespace
}  // namespace demcal::studies
