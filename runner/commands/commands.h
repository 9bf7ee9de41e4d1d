#pragma once
// The table of demcal's commands: adding one is a file in runner/commands/ plus one row in
// commands.cc. Each `add` function declares its options on the subcommand and sets a callback
// that runs the command and stores its exit status in the shared CommandResult.
#include <CLI/CLI.hpp>

#include <span>
#include <string_view>

namespace demcal::runner {

struct CommandResult {
  int exit_status = 0;
};

struct CommandEntry {
  std::string_view name;
  std::string_view summary;
  void (*add)(CLI::App& sub, CommandResult& result);
};

std::span<const CommandEntry> command_table();

void add_submit_command(CLI::App& sub, CommandResult& result);
void add_run_command(CLI::App& sub, CommandResult& result);
void add_work_command(CLI::App& sub, CommandResult& result);
void add_status_command(CLI::App& sub, CommandResult& result);
void add_results_command(CLI::App& sub, CommandResult& result);
void add_show_command(CLI::App& sub, CommandResult& result);
void add_export_command(CLI::App& sub, CommandResult& result);
void add_plot_command(CLI::App& sub, CommandResult& result);
void add_report_command(CLI::App& sub, CommandResult& result);
void add_query_command(CLI::App& sub, CommandResult& result);
void add_cancel_command(CLI::App& sub, CommandResult& result);
void add_retry_command(CLI::App& sub, CommandResult& result);
void add_scenarios_command(CLI::App& sub, CommandResult& result);
void add_calibrate_command(CLI::App& sub, CommandResult& result);
void add_calibrations_command(CLI::App& sub, CommandResult& result);
void add_calibration_command(CLI::App& sub, CommandResult& result);
void add_demo_command(CLI::App& sub, CommandResult& result);

}  // namespace demcal::runner
