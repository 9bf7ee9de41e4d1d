#include "runner/process_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <optional>

#include "runner/outcome_codec.h"
#include "runner/snapshot_capture.h"

namespace demcal::runner {
namespace {

using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

solver::ScenarioError internal_error(std::string message) {
  solver::ScenarioError e;
  e.kind = solver::ScenarioError::Kind::kInternal;
  e.message = std::move(message);
  return e;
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

[[noreturn]] void child_main(const solver::ScenarioRegistry& registry, const PointJob& job, int fd) {
  // Ctrl-C goes to the whole process group: the parent decides whether a point is stopped,
  // so a child ignores it. A child whose parent dies (kill -9 of the runner) dies too, so no
  // orphan keeps computing a point that someone else will take over.
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGPIPE, SIG_IGN);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  solver::RunContext context;
  context.threads = job.threads;
  auto last = SteadyClock::now() - std::chrono::seconds(1);
  context.progress = [&](double t, double end) {
    if (seconds_since(last) < 0.25) return;  // a few reports a second are enough for a terminal
    last = SteadyClock::now();
    write_all(fd, encode_progress_frame(t, end));
  };
  const solver::ScenarioResult result = run_job(registry, job, context);
  const bool ok = write_all(fd, encode_result_frame(result));
  ::close(fd);
  ::_exit(ok ? 0 : 3);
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
    if (std::holds_alternative<solver::ScenarioOutput>(result) && !finished) {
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
  struct Slot {
    pid_t pid = -1;
    int fd = -1;
    std::int64_t point_id = 0;
    std::string buffer;
    SteadyClock::time_point started;
    double timeout_s = 0.0;
    std::optional<solver::ScenarioResult> result;
    std::optional<PointProgress> progress;
    std::string protocol_error;
  };
  const solver::ScenarioRegistry& registry;
  int slots;
  std::vector<Slot> running;

  Impl(const solver::ScenarioRegistry& r, int n) : registry(r), slots(n) {}

  // Reads what is available; returns true at end of file.
  static bool drain(Slot& s) {
    char chunk[65536];
    while (true) {
      const ssize_t n = ::read(s.fd, chunk, sizeof(chunk));
      if (n > 0) {
        s.buffer.append(chunk, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) return true;
      if (errno == EINTR) continue;
      return errno != EAGAIN && errno != EWOULDBLOCK;
    }
  }

  static void parse(Slot& s) {
    while (true) {
      std::string error;
      auto frame = take_frame(s.buffer, &error);
      if (!frame) {
        if (!error.empty()) s.protocol_error = error, s.buffer.clear();
        return;
      }
      if (frame->kind == FrameKind::kProgress) {
        s.progress = PointProgress{s.point_id, frame->simulated_time, frame->end_time};
      } else {
        s.result = std::move(frame->result);
      }
    }
  }

  PointCompletion finish(Slot& s, int status) {
    PointCompletion c;
    c.point_id = s.point_id;
    c.wall_time_s = seconds_since(s.started);
    if (s.result && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      c.result = std::move(*s.result);
    } else if (!s.protocol_error.empty()) {
      c.result = internal_error(s.protocol_error);
    } else {
      c.result = internal_error(describe_exit(status));
    }
    ::close(s.fd);
    return c;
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

ProcessPool::~ProcessPool() { kill_all(); }

int ProcessPool::capacity() const { return impl_->slots; }
int ProcessPool::running() const { return static_cast<int>(impl_->running.size()); }

void ProcessPool::start(PointJob job) {
  int fds[2];
  Impl::Slot slot;
  slot.point_id = job.point_id;
  slot.started = SteadyClock::now();
  slot.timeout_s = job.timeout_s;
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    slot.result = internal_error(std::string("cannot create a pipe for the worker: ") + std::strerror(errno));
    slot.fd = -1;
    impl_->running.push_back(std::move(slot));
    return;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    child_main(impl_->registry, job, fds[1]);
  }
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    slot.result = internal_error(std::string("cannot start a worker process: ") + std::strerror(errno));
    slot.fd = -1;
  } else {
    ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    slot.pid = pid;
    slot.fd = fds[0];
  }
  impl_->running.push_back(std::move(slot));
}

std::vector<PointCompletion> ProcessPool::poll(double timeout_s, std::vector<PointProgress>* progress) {
  std::vector<PointCompletion> done;
  auto& running = impl_->running;
  // Slots that never started (fork failed) complete at once.
  for (std::size_t i = 0; i < running.size();) {
    if (running[i].pid < 0) {
      PointCompletion c{running[i].point_id, std::move(*running[i].result), 0.0};
      done.push_back(std::move(c));
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  if (!done.empty() || running.empty()) return done;

  // Wait no longer than the nearest point timeout.
  double wait_s = timeout_s;
  for (const auto& s : running) {
    if (s.timeout_s > 0) wait_s = std::min(wait_s, std::max(0.0, s.timeout_s - seconds_since(s.started)));
  }
  std::vector<pollfd> fds;
  for (const auto& s : running) fds.push_back({s.fd, POLLIN, 0});
  const int rc = ::poll(fds.data(), fds.size(), static_cast<int>(wait_s * 1000.0));
  (void)rc;  // EINTR (a signal, e.g. Ctrl-C) just ends this wait early

  for (std::size_t i = 0; i < running.size();) {
    Impl::Slot& s = running[i];
    bool eof = false;
    if (fds[i].revents != 0) {
      eof = Impl::drain(s);
      Impl::parse(s);
    }
    if (s.progress && progress != nullptr) progress->push_back(*s.progress);
    if (eof) {
      done.push_back(impl_->finish(s, Impl::reap(s.pid)));
    } else if (s.timeout_s > 0 && seconds_since(s.started) >= s.timeout_s) {
      ::kill(s.pid, SIGKILL);
      Impl::reap(s.pid);
      ::close(s.fd);
      PointCompletion c;
      c.point_id = s.point_id;
      c.wall_time_s = seconds_since(s.started);
      c.result = internal_error("timed out after " + std::to_string(static_cast<long long>(s.timeout_s)) +
                                " s (--timeout) and was stopped");
      done.push_back(std::move(c));
    } else {
      ++i;
      continue;
    }
    fds.erase(fds.begin() + static_cast<std::ptrdiff_t>(i));
    running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return done;
}

std::vector<std::int64_t> ProcessPool::kill_all() {
  std::vector<std::int64_t> ids;
  for (auto& s : impl_->running) {
    ids.push_back(s.point_id);
    if (s.pid > 0) {
      ::kill(s.pid, SIGKILL);
      Impl::reap(s.pid);
      ::close(s.fd);
    }
  }
  impl_->running.clear();
  return ids;
}

}  // namespace demcal::runner
