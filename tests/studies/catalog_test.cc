#include "studies/catalog.h"

#include <gtest/gtest.h>

#include "studies/test_catalog.h"

namespace demcal::studies {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // the textbook example
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("max_strain", "max_strain"), 0u);
  EXPECT_EQ(edit_distance("max_strian", "max_strain"), 2u);  // a transposition is two edits
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
}

TEST(NearestName, SuggestsTheClosestKnownName) {
  const std::vector<std::string> known{"rod_modulus", "max_strain", "yield_strain", "rake_angle"};
  EXPECT_EQ(nearest_name("max_strian", known).value_or(""), "max_strain");
  EXPECT_EQ(nearest_name("rod_modulous", known).value_or(""), "rod_modulus");
  EXPECT_EQ(nearest_name("rake", known), std::nullopt);  // too far from anything: no guess
  EXPECT_EQ(nearest_name("temperature", known), std::nullopt);
}

TEST(Catalog, FindsScenariosAndTheirDeclarations) {
  const Catalog c = testing::test_catalog();
  ASSERT_NE(c.find("charpy"), nullptr);
  EXPECT_EQ(c.find("charpi"), nullptr);
  const ScenarioSpec& charpy = *c.find("charpy");
  ASSERT_NE(charpy.find_param("max_strain"), nullptr);
  EXPECT_EQ(charpy.find_param("rake_angle"), nullptr);
  ASSERT_NE(charpy.find_result("absorbed_energy"), nullptr);
  EXPECT_EQ(charpy.find_result("absorbed_energy")->unit, "J");
  EXPECT_TRUE(charpy.has_preset("quick"));
  EXPECT_FALSE(charpy.has_preset("fast"));
  EXPECT_EQ(c.names(), (std::vector<std::string>{"tensile", "charpy", "cutting", "cutting_elastic_tool"}));
}

TEST(Catalog, ASecondSpecWithTheSameNameReplacesTheFirst) {
  Catalog c;
  c.add(ScenarioSpec{"a", "first", {}, {}, {}});
  c.add(ScenarioSpec{"a", "second", {}, {}, {}});
  ASSERT_EQ(c.scenarios().size(), 1u);
  EXPECT_EQ(c.find("a")->description, "second");
}

}  // namespace
}  // namespace demcal::studies
