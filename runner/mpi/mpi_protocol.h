#pragma once
// The messages between rank 0 and the worker ranks. Every message is a byte string
// (MPI_BYTE); its tag says what it holds. Jobs are runner/job_codec, results
// runner/outcome_codec, the rest is encoded here. Both ends are the same build.
//
//   worker -> 0   kHello      cores, pid, host                  once, at start
//   0 -> worker   kConfig     points at once (slots)            once, or kStop
//   0 -> worker   kJob        a PointJob                         when a slot is free
//   worker -> 0   kHeartbeat  progress of its running points     every heartbeat interval
//   worker -> 0   kResult     point id, wall time, the result    when a point ends
//   0 -> worker   kPing       nothing                            every heartbeat interval
//   0 -> worker   kKill       nothing: stop every running point (second Ctrl-C)
//   0 -> worker   kStop       nothing: no more work, exit
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runner/executor.h"

namespace demcal::runner::mpi {

enum Tag : int { kHello = 1, kConfig, kJob, kHeartbeat, kResult, kPing, kKill, kStop };

struct Hello {
  std::int32_t cores = 1;
  std::int64_t pid = 0;
  std::string host;
};
std::string encode_hello(const Hello& h);
std::optional<Hello> decode_hello(std::string_view bytes);

std::string encode_config(std::int32_t slots);
std::optional<std::int32_t> decode_config(std::string_view bytes);

std::string encode_heartbeat(const std::vector<PointProgress>& progress);
std::optional<std::vector<PointProgress>> decode_heartbeat(std::string_view bytes);

// The completion of a point (its host is the sender's, filled by rank 0).
std::string encode_completion(const PointCompletion& c);
std::optional<PointCompletion> decode_completion(std::string_view bytes, std::string* error);

}  // namespace demcal::runner::mpi
