#include "db/series_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

#include "db/h5_handle.h"
#include "db/hdf5_reason.h"

namespace demcal::db {
namespace {

namespace fs = std::filesystem;

// HDF5 prints its error stack to stderr by default; a corrupt file must be an error value,
// not noise. The setting is per thread in a thread-safe HDF5, hence at every entry point.
void silence_hdf5() noexcept {
  // HDF5 1.10 closes every file still open at exit; a file whose close failed for a full disk
  // (ENOSPC while flushing) stays in its table and made that exit-time close segfault after
  // the runner had already reported the disk full (Faults.FullFileSystem...). Our files are
  // all closed explicitly, so the exit-time clean-up is turned off, before HDF5 starts.
  static const bool no_atexit = (H5dont_atexit(), true);
  (void)no_atexit;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Eclear2(H5E_DEFAULT);
}

DbError corrupt(const std::string& path, const std::string& what) {
  return make_db_error(DbErrorKind::corrupt, "series file '" + path + "': " + what + hdf5_reason());
}

DbError io_error(const std::string& path, const std::string& what) {
  return make_db_error(DbErrorKind::io, "series file '" + path + "': " + what + hdf5_reason());
}

Status write_unit(hid_t dataset, const std::string& unit, const std::string& path) {
  // A fixed-length, NUL-padded string of at least one byte (HDF5 refuses size 0).
  H5Datatype type(H5Tcopy(H5T_C_S1));
  if (!type.valid() || H5Tset_size(type.get(), unit.empty() ? 1 : unit.size()) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLPAD) < 0) {
    return io_error(path, "cannot make the unit string type");
  }
  H5Dataspace scalar(H5Screate(H5S_SCALAR));
  H5Attribute attribute(H5Acreate2(dataset, "unit", type.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT));
  const std::string padded = unit.empty() ? std::string(1, '\0') : unit;
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), padded.data()) < 0) {
    return io_error(path, "cannot write unit attribute");
  }
  return {};
}

Result<std::string> read_unit(hid_t dataset, const std::string& path, const std::string& where) {
  const htri_t exists = H5Aexists(dataset, "unit");
  if (exists < 0) return corrupt(path, where + ": cannot read attributes");
  if (exists == 0) return std::string();
  H5Attribute attribute(H5Aopen(dataset, "unit", H5P_DEFAULT));
  if (!attribute.valid()) return corrupt(path, where + ": cannot open attribute 'unit'");
  H5Datatype type(H5Aget_type(attribute.get()));
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0) {
    return corrupt(path, where + ": attribute 'unit' is not a fixed-length string");
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > 4096) return corrupt(path, where + ": attribute 'unit' has an implausible size");
  std::string buffer(size, '\0');
  if (H5Aread(attribute.get(), type.get(), buffer.data()) < 0) {
    return corrupt(path, where + ": cannot read attribute 'unit'");
  }
  buffer.resize(std::strlen(buffer.c_str()));
  return buffer;
}

struct LinkNames {
  std::vector<std::string> names;
};

herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<LinkNames*>(out)->names.emplace_back(name);
  return 0;
}

// Names of the links in a group, in creation order when the file tracks it (ours do),
// else by name.
Result<std::vector<std::string>> link_names(hid_t group, const std::string& path, const std::string& where) {
  LinkNames out;
  hsize_t index = 0;
  if (H5Literate(group, H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, collect_link, &out) >= 0) return out.names;
  H5Eclear2(H5E_DEFAULT);
  out.names.clear();
  index = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect_link, &out) >= 0) return out.names;
  return corrupt(path, where + ": cannot list its contents");
}

H5PropertyList creation_order_plist(hid_t klass) {
  H5PropertyList plist(H5Pcreate(klass));
  if (plist.valid()) H5Pset_link_creation_order(plist.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  return plist;
}

Result<H5File> open_for_reading(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return make_db_error(DbErrorKind::io, "series file '" + path + "': no such file");
  }
  H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) return corrupt(path, "not a readable HDF5 file (truncated or corrupt?)");
  return file;
}

// Makes the rename itself durable: without this a crash can leave the directory entry out.
void fsync_directory(const fs::path& dir) noexcept {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

Status sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return make_db_error(DbErrorKind::io, "cannot open '" + path + "' to sync it: " + std::strerror(errno));
  // fdatasync: the data and the size, which is all a reader needs; the mtime can wait.
  const int rc = ::fdatasync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) return make_db_error(DbErrorKind::io, "cannot sync '" + path + "': " + std::strerror(saved));
  return {};
}

// The 1.8+ file format puts a checksum on every metadata block (superblock v2, object
// headers v2, B-tree v2, ...): a flipped byte in the metadata is then reported as a checksum
// error instead of being parsed, which in HDF5 1.10 can crash on crafted input.
H5PropertyList checksummed_file_access() {
  H5PropertyList fapl(H5Pcreate(H5P_FILE_ACCESS));
  if (fapl.valid()) H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  return fapl;
}

// Chunked with the Fletcher-32 filter, so corrupted numbers are an error on read, not
// silently wrong values. (An empty dataset cannot be chunked with zero-size chunks.)
H5PropertyList checksummed_dataset(hsize_t n) {
  H5PropertyList dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (dcpl.valid() && n > 0) {
    const hsize_t chunk = std::min<hsize_t>(n, 65536);
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    H5Pset_fletcher32(dcpl.get());
  }
  return dcpl;
}

Status write_all(const std::string& temp, const std::vector<Series>& series, bool sync, bool onto_base) {
  H5PropertyList fcpl = creation_order_plist(H5P_FILE_CREATE);
  H5PropertyList fapl = checksummed_file_access();
  H5File file(onto_base ? H5Fopen(temp.c_str(), H5F_ACC_RDWR, fapl.get())
                        : H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!file.valid()) return io_error(temp, onto_base ? "cannot open the snapshot file to add series" : "cannot create");
  H5PropertyList gcpl = creation_order_plist(H5P_GROUP_CREATE);
  for (const Series& s : series) {
    const std::string group_name = sanitize_name(s.name);
    H5Group group(H5Gcreate2(file.get(), group_name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
    if (!group.valid()) return io_error(temp, "cannot create group '" + group_name + "'");
    for (const SeriesColumn& c : s.columns) {
      const std::string column_name = sanitize_name(c.name);
      const hsize_t n = c.values.size();
      H5Dataspace space(H5Screate_simple(1, &n, nullptr));
      H5PropertyList dcpl = checksummed_dataset(n);
      H5Dataset dataset(H5Dcreate2(group.get(), column_name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                   dcpl.get(), H5P_DEFAULT));
      if (!dataset.valid()) return io_error(temp, "cannot create dataset '" + group_name + "/" + column_name + "'");
      if (n > 0 &&
          H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) < 0) {
        return io_error(temp, "cannot write dataset '" + group_name + "/" + column_name + "'");
      }
      if (Status unit = write_unit(dataset.get(), c.unit, temp); !unit) return unit;
    }
  }
  if (!file.close()) return io_error(temp, "cannot close (disk full?)");
  return sync ? sync_file(temp) : Status();
}

}  // namespace

std::string sanitize_name(std::string_view name) {
  std::string out;
  out.reserve(std::min<std::size_t>(name.size(), 128));
  for (char c : name) {
    if (out.size() == 128) break;
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                      c == '-' || c == '.';
    out += keep ? c : '_';
  }
  // No leading '.': rules out ".", ".." and hidden names; with '/' gone nothing can climb.
  if (!out.empty() && out.front() == '.') out.front() = '_';
  return out;
}

namespace {
Status write_series_file_once(const std::string& path, const std::vector<Series>& series,
                              const SeriesWriteOptions& options);
}  // namespace

Status write_series_file(const std::string& path, const std::vector<Series>& series,
                         const SeriesWriteOptions& options) {
  Status s = write_series_file_once(path, series, options);
  if (!s && !options.base_file.empty()) {
    std::error_code ec;
    fs::remove(options.base_file, ec);  // consumed whatever the outcome
  }
  return s;
}

namespace {
Status write_series_file_once(const std::string& path, const std::vector<Series>& series,
                              const SeriesWriteOptions& options) {
  // Validate everything first: a refused write leaves nothing behind.
  std::set<std::string> series_names;
  for (const Series& s : series) {
    const std::string name = sanitize_name(s.name);
    if (name.empty()) return make_db_error(DbErrorKind::invalid_argument, "series file '" + path + "': a series has no name");
    if (name == kSnapshotsGroup) {
      return make_db_error(DbErrorKind::invalid_argument,
                           "series file '" + path + "': '" + name + "' is reserved for snapshots, not a series name");
    }
    if (!series_names.insert(name).second) {
      return make_db_error(DbErrorKind::invalid_argument,
                           "series file '" + path + "': two series are both named '" + name + "' (after sanitising)");
    }
    if (s.columns.empty()) {
      return make_db_error(DbErrorKind::invalid_argument, "series '" + name + "': has no columns");
    }
    std::set<std::string> column_names;
    for (const SeriesColumn& c : s.columns) {
      const std::string column = sanitize_name(c.name);
      if (column.empty()) return make_db_error(DbErrorKind::invalid_argument, "series '" + name + "': a column has no name");
      if (!column_names.insert(column).second) {
        return make_db_error(DbErrorKind::invalid_argument,
                             "series '" + name + "': two columns are both named '" + column + "'");
      }
      if (c.values.size() > kMaxSeriesRows) {
        return make_db_error(DbErrorKind::invalid_argument,
                             "series '" + name + "': column '" + column + "' has " + std::to_string(c.values.size()) +
                                 " values, more than the limit " + std::to_string(kMaxSeriesRows) + " of a series");
      }
      if (c.values.size() != s.columns.front().values.size()) {
        return make_db_error(DbErrorKind::invalid_argument,
                             "series '" + name + "': column '" + column + "' has " + std::to_string(c.values.size()) +
                                 " values, column '" + sanitize_name(s.columns.front().name) + "' has " +
                                 std::to_string(s.columns.front().values.size()) + ": columns must be equally long");
      }
    }
  }
  silence_hdf5();
  static std::atomic<unsigned> counter{0};
  // Unique per writer: a slow former lease holder and the new one never share a temp file.
  const std::string temp = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const bool onto_base = !options.base_file.empty();
  if (onto_base && std::rename(options.base_file.c_str(), temp.c_str()) != 0) {
    const int saved = errno;
    std::error_code ec;
    fs::remove(options.base_file, ec);
    return make_db_error(DbErrorKind::io, "cannot rename '" + options.base_file + "' to '" + temp + "': " +
                                              std::strerror(saved));
  }
  Status written = write_all(temp, series, options.sync_file, onto_base);
  if (!written) {
    std::error_code ec;
    fs::remove(temp, ec);
    return written;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    std::error_code ec;
    fs::remove(temp, ec);
    return make_db_error(DbErrorKind::io, "cannot rename '" + temp + "' to '" + path + "': " + std::strerror(saved));
  }
  if (options.sync_directory) fsync_directory(fs::path(path).parent_path());
  return {};
}
}  // namespace

Result<std::int64_t> remove_stale_series_temporaries(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return std::int64_t{0};
  std::int64_t removed = 0;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto mark = name.rfind(".tmp-");
    if (mark == std::string::npos || !it->is_regular_file(ec)) continue;
    // ".tmp-<pid>-<counter>", as write_series_file names them.
    const std::string rest = name.substr(mark + 5);
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0) continue;
    long pid = 0;
    try {
      pid = std::stol(rest.substr(0, dash));
    } catch (...) {
      continue;
    }
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      std::error_code remove_ec;
      if (fs::remove(it->path(), remove_ec)) ++removed;
    }
  }
  if (ec) return make_db_error(DbErrorKind::io, "cannot scan '" + folder + "': " + ec.message());
  return removed;
}

Result<std::vector<std::string>> list_series(const std::string& path) {
  silence_hdf5();
  Result<H5File> file = open_for_reading(path);
  if (!file) return file.error();
  Result<std::vector<std::string>> names = link_names(file->get(), path, "root group");
  if (!names) return names;
  std::erase(*names, std::string(kSnapshotsGroup));
  return names;
}

Result<Series> read_series(const std::string& path, const std::string& name) {
  silence_hdf5();
  const std::string group_name = sanitize_name(name);
  if (group_name.empty()) return make_db_error(DbErrorKind::invalid_argument, "series name: must not be empty");
  Result<H5File> file = open_for_reading(path);
  if (!file) return file.error();
  const htri_t exists = H5Lexists(file->get(), group_name.c_str(), H5P_DEFAULT);
  if (exists < 0) return corrupt(path, "cannot look up series '" + group_name + "'");
  if (exists == 0) {
    return make_db_error(DbErrorKind::not_found, "series file '" + path + "' has no series '" + group_name + "'");
  }
  H5Group group(H5Gopen2(file->get(), group_name.c_str(), H5P_DEFAULT));
  if (!group.valid()) return corrupt(path, "'" + group_name + "' is not a series group");
  Result<std::vector<std::string>> columns = link_names(group.get(), path, "series '" + group_name + "'");
  if (!columns) return columns.error();
  Series series;
  series.name = group_name;
  for (const std::string& column : *columns) {
    const std::string where = "dataset '" + group_name + "/" + column + "'";
    H5Dataset dataset(H5Dopen2(group.get(), column.c_str(), H5P_DEFAULT));
    if (!dataset.valid()) return corrupt(path, "cannot open " + where);
    H5Dataspace space(H5Dget_space(dataset.get()));
    if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1) {
      return corrupt(path, where + " is not one-dimensional");
    }
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.get(), &n, nullptr);
    // A damaged or foreign file may claim any length: never allocate beyond what a writer writes.
    if (n > kMaxSeriesRows) {
      return corrupt(path, where + " claims " + std::to_string(n) + " values, more than the limit " +
                               std::to_string(kMaxSeriesRows) + " of a series");
    }
    SeriesColumn c;
    c.name = column;
    c.values.resize(static_cast<std::size_t>(n));
    if (n > 0 && H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) < 0) {
      return corrupt(path, "cannot read " + where);
    }
    Result<std::string> unit = read_unit(dataset.get(), path, where);
    if (!unit) return unit.error();
    c.unit = std::move(unit).value();
    if (!series.columns.empty() && c.values.size() != series.columns.front().values.size()) {
      return corrupt(path, where + " has another length than '" + series.columns.front().name + "'");
    }
    series.columns.push_back(std::move(c));
  }
  if (series.columns.empty()) return corrupt(path, "series '" + group_name + "' has no columns");
  return series;
}

}  // namespace demcal::db
