#pragma once
// The exit statuses every demcal command keeps (docs: README, "Using it"). Their own header so
// that a command file needs them without the command line that includes every command.

namespace demcal::runner {

inline constexpr int kExitOk = 0;           // success
inline constexpr int kExitPointsFailed = 1;  // the work ran, but some points failed
inline constexpr int kExitUsage = 2;         // usage or input error; nothing was changed

}  // namespace demcal::runner
