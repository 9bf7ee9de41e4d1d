#include "runner/outcome_codec.h"

#include <cstring>

#include "runner/byte_codec.h"
#include "runner/job_codec.h"

namespace demcal::runner {
namespace {

constexpr std::uint8_t kTagOutput = 1;
constexpr std::uint8_t kTagError = 2;

std::string frame(FrameKind kind, const std::string& payload) {
  ByteWriter w;
  w.put(static_cast<std::uint8_t>(kind));
  w.put<std::uint64_t>(payload.size());
  std::string out = w.take();
  out += payload;
  return out;
}

}  // namespace

std::string encode_result(const solver::ScenarioResult& result) {
  ByteWriter w;
  if (result.ok()) {
    const solver::ScenarioOutput& out = result.value();
    w.put(kTagOutput);
    w.put<std::uint64_t>(out.scalars.size());
    for (const auto& s : out.scalars) {
      w.put_string(s.name);
      w.put(s.value);
      w.put_string(s.unit);
    }
    w.put<std::uint64_t>(out.series.size());
    for (const auto& s : out.series) {
      w.put_string(s.name);
      w.put<std::uint64_t>(s.columns.size());
      for (std::size_t c = 0; c < s.columns.size(); ++c) {
        w.put_string(s.columns[c]);
        w.put_string(c < s.units.size() ? s.units[c] : std::string());
        w.put_doubles(c < s.values.size() ? s.values[c] : std::vector<double>());
      }
    }
    const auto& p = out.provenance;
    w.put(p.particles), w.put(p.rods), w.put(p.time_step), w.put(p.steps), w.put(p.simulated_time);
    w.put(p.wall_time), w.put(p.energy_balance_error), w.put(p.threads);
    w.put_string(p.stop_reason);
  } else {
    const auto& e = result.error();
    w.put(kTagError);
    w.put(static_cast<std::int32_t>(e.kind));
    w.put<std::uint64_t>(e.parameters.size());
    for (const auto& name : e.parameters) w.put_string(name);
    w.put_string(e.message);
  }
  return w.take();
}

std::optional<solver::ScenarioResult> decode_result(std::string_view bytes, std::string* error) {
  ByteReader r(bytes);
  auto fail = [&](const char* what) -> std::optional<solver::ScenarioResult> {
    if (error != nullptr) *error = std::string("malformed result message: ") + what;
    return std::nullopt;
  };
  std::uint8_t tag = 0;
  if (!r.get(tag)) return fail("empty");
  if (tag == kTagOutput) {
    solver::ScenarioOutput out;
    std::uint64_t n = 0;
    if (!r.get(n) || !r.plausible_count(n, 24)) return fail("scalar count");
    out.scalars.resize(n);
    for (auto& s : out.scalars) {
      if (!r.get_string(s.name) || !r.get(s.value) || !r.get_string(s.unit)) return fail("scalar");
    }
    if (!r.get(n) || !r.plausible_count(n, 16)) return fail("series count");
    out.series.resize(n);
    for (auto& s : out.series) {
      std::uint64_t columns = 0;
      if (!r.get_string(s.name) || !r.get(columns) || !r.plausible_count(columns, 24)) return fail("series header");
      s.columns.resize(columns), s.units.resize(columns), s.values.resize(columns);
      for (std::size_t c = 0; c < columns; ++c) {
        if (!r.get_string(s.columns[c]) || !r.get_string(s.units[c]) || !r.get_doubles(s.values[c])) {
          return fail("series column");
        }
      }
    }
    auto& p = out.provenance;
    if (!r.get(p.particles) || !r.get(p.rods) || !r.get(p.time_step) || !r.get(p.steps) ||
        !r.get(p.simulated_time) || !r.get(p.wall_time) || !r.get(p.energy_balance_error) || !r.get(p.threads) ||
        !r.get_string(p.stop_reason)) {
      return fail("provenance");
    }
    if (!r.empty()) return fail("trailing bytes");
    return solver::ScenarioResult{std::move(out)};
  }
  if (tag == kTagError) {
    solver::ScenarioError e;
    std::int32_t kind = 0;
    std::uint64_t n = 0;
    if (!r.get(kind) || kind < 0 || kind > static_cast<std::int32_t>(solver::ScenarioError::Kind::kInternal)) {
      return fail("error kind");
    }
    e.kind = static_cast<solver::ScenarioError::Kind>(kind);
    if (!r.get(n) || !r.plausible_count(n, 8)) return fail("parameter count");
    e.parameters.resize(n);
    for (auto& name : e.parameters) {
      if (!r.get_string(name)) return fail("parameter name");
    }
    if (!r.get_string(e.message) || !r.empty()) return fail("error message");
    return solver::ScenarioResult{std::move(e)};
  }
  return fail("unknown tag");
}

std::string encode_checkpoint_frame() { return frame(FrameKind::kCheckpoint, {}); }

std::string encode_series_file_frame(const std::string& temporary_path) {
  return frame(FrameKind::kSeriesFile, temporary_path);
}

std::string encode_job_frame(const PointJob& job) { return frame(FrameKind::kJob, encode_job(job)); }

std::string encode_progress_frame(double simulated_time, double end_time) {
  ByteWriter w;
  w.put(simulated_time);
  w.put(end_time);
  return frame(FrameKind::kProgress, w.take());
}

std::string encode_result_frame(const solver::ScenarioResult& result) {
  return frame(FrameKind::kResult, encode_result(result));
}

std::optional<DecodedFrame> take_frame(std::string& buffer, std::string* error) {
  constexpr std::size_t kHeader = 1 + sizeof(std::uint64_t);
  if (buffer.size() < kHeader) return std::nullopt;
  const auto kind = static_cast<FrameKind>(static_cast<std::uint8_t>(buffer[0]));
  std::uint64_t length = 0;
  std::memcpy(&length, buffer.data() + 1, sizeof(length));
  if (kind != FrameKind::kProgress && kind != FrameKind::kResult && kind != FrameKind::kCheckpoint &&
      kind != FrameKind::kSeriesFile && kind != FrameKind::kJob) {
    if (error != nullptr) *error = "malformed frame: unknown kind";
    return std::nullopt;
  }
  if (buffer.size() - kHeader < length) return std::nullopt;
  const std::string_view payload(buffer.data() + kHeader, length);
  DecodedFrame f;
  f.kind = kind;
  if (kind == FrameKind::kProgress) {
    ByteReader r(payload);
    if (!r.get(f.simulated_time) || !r.get(f.end_time)) {
      if (error != nullptr) *error = "malformed progress frame";
      return std::nullopt;
    }
  } else if (kind == FrameKind::kResult) {
    f.result = decode_result(payload, error);
    if (!f.result) return std::nullopt;
  } else if (kind == FrameKind::kSeriesFile) {
    f.path.assign(payload);
  } else if (kind == FrameKind::kJob) {
    f.job = decode_job(payload, error);
    if (!f.job) return std::nullopt;
  }
  buffer.erase(0, kHeader + length);
  return f;
}

}  // namespace demcal::runner
