// The shipped example studies and the malformed-study corpus, read from disk as users' files
// are: every example is accepted, every malformed file is refused with exactly its message.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "studies/study_parser.h"
#include "studies/test_catalog.h"

namespace demcal::studies {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> files(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const fs::path kExamples = fs::path(DEMCAL_SOURCE_DIR) / "studies" / "examples";
const fs::path kMalformed = fs::path(DEMCAL_TEST_DATA_DIR) / "studies" / "malformed";

Result<Study> parse_file(const fs::path& p) {
  static const Catalog catalog = testing::test_catalog();
  return parse_study(read(p), p.filename().string(), catalog);
}

TEST(ExampleStudies, EveryExampleParsesAndValidates) {
  const auto examples = files(kExamples, ".json");
  ASSERT_GE(examples.size(), 7u);
  for (const fs::path& p : examples) {
    Result<Study> r = parse_file(p);
    EXPECT_TRUE(r.ok()) << p << ": " << (r.ok() ? "" : r.error().message());
  }
}

TEST(ExampleStudies, ExpandToTheirDocumentedSizes) {
  const std::map<std::string, std::size_t> sizes{{"charpy-max-strain-quick.json", 3},
                                                 {"cutting-depth-rake-quick.json", 9},
                                                 {"lhs-six-parameters.json", 32},
                                                 {"table-14-3-paper.json", 6},
                                                 {"cutting-c45-table-14-2.json", 2},
                                                 {"cutting-aluminium-paper.json", 3},
                                                 {"cutting-c45-fig-14-19.json", 7}};
  for (const auto& [name, n] : sizes) {
    Result<Study> r = parse_file(kExamples / name);
    ASSERT_TRUE(r.ok()) << name;
    EXPECT_EQ(r->point_count, n) << name;
  }
  for (const char* name : {"charpy-energy-quick.json", "charpy-energy-paper.json", "charpy-plus-cutting.json",
                           "aluminium-charpy-paper.json"}) {
    Result<Study> r = parse_file(kExamples / name);
    ASSERT_TRUE(r.ok()) << name;
    ASSERT_TRUE(r->calibrate) << name;
    EXPECT_EQ(r->calibrate->targets.front().value, 6.99) << name;
    EXPECT_EQ(r->calibrate->targets.front().sigma.value_or(0), 0.07) << name;
  }
  // The aluminium Charpy set at paper resolution searches on the quick preset at its own
  // 1 mm spheres and spends at most the 10 paper runs.
  Result<Study> aluminium = parse_file(kExamples / "aluminium-charpy-paper.json");
  ASSERT_TRUE(aluminium.ok());
  ASSERT_TRUE(aluminium->calibrate->cheap_fidelity);
  EXPECT_EQ(aluminium->calibrate->cheap_fidelity->preset, "quick");
  EXPECT_EQ(std::get<double>(aluminium->calibrate->cheap_fidelity->parameters.at("particle_radius")), 0.001);
  EXPECT_EQ(aluminium->preset, "paper");
  EXPECT_EQ(aluminium->calibrate->max_expensive_evaluations, 10);
}

TEST(MalformedStudies, EachFileIsRefusedWithItsExactMessage) {
  const auto bad = files(kMalformed, ".json");
  ASSERT_GE(bad.size(), 20u);
  for (const fs::path& p : bad) {
    fs::path expected_file = p;
    expected_file.replace_extension(".expected");
    ASSERT_TRUE(fs::exists(expected_file)) << expected_file;
    std::string expected = read(expected_file);
    while (!expected.empty() && (expected.back() == '\n' || expected.back() == '\r')) expected.pop_back();
    Result<Study> r = parse_file(p);
    ASSERT_FALSE(r.ok()) << p << " was accepted";
    EXPECT_EQ(r.error().message(), expected) << p;
    EXPECT_EQ(r.error().message().find('\n'), std::string::npos) << "one line: " << p;
  }
  EXPECT_EQ(files(kMalformed, ".expected").size(), bad.size()) << "an .expected file without its study";
}

// The schema and the docs list the same top-level keys as the parser accepts.
TEST(StudySchema, DeclaresEveryTopLevelKeyTheParserAccepts) {
  const nlohmann::json schema = nlohmann::json::parse(read(fs::path(DEMCAL_SOURCE_DIR) / "studies" / "study.schema.json"));
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  std::set<std::string> keys;
  for (const auto& [k, v] : schema.at("properties").items()) keys.insert(k);
  const std::set<std::string> parser_keys{"$schema", "name", "description", "scenario", "preset", "parameters",
                                          "sweep", "repeat", "calibrate", "limits", "snapshots"};
  EXPECT_EQ(keys, parser_keys);
  // Each accepted key must be documented, and an unknown one refused by the parser too.
  const std::string docs = read(fs::path(DEMCAL_SOURCE_DIR) / "docs" / "study-format.md");
  for (const std::string& k : parser_keys) EXPECT_NE(docs.find("`" + k + "`"), std::string::npos) << k;
  for (const auto& p : files(kExamples, ".json")) {
    const nlohmann::json study = nlohmann::json::parse(read(p));
    for (const auto& [k, v] : study.items()) EXPECT_EQ(keys.count(k), 1u) << p << ": " << k;
  }
}

}  // namespace
}  // namespace demcal::studies
