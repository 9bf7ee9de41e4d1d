#include "db/snapshot_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "db/h5_handle.h"
#include "db/hdf5_reason.h"
#include "db/xml_escape.h"

namespace demcal::db {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGroup = "snapshots";

void silence_hdf5() noexcept {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Eclear2(H5E_DEFAULT);
}

DbError io_error(const std::string& path, const std::string& what) {
  return make_db_error(DbErrorKind::io, "snapshot file '" + path + "': " + what + hdf5_reason());
}
DbError corrupt(const std::string& path, const std::string& what) {
  return make_db_error(DbErrorKind::corrupt, "snapshot file '" + path + "': " + what + hdf5_reason());
}

std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06zu", k);
  return buf;
}

template <class T>
hid_t file_type();
template <>
hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <>
hid_t file_type<std::int32_t>() { return H5T_STD_I32LE; }
template <>
hid_t file_type<std::uint32_t>() { return H5T_STD_U32LE; }
template <>
hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <>
hid_t file_type<std::uint8_t>() { return H5T_STD_U8LE; }
template <class T>
hid_t memory_type();
template <>
hid_t memory_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t memory_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <>
hid_t memory_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <>
hid_t memory_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <>
hid_t memory_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

// A dataset of `rows` x `width` (width 1: one-dimensional). Skipped when rows is 0.
template <class T>
Status write_dataset(hid_t group, const char* name, const std::vector<T>& values, hsize_t width,
                     const std::string& path) {
  const hsize_t rows = width == 0 ? 0 : values.size() / width;
  if (rows == 0) return {};
  const hsize_t dims[2] = {rows, width};
  H5Dataspace space(H5Screate_simple(width == 1 ? 1 : 2, dims, nullptr));
  H5Dataset d(H5Dcreate2(group, name, file_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!d.valid() || H5Dwrite(d.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    return io_error(path, std::string("cannot write dataset '") + name + "'");
  }
  return {};
}

Status write_string_attribute(hid_t object, const char* name, const std::string& value, const std::string& path) {
  H5Datatype type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Dataspace scalar(H5Screate(H5S_SCALAR));
  H5Attribute a(H5Acreate2(object, name, type.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT));
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (!a.valid() || H5Awrite(a.get(), type.get(), padded.data()) < 0) {
    return io_error(path, std::string("cannot write attribute '") + name + "'");
  }
  return {};
}

Status write_count_attribute(hid_t object, const char* name, std::int64_t value, const std::string& path) {
  H5Dataspace scalar(H5Screate(H5S_SCALAR));
  H5Attribute a(H5Acreate2(object, name, H5T_STD_I64LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_INT64, &value) < 0) {
    return io_error(path, std::string("cannot write attribute '") + name + "'");
  }
  return {};
}

Result<std::string> read_string_attribute(hid_t object, const char* name, const std::string& path) {
  if (H5Aexists(object, name) <= 0) return std::string();
  H5Attribute a(H5Aopen(object, name, H5P_DEFAULT));
  H5Datatype type(H5Aget_type(a.get()));
  if (!a.valid() || !type.valid() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0) {
    return corrupt(path, std::string("attribute '") + name + "' is not a fixed-length string");
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > 4096) return corrupt(path, std::string("attribute '") + name + "' has an implausible size");
  std::string buffer(size, '\0');
  if (H5Aread(a.get(), type.get(), buffer.data()) < 0) return corrupt(path, std::string("cannot read '") + name + "'");
  buffer.resize(std::strlen(buffer.c_str()));
  return buffer;
}

// Reads a dataset of `width` columns; a missing one reads as empty when `optional`.
template <class T>
Result<std::vector<T>> read_dataset(hid_t group, const std::string& name, hsize_t width, const std::string& path,
                                    bool optional = false) {
  if (H5Lexists(group, name.c_str(), H5P_DEFAULT) <= 0) {
    if (optional) return std::vector<T>();
    return corrupt(path, "no dataset '" + name + "'");
  }
  H5Dataset d(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) return corrupt(path, "cannot open dataset '" + name + "'");
  H5Dataspace space(H5Dget_space(d.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 1};
  if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
      (rank == 2 ? dims[1] : 1) != width) {
    return corrupt(path, "dataset '" + name + "' does not have " + std::to_string(width) + " column(s)");
  }
  std::vector<T> values(static_cast<std::size_t>(dims[0] * width));
  if (!values.empty() && H5Dread(d.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    return corrupt(path, "cannot read dataset '" + name + "'");
  }
  return values;
}

Result<std::int64_t> read_count_attribute(hid_t object, const char* name, const std::string& path) {
  if (H5Aexists(object, name) <= 0) return corrupt(path, std::string("no attribute '") + name + "'");
  H5Attribute a(H5Aopen(object, name, H5P_DEFAULT));
  std::int64_t v = 0;
  if (!a.valid() || H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0 || v < 0) {
    return corrupt(path, std::string("cannot read attribute '") + name + "'");
  }
  return v;
}

Result<H5File> open_read(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return make_db_error(DbErrorKind::io, "snapshot file '" + path + "': no such file");
  H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) return corrupt(path, "not a readable HDF5 file");
  return file;
}

Result<H5Group> open_snapshots(hid_t file, const std::string& path) {
  if (H5Lexists(file, kGroup, H5P_DEFAULT) <= 0) {
    return make_db_error(DbErrorKind::not_found, "file '" + path + "' has no snapshots");
  }
  H5Group g(H5Gopen2(file, kGroup, H5P_DEFAULT));
  if (!g.valid()) return corrupt(path, "cannot open group '/snapshots'");
  return g;
}

}  // namespace

// ---- writer -----------------------------------------------------------------------------

struct SnapshotWriter::Impl {
  std::string path;
  H5File file;
  H5Group group;
  std::vector<double> times;
  std::vector<std::int64_t> steps;
  std::string schedule;
  std::size_t particles = 0, rods = 0, bodies = 0;
};

SnapshotWriter::SnapshotWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SnapshotWriter::SnapshotWriter(SnapshotWriter&&) noexcept = default;
SnapshotWriter& SnapshotWriter::operator=(SnapshotWriter&&) noexcept = default;
SnapshotWriter::~SnapshotWriter() = default;
std::size_t SnapshotWriter::frames() const noexcept { return impl_->times.size(); }
const std::string& SnapshotWriter::path() const noexcept { return impl_->path; }

Result<SnapshotWriter> SnapshotWriter::create(const std::string& path) {
  silence_hdf5();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  // The same creation properties as series files (creation order tracked, 1.8+ format with
  // metadata checksums), so write_series_file can take this file over as its base.
  H5PropertyList fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  H5PropertyList fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  impl->file = H5File(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!impl->file.valid()) return io_error(path, "cannot create");
  H5PropertyList gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  impl->group = H5Group(H5Gcreate2(impl->file.get(), kGroup, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
  if (!impl->group.valid()) return io_error(path, "cannot create group '/snapshots'");
  return SnapshotWriter(std::move(impl));
}

Status SnapshotWriter::append(const SnapshotStatic& c, const SnapshotFrame& f) {
  silence_hdf5();
  Impl& m = *impl_;
  if (!m.group.valid()) return io_error(m.path, "append after finish");
  if (m.times.empty()) {
    m.schedule = c.schedule;
    m.particles = c.radius.size();
    m.rods = c.rod_cells.size() / 2;
    m.bodies = c.body_triangles.size();
    if (Status s = write_dataset(m.group.get(), "radius", c.radius, 1, m.path); !s) return s;
    if (Status s = write_dataset(m.group.get(), "rod_cells", c.rod_cells, 2, m.path); !s) return s;
    for (std::size_t b = 0; b < m.bodies; ++b) {
      const std::string name = "body_" + std::to_string(b) + "_triangles";
      if (Status s = write_dataset(m.group.get(), name.c_str(), c.body_triangles[b], 3, m.path); !s) return s;
    }
  }
  const std::size_t n = m.particles;
  if (f.position.size() != 3 * n || f.velocity.size() != 3 * n || f.displacement.size() != 3 * n ||
      f.temperature.size() != n || f.plastic_strain.size() != n || f.broken_rods.size() != n || f.held.size() != n ||
      f.rod_broken.size() != m.rods || f.rod_plastic_strain.size() != m.rods || f.body_vertices.size() != m.bodies) {
    return make_db_error(DbErrorKind::invalid_argument,
                         "snapshot file '" + m.path + "': frame " + std::to_string(m.times.size()) +
                             " does not match the first frame's particle, rod or body counts");
  }
  const std::string name = frame_name(m.times.size());
  H5Group g(H5Gcreate2(m.group.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) return io_error(m.path, "cannot create group '" + name + "'");
  const hid_t id = g.get();
  for (Status s : {write_dataset(id, "position", f.position, 3, m.path),
                   write_dataset(id, "velocity", f.velocity, 3, m.path),
                   write_dataset(id, "displacement", f.displacement, 3, m.path),
                   write_dataset(id, "temperature", f.temperature, 1, m.path),
                   write_dataset(id, "plastic_strain", f.plastic_strain, 1, m.path),
                   write_dataset(id, "broken_rods", f.broken_rods, 1, m.path),
                   write_dataset(id, "held", f.held, 1, m.path),
                   write_dataset(id, "rod_broken", f.rod_broken, 1, m.path),
                   write_dataset(id, "rod_plastic_strain", f.rod_plastic_strain, 1, m.path)}) {
    if (!s) return s;
  }
  for (std::size_t b = 0; b < m.bodies; ++b) {
    const std::string body = "body_" + std::to_string(b) + "_vertices";
    if (Status s = write_dataset(id, body.c_str(), f.body_vertices[b], 3, m.path); !s) return s;
  }
  m.times.push_back(f.time);
  m.steps.push_back(f.step);
  return {};
}

Status SnapshotWriter::finish() {
  silence_hdf5();
  Impl& m = *impl_;
  if (!m.group.valid()) return {};
  const hid_t g = m.group.get();
  for (Status s : {write_dataset(g, "time", m.times, 1, m.path), write_dataset(g, "step", m.steps, 1, m.path),
                   write_string_attribute(g, "schedule", m.schedule, m.path),
                   write_count_attribute(g, "frames", static_cast<std::int64_t>(m.times.size()), m.path),
                   write_count_attribute(g, "particles", static_cast<std::int64_t>(m.particles), m.path),
                   write_count_attribute(g, "rods", static_cast<std::int64_t>(m.rods), m.path),
                   write_count_attribute(g, "bodies", static_cast<std::int64_t>(m.bodies), m.path)}) {
    if (!s) return s;
  }
  m.group.reset();
  if (!m.file.close()) return io_error(m.path, "cannot close (disk full?)");
  return {};
}

// ---- readers ----------------------------------------------------------------------------

Result<bool> has_snapshots(const std::string& path) {
  silence_hdf5();
  Result<H5File> file = open_read(path);
  if (!file) return file.error();
  return H5Lexists(file->get(), kGroup, H5P_DEFAULT) > 0;
}

Result<SnapshotIndex> read_snapshot_index(const std::string& path) {
  silence_hdf5();
  Result<H5File> file = open_read(path);
  if (!file) return file.error();
  Result<H5Group> group = open_snapshots(file->get(), path);
  if (!group) return group.error();
  const hid_t g = group->get();
  SnapshotIndex index;
  Result<std::string> schedule = read_string_attribute(g, "schedule", path);
  if (!schedule) return schedule.error();
  index.schedule = *schedule;
  Result<std::int64_t> particles = read_count_attribute(g, "particles", path);
  if (!particles) return particles.error();
  Result<std::int64_t> rods = read_count_attribute(g, "rods", path);
  if (!rods) return rods.error();
  Result<std::int64_t> bodies = read_count_attribute(g, "bodies", path);
  if (!bodies) return bodies.error();
  index.particles = static_cast<std::size_t>(*particles);
  index.rods = static_cast<std::size_t>(*rods);
  Result<std::vector<double>> time = read_dataset<double>(g, "time", 1, path, true);
  if (!time) return time.error();
  Result<std::vector<std::int64_t>> step = read_dataset<std::int64_t>(g, "step", 1, path, true);
  if (!step) return step.error();
  if (time->size() != step->size()) return corrupt(path, "'time' and 'step' differ in length");
  index.time = std::move(time).value();
  index.step = std::move(step).value();
  for (std::int64_t b = 0; b < *bodies; ++b) {
    const std::string tri = "body_" + std::to_string(b) + "_triangles";
    Result<std::vector<std::int32_t>> t = read_dataset<std::int32_t>(g, tri, 3, path, true);
    if (!t) return t.error();
    index.body_triangles.push_back(t->size() / 3);
    std::size_t vertices = 0;
    if (!index.time.empty()) {
      const std::string v = frame_name(0) + "/body_" + std::to_string(b) + "_vertices";
      if (H5Lexists(g, frame_name(0).c_str(), H5P_DEFAULT) > 0 && H5Lexists(g, v.c_str(), H5P_DEFAULT) > 0) {
        H5Dataset d(H5Dopen2(g, v.c_str(), H5P_DEFAULT));
        H5Dataspace space(H5Dget_space(d.get()));
        hsize_t dims[2] = {0, 0};
        if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) == 2) vertices = static_cast<std::size_t>(dims[0]);
      }
    }
    index.body_vertices.push_back(vertices);
  }
  return index;
}

Result<SnapshotStatic> read_snapshot_static(const std::string& path) {
  silence_hdf5();
  Result<H5File> file = open_read(path);
  if (!file) return file.error();
  Result<H5Group> group = open_snapshots(file->get(), path);
  if (!group) return group.error();
  const hid_t g = group->get();
  SnapshotStatic c;
  Result<std::string> schedule = read_string_attribute(g, "schedule", path);
  if (!schedule) return schedule.error();
  c.schedule = *schedule;
  Result<std::vector<double>> radius = read_dataset<double>(g, "radius", 1, path, true);
  if (!radius) return radius.error();
  c.radius = std::move(radius).value();
  Result<std::vector<std::uint32_t>> cells = read_dataset<std::uint32_t>(g, "rod_cells", 2, path, true);
  if (!cells) return cells.error();
  c.rod_cells = std::move(cells).value();
  Result<std::int64_t> bodies = read_count_attribute(g, "bodies", path);
  if (!bodies) return bodies.error();
  for (std::int64_t b = 0; b < *bodies; ++b) {
    Result<std::vector<std::int32_t>> t =
        read_dataset<std::int32_t>(g, "body_" + std::to_string(b) + "_triangles", 3, path, true);
    if (!t) return t.error();
    c.body_triangles.push_back(std::move(t).value());
  }
  return c;
}

Result<SnapshotFrame> read_snapshot_frame(const std::string& path, std::size_t k) {
  Result<SnapshotIndex> index = read_snapshot_index(path);
  if (!index) return index.error();
  if (k >= index->time.size()) {
    return make_db_error(DbErrorKind::not_found, "snapshot file '" + path + "' has " +
                                                     std::to_string(index->time.size()) + " frames, no frame " +
                                                     std::to_string(k));
  }
  Result<H5File> file = open_read(path);
  if (!file) return file.error();
  Result<H5Group> group = open_snapshots(file->get(), path);
  if (!group) return group.error();
  H5Group g(H5Gopen2(group->get(), frame_name(k).c_str(), H5P_DEFAULT));
  if (!g.valid()) return corrupt(path, "cannot open group '" + frame_name(k) + "'");
  SnapshotFrame f;
  f.time = index->time[k];
  f.step = index->step[k];
  const bool no_particles = index->particles == 0, no_rods = index->rods == 0;
  auto get_d = [&](const char* name, hsize_t width, bool optional, std::vector<double>* out) -> Status {
    Result<std::vector<double>> r = read_dataset<double>(g.get(), name, width, path, optional);
    if (!r) return r.error();
    *out = std::move(r).value();
    return {};
  };
  for (Status s : {get_d("position", 3, no_particles, &f.position), get_d("velocity", 3, no_particles, &f.velocity),
                   get_d("displacement", 3, no_particles, &f.displacement),
                   get_d("temperature", 1, no_particles, &f.temperature),
                   get_d("plastic_strain", 1, no_particles, &f.plastic_strain),
                   get_d("rod_plastic_strain", 1, no_rods, &f.rod_plastic_strain)}) {
    if (!s) return s.error();
  }
  Result<std::vector<std::int32_t>> broken = read_dataset<std::int32_t>(g.get(), "broken_rods", 1, path, no_particles);
  if (!broken) return broken.error();
  f.broken_rods = std::move(broken).value();
  Result<std::vector<std::uint8_t>> held = read_dataset<std::uint8_t>(g.get(), "held", 1, path, no_particles);
  if (!held) return held.error();
  f.held = std::move(held).value();
  Result<std::vector<std::uint8_t>> rod_broken = read_dataset<std::uint8_t>(g.get(), "rod_broken", 1, path, no_rods);
  if (!rod_broken) return rod_broken.error();
  f.rod_broken = std::move(rod_broken).value();
  for (std::size_t b = 0; b < index->body_triangles.size(); ++b) {
    std::vector<double> v;
    const std::string name = "body_" + std::to_string(b) + "_vertices";
    Result<std::vector<double>> r = read_dataset<double>(g.get(), name, 3, path, true);
    if (!r) return r.error();
    f.body_vertices.push_back(std::move(r).value());
  }
  return f;
}

// ---- XDMF -------------------------------------------------------------------------------

namespace {

struct XdmfWriter {
  std::ostringstream out;
  std::string file;  // HDF5 file name relative to the XDMF file

  void item(const std::string& dataset, const std::string& dims, const char* number_type, int precision) {
    out << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << number_type << "\" Precision=\""
        << precision << "\" Format=\"HDF\">" << xml_escape(file) << ":/snapshots/" << dataset << "</DataItem>\n";
  }
  void attribute(const char* name, const char* type, const char* center, const std::string& dataset,
                 const std::string& dims, const char* number_type, int precision) {
    out << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"" << center << "\">\n";
    item(dataset, dims, number_type, precision);
    out << "        </Attribute>\n";
  }
};

}  // namespace

Status write_xdmf(const std::string& h5_path, const std::string& xdmf_path) {
  Result<SnapshotIndex> index = read_snapshot_index(h5_path);
  if (!index) return index.error();
  XdmfWriter w;
  const fs::path h5 = fs::absolute(h5_path), xdmf = fs::absolute(xdmf_path);
  w.file = h5.parent_path() == xdmf.parent_path() ? h5.filename().string() : h5.string();
  const std::string n = std::to_string(index->particles), m = std::to_string(index->rods);
  w.out.precision(17);
  w.out << "<?xml version=\"1.0\" ?>\n"
        << "<!-- demcal snapshots of " << xml_escape(h5.filename().string()) << " (schedule "
        << xml_escape(index->schedule) << "): open this file in ParaView (Xdmf3 reader) -->\n"
        << "<Xdmf Version=\"3.0\">\n  <Domain>\n"
        << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < index->time.size(); ++k) {
    const std::string f = frame_name(k) + "/";
    w.out << "    <Grid Name=\"" << frame_name(k) << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
          << "      <Time Value=\"" << index->time[k] << "\"/>\n";
    if (index->particles > 0) {
      w.out << "      <Grid Name=\"particles\" GridType=\"Uniform\">\n"
            << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
            << "        <Geometry GeometryType=\"XYZ\">\n";
      w.item(f + "position", n + " 3", "Float", 8);
      w.out << "        </Geometry>\n";
      w.attribute("radius", "Scalar", "Node", "radius", n, "Float", 8);
      w.attribute("velocity", "Vector", "Node", f + "velocity", n + " 3", "Float", 8);
      w.attribute("displacement", "Vector", "Node", f + "displacement", n + " 3", "Float", 8);
      w.attribute("temperature", "Scalar", "Node", f + "temperature", n, "Float", 8);
      w.attribute("plastic_strain", "Scalar", "Node", f + "plastic_strain", n, "Float", 8);
      w.attribute("broken_rods", "Scalar", "Node", f + "broken_rods", n, "Int", 4);
      w.attribute("held", "Scalar", "Node", f + "held", n, "UChar", 1);
      w.out << "      </Grid>\n";
    }
    if (index->rods > 0) {
      w.out << "      <Grid Name=\"rods\" GridType=\"Uniform\">\n"
            << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << m << "\" NodesPerElement=\"2\">\n";
      w.item("rod_cells", m + " 2", "UInt", 4);
      w.out << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
      w.item(f + "position", n + " 3", "Float", 8);
      w.out << "        </Geometry>\n";
      w.attribute("broken", "Scalar", "Cell", f + "rod_broken", m, "UChar", 1);
      w.attribute("plastic_strain", "Scalar", "Cell", f + "rod_plastic_strain", m, "Float", 8);
      w.out << "      </Grid>\n";
    }
    for (std::size_t b = 0; b < index->body_triangles.size(); ++b) {
      const std::size_t t = index->body_triangles[b], v = index->body_vertices[b];
      if (t == 0 || v == 0) continue;
      const std::string body = "body_" + std::to_string(b);
      w.out << "      <Grid Name=\"" << body << "\" GridType=\"Uniform\">\n"
            << "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << t << "\">\n";
      w.item(body + "_triangles", std::to_string(t) + " 3", "Int", 4);
      w.out << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
      w.item(f + body + "_vertices", std::to_string(v) + " 3", "Float", 8);
      w.out << "        </Geometry>\n      </Grid>\n";
    }
    w.out << "    </Grid>\n";
  }
  w.out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  const std::string temp = xdmf_path + ".tmp-" + std::to_string(::getpid()) + "-x";
  {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    file << w.out.str();
    file.flush();
    if (!file) {
      std::error_code ec;
      fs::remove(temp, ec);
      return make_db_error(DbErrorKind::io, "cannot write '" + temp + "'");
    }
  }
  if (std::rename(temp.c_str(), xdmf_path.c_str()) != 0) {
    const int saved = errno;
    std::error_code ec;
    fs::remove(temp, ec);
    return make_db_error(DbErrorKind::io, "cannot rename '" + temp + "' to '" + xdmf_path + "': " + std::strerror(saved));
  }
  return {};
}

}  // namespace demcal::db
