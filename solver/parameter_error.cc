#include "solver/parameter_error.h"

namespace demcal::solver {

std::string ParameterError::message() const {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  if (!out.empty()) out += ": ";
  return out + rule;
}

}  // namespace demcal::solver
