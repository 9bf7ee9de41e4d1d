#pragma once
// Runs the built demcal binary (DEMCAL_BINARY, set by tests/CMakeLists.txt) and captures
// its exit status and its stdout+stderr, for tests that pin what a user sees.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace demcal::testing {

struct CommandOutput {
  int exit_status = -1;
  std::string output;  // stdout and stderr together
};

inline CommandOutput run_demcal(const std::string& args) {
  const std::string command = std::string(DEMCAL_BINARY) + " " + args + " 2>&1";
  CommandOutput result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// The JSON document on the last line of a command's output (`--format json` prints its result
// there, after any progress lines).
inline nlohmann::json last_json_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return nlohmann::json::parse(t.substr(t.rfind('\n') + 1));
}

// A fresh folder under the temp directory, named for the test and the process, removed again
// when the test is done; one_point_study() writes a study of one quick tensile point into it.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] std::string one_point_study() const {
    const std::string study = file("one.json");
    std::ofstream(study) << R"({ "name": "one", "scenario": "tensile", "preset": "quick",
    "parameters": { "workpiece_length": "6 mm" } })";
    return study;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace demcal::testing
