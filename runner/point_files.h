#pragma once
// The files a point leaves beside the database, as the runner and its workers handle them:
// the scenario's series written to a temporary name (by the worker that ran the point, so the
// flushes of several workers run in parallel) and renamed into place, and the point's
// checkpoint files removed when it is done.
#include <string>
#include <vector>

#include "db/result.h"
#include "db/series_file.h"
#include "solver/scenarios/scenario.h"

namespace demcal::runner {

// Writes the series into a complete file named "<final_path>.tmp-<pid>-<n>" (a name that
// db::remove_stale_series_temporaries removes once this process is gone) and returns its path.
// `sync`: fdatasync it before returning. The caller renames it to final_path.
db::Result<std::string> write_series_temporary(const std::string& final_path,
                                               const std::vector<solver::SeriesResult>& series, bool sync);

// Renames a worker's temporary series file into place; with `sync`, fsyncs the folder so the
// rename survives a power loss.
db::Status install_series_file(const std::string& temporary_path, const std::string& final_path, bool sync);

// Removes a point's checkpoint (the file and its companions, see RunContext::checkpoint).
void remove_point_checkpoint(const std::string& checkpoint_path);

}  // namespace demcal::runner
