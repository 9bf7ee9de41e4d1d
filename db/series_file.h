#pragma once
// Per-point HDF5 series files. Layout (docs/schema.md): one group per series at the file's
// root, named after the series (sanitised); in it one 1-D double dataset per column, all of
// the same length, each with a string attribute `unit`; the group's attribute `columns`
// lists the column names in order (the first is the abscissa, normally `time` in s).
//
// write_series_file writes to a temporary name beside `path`, fsyncs it and renames it
// over `path` only when complete, so a reader sees the old file, the new one, or none.
// Readers turn every HDF5 failure (truncated, corrupt, missing) into a DbError (kind corrupt
// or io); HDF5's own printing to stderr is silenced.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "db/result.h"

namespace demcal::db {

struct SeriesColumn {
  std::string name;            // e.g. "time", "force_x"
  std::string unit;            // SI unit symbol, e.g. "s", "N"
  std::vector<double> values;
};

struct Series {
  std::string name;                  // e.g. "cutting_force"
  std::vector<SeriesColumn> columns; // columns[0] is the abscissa (time); equal lengths
};

// The longest column a series may have (80 MB of doubles); the writer refuses a longer one
// (invalid_argument) and the reader a file that claims one (corrupt) before allocating.
// The scenarios sample at most about 4000 rows per series.
inline constexpr std::size_t kMaxSeriesRows = 10000000;

struct SeriesWriteOptions {
  // fdatasync the temporary file before the rename (default on): after a power loss the
  // file named by a committed row then holds its data, not zeros. Costs one disk flush.
  bool sync_file = true;
  // fsync the folder after the rename (default on), so the rename itself survives a power
  // loss. Neither flush is needed against a crash of the process (kill -9): the kernel keeps
  // the written pages; turning them off trades power-loss safety for speed on slow disks.
  bool sync_directory = true;
  // When set: an HDF5 file (a SnapshotWriter's, snapshot_file.h, finished) that becomes the
  // series file: it is renamed to the temporary name and the series are added to it, so the
  // snapshots and the series end up in one file. It is consumed (gone) whatever the outcome.
  std::string base_file;
};

// The root group snapshot_file.h uses; no series may take this name, and list_series skips it.
inline constexpr const char* kSnapshotsGroup = "snapshots";

// Writes all series into one file at `path` (replacing it atomically). Refuses (nothing
// written) an empty or duplicate series/column name after sanitising, or columns of unequal
// length.
Status write_series_file(const std::string& path, const std::vector<Series>& series,
                         const SeriesWriteOptions& options = {});

// Names of the series in the file, in the order they were written.
Result<std::vector<std::string>> list_series(const std::string& path);

// One series with its columns and units. `name` is sanitised the same way as on writing.
Result<Series> read_series(const std::string& path, const std::string& name);

// Removes, under `folder` and its sub-folders, temporary series files ("*.tmp-<pid>-<n>")
// left by writers of this host that no longer run (a writer killed mid-write). Files of
// live processes are kept. Returns how many were removed. Call it when a runner starts.
Result<std::int64_t> remove_stale_series_temporaries(const std::string& folder);

// The name as it may appear in a file or group name: letters, digits, '_', '-', '.' kept,
// every other byte becomes '_', no leading '.', at most 128 bytes; "" stays "" (refused by
// the writers). Never contains '/' or "..": it cannot leave a folder.
std::string sanitize_name(std::string_view name);

}  // namespace demcal::db
