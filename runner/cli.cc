#include "runner/cli.h"

#include <CLI/CLI.hpp>

#include <iostream>

#include "demcal_version.h"
#include "runner/exit_status.h"
#include "runner/commands/commands.h"

namespace demcal::runner {

std::string version_line() {
  return std::string("demcal ") + DEMCAL_VERSION + " (commit " + DEMCAL_GIT_COMMIT + ")";
}

int run_cli(int argc, char** argv) {
  CLI::App app{"demcal: parameter studies and calibration of a DEM model of metal cutting.\n"
               "Run 'demcal COMMAND --help' for a command's options and an example."};
  app.set_version_flag("--version", version_line());
  // At most one command; none prints the help below (exit 0, as --help does): a bare
  // `demcal` is a newcomer asking what it can do, not a usage error.
  app.require_subcommand(0, 1);
  app.fallthrough(false);

  CommandResult result;
  for (const CommandEntry& entry : command_table()) {
    CLI::App* sub = app.add_subcommand(std::string(entry.name), std::string(entry.summary));
    entry.add(*sub, result);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;  // CLI11 uses its own codes; demcal promises 2 for any usage error
  }
  if (app.get_subcommands().empty()) {
    std::cout << app.help();
    return kExitOk;
  }
  return result.exit_status;
}

}  // namespace demcal::runner
