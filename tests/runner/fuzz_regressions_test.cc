// Every input the fuzzers found a bug with (fuzz/regressions/, scripts/fuzz.sh) and every
// seed, through the same checks as the fuzz targets but in the ordinary build and under
// scripts/test.sh --sanitize: parse_study with the real catalog must accept or refuse with a
// message naming the file, and parse_unit_value must give a finite value or a one-line reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runner/scenario_catalog.h"
#include "studies/expansion.h"
#include "studies/study_canonical.h"
#include "studies/study_parser.h"
#include "studies/units.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_in(const std::vector<fs::path>& folders) {
  std::vector<fs::path> files;
  for (const fs::path& folder : folders) {
    if (!fs::exists(folder)) continue;
    for (const auto& e : fs::directory_iterator(folder)) {
      if (e.is_regular_file() && e.path().extension() != ".expected" && e.path().filename() != "README.md") {
        files.push_back(e.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path kSource = DEMCAL_SOURCE_DIR;

TEST(FuzzRegressions, EveryStudyInputIsAcceptedOrRefusedWithAMessage) {
  const studies::Catalog catalog = runner::catalog_from_registry(solver::ScenarioRegistry::builtin());
  const auto files = inputs_in({kSource / "fuzz/regressions/study", kSource / "studies/examples",
                                kSource / "tests/data/studies/malformed"});
  ASSERT_GT(files.size(), 30u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    auto r = studies::parse_study(bytes_of(f), "fuzz.json", catalog);
    if (!r) {
      EXPECT_FALSE(r.error().rule.empty());
      EXPECT_EQ(r.error().message().rfind("fuzz.json", 0), 0u) << r.error().message();
      EXPECT_EQ(r.error().message().find('\n'), std::string::npos) << r.error().message();
      continue;
    }
    EXPECT_FALSE(studies::canonical_json(*r).empty());
    const std::size_t n = studies::count_points(*r);
    EXPECT_LE(n, r->limits.max_points);
    if (n <= 2000) {
      EXPECT_EQ(studies::expand(*r).size(), n);
    }
  }
}

TEST(FuzzRegressions, EveryUnitInputGivesAFiniteValueOrAOneLineReason) {
  const auto files = inputs_in({kSource / "fuzz/regressions/units", kSource / "fuzz/corpus/units"});
  ASSERT_GE(files.size(), 10u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::string error;
    const auto v = studies::parse_unit_value(bytes_of(f), &error);
    if (v) {
      EXPECT_TRUE(std::isfinite(v->value));
    } else {
      EXPECT_FALSE(error.empty());
      EXPECT_EQ(error.find('\n'), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace demcal
