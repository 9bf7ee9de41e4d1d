#pragma once
// Study files in, validated Study values out: JSON syntax (with line and column), keys,
// names (with the nearest known one suggested), types, units, ranges, sweep shapes, the
// point limit and the calibrate block, each refused as one StudyError. Nothing is written
// anywhere; the caller stores the study only when this succeeds.
#include <string>
#include <string_view>

#include "studies/catalog.h"
#include "studies/study.h"
#include "studies/study_error.h"

namespace demcal::studies {

// `text` is the file's content, `file` the name used in messages (usually its path).
Result<Study> parse_study(std::string_view text, std::string_view file, const Catalog& catalog);

// The text of the study file at `path`, for parse_study (and for the store, which keeps the
// submitted text): a file that cannot be opened or read, or is larger than kMaxStudyFileBytes,
// is a StudyError with the reason.
Result<std::string> read_study_file(const std::string& path);

// read_study_file, then parse_study.
Result<Study> load_study(const std::string& path, const Catalog& catalog);

}  // namespace demcal::studies
