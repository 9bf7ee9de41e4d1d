#pragma once
// Byte encoding of what a point's run sends back to the process that owns the database: a
// scenario's result (scalars, series, provenance) or its error, and progress reports. Used
// between a worker child process and its runner (over a pipe), and between MPI ranks.
// The encoding is raw host-endian doubles with length prefixes: both ends are the same build.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "runner/executor.h"
#include "solver/scenarios/scenario.h"

namespace demcal::runner {

// Worker to runner: progress, a checkpoint saved, the series file written (its temporary
// path), the result. Runner to worker: a job.
enum class FrameKind : std::uint8_t {
  kProgress = 'P',
  kResult = 'R',
  kCheckpoint = 'C',
  kSeriesFile = 'F',
  kJob = 'J'
};

// A frame on the wire: 1 byte kind, 8 bytes payload length, payload.
std::string encode_progress_frame(double simulated_time, double end_time);
std::string encode_result_frame(const solver::ScenarioResult& result);
std::string encode_checkpoint_frame();
std::string encode_series_file_frame(const std::string& temporary_path);
std::string encode_job_frame(const PointJob& job);

struct DecodedFrame {
  FrameKind kind = FrameKind::kProgress;
  double simulated_time = 0.0, end_time = 0.0;  // kProgress
  std::optional<solver::ScenarioResult> result;  // kResult
  std::string path;                              // kSeriesFile
  std::optional<PointJob> job;                   // kJob
};

// Takes the first complete frame off the front of `buffer` (removing its bytes). nullopt when
// the buffer holds no complete frame yet; sets *error (and returns nullopt) on a malformed one.
std::optional<DecodedFrame> take_frame(std::string& buffer, std::string* error);

std::string encode_result(const solver::ScenarioResult& result);
std::optional<solver::ScenarioResult> decode_result(std::string_view bytes, std::string* error);

}  // namespace demcal::runner
