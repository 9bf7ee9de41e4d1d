#pragma once
// The demcal command line: one CLI11 app, one subcommand per file in runner/commands/.
#include <string>

namespace demcal::runner {

// "demcal 0.1.0 (commit 1a2b3c4d5e6f)"
std::string version_line();

// Parses argv, runs the chosen command, returns its exit status.
int run_cli(int argc, char** argv);

}  // namespace demcal::runner
