#include "runner/mpi/mpi_worker.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <ostream>
#include <thread>

#include "runner/job_codec.h"
#include "runner/mpi/mpi_channel.h"
#include "runner/process_pool.h"

namespace demcal::runner::mpi {
namespace {

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

PointCompletion internal_failure(std::int64_t point_id, std::string message) {
  solver::ScenarioError e;
  e.kind = solver::ScenarioError::Kind::kInternal;
  e.message = std::move(message);
  PointCompletion c;
  c.point_id = point_id;
  c.result = std::move(e);
  return c;
}

}  // namespace

double heartbeat_interval(double timeout_s) { return std::clamp(timeout_s / 8.0, 0.05, 2.0); }

WorkerEnd serve_points(const solver::ScenarioRegistry& registry, const Hello& hello, double timeout_s,
                       std::ostream& log) {
  Channel channel;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  channel.send(0, kHello, encode_hello(hello));
  const double beat_s = heartbeat_interval(timeout_s);
  std::unique_ptr<ProcessPool> pool;
  std::map<std::int64_t, PointProgress> progress;
  auto heard = SteadyClock::now();
  auto last_beat = SteadyClock::now();
  auto idle_sleep = std::chrono::microseconds(200);

  auto send_completion = [&](const PointCompletion& c) {
    progress.erase(c.point_id);
    if (!channel.send(0, kResult, encode_completion(c))) {
      // Too large for one message (or MPI refused): the point's error, not silence.
      channel.send(0, kResult, encode_completion(internal_failure(c.point_id, "rank " + std::to_string(rank) +
                                                                               " could not send the result: " +
                                                                               channel.last_error())));
    }
  };

  while (true) {
    bool active = false;
    while (auto m = channel.receive(0)) {
      active = true;
      heard = SteadyClock::now();
      switch (m->tag) {
        case kConfig:
          if (auto slots = decode_config(m->bytes); slots && !pool) {
            pool = std::make_unique<ProcessPool>(registry, *slots);
          }
          break;
        case kJob: {
          std::string error;
          auto job = decode_job(m->bytes, &error);
          if (!job || !pool || pool->running() >= pool->capacity()) {
            std::int64_t id = 0;
            if (m->bytes.size() >= sizeof id) std::memcpy(&id, m->bytes.data(), sizeof id);
            send_completion(internal_failure(id, !job ? error : "rank " + std::to_string(rank) + " had no free slot"));
          } else {
            progress[job->point_id] = PointProgress{job->point_id, 0.0, 0.0};
            pool->start(std::move(*job));
          }
          break;
        }
        case kKill:
          if (pool) pool->kill_all();
          progress.clear();
          break;
        case kStop:
          if (pool) pool->kill_all();
          channel.flush(5.0);
          return WorkerEnd::kStopped;
        default:  // kPing: being heard is all it says
          break;
      }
    }
    if (seconds_since(heard) > timeout_s) {
      log << "demcal: rank " << rank << ": nothing from rank 0 for " << timeout_s
          << " s: taking it as gone and stopping\n"
          << std::flush;
      if (pool) pool->kill_all();
      return WorkerEnd::kRankZeroSilent;
    }
    if (pool && pool->running() > 0) {
      std::vector<PointProgress> reports;
      // The pool wakes at once when a child writes (progress or result): a short wait here
      // costs no latency, and bounds how late a message from rank 0 is read.
      for (PointCompletion& c : pool->poll(0.005, &reports)) {
        send_completion(c);
        active = true;
      }
      for (const auto& p : reports) {
        if (progress.contains(p.point_id)) progress[p.point_id] = p;
      }
    } else if (!active) {
      std::this_thread::sleep_for(idle_sleep);
      idle_sleep = std::min(idle_sleep * 2, std::chrono::microseconds(5000));
    }
    if (active) idle_sleep = std::chrono::microseconds(200);
    if (seconds_since(last_beat) >= beat_s) {
      last_beat = SteadyClock::now();
      std::vector<PointProgress> list;
      for (const auto& [id, p] : progress) list.push_back(p);
      channel.send(0, kHeartbeat, encode_heartbeat(list));
    }
    channel.progress();
  }
}

}  // namespace demcal::runner::mpi
