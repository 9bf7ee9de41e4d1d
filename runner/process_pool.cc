#include "runner/process_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>

#include "runner/outcome_codec.h"
#include "runner/point_files.h"
#include "runner/snapshot_capture.h"

namespace demcal::runner {
namespace {

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

// Writes all of `bytes`, retrying on EINTR and partial writes. False if the reader is gone.
bool write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return "worker process killed by signal " + std::to_string(sig) + " (SIG" + (name ? name : "?") + ")";
  }
  if (WIFEXITED(status)) return "worker process exited with status " + std::to_string(WEXITSTATUS(status));
  return "worker process ended abnormally";
}

// Reads from `fd` until one complete frame is in `buffer`; nullopt at end of file (the runner
// closed the channel: the worker's work is over) or on a malformed frame.
std::optional<DecodedFrame> read_frame(int fd, std::string& buffer) {
  char chunk[65536];
  while (true) {
    std::string error;
    if (auto f = take_frame(buffer, &error)) return f;
    if (!error.empty()) return std::nullopt;
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n > 0) {
      buffer.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return std::nullopt;
    }
  }
}

// A worker: a long-lived child that runs job after job from its channel (one at a time),
// sending progress, checkpoint notices, its series file and the result of each back, until
// the runner closes the channel.
[[noreturn]] void worker_main(const solver::ScenarioRegistry& registry, int fd, pid_t parent) {
  // Ctrl-C and SIGTERM to the process group are the runner's to handle: it decides whether a
  // point is stopped, so a worker ignores them. A worker whose runner dies (kill -9) dies
  // too, so no orphan keeps computing a point that someone else will take over.
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  ::signal(SIGPIPE, SIG_IGN);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(4);  // the runner died before the prctl
  std::string buffer;
  while (true) {
    std::optional<DecodedFrame> frame = read_frame(fd, buffer);
    if (!frame) ::_exit(0);
    if (frame->kind != FrameKind::kJob || !frame->job) ::_exit(5);
    const PointJob& job = *frame->job;
    solver::RunContext context;
    context.threads = job.threads;
    context.row_balance = job.row_balance;
    auto last = SteadyClock::now() - std::chrono::seconds(1);
    context.progress = [&](double t, double end) {
      if (seconds_since(last) < 0.25) return;  // a few reports a second are enough for a terminal
      last = SteadyClock::now();
      write_all(fd, encode_progress_frame(t, end));
    };
    solver::CheckpointSettings checkpoint;
    if (!job.checkpoint_path.empty()) {
      checkpoint.path = job.checkpoint_path;
      checkpoint.interval_s = job.checkpoint_interval_s;
      checkpoint.saved = [fd] { write_all(fd, encode_checkpoint_frame()); };
      context.checkpoint = &checkpoint;
    }
    solver::ScenarioResult result = run_job(registry, job, context);
    // The series file is written here, so that the flushes of several workers overlap; the
    // runner renames it into place and commits the row after the rename. When the worker
    // cannot write it (an unwritable or full results folder), the series go back in the result
    // and the runner writes them itself, so that it stops with the folder's reason and puts the
    // point back (docs/reliability.md) instead of failing a point that did nothing wrong.
    solver::ScenarioOutput* output = result.ok() ? &result.value() : nullptr;
    if (output != nullptr && !output->series.empty() && !job.series_path.empty()) {
      auto temp = write_series_temporary(job.series_path, output->series, job.sync_series);
      if (temp) {
        output->series.clear();
        if (!write_all(fd, encode_series_file_frame(*temp))) ::_exit(3);
      }
    }
    if (!write_all(fd, encode_result_frame(result))) ::_exit(3);
  }
}

}  // namespace

solver::ScenarioResult run_job(const solver::ScenarioRegistry& registry, const PointJob& job,
                               const solver::RunContext& context) {
  const solver::ScenarioEntry* entry = registry.find(job.scenario);
  if (entry == nullptr) return internal_error("unknown scenario '" + job.scenario + "'");
  try {
    const std::unique_ptr<solver::Scenario> scenario = entry->factory();
    if (job.snapshot_path.empty() || !job.snapshots.on()) return scenario->run(job.parameters, context);
    // Snapshots: the frames go straight to their file (in the child, for the process pool), so
    // they never cross the pipe; the runner adds the series to that file afterwards.
    auto writer = db::SnapshotWriter::create(job.snapshot_path);
    if (!writer) return internal_error("snapshots: " + writer.error().message);
    SnapshotCapture capture(std::move(writer).value(), to_string(job.snapshots));
    solver::RunContext with_frames = context;
    with_frames.snapshots = job.snapshots;
    with_frames.frames = &capture;
    solver::ScenarioResult result = scenario->run(job.parameters, with_frames);
    db::Status finished = capture.finish();
    if (result.ok() && !finished) {
      return internal_error("snapshots: " + finished.error().message);
    }
    return result;
  } catch (const std::exception& e) {
    return internal_error(std::string("scenario '") + job.scenario + "' threw: " + e.what());
  } catch (...) {
    return internal_error("scenario '" + job.scenario + "' threw a non-standard exception");
  }
}

struct ProcessPool::Impl {
  // One long-lived worker child and the point it runs (busy) or none (idle).
  struct Worker {
    pid_t pid = -1;
    int fd = -1;  // the runner's end of a socketpair: jobs go out, frames come back
    bool busy = false;
    std::int64_t point_id = 0;
    std::string buffer;
    SteadyClock::time_point started;
    double timeout_s = 0.0;
    std::optional<solver::ScenarioResult> result;
    std::optional<PointProgress> progress;
    std::string series_file;
    int checkpoints = 0;
    std::string protocol_error;
  };
  const solver::ScenarioRegistry& registry;
  int slots;
  std::vector<Worker> workers;
  std::vector<PointCompletion> immediate;  // points that could not be started at all

  Impl(const solver::ScenarioRegistry& r, int n) : registry(r), slots(n) {}

  // Starts a worker child; false (and *error) when the system refuses.
  bool spawn(std::string* error) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
      *error = std::string("cannot create a channel for the worker: ") + std::strerror(errno);
      return false;
    }
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      // The other workers' channels are not this one's: holding them would keep them open.
      for (const Worker& w : workers) ::close(w.fd);
      worker_main(registry, fds[1], parent);
    }
    ::close(fds[1]);
    if (pid < 0) {
      ::close(fds[0]);
      *error = std::string("cannot start a worker process: ") + std::strerror(errno);
      return false;
    }
    Worker w;
    w.pid = pid;
    w.fd = fds[0];
    workers.push_back(std::move(w));
    return true;
  }

  // Sends the job to an idle worker (starting one if there is room). A worker that died
  // while idle is replaced once.
  std::string dispatch(const PointJob& job) {
    const std::string frame = encode_job_frame(job);
    std::string error;
    for (int attempt = 0; attempt < 2; ++attempt) {
      auto it = std::find_if(workers.begin(), workers.end(), [](const Worker& w) { return !w.busy; });
      if (it == workers.end()) {
        if (!spawn(&error)) return error;
        it = workers.end() - 1;
      }
      if (send_all(it->fd, frame)) {
        it->busy = true;
        it->point_id = job.point_id;
        it->started = SteadyClock::now();
        it->timeout_s = job.timeout_s;
        it->buffer.clear();
        it->result.reset();
        it->progress.reset();
        it->series_file.clear();
        it->checkpoints = 0;
        it->protocol_error.clear();
        return "";
      }
      error = std::string("cannot send the point to its worker: ") + std::strerror(errno);
      stop(*it);
      workers.erase(it);
    }
    return error;
  }

  static bool send_all(int fd, const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  // Reads what is available; returns true at end of file (the worker is gone).
  static bool drain(Worker& w) {
    char chunk[65536];
    while (true) {
      const ssize_t n = ::recv(w.fd, chunk, sizeof(chunk), MSG_DONTWAIT);
      if (n > 0) {
        w.buffer.append(chunk, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) return true;
      if (errno == EINTR) continue;
      return errno != EAGAIN && errno != EWOULDBLOCK;
    }
  }

  static void parse(Worker& w) {
    while (!w.result) {
      std::string error;
      auto frame = take_frame(w.buffer, &error);
      if (!frame) {
        if (!error.empty()) w.protocol_error = error, w.buffer.clear();
        return;
      }
      switch (frame->kind) {
        case FrameKind::kProgress:
          w.progress = PointProgress{w.point_id, frame->simulated_time, frame->end_time, w.checkpoints};
          break;
        case FrameKind::kCheckpoint:
          ++w.checkpoints;
          if (!w.progress) w.progress = PointProgress{w.point_id, 0.0, 0.0, 0};
          w.progress->checkpoints = w.checkpoints;
          break;
        case FrameKind::kSeriesFile:
          w.series_file = frame->path;
          break;
        case FrameKind::kResult:
          w.result = std::move(frame->result);
          break;
        case FrameKind::kJob:
          w.protocol_error = "malformed frame: a job from a worker";
          return;
      }
    }
  }

  PointCompletion completion(Worker& w) {
    PointCompletion c;
    c.point_id = w.point_id;
    c.wall_time_s = seconds_since(w.started);
    c.result = std::move(*w.result);
    c.series_file = std::move(w.series_file);
    w.busy = false;
    w.result.reset();
    return c;
  }

  PointCompletion lost(Worker& w, const std::string& why) {
    PointCompletion c;
    c.point_id = w.point_id;
    c.wall_time_s = seconds_since(w.started);
    c.result = internal_error(why);
    if (!w.series_file.empty()) std::filesystem::remove(w.series_file);
    return c;
  }

  // Kills and reaps the worker; returns its wait status.
  static int stop(Worker& w) {
    ::kill(w.pid, SIGKILL);
    ::close(w.fd);
    return reap(w.pid);
  }

  static int reap(pid_t pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return status;
  }
};

ProcessPool::ProcessPool(const solver::ScenarioRegistry& registry, int slots)
    : impl_(std::make_unique<Impl>(registry, slots < 1 ? 1 : slots)) {}

ProcessPool::~ProcessPool() {
  kill_all();
  // Idle workers end at the end of their channel; SIGKILL as well, so that none lingers.
  for (auto& w : impl_->workers) Impl::stop(w);
}

int ProcessPool::capacity() const { return impl_->slots; }
int ProcessPool::running() const {
  int n = static_cast<int>(impl_->immediate.size());
  for (const auto& w : impl_->workers) n += w.busy ? 1 : 0;
  return n;
}

void ProcessPool::start(PointJob job) {
  if (std::string error = impl_->dispatch(job); !error.empty()) {
    PointCompletion refused;
    refused.point_id = job.point_id;
    refused.result = internal_error(error);
    impl_->immediate.push_back(std::move(refused));
  }
}

std::vector<PointCompletion> ProcessPool::poll(double timeout_s, std::vector<PointProgress>* progress) {
  std::vector<PointCompletion> done = std::exchange(impl_->immediate, {});
  auto& workers = impl_->workers;
  std::vector<std::size_t> busy;
  for (std::size_t i = 0; i < workers.size(); ++i) {
    if (workers[i].busy) busy.push_back(i);
  }
  if (!done.empty() || busy.empty()) return done;

  // Wait no longer than the nearest point timeout.
  double wait_s = timeout_s;
  for (std::size_t i : busy) {
    const auto& w = workers[i];
    if (w.timeout_s > 0) wait_s = std::min(wait_s, std::max(0.0, w.timeout_s - seconds_since(w.started)));
  }
  std::vector<pollfd> fds;
  for (std::size_t i : busy) fds.push_back({workers[i].fd, POLLIN, 0});
  const int rc = ::poll(fds.data(), fds.size(), static_cast<int>(wait_s * 1000.0));
  (void)rc;  // EINTR (a signal, e.g. Ctrl-C) just ends this wait early

  std::vector<std::size_t> dead;  // workers to remove (crashed, timed out, broken channel)
  for (std::size_t k = 0; k < busy.size(); ++k) {
    Impl::Worker& w = workers[busy[k]];
    bool eof = false;
    if (fds[k].revents != 0) {
      eof = Impl::drain(w);
      Impl::parse(w);
    }
    if (w.progress && progress != nullptr) progress->push_back(*w.progress);
    if (w.result) {
      done.push_back(impl_->completion(w));
      if (eof) dead.push_back(busy[k]);
    } else if (!w.protocol_error.empty()) {
      done.push_back(impl_->lost(w, w.protocol_error));
      dead.push_back(busy[k]);
    } else if (eof) {
      // The worker died with the point (a segfault, abort, the OOM killer): only this point
      // fails; the worker is replaced at the next start.
      ::close(w.fd);
      w.fd = -1;
      const int status = Impl::reap(w.pid);
      w.pid = -1;
      done.push_back(impl_->lost(w, describe_exit(status)));
      dead.push_back(busy[k]);
    } else if (w.timeout_s > 0 && seconds_since(w.started) >= w.timeout_s) {
      done.push_back(impl_->lost(w, "timed out after " + std::to_string(static_cast<long long>(w.timeout_s)) +
                                        " s (--timeout) and was stopped"));
      dead.push_back(busy[k]);
    }
  }
  for (auto it = dead.rbegin(); it != dead.rend(); ++it) {
    Impl::Worker& w = workers[*it];
    if (w.pid > 0) Impl::stop(w);
    workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(*it));
  }
  return done;
}

std::vector<std::int64_t> ProcessPool::kill_all() {
  std::vector<std::int64_t> ids;
  for (const auto& c : impl_->immediate) ids.push_back(c.point_id);
  impl_->immediate.clear();
  auto& workers = impl_->workers;
  for (auto it = workers.begin(); it != workers.end();) {
    if (!it->busy) {
      ++it;
      continue;
    }
    ids.push_back(it->point_id);
    if (!it->series_file.empty()) std::filesystem::remove(it->series_file);
    Impl::stop(*it);
    it = workers.erase(it);
  }
  return ids;
}

}  // namespace demcal::runner
