#include "studies/study_error.h"

#include <cstdio>

namespace demcal::studies {
namespace {

// Control bytes a study file may put into a key, a name or a unit string ("a\nb") would break
// the message over lines (found by fuzz/study_fuzzer): they are shown escaped instead.
void append_one_line(std::string& out, const std::string& text) {
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += ch;
    }
  }
}

}  // namespace

std::string StudyError::message() const {
  std::string text;
  append_one_line(text, file);
  if (line > 0) text += ":" + std::to_string(line) + ":" + std::to_string(column);
  text += ": ";
  if (!json_path.empty()) {
    append_one_line(text, json_path);
    text += ": ";
  }
  append_one_line(text, rule);
  return text;
}

}  // namespace demcal::studies
