#pragma once
// Where nlohmann-json stopped reading a JSON text it refused (internal to studies/).
// nlohmann's DOM parser reports a syntax error's byte offset but a number overflow
// ("1e400") without any position, and neither says which key was being read; its SAX
// parser hands every failure over with the offset. So a refused text is read a second time
// with a SAX handler that keeps the path of the value being read, and the failure is
// described from that pass.
#include <string>
#include <string_view>

#include "studies/study_error.h"

namespace demcal::studies {

// The StudyError for `text`, which nlohmann has refused: "JSON <nlohmann's rule>" with the
// 1-based line and column (in bytes) of the failure and, where known, the JSON path:
//   "bad.json:4:38: parameters.rod_modulus: JSON number overflow parsing '1e400'"
// The column is where the offending number starts; for syntax errors it is the byte that
// nlohmann could not accept. The path names the value being read (a key whose value or ':'
// is broken, a list element that overflows), else the innermost object or list; it is
// empty at the top level. `fallback_rule` is used if the second pass, against expectation,
// accepts the text.
StudyError json_failure(std::string_view text, const std::string& file, const std::string& fallback_rule);

// "sweep.grid" + "max_strain" -> "sweep.grid.max_strain"; "" + "name" -> "name".
std::string child(const std::string& path, std::string_view key);
// "sweep" + 1 -> "sweep[1]".
std::string element(const std::string& path, std::size_t i);

}  // namespace demcal::studies
