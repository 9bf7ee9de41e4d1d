#include "studies/point.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>

namespace demcal::studies {
namespace {

TEST(FormatNumber, WritesTheShortestTextThatReadsBackExactly) {
  EXPECT_EQ(format_number(0.08), "0.08");
  EXPECT_EQ(format_number(5.31e10), "5.31e+10");
  EXPECT_EQ(format_number(1500.0), "1500");
  EXPECT_EQ(format_number(2e-4), "2e-04");
  EXPECT_EQ(format_number(1e-7), "1e-07");
  EXPECT_EQ(format_number(3.0), "3");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_number(-0.0), "0");
  for (double x : {0.1, 1.0 / 3.0, 6.02214076e23, 4.9e-324, 1.7976931348623157e308, -2.5e-9}) {
    const std::string text = format_number(x);
    double back = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(back, x) << text;
  }
}

TEST(CanonicalJson, SortsKeysAndQuotesChoices) {
  ParamMap m{{"rod_modulus", 5.31e10}, {"max_strain", 0.08}, {"packing", std::string("fcc")}};
  EXPECT_EQ(canonical_json(m), R"({"max_strain":0.08,"packing":"fcc","rod_modulus":5.31e+10})");
  Point p{7, "charpy", std::string("quick"), m};
  EXPECT_EQ(canonical_json(p),
            R"({"parameters":{"max_strain":0.08,"packing":"fcc","rod_modulus":5.31e+10},"preset":"quick","scenario":"charpy"})");
  p.preset.reset();
  EXPECT_EQ(canonical_json(p),
            R"({"parameters":{"max_strain":0.08,"packing":"fcc","rod_modulus":5.31e+10},"scenario":"charpy"})");
}

TEST(CanonicalJson, EscapesStringsAsJson) {
  ParamMap m{{"a\"b", std::string("x\\y\n\x01")}};
  EXPECT_EQ(canonical_json(m), "{\"a\\\"b\":\"x\\\\y\\n\\u0001\"}");
}

// FIPS 180-2 appendix B test vectors.
TEST(Sha256, MatchesTheStandardsTestVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingBoundariesAt55And56And64Bytes) {
  // Values from coreutils sha256sum of the same bytes.
  EXPECT_EQ(sha256_hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(sha256_hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(sha256_hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(ConfigHash, SamePointInTwoStudiesHashesTheSame) {
  Point a{0, "charpy", std::string("quick"), {{"max_strain", 0.08}, {"rod_modulus", 5.31e10}}};
  Point b{41, "charpy", std::string("quick"), {{"rod_modulus", 5.31e10}, {"max_strain", 0.08}}};
  EXPECT_EQ(config_hash(a, "solver 1"), config_hash(b, "solver 1"));
  EXPECT_EQ(config_hash(a, "solver 1").size(), 64u);
}

TEST(ConfigHash, ChangesWithVersionValueScenarioAndPreset) {
  Point a{0, "charpy", std::string("quick"), {{"max_strain", 0.08}}};
  const std::string h = config_hash(a, "v1");
  EXPECT_NE(h, config_hash(a, "v2"));
  Point b = a;
  b.parameters["max_strain"] = std::nextafter(0.08, 1.0);
  EXPECT_NE(h, config_hash(b, "v1"));
  Point c = a;
  c.scenario = "tensile";
  EXPECT_NE(h, config_hash(c, "v1"));
  Point d = a;
  d.preset.reset();
  EXPECT_NE(h, config_hash(d, "v1"));
  EXPECT_EQ(config_hash(canonical_json(a), "v1"), h);
}

}  // namespace
}  // namespace demcal::studies
