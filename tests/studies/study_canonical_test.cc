#include "studies/study_canonical.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "studies/study_parser.h"
#include "studies/test_catalog.h"

namespace demcal::studies {
namespace {

Study study(const std::string& text) {
  static const Catalog catalog = testing::test_catalog();
  Result<Study> r = parse_study(text, "c.json", catalog);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
  return r.ok() ? std::move(r).value() : Study{};
}

TEST(StudyCanonical, TwoSpellingsOfOneStudyGiveOneText) {
  const Study a = study(R"({"name": "s", "scenario": "cutting", "preset": "quick",
      "parameters": {"rake_angle": "8 deg", "depth_of_cut": "0.2 mm"},
      "sweep": {"grid": {"max_strain": {"from": 0.07, "to": 0.09, "steps": 3}}}})");
  const Study b = study(R"({"scenario": "cutting", "name": "s", "preset": "quick",
      "parameters": {"depth_of_cut": 2e-4, "rake_angle": 8},
      "sweep": [{"grid": {"max_strain": [0.07, 0.08, 0.09]}}], "limits": {"max_points": 100000}})");
  EXPECT_EQ(canonical_json(a), canonical_json(b));
  EXPECT_EQ(canonical_json(a),
            R"({"limits":{"max_points":100000},"name":"s","parameters":{"depth_of_cut":2e-04,"rake_angle":8},)"
            R"("preset":"quick","scenario":"cutting","sweep":[{"grid":{"axes":[{"name":"max_strain",)"
            R"("values":[0.07,0.08,0.09]}]}}]})");
}

TEST(StudyCanonical, CalibrationFormIsValidJsonWithItsSettings) {
  const Study s = study(R"({"name": "c", "scenario": "charpy", "calibrate": {
      "free": {"max_strain": {"min": 0.03, "max": 0.2, "start": 0.08}},
      "targets": [{"quantity": "absorbed_energy", "value": "6.99 J", "sigma": 0.07, "note": "chapter"}],
      "algorithm": "LN_BOBYQA", "max_evaluations": 30}})");
  const nlohmann::json j = nlohmann::json::parse(canonical_json(s));
  EXPECT_EQ(j.at("calibrate").at("algorithm"), "LN_BOBYQA");
  EXPECT_EQ(j.at("calibrate").at("max_evaluations"), 30);
  EXPECT_EQ(j.at("calibrate").at("targets")[0].at("value"), 6.99);
  EXPECT_EQ(j.at("calibrate").at("targets")[0].at("note"), "chapter");
  EXPECT_EQ(j.at("calibrate").at("free")[0].at("start"), 0.08);
  EXPECT_FALSE(j.contains("sweep"));
}

TEST(StudyCanonical, EveryBlockKindSerialises) {
  const Study s = study(R"({"name": "b", "scenario": "cutting", "parameters": {"rake_angle": 8}, "repeat": 2,
      "sweep": [{"zip": {"packing": ["fcc", "inflated"]}},
                {"lhs": {"samples": 3, "seed": 5, "ranges": {"max_strain": [0.05, 0.1]}}},
                {"sobol": {"samples": 4, "scramble": true, "ranges": {"rod_modulus": {"low": 1e10, "high": 1e11, "scale": "log"}}}},
                {"one_at_a_time": {"vary": {"rake_angle": {"offsets": [-2, 2]}}}}]})");
  const nlohmann::json j = nlohmann::json::parse(canonical_json(s));
  ASSERT_EQ(j.at("sweep").size(), 4u);
  EXPECT_EQ(j.at("sweep")[0].at("zip").at("axes")[0].at("values")[1], "inflated");
  EXPECT_EQ(j.at("sweep")[1].at("lhs").at("seed"), 5);
  EXPECT_EQ(j.at("sweep")[2].at("sobol").at("ranges")[0].at("scale"), "log");
  EXPECT_EQ(j.at("sweep")[2].at("sobol").at("scramble"), true);
  EXPECT_EQ(j.at("sweep")[3].at("one_at_a_time").at("base").at("rake_angle"), 8);
  EXPECT_EQ(j.at("repeat_seeds"), nlohmann::json::parse("[1, 2]"));
}

}  // namespace
}  // namespace demcal::studies
