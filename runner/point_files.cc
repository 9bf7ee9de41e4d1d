#include "runner/point_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "runner/point_translation.h"
#include "solver/scenarios/scenario_checkpoint.h"

namespace demcal::runner {

db::Result<std::string> write_series_temporary(const std::string& final_path,
                                               const std::vector<solver::SeriesResult>& series, bool sync) {
  static std::atomic<unsigned> counter{0};
  const std::string temp =
      final_path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(1000000 + counter++);
  db::SeriesWriteOptions options;
  options.sync_file = sync;
  options.sync_directory = false;  // the rename that matters is the runner's (install_series_file)
  if (auto s = db::write_series_file(temp, to_db_series(series), options); !s) return s.error();
  return temp;
}

db::Status install_series_file(const std::string& temporary_path, const std::string& final_path, bool sync) {
  if (std::rename(temporary_path.c_str(), final_path.c_str()) != 0) {
    const int saved = errno;
    std::error_code ec;
    std::filesystem::remove(temporary_path, ec);
    return db::make_db_error(db::DbErrorKind::io, "cannot rename '" + temporary_path + "' to '" + final_path +
                                                      "': " + std::strerror(saved));
  }
  if (sync) {
    const std::string dir = std::filesystem::path(final_path).parent_path().string();
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  return {};
}

void remove_point_checkpoint(const std::string& checkpoint_path) { solver::remove_checkpoint_files(checkpoint_path); }

}  // namespace demcal::runner
