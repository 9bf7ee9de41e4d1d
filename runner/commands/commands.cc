#include "runner/commands/commands.h"

#include <array>

namespace demcal::runner {

std::span<const CommandEntry> command_table() {
  static const std::array<CommandEntry, 0> table{};
  return table;
}

}  // namespace demcal::runner
