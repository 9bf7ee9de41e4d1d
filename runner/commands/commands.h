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

}  // namespace demcal::runner
