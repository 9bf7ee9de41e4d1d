#include "studies/study_error.h"

namespace demcal::studies {

std::string StudyError::message() const {
  std::string text = file;
  if (line > 0) text += ":" + std::to_string(line) + ":" + std::to_string(column);
  text += ": ";
  if (!json_path.empty()) text += json_path + ": ";
  text += rule;
  return text;
}

}  // namespace demcal::studies
