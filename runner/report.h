#pragma once
// `demcal report STUDY`: one self-contained HTML page (no network needed: inline CSS, inline
// SVG plots from gnuplot, a few lines of inline script for sorting) with the study file, a
// sortable table of the points with their parameters and results, the plots, the failed points
// with their errors, provenance and, for a calibration, its targets against the simulated values.
#include <cstdint>
#include <string>

#include "db/store.h"

namespace demcal::runner {

struct ReportOptions {
  std::int64_t study_id = 0;
  std::string database;  // shown in the provenance section
  int max_plots = 8;     // study plots: one per result, up to this many
};

// Returns the page, or an error message in *error (then the page is empty).
std::string build_report(db::Store& store, const ReportOptions& options, std::string* error);

}  // namespace demcal::runner
