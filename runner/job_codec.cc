#include "runner/job_codec.h"

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace demcal::runner {
namespace {

constexpr std::uint8_t kNumber = 0;
constexpr std::uint8_t kText = 1;

template <typename T>
  requires std::is_trivially_copyable_v<T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void put_string(std::string& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out += s;
}

template <typename T>
  requires std::is_trivially_copyable_v<T>
bool get(std::string_view& in, T& v) {
  if (in.size() < sizeof(T)) return false;
  std::memcpy(&v, in.data(), sizeof(T));
  in.remove_prefix(sizeof(T));
  return true;
}

bool get_string(std::string_view& in, std::string& s) {
  std::uint64_t n = 0;
  if (!get(in, n) || in.size() < n) return false;
  s.assign(in.data(), n);
  in.remove_prefix(n);
  return true;
}

}  // namespace

std::string encode_job(const PointJob& job) {
  std::string out;
  put(out, job.point_id);
  put_string(out, job.scenario);
  put(out, job.timeout_s);
  put<std::int32_t>(out, job.threads);
  // Where the worker puts its files (empty when rank 0 writes them) and its snapshot schedule.
  put_string(out, job.series_path);
  put<std::uint8_t>(out, job.sync_series ? 1 : 0);
  put_string(out, job.checkpoint_path);
  put(out, job.checkpoint_interval_s);
  put<std::uint8_t>(out, static_cast<std::uint8_t>(job.snapshots.kind));
  put(out, job.snapshots.n);
  put_string(out, job.snapshot_path);
  put<std::uint64_t>(out, job.parameters.size());
  for (const auto& [name, value] : job.parameters) {
    put_string(out, name);
    if (const auto* number = std::get_if<double>(&value)) {
      put(out, kNumber);
      put(out, *number);
    } else {
      put(out, kText);
      put_string(out, std::get<std::string>(value));
    }
  }
  return out;
}

std::optional<PointJob> decode_job(std::string_view in, std::string* error) {
  auto fail = [&](const char* what) -> std::optional<PointJob> {
    if (error != nullptr) *error = std::string("malformed job message: ") + what;
    return std::nullopt;
  };
  PointJob job;
  std::int32_t threads = 0;
  std::uint64_t count = 0;
  std::uint8_t sync = 0, snapshot_kind = 0;
  if (!get(in, job.point_id) || !get_string(in, job.scenario) || !get(in, job.timeout_s) || !get(in, threads) ||
      !get_string(in, job.series_path) || !get(in, sync) || !get_string(in, job.checkpoint_path) ||
      !get(in, job.checkpoint_interval_s) || !get(in, snapshot_kind) || !get(in, job.snapshots.n) ||
      !get_string(in, job.snapshot_path) || !get(in, count)) {
    return fail("header");
  }
  if (snapshot_kind > static_cast<std::uint8_t>(solver::SnapshotSchedule::Kind::kFrames)) return fail("snapshot kind");
  job.threads = threads;
  job.sync_series = sync != 0;
  job.snapshots.kind = static_cast<solver::SnapshotSchedule::Kind>(snapshot_kind);
  // Each parameter takes at least a name length, a tag and 8 value bytes: a corrupt count
  // cannot make the loop outrun the message.
  if (count > in.size() / 17) return fail("parameter count");
  for (std::uint64_t i = 0; i < count; ++i) {
    std::string name;
    std::uint8_t tag = 0;
    if (!get_string(in, name) || !get(in, tag)) return fail("parameter name");
    if (tag == kNumber) {
      double v = 0;
      if (!get(in, v)) return fail("parameter value");
      job.parameters[name] = v;
    } else if (tag == kText) {
      std::string v;
      if (!get_string(in, v)) return fail("parameter value");
      job.parameters[name] = std::move(v);
    } else {
      return fail("parameter kind");
    }
  }
  if (!in.empty()) return fail("trailing bytes");
  return job;
}

}  // namespace demcal::runner
