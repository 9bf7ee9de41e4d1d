#include "runner/mpi/mpi_executor.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "runner/job_codec.h"
#include "runner/mpi/mpi_channel.h"
#include "runner/mpi/mpi_protocol.h"
#include "runner/mpi/mpi_worker.h"
#include "runner/parallelism.h"

namespace demcal::runner::mpi {
namespace {

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

}  // namespace

struct MpiExecutor::Impl {
  struct Rank {
    int rank = 0;
    bool hello = false, lost = false, stop_sent = false;
    Hello info;
    int slots = 0, threads = 1;
    std::string note;
    SteadyClock::time_point last_heard = SteadyClock::now();
    std::map<std::int64_t, PointProgress> points;  // running on it
    [[nodiscard]] std::string name() const {
      std::string s = "rank " + std::to_string(rank);
      if (hello) s += " (" + info.host + ", pid " + std::to_string(info.pid) + ")";
      return s;
    }
  };
  struct Outgoing {
    int rank, tag;
    std::string bytes;
  };

  MpiSettings settings;
  std::ostream& log;
  const SteadyClock::time_point started = SteadyClock::now();
  mutable std::mutex mutex;
  std::condition_variable changed;
  std::vector<Rank> ranks;  // index: the rank; [0] is this one, unused
  std::vector<Outgoing> outbox;
  std::vector<PointCompletion> done;
  std::vector<std::string> notices;
  bool configured = false, quit = false;
  std::thread comm;

  Impl(int world_size, const MpiSettings& s, std::ostream& l) : settings(s), log(l) {
    ranks.resize(static_cast<std::size_t>(world_size));
    for (int r = 0; r < world_size; ++r) ranks[static_cast<std::size_t>(r)].rank = r;
  }

  // ---- under the mutex -----------------------------------------------------------------
  int capacity_locked() const {
    int n = 0;
    for (std::size_t r = 1; r < ranks.size(); ++r) n += ranks[r].lost ? 0 : ranks[r].slots;
    return n;
  }
  int running_locked() const {
    int n = 0;
    for (std::size_t r = 1; r < ranks.size(); ++r) n += static_cast<int>(ranks[r].points.size());
    return n;
  }
  void tell_to_stop(Rank& r) {
    if (r.stop_sent) return;
    r.stop_sent = true;
    outbox.push_back({r.rank, kStop, {}});
  }
  void lose(Rank& r, const std::string& why) {
    r.lost = true;
    for (const auto& [id, p] : r.points) {
      PointCompletion c;
      c.point_id = id;
      c.retry = true;
      c.wall_time_s = 0;
      c.result = internal_error("MPI " + r.name() + " " + why + ": taken as lost");
      done.push_back(std::move(c));
    }
    notices.push_back("demcal: MPI " + r.name() + " " + why + ": taken as lost; " +
                      std::to_string(r.points.size()) + " point(s) go back to the queue, " +
                      std::to_string(capacity_locked()) + " slot(s) remain");
    r.points.clear();
    tell_to_stop(r);  // in case it is only slow: it must not go on computing unseen
  }
  void handle(Channel::Message& m) {
    if (m.source <= 0 || static_cast<std::size_t>(m.source) >= ranks.size()) return;
    Rank& r = ranks[static_cast<std::size_t>(m.source)];
    if (r.lost) {
      if (!r.stop_sent) notices.push_back("demcal: MPI " + r.name() + " spoke again after it was taken as lost: told to stop");
      tell_to_stop(r);
      return;
    }
    r.last_heard = SteadyClock::now();
    if (m.tag == kHello) {
      if (auto h = decode_hello(m.bytes)) {
        r.info = *h;
        r.hello = true;
      }
    } else if (m.tag == kHeartbeat) {
      if (auto list = decode_heartbeat(m.bytes)) {
        for (const auto& p : *list) {
          if (auto it = r.points.find(p.point_id); it != r.points.end()) it->second = p;
        }
      }
    } else if (m.tag == kResult) {
      std::string error;
      auto c = decode_completion(m.bytes, &error);
      if (!c) {
        std::int64_t id = 0;
        if (m.bytes.size() >= sizeof id) std::memcpy(&id, m.bytes.data(), sizeof id);
        c = PointCompletion{};
        c->point_id = id;
        c->result = internal_error("from MPI " + r.name() + ": " + error);
      }
      if (r.points.erase(c->point_id) == 0) return;  // killed meanwhile (second Ctrl-C)
      c->host = r.info.host;
      done.push_back(std::move(*c));
    }
  }
  void check_liveness() {
    for (std::size_t i = 1; i < ranks.size(); ++i) {
      Rank& r = ranks[i];
      if (r.lost) continue;
      if (!r.hello) {
        if (seconds_since(started) > settings.timeout_s) lose(r, "did not say hello within " + seconds_text());
      } else if (seconds_since(r.last_heard) > settings.timeout_s) {
        lose(r, "sent nothing for " + seconds_text());
      }
    }
  }
  std::string seconds_text() const {
    std::ostringstream s;
    s << settings.timeout_s << " s (--mpi-timeout)";
    return s.str();
  }

  // ---- the communication thread ----------------------------------------------------------
  void communicate() {
    Channel channel;
    const double beat_s = heartbeat_interval(settings.timeout_s);
    auto last_ping = SteadyClock::now() - std::chrono::hours(1);
    auto sleep = std::chrono::microseconds(100);
    while (true) {
      std::vector<Outgoing> out;
      bool quitting = false;
      {
        std::lock_guard lock(mutex);
        out.swap(outbox);
        quitting = quit;
      }
      std::vector<int> refused;
      for (auto& o : out) {
        if (!channel.send(o.rank, o.tag, std::move(o.bytes))) refused.push_back(o.rank);
      }
      if (quitting) {
        std::lock_guard lock(mutex);
        for (std::size_t r = 1; r < ranks.size(); ++r) {
          if (!ranks[r].stop_sent) channel.send(static_cast<int>(r), kStop, {});
          ranks[r].stop_sent = true;
        }
        break;
      }
      std::vector<Channel::Message> inbox;
      while (auto m = channel.receive()) inbox.push_back(std::move(*m));
      const bool ping = seconds_since(last_ping) >= beat_s;
      {
        std::lock_guard lock(mutex);
        for (int r : refused) {
          if (!ranks[static_cast<std::size_t>(r)].lost) lose(ranks[static_cast<std::size_t>(r)], "refused a message (" + channel.last_error() + ")");
        }
        for (auto& m : inbox) handle(m);
        check_liveness();
        if (ping) {
          last_ping = SteadyClock::now();
          for (std::size_t r = 1; r < ranks.size(); ++r) {
            if (!ranks[r].lost) outbox.push_back({static_cast<int>(r), kPing, {}});
          }
        }
      }
      changed.notify_all();
      channel.progress();
      if (!out.empty() || !inbox.empty()) {
        sleep = std::chrono::microseconds(100);
      } else {
        std::this_thread::sleep_for(sleep);
        sleep = std::min(sleep * 2, std::chrono::microseconds(2000));
      }
    }
    channel.flush(5.0);
  }

  void print_notices(std::unique_lock<std::mutex>& lock) {
    std::vector<std::string> lines;
    lines.swap(notices);
    lock.unlock();
    for (const auto& l : lines) log << l << "\n";
    log << std::flush;
    lock.lock();
  }
};

MpiExecutor::MpiExecutor(int world_size, const MpiSettings& settings, std::ostream& log)
    : impl_(std::make_unique<Impl>(world_size, settings, log)) {
  impl_->comm = std::thread([this] { impl_->communicate(); });
}

MpiExecutor::~MpiExecutor() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->quit = true;
  }
  impl_->comm.join();
}

void MpiExecutor::configure(std::int64_t points) {
  std::unique_lock lock(impl_->mutex);
  auto& ranks = impl_->ranks;
  auto all_heard = [&] {
    for (std::size_t r = 1; r < ranks.size(); ++r) {
      if (!ranks[r].hello && !ranks[r].lost) return false;
    }
    return true;
  };
  impl_->changed.wait(lock, all_heard);  // the communication thread loses the silent ones
  int workers = 0;
  for (std::size_t r = 1; r < ranks.size(); ++r) workers += ranks[r].lost ? 0 : 1;
  const std::int64_t per_rank = points > 0 && workers > 0 ? (points + workers - 1) / workers : 0;
  for (std::size_t r = 1; r < ranks.size(); ++r) {
    auto& rank = ranks[r];
    if (rank.lost) continue;
    const Split split = choose_split(rank.info.cores, per_rank, impl_->settings.jobs, impl_->settings.threads);
    rank.slots = split.jobs;
    rank.threads = split.threads;
    rank.note = split.note;
    impl_->outbox.push_back({static_cast<int>(r), kConfig, encode_config(rank.slots)});
  }
  impl_->configured = true;
  impl_->print_notices(lock);
}

std::string MpiExecutor::describe() const {
  std::lock_guard lock(impl_->mutex);
  std::ostringstream s;
  for (std::size_t r = 1; r < impl_->ranks.size(); ++r) {
    const auto& rank = impl_->ranks[r];
    s << "  " << rank.name() << ": ";
    if (rank.lost) {
      s << "lost\n";
      continue;
    }
    s << rank.info.cores << " core(s), " << rank.slots << " point(s) at once x " << rank.threads << " thread(s)";
    if (!rank.note.empty()) s << " (" << rank.note << ")";
    s << "\n";
  }
  return s.str();
}

int MpiExecutor::lost_ranks() const {
  std::lock_guard lock(impl_->mutex);
  int n = 0;
  for (std::size_t r = 1; r < impl_->ranks.size(); ++r) n += impl_->ranks[r].lost ? 1 : 0;
  return n;
}

int MpiExecutor::capacity() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->capacity_locked();
}

int MpiExecutor::running() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->running_locked() + static_cast<int>(impl_->done.size());
}

void MpiExecutor::start(PointJob job) {
  std::lock_guard lock(impl_->mutex);
  Impl::Rank* best = nullptr;
  for (std::size_t r = 1; r < impl_->ranks.size(); ++r) {
    auto& rank = impl_->ranks[r];
    if (rank.lost) continue;
    const int free = rank.slots - static_cast<int>(rank.points.size());
    if (free > 0 && (best == nullptr || free > best->slots - static_cast<int>(best->points.size()))) best = &rank;
  }
  if (best == nullptr) {
    PointCompletion c;
    c.point_id = job.point_id;
    c.result = internal_error("no MPI worker rank had a free slot");
    impl_->done.push_back(std::move(c));
    return;
  }
  job.threads = best->threads;
  // Rank 0 writes every file (the worker's host may not see this file system): the series
  // come back in the result; no snapshots or checkpoints on worker ranks yet.
  job.series_path.clear();
  job.snapshot_path.clear();
  job.snapshots = {};
  job.checkpoint_path.clear();
  best->points[job.point_id] = PointProgress{job.point_id, 0.0, 0.0};
  impl_->outbox.push_back({best->rank, kJob, encode_job(job)});
}

std::vector<PointCompletion> MpiExecutor::poll(double timeout_s, std::vector<PointProgress>* progress) {
  std::unique_lock lock(impl_->mutex);
  impl_->changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                          [&] { return !impl_->done.empty() || impl_->running_locked() == 0; });
  std::vector<PointCompletion> out;
  out.swap(impl_->done);
  if (progress != nullptr) {
    for (std::size_t r = 1; r < impl_->ranks.size(); ++r) {
      for (const auto& [id, p] : impl_->ranks[r].points) progress->push_back(p);
    }
  }
  if (!impl_->notices.empty()) impl_->print_notices(lock);
  return out;
}

std::vector<std::int64_t> MpiExecutor::kill_all() {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::int64_t> ids;
  for (const auto& c : impl_->done) ids.push_back(c.point_id);
  impl_->done.clear();
  for (std::size_t r = 1; r < impl_->ranks.size(); ++r) {
    auto& rank = impl_->ranks[r];
    if (rank.points.empty()) continue;
    for (const auto& [id, p] : rank.points) ids.push_back(id);
    rank.points.clear();
    if (!rank.lost) impl_->outbox.push_back({rank.rank, kKill, {}});
  }
  return ids;
}

}  // namespace demcal::runner::mpi
