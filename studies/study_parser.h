#pragma once
// Study files in, validated Study values out: JSON syntax (with line and column), keys,
// names (with the nearest known one suggested), types, units, ranges, sweep shapes, the
// point limit and the calibrate block, each refused as one StudyError. Nothing is written
// anywhere; the caller stores the study only when this succeeds.
#include <string_view>

#include "studies/catalog.h"
#include "studies/study.h"
#include "studies/study_error.h"

namespace demcal::studies {

// `text` is the file's content, `file` the name used in messages (usually its path).
Result<Study> parse_study(std::string_view text, std::string_view file, const Catalog& catalog);

// Reads `path` and parses it; a file that cannot be read is a StudyError with the reason.
Result<Study> load_study(const std::string& path, const Catalog& catalog);

}  // namespace demcal::studies
