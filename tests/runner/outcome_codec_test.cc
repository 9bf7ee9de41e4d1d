#include "runner/outcome_codec.h"

#include <gtest/gtest.h>

namespace demcal::runner {
namespace {

solver::ScenarioOutput sample_output() {
  solver::ScenarioOutput out;
  out.scalars = {{"absorbed_energy", 6.99, "J"}, {"fractured", 1.0, ""}};
  out.series = {{"striker_force", {"time", "force"}, {"s", "N"}, {{0.0, 1e-6}, {0.0, 1234.5}}}};
  out.provenance.particles = 15876;
  out.provenance.rods = 87686;
  out.provenance.time_step = 1.4729e-8;
  out.provenance.steps = 12000;
  out.provenance.stop_reason = "end_time";
  out.provenance.threads = 2;
  return out;
}

TEST(OutcomeCodec, OutputRoundTripsBitForBit) {
  const auto bytes = encode_result(sample_output());
  std::string error;
  auto back = decode_result(bytes, &error);
  ASSERT_TRUE(back) << error;
  const auto& out = (*back).value();
  ASSERT_EQ(out.scalars.size(), 2u);
  EXPECT_EQ(out.scalars[0].name, "absorbed_energy");
  EXPECT_EQ(out.scalars[0].value, 6.99);
  EXPECT_EQ(out.series[0].values[1][1], 1234.5);
  EXPECT_EQ(out.series[0].units[1], "N");
  EXPECT_EQ(out.provenance.rods, 87686);
  EXPECT_EQ(out.provenance.time_step, 1.4729e-8);
  EXPECT_EQ(out.provenance.stop_reason, "end_time");
  EXPECT_EQ(encode_result(*back), bytes);
}

TEST(OutcomeCodec, ErrorRoundTrips) {
  solver::ScenarioError e;
  e.kind = solver::ScenarioError::Kind::kDiverged;
  e.parameters = {"rod_modulus"};
  e.message = "diverged at step 12 (t = 1e-7 s): kinetic energy grew without bound";
  auto back = decode_result(encode_result(e), nullptr);
  ASSERT_TRUE(back);
  const auto& got = (*back).error();
  EXPECT_EQ(got.kind, e.kind);
  EXPECT_EQ(got.parameters, e.parameters);
  EXPECT_EQ(got.message, e.message);
}

TEST(OutcomeCodec, TruncatedMessagesAreRejectedNotCrashed) {
  const auto bytes = encode_result(sample_output());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::string error;
    EXPECT_FALSE(decode_result(std::string_view(bytes).substr(0, n), &error)) << n;
    EXPECT_FALSE(error.empty());
  }
}

TEST(OutcomeCodec, FramesAreTakenOnlyWhenComplete) {
  std::string stream = encode_progress_frame(0.5, 1.0) + encode_result_frame(sample_output());
  std::string buffer;
  std::vector<DecodedFrame> frames;
  for (char c : stream) {  // byte by byte, as a pipe may deliver it
    buffer.push_back(c);
    while (auto f = take_frame(buffer, nullptr)) frames.push_back(std::move(*f));
  }
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].kind, FrameKind::kProgress);
  EXPECT_EQ(frames[0].simulated_time, 0.5);
  EXPECT_EQ(frames[1].kind, FrameKind::kResult);
  EXPECT_TRUE(buffer.empty());
}

}  // namespace
}  // namespace demcal::runner
