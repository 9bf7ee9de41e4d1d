#pragma once
// Byte encoding of what a point's run sends back to the process that owns the database: a
// scenario's result (scalars, series, provenance) or its error, and progress reports. Used
// between a worker child process and its runner (over a pipe), and between MPI ranks.
// The encoding is raw host-endian doubles with length prefixes: both ends are the same build.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "solver/scenarios/scenario.h"

namespace demcal::runner {

enum class FrameKind : std::uint8_t { kProgress = 'P', kResult = 'R' };

// A frame on the wire: 1 byte kind, 8 bytes payload length, payload.
std::string encode_progress_frame(double simulated_time, double end_time);
std::string encode_result_frame(const solver::ScenarioResult& result);

struct DecodedFrame {
  FrameKind kind = FrameKind::kProgress;
  double simulated_time = 0.0, end_time = 0.0;  // kProgress
  std::optional<solver::ScenarioResult> result;  // kResult
};

// Takes the first complete frame off the front of `buffer` (removing its bytes). nullopt when
// the buffer holds no complete frame yet; sets *error (and returns nullopt) on a malformed one.
std::optional<DecodedFrame> take_frame(std::string& buffer, std::string* error);

std::string encode_result(const solver::ScenarioResult& result);
std::optional<solver::ScenarioResult> decode_result(std::string_view bytes, std::string* error);

}  // namespace demcal::runner
