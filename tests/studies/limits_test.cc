// Bounds on study size (docs/reliability.md, Limits): limits.max_points cannot be raised past
// kMaxPointsCeiling, a sweep above the study's limit is refused before expansion, and
// load_study refuses a file larger than kMaxStudyFileBytes without reading it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "studies/study_parser.h"
#include "studies/test_catalog.h"

namespace demcal::studies {
namespace {

const Catalog& catalog() {
  static const Catalog c = testing::test_catalog();
  return c;
}

std::string refusal(const std::string& text) {
  Result<Study> r = parse_study(text, "s.json", catalog());
  EXPECT_FALSE(r.ok()) << "accepted: " << text;
  return r.ok() ? "" : r.error().message();
}

TEST(StudyLimits, MaxPointsCannotBeRaisedAboveTheCeiling) {
  const std::string m = refusal(R"({"name": "big", "scenario": "charpy", "limits": {"max_points": 1000000000000},
    "sweep": {"grid": {"rod_modulus": {"from": 4e10, "to": 6e10, "steps": 1000000}}}})");
  EXPECT_NE(m.find("s.json: limits.max_points: 1000000000000 is above the maximum " +
                   std::to_string(kMaxPointsCeiling)),
            std::string::npos)
      << m;
}

TEST(StudyLimits, TheCeilingItselfIsAcceptedAsALimit) {
  Result<Study> r = parse_study(R"({"name": "ok", "scenario": "charpy", "limits": {"max_points": 1000000}})",
                                "s.json", catalog());
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->limits.max_points, kMaxPointsCeiling);
}

TEST(StudyLimits, AProductOfGridsAboveTheLimitIsRefusedWithoutExpanding) {
  // 1000^3 = 1e9 points: refused by counting, in no measurable time or memory.
  const std::string m = refusal(R"({"name": "big", "scenario": "charpy", "limits": {"max_points": 1000000},
    "sweep": [{"grid": {"rod_modulus": {"from": 4e10, "to": 6e10, "steps": 1000}}},
              {"grid": {"max_strain": {"from": 0.05, "to": 0.1, "steps": 1000}}},
              {"grid": {"yield_strain": {"from": 0.001, "to": 0.004, "steps": 1000}}}]})");
  EXPECT_NE(m.find("expands to 1000000000 points, more than the limit 1000000"), std::string::npos) << m;
}

TEST(StudyLimits, AFileLargerThanTheLimitIsRefusedUnread) {
  const std::string path = ::testing::TempDir() + "/demcal_big_study_" + std::to_string(::getpid()) + ".json";
  {
    std::ofstream out(path, std::ios::binary);
    out << R"({"name": "big", "scenario": "charpy", "description": ")";
    out << std::string(kMaxStudyFileBytes, 'x') << "\"}";
  }
  Result<Study> r = load_study(path, catalog());
  std::filesystem::remove(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("larger than the " + std::to_string(kMaxStudyFileBytes) + " bytes"),
            std::string::npos)
      << r.error().message();
  EXPECT_NE(r.error().message().find(path), std::string::npos);
}

}  // namespace
}  // namespace demcal::studies
