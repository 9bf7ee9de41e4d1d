#pragma once
// Why a checkpoint could not be written or read back: an I/O or format failure of a file,
// not a refused parameter, so a caller can tell a bad file from a bad input (ParameterError).
#include <string>

namespace demcal::solver {

struct CheckpointError {
  std::string path;  // the file that failed (the temporary for a failed write)
  std::string what;  // "truncated or corrupt", "rename failed: No space left on device"

  // "checkpoint /runs/p7.ckpt.sim-2000: truncated or corrupt"
  [[nodiscard]] std::string message() const { return "checkpoint " + path + ": " + what; }
};

}  // namespace demcal::solver
