// Checkpoints of long points (issue 5): a run stopped after a checkpoint and resumed from it
// ends bit-identical to an uninterrupted run, with the scenario's own state (the series sampled
// so far, the load ramp's phase) restored; through the process pool the worker is killed with
// SIGKILL mid-run and the point resumes in a fresh worker; the runner removes the checkpoint
// once the point is done. Tested on the quick presets of all four scenarios (charpy and the
// two cutting ones with their rigid bodies).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <sstream>
#include <thread>

#include "db/series_file.h"
#include "db/store.h"
#include "runner/job_runner.h"
#include "runner/process_pool.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {
namespace {

namespace fs = std::filesystem;

solver::ParameterSet quick(const std::string& name) {
  const solver::ScenarioEntry* entry = solver::ScenarioRegistry::builtin().find(name);
  auto scenario = entry->factory();
  auto resolved = solver::resolve_parameters(*scenario, "quick", {});
  return resolved.value();
}
solver::ParameterSet tensile_quick() { return quick("tensile"); }

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_ckpt_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void expect_identical(const solver::ScenarioOutput& a, const solver::ScenarioOutput& b) {
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (std::size_t i = 0; i < a.scalars.size(); ++i) {
    EXPECT_EQ(a.scalars[i].name, b.scalars[i].name);
    EXPECT_EQ(a.scalars[i].value, b.scalars[i].value) << a.scalars[i].name;  // bit for bit
  }
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t s = 0; s < a.series.size(); ++s) {
    ASSERT_EQ(a.series[s].values.size(), b.series[s].values.size());
    for (std::size_t c = 0; c < a.series[s].values.size(); ++c) {
      EXPECT_EQ(a.series[s].values[c], b.series[s].values[c]) << a.series[s].name << " column " << c;
    }
  }
  EXPECT_EQ(a.provenance.steps, b.provenance.steps);
  EXPECT_EQ(a.provenance.stop_reason, b.provenance.stop_reason);
}

const solver::ScenarioOutput& output(const solver::ScenarioResult& r) {
  if (!r.ok()) ADD_FAILURE() << r.error().message;
  return r.value();
}

// The step of the simulation file a checkpoint names ("<path>.sim-<step>"), 0 if none.
std::uint64_t checkpointed_step(const fs::path& checkpoint) {
  std::uint64_t step = 0;
  const std::string prefix = checkpoint.filename().string() + ".sim-";
  for (const auto& e : fs::directory_iterator(checkpoint.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.find(".tmp") == std::string::npos) {
      step = std::max<std::uint64_t>(step, std::stoull(name.substr(prefix.size())));
    }
  }
  return step;
}

// Runs the scenario's quick preset once whole, once stopped after its fifth checkpoint, and
// once resumed from that checkpoint: the resumed result must be the whole one, bit for bit.
void expect_stopped_run_resumes_bit_identical(const std::string& name) {
  const auto& registry = solver::ScenarioRegistry::builtin();
  const solver::ParameterSet parameters = quick(name);
  auto scenario = registry.find(name)->factory();
  const solver::ScenarioResult uninterrupted = scenario->run(parameters, {});

  const fs::path dir = temp_dir("inline_" + name);
  const fs::path path = dir / "point.ckpt";
  std::atomic<bool> cancel{false};
  int saves = 0;
  solver::CheckpointSettings settings{path.string(), 0.0, [&] {
                                        if (++saves == 5) cancel = true;  // stop after the fifth
                                      }};
  solver::RunContext first;
  first.cancel = &cancel;
  first.checkpoint = &settings;
  const solver::ScenarioResult stopped = scenario->run(parameters, first);
  ASSERT_TRUE(!stopped.ok());
  EXPECT_EQ(stopped.error().kind, solver::ScenarioError::Kind::kCancelled);
  ASSERT_TRUE(fs::exists(path));
  const std::uint64_t step = checkpointed_step(path);
  ASSERT_GT(step, 0u);

  solver::CheckpointSettings resume_settings{path.string(), 1e9, {}};
  solver::RunContext second;
  second.checkpoint = &resume_settings;
  double first_report = -1;
  second.progress = [&](double t, double) {
    if (first_report < 0) first_report = t;
  };
  const solver::ScenarioResult resumed = scenario->run(parameters, second);
  const auto& a = output(uninterrupted);
  const auto& b = output(resumed);
  expect_identical(a, b);
  // It did resume: its first progress report lies past the checkpoint's step.
  EXPECT_GE(first_report, static_cast<double>(step) * a.provenance.time_step * (1 - 1e-9));
  fs::remove_all(dir);
}

TEST(CheckpointResume, AStoppedRunResumesBitIdenticalWithTheScenariosState) {
  expect_stopped_run_resumes_bit_identical("tensile");
}

// Charpy has three rigid bodies (two anvils, the free striker with its own dynamics) and
// contact history on them at the checkpoint.
TEST(CheckpointResume, AStoppedCharpyRunWithItsRigidBodiesResumesBitIdentical) {
  expect_stopped_run_resumes_bit_identical("charpy");
}

// Cutting: a kinematic tool mesh on a periodic slice; the elastic tool adds the co-simulated
// pivot's integrator state.
TEST(CheckpointResume, AStoppedCuttingRunResumesBitIdentical) { expect_stopped_run_resumes_bit_identical("cutting"); }
TEST(CheckpointResume, AStoppedElasticToolRunResumesBitIdentical) {
  expect_stopped_run_resumes_bit_identical("cutting_elastic_tool");
}

TEST(CheckpointResume, AWorkerKilledMidRunResumesInAFreshWorkerBitIdentical) {
  const auto& registry = solver::ScenarioRegistry::builtin();
  const solver::ParameterSet parameters = tensile_quick();
  const solver::ScenarioResult uninterrupted = registry.find("tensile")->factory()->run(parameters, {});

  const fs::path dir = temp_dir("pool");
  const fs::path path = dir / "point.ckpt";
  PointJob job;
  job.point_id = 1;
  job.scenario = "tensile";
  job.parameters = parameters;
  job.checkpoint_path = path.string();
  job.checkpoint_interval_s = 0.0;  // at every check step
  ProcessPool pool(registry, 1);
  pool.start(job);
  // Wait for a few checkpoints, then SIGKILL the worker (what a dying machine does).
  int checkpoints = 0;
  while (checkpoints < 3) {
    std::vector<PointProgress> progress;
    auto done = pool.poll(0.05, &progress);
    ASSERT_TRUE(done.empty()) << "finished before it could be killed";
    for (const auto& p : progress) checkpoints = std::max(checkpoints, p.checkpoints);
  }
  ASSERT_EQ(pool.kill_all(), std::vector<std::int64_t>{1});
  const std::uint64_t step = checkpointed_step(path);
  ASSERT_GT(step, 0u);

  job.checkpoint_interval_s = 1e9;
  pool.start(job);
  std::vector<PointCompletion> done;
  double first_report = -1;
  while (done.empty()) {
    std::vector<PointProgress> progress;
    done = pool.poll(0.05, &progress);
    for (const auto& p : progress) {
      if (first_report < 0 && p.end_time > 0) first_report = p.simulated_time;
    }
  }
  const auto& a = output(uninterrupted);
  const auto& b = output(done.at(0).result);
  expect_identical(a, b);
  EXPECT_GE(first_report, static_cast<double>(step) * a.provenance.time_step * (1 - 1e-9));
  fs::remove_all(dir);
}

TEST(CheckpointResume, TheRunnerRecordsTheCheckpointAndRemovesItWhenThePointIsDone) {
  const fs::path dir = temp_dir("runner");
  auto store = db::Store::open((dir / "test.db").string());
  ASSERT_TRUE(store) << store.error().message;
  db::StudyRow study;
  study.name = "tensile-checkpoint";
  study.scenario = "tensile";
  // The stored parameters are the study's; the runner resolves them (quick preset values).
  std::ostringstream json;
  json << "{";
  bool first = true;
  for (const auto& [name, value] : tensile_quick()) {
    json << (first ? "" : ",") << "\"" << name << "\":";
    if (const auto* d = std::get_if<double>(&value)) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", *d);
      json << buf;
    } else {
      json << "\"" << std::get<std::string>(value) << "\"";
    }
    first = false;
  }
  json << "}";
  auto receipt = store->submit_study(study, {{0, json.str(), "tensile-ckpt-hash", "", ""}});
  ASSERT_TRUE(receipt) << receipt.error().message;
  const std::int64_t point = receipt->point_ids.at(0);

  // First run: stopped (as by a second Ctrl-C: the worker is killed, the point put back) once
  // its checkpoint is recorded in the row.
  // The watcher has no deadline of its own (under a sanitizer the first checkpoint comes late):
  // it watches until it stops the run or the run ends by itself.
  std::atomic<int> stop{0};
  std::atomic<bool> run_ended{false};
  std::thread watcher([&] {
    auto reader = db::Store::open((dir / "test.db").string());
    while (stop.load() == 0 && !run_ended.load()) {
      if (auto row = reader->point(point); row && !row->checkpoint_path.empty()) stop = 2;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  ProcessPool pool(solver::ScenarioRegistry::builtin(), 1);
  RunOptions options;
  options.checkpoint_interval_s = 0.0;
  options.progress_interval_s = 1e9;
  options.stop_requests = &stop;
  std::ostringstream progress;
  RunSummary first_run = run_queue(*store, pool, solver::ScenarioRegistry::builtin(), options, progress);
  run_ended = true;
  watcher.join();
  ASSERT_TRUE(first_run.interrupted) << "finished before its checkpoint was recorded";
  auto row = store->point(point);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->state, db::PointState::queued);
  const std::string checkpoint = store->checkpoint_path_for(row->study_id, point).value();
  EXPECT_TRUE(fs::exists(checkpoint));

  std::atomic<int> no_stop{0};
  options.stop_requests = &no_stop;
  RunSummary second_run = run_queue(*store, pool, solver::ScenarioRegistry::builtin(), options, progress);
  EXPECT_EQ(second_run.done, 1);
  row = store->point(point);
  EXPECT_EQ(row->state, db::PointState::done);
  EXPECT_TRUE(row->checkpoint_path.empty());
  for (const auto& e : fs::directory_iterator(fs::path(checkpoint).parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(fs::path(checkpoint).filename().string()), std::string::npos)
        << "left behind: " << e.path();
  }
  // Its results are those of an uninterrupted run.
  // Kept in a variable: output() returns a reference into the result (ASan caught the
  // temporary's end of life when it was passed straight in).
  const solver::ScenarioResult reference =
      solver::ScenarioRegistry::builtin().find("tensile")->factory()->run(tensile_quick(), {});
  const auto& a = output(reference);
  auto detail = store->show_point(point);
  ASSERT_TRUE(detail) << detail.error().message;
  for (const auto& s : a.scalars) {
    bool found = false;
    for (const auto& r : detail->results) {
      if (r.name == s.name) {
        EXPECT_EQ(r.value, s.value) << s.name;
        found = true;
      }
    }
    EXPECT_TRUE(found) << s.name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace demcal::runner
