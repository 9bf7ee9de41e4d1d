#include "solver/scenarios/scenario_checkpoint.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "solver/checkpoint_io.h"

namespace demcal::solver {
namespace {

constexpr char kMagic[8] = {'D', 'E', 'M', 'C', 'S', 'C', 'N', '1'};

namespace fs = std::filesystem;

}  // namespace

ScenarioCheckpoint::ScenarioCheckpoint(const RunContext& context)
    : context_(context), last_(std::chrono::steady_clock::now()) {
  if (context.checkpoint != nullptr) {
    path_ = context.checkpoint->path;
    interval_s_ = context.checkpoint->interval_s;
  }
}

bool ScenarioCheckpoint::resume(std::unique_ptr<Simulation>& sim) {
  if (path_.empty() || !load_state) return false;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return false;
  char magic[8];
  std::string sim_file;
  std::uint64_t loop_count = 0;
  std::vector<char> state;
  if (!in.read(magic, sizeof magic) || std::string(magic, 8) != std::string(kMagic, 8)) return false;
  std::vector<char> name;
  if (!checkpoint::get(in, name) || !checkpoint::get(in, loop_count) || !checkpoint::get(in, state)) return false;
  sim_file.assign(name.begin(), name.end());
  const std::string sim_path = (fs::path(path_).parent_path() / sim_file).string();
  // A checkpoint that does not read back is no checkpoint: the run starts over.
  auto resumed = Simulation::resume(sim_path, sim->options());
  if (!resumed) return false;
  std::istringstream state_in(std::string(state.begin(), state.end()), std::ios::binary);
  if (!load_state(state_in)) return false;
  sim = std::move(resumed).value();
  resumed_ = true;
  loop_count_ = loop_count;
  last_sim_file_ = sim_file;
  last_ = std::chrono::steady_clock::now();
  return true;
}

bool ScenarioCheckpoint::due() const {
  return !path_.empty() && !refused_ &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= interval_s_;
}

std::optional<CheckpointError> ScenarioCheckpoint::save(const Simulation& sim, std::uint64_t loop_count) {
  last_ = std::chrono::steady_clock::now();
  const std::string sim_file = fs::path(path_).filename().string() + ".sim-" + std::to_string(sim.steps());
  const std::string sim_path = (fs::path(path_).parent_path() / sim_file).string();
  if (auto e = sim.save_checkpoint(sim_path)) {
    refused_ = true;
    return e;
  }
  std::ostringstream state(std::ios::binary);
  if (save_state) save_state(state);
  const std::string bytes = state.str();
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof kMagic);
    checkpoint::put(out, std::vector<char>(sim_file.begin(), sim_file.end()));
    checkpoint::put(out, loop_count);
    checkpoint::put(out, std::vector<char>(bytes.begin(), bytes.end()));
    if (!out) {
      refused_ = true;
      return CheckpointError{tmp, "write failed"};
    }
  }
  std::error_code ec;
  fs::rename(tmp, path_, ec);
  if (ec) {
    refused_ = true;
    return CheckpointError{path_, "rename failed: " + ec.message()};
  }
  if (!last_sim_file_.empty() && last_sim_file_ != sim_file) {
    fs::remove(fs::path(path_).parent_path() / last_sim_file_, ec);
  }
  last_sim_file_ = sim_file;
  if (context_.checkpoint != nullptr && context_.checkpoint->saved) context_.checkpoint->saved();
  return std::nullopt;
}

void remove_checkpoint_files(const std::string& path) {
  if (path.empty()) return;
  const fs::path p(path);
  const std::string prefix = p.filename().string() + ".";
  std::error_code ec;
  fs::remove(p, ec);
  for (fs::directory_iterator it(p.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0) fs::remove(it->path(), ec);
  }
}

}  // namespace demcal::solver
