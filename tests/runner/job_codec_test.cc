// A PointJob survives its byte encoding exactly (the bits of every parameter value), and a
// damaged message is refused with a reason instead of being read past its end.
#include "runner/job_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace demcal::runner {
namespace {

PointJob sample() {
  PointJob job;
  job.point_id = 123456789012LL;
  job.scenario = "charpy";
  job.timeout_s = 3600.5;
  job.threads = 4;
  job.row_balance = solver::RowBalance::kMeasured;
  job.series_path = "/results/study-1/point-7.h5";
  job.sync_series = true;
  job.checkpoint_path = "/results/study-1/point-7.ckpt";
  job.checkpoint_interval_s = 12.5;
  job.snapshots = {solver::SnapshotSchedule::Kind::kFrames, 50};
  job.snapshot_path = "/results/study-1/point-7.h5.tmp-1-snap";
  job.parameters = {{"max_strain", 0.1 + 0.2},  // not a short decimal: its bits must survive
                    {"rod_modulus", 53.1e9},
                    {"tiny", std::numeric_limits<double>::denorm_min()},
                    {"negative_zero", -0.0},
                    {"packing", std::string("fcc")},
                    {"empty", std::string()}};
  return job;
}

TEST(JobCodec, RoundTripKeepsEveryBit) {
  const PointJob job = sample();
  std::string error;
  auto back = decode_job(encode_job(job), &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->point_id, job.point_id);
  EXPECT_EQ(back->scenario, job.scenario);
  EXPECT_EQ(back->timeout_s, job.timeout_s);
  EXPECT_EQ(back->threads, job.threads);
  EXPECT_EQ(back->row_balance, job.row_balance);
  EXPECT_EQ(back->series_path, job.series_path);
  EXPECT_EQ(back->sync_series, job.sync_series);
  EXPECT_EQ(back->checkpoint_path, job.checkpoint_path);
  EXPECT_EQ(back->checkpoint_interval_s, job.checkpoint_interval_s);
  EXPECT_EQ(back->snapshots.kind, job.snapshots.kind);
  EXPECT_EQ(back->snapshots.n, job.snapshots.n);
  EXPECT_EQ(back->snapshot_path, job.snapshot_path);
  ASSERT_EQ(back->parameters.size(), job.parameters.size());
  for (const auto& [name, value] : job.parameters) {
    ASSERT_TRUE(back->parameters.contains(name)) << name;
    const auto& got = back->parameters.at(name);
    ASSERT_EQ(got.index(), value.index()) << name;
    if (const auto* d = std::get_if<double>(&value)) {
      const double g = std::get<double>(got);
      EXPECT_EQ(std::memcmp(&g, d, sizeof g), 0) << name;
    } else {
      EXPECT_EQ(std::get<std::string>(got), std::get<std::string>(value)) << name;
    }
  }
}

TEST(JobCodec, TruncatedOrPaddedMessagesAreRefused) {
  const std::string bytes = encode_job(sample());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::string error;
    EXPECT_FALSE(decode_job(bytes.substr(0, n), &error)) << n;
    EXPECT_NE(error.find("malformed job message"), std::string::npos);
  }
  std::string error;
  EXPECT_FALSE(decode_job(bytes + "x", &error));
  EXPECT_NE(error.find("trailing bytes"), std::string::npos) << error;
}

TEST(JobCodec, AnUnknownRowBalanceIsRefused) {
  PointJob work = sample();
  work.row_balance = solver::RowBalance::kWork;
  const std::string measured = encode_job(sample());
  std::string bytes = encode_job(work);
  ASSERT_EQ(bytes.size(), measured.size());
  std::size_t at = 0;  // the one byte in which the two differ: the balance's
  while (at < bytes.size() && bytes[at] == measured[at]) ++at;
  ASSERT_LT(at, bytes.size());
  bytes[at] = 7;
  std::string error;
  EXPECT_FALSE(decode_job(bytes, &error));
  EXPECT_NE(error.find("row balance"), std::string::npos) << error;
}

TEST(JobCodec, AHugeParameterCountCannotAskForMemory) {
  PointJob job;
  job.scenario = "x";
  std::string bytes = encode_job(job);
  // The count is the last 8 bytes of a job without parameters.
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  std::memcpy(bytes.data() + bytes.size() - sizeof huge, &huge, sizeof huge);
  std::string error;
  EXPECT_FALSE(decode_job(bytes, &error));
  EXPECT_NE(error.find("parameter count"), std::string::npos) << error;
}

}  // namespace
}  // namespace demcal::runner
