#include "runner/job_codec.h"

#include <cstdint>

#include "runner/byte_codec.h"

namespace demcal::runner {
namespace {

constexpr std::uint8_t kNumber = 0;
constexpr std::uint8_t kText = 1;

}  // namespace

std::string encode_job(const PointJob& job) {
  ByteWriter w;
  w.put(job.point_id);
  w.put_string(job.scenario);
  w.put(job.timeout_s);
  w.put<std::int32_t>(job.threads);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(job.row_balance));
  // Where the worker puts its files (empty when rank 0 writes them) and its snapshot schedule.
  w.put_string(job.series_path);
  w.put<std::uint8_t>(job.sync_series ? 1 : 0);
  w.put_string(job.checkpoint_path);
  w.put(job.checkpoint_interval_s);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(job.snapshots.kind));
  w.put(job.snapshots.n);
  w.put_string(job.snapshot_path);
  w.put<std::uint64_t>(job.parameters.size());
  for (const auto& [name, value] : job.parameters) {
    w.put_string(name);
    if (const auto* number = std::get_if<double>(&value)) {
      w.put(kNumber);
      w.put(*number);
    } else {
      w.put(kText);
      w.put_string(std::get<std::string>(value));
    }
  }
  return w.take();
}

std::optional<PointJob> decode_job(std::string_view in, std::string* error) {
  auto fail = [&](const char* what) -> std::optional<PointJob> {
    if (error != nullptr) *error = std::string("malformed job message: ") + what;
    return std::nullopt;
  };
  ByteReader r(in);
  PointJob job;
  std::int32_t threads = 0;
  std::uint64_t count = 0;
  std::uint8_t sync = 0, snapshot_kind = 0, balance = 0;
  if (!r.get(job.point_id) || !r.get_string(job.scenario) || !r.get(job.timeout_s) || !r.get(threads) || !r.get(balance) ||
      !r.get_string(job.series_path) || !r.get(sync) || !r.get_string(job.checkpoint_path) ||
      !r.get(job.checkpoint_interval_s) || !r.get(snapshot_kind) || !r.get(job.snapshots.n) ||
      !r.get_string(job.snapshot_path) || !r.get(count)) {
    return fail("header");
  }
  if (snapshot_kind > static_cast<std::uint8_t>(solver::SnapshotSchedule::Kind::kFrames)) return fail("snapshot kind");
  if (balance > static_cast<std::uint8_t>(solver::RowBalance::kMeasured)) return fail("row balance");
  job.threads = threads;
  job.row_balance = static_cast<solver::RowBalance>(balance);
  job.sync_series = sync != 0;
  job.snapshots.kind = static_cast<solver::SnapshotSchedule::Kind>(snapshot_kind);
  // Each parameter takes at least a name length, a tag and 8 value bytes: a corrupt count
  // cannot make the loop outrun the message.
  if (!r.plausible_count(count, 17)) return fail("parameter count");
  for (std::uint64_t i = 0; i < count; ++i) {
    std::string name;
    std::uint8_t tag = 0;
    if (!r.get_string(name) || !r.get(tag)) return fail("parameter name");
    if (tag == kNumber) {
      double v = 0;
      if (!r.get(v)) return fail("parameter value");
      job.parameters[name] = v;
    } else if (tag == kText) {
      std::string v;
      if (!r.get_string(v)) return fail("parameter value");
      job.parameters[name] = std::move(v);
    } else {
      return fail("parameter kind");
    }
  }
  if (!r.empty()) return fail("trailing bytes");
  return job;
}

}  // namespace demcal::runner
