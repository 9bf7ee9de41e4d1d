// Wall time and particle count of each scenario preset (issue 4, "Speed"). Prints one line per
// run; asserts nothing. Usage: scenario_presets [--only NAME] [--threads N] [--balance work|measured]
// [--series DIR] [--digits D] [name=value ...] [preset ...] (default preset: quick); --balance
// deals the threads' rows by the work model (the default) or by their measured busy times
// (SimulationOptions::row_balance); name=value overrides a
// parameter of the preset (a number, or a choice such as packing=inflated); --digits prints the
// scalar results with D significant digits (default 6; 17 compares two builds bit for bit). The
// paper presets run for minutes each (docs/validation.md, "Scenarios", has the measured figures).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/scenarios/scenario_registry.h"

int main(int argc, char** argv) {
  using namespace demcal::solver;
  std::vector<std::string> presets;
  std::string only, series_dir;
  int threads = 1, digits = 6;
  RowBalance balance = RowBalance::kWork;
  ParameterSet given;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (arg == "--series" && i + 1 < argc) {
      series_dir = argv[++i];
    } else if (arg == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--balance" && i + 1 < argc) {
      const std::string how = argv[++i];
      if (how != "work" && how != "measured") {
        std::fprintf(stderr, "scenario_presets: --balance %s: must be work or measured\n", how.c_str());
        return 2;
      }
      balance = how == "measured" ? RowBalance::kMeasured : RowBalance::kWork;
    } else if (arg == "--digits" && i + 1 < argc) {
      digits = std::atoi(argv[++i]);
    } else if (const auto eq = arg.find('='); eq != std::string::npos) {
      const std::string value = arg.substr(eq + 1);
      char* end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (end != value.c_str() && *end == '\0') {
        given[arg.substr(0, eq)] = number;
      } else {
        given[arg.substr(0, eq)] = value;
      }
    } else {
      presets.push_back(arg);
    }
  }
  if (presets.empty()) presets = {"quick"};
  std::printf("%-22s %-6s %10s %8s %10s %9s %10s  %s\n", "scenario", "preset", "particles", "rods", "steps", "wall_s",
              "energy_err", "stop");
  int failures = 0;
  for (const ScenarioEntry& entry : ScenarioRegistry::builtin().entries()) {
    if (!only.empty() && entry.name != only) continue;
    const auto scenario = entry.factory();
    for (const std::string& preset : presets) {
      const auto resolved = resolve_parameters(*scenario, preset, given);
      if (!resolved.ok()) {
        std::printf("%-22s %-6s refused: %s\n", entry.name.c_str(), preset.c_str(), resolved.error().message.c_str());
        ++failures;
        continue;
      }
      const ScenarioResult result = scenario->run(resolved.value(), [&] {
        RunContext context;
        context.threads = threads;
        context.row_balance = balance;
        return context;
      }());
      if (!result.ok()) {
        std::printf("%-22s %-6s failed: %s\n", entry.name.c_str(), preset.c_str(), result.error().message.c_str());
        ++failures;
        continue;
      }
      const ScenarioProvenance& p = result.value().provenance;
      std::printf("%-22s %-6s %10lld %8lld %10lld %9.2f %10.2e  %s\n", entry.name.c_str(), preset.c_str(), p.particles,
                  p.rods, p.steps, p.wall_time, p.energy_balance_error, p.stop_reason.c_str());
      for (const ScalarResult& s : result.value().scalars) {
        std::printf("    %s = %.*g %s\n", s.name.c_str(), digits, s.value, s.unit.c_str());
      }
      if (!series_dir.empty()) {  // one CSV per series: <dir>/<scenario>_<preset>_<series>.csv
        for (const SeriesResult& series : result.value().series) {
          const std::string path = series_dir + "/" + entry.name + "_" + preset + "_" + series.name + ".csv";
          std::error_code ec;
          std::filesystem::create_directories(series_dir, ec);
          FILE* f = std::fopen(path.c_str(), "w");
          if (f == nullptr) {  // said, not skipped: a long paper run's series must not vanish
            std::printf("    series %s: cannot write %s\n", series.name.c_str(), path.c_str());
            ++failures;
          } else {
            for (std::size_t c = 0; c < series.columns.size(); ++c) {
              std::fprintf(f, "%s%s", c ? "," : "", series.columns[c].c_str());
            }
            std::fprintf(f, "\n");
            const std::size_t rows = series.values.empty() ? 0 : series.values[0].size();
            for (std::size_t k = 0; k < rows; ++k) {
              for (std::size_t c = 0; c < series.values.size(); ++c) std::fprintf(f, "%s%.6g", c ? "," : "", series.values[c][k]);
              std::fprintf(f, "\n");
            }
            std::fclose(f);
          }
        }
      }
      std::fflush(stdout);
    }
  }
  return failures == 0 ? 0 : 1;
}
