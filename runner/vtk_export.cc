#include "runner/vtk_export.h"

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "db/snapshot_file.h"

namespace demcal::runner {
namespace {

namespace fs = std::filesystem;

// Legacy binary VTK is big-endian.
template <class T>
void put_be(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) {
    for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>(bytes[sizeof(T) - 1 - i]));
  } else {
    out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
  }
}

void header(std::string& out, const std::string& title, const std::vector<double>& xyz) {
  out += "# vtk DataFile Version 3.0\n" + title + "\nBINARY\nDATASET POLYDATA\n";
  out += "POINTS " + std::to_string(xyz.size() / 3) + " double\n";
  for (double v : xyz) put_be(out, v);
  out += "\n";
}

void scalars_double(std::string& out, const char* name, const std::vector<double>& v) {
  out += std::string("SCALARS ") + name + " double 1\nLOOKUP_TABLE default\n";
  for (double x : v) put_be(out, x);
  out += "\n";
}

void scalars_int(std::string& out, const char* name, const std::vector<std::int32_t>& v) {
  out += std::string("SCALARS ") + name + " int 1\nLOOKUP_TABLE default\n";
  for (std::int32_t x : v) put_be(out, x);
  out += "\n";
}

void vectors(std::string& out, const char* name, const std::vector<double>& v) {
  out += std::string("VECTORS ") + name + " double\n";
  for (double x : v) put_be(out, x);
  out += "\n";
}

bool write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(f);
}

std::string frame_tag(std::size_t k) {
  char buf[24];  // room for any size_t, so the format can never truncate
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

}  // namespace

std::string export_vtk(const std::string& h5_path, const std::string& folder, VtkExportSummary* summary) {
  auto index = db::read_snapshot_index(h5_path);
  if (!index) return index.error().message;
  auto constants = db::read_snapshot_static(h5_path);
  if (!constants) return constants.error().message;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return "cannot create folder '" + folder + "': " + ec.message();
  std::ostringstream pvd;
  pvd.precision(17);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  const std::size_t n = index->particles, m = index->rods;
  for (std::size_t k = 0; k < index->time.size(); ++k) {
    auto frame = db::read_snapshot_frame(h5_path, k);
    if (!frame) return frame.error().message;
    const std::string tag = frame_tag(k);
    const std::string title = "demcal snapshot frame " + std::to_string(k) + " t = " + std::to_string(frame->time) + " s";
    std::vector<std::pair<std::string, std::string>> files;
    {
      std::string out;
      header(out, title + " particles", frame->position);
      out += "VERTICES " + std::to_string(n) + " " + std::to_string(2 * n) + "\n";
      for (std::size_t i = 0; i < n; ++i) {
        put_be<std::int32_t>(out, 1);
        put_be<std::int32_t>(out, static_cast<std::int32_t>(i));
      }
      out += "\nPOINT_DATA " + std::to_string(n) + "\n";
      scalars_double(out, "radius", constants->radius);
      scalars_double(out, "temperature", frame->temperature);
      scalars_double(out, "plastic_strain", frame->plastic_strain);
      scalars_int(out, "broken_rods", frame->broken_rods);
      scalars_int(out, "held", std::vector<std::int32_t>(frame->held.begin(), frame->held.end()));
      vectors(out, "velocity", frame->velocity);
      vectors(out, "displacement", frame->displacement);
      files.emplace_back("particles", std::move(out));
    }
    if (m > 0) {
      std::string out;
      header(out, title + " rods", frame->position);
      out += "LINES " + std::to_string(m) + " " + std::to_string(3 * m) + "\n";
      for (std::size_t r = 0; r < m; ++r) {
        put_be<std::int32_t>(out, 2);
        put_be<std::int32_t>(out, static_cast<std::int32_t>(constants->rod_cells[2 * r]));
        put_be<std::int32_t>(out, static_cast<std::int32_t>(constants->rod_cells[2 * r + 1]));
      }
      out += "\nCELL_DATA " + std::to_string(m) + "\n";
      std::vector<std::int32_t> broken(frame->rod_broken.begin(), frame->rod_broken.end());
      scalars_int(out, "broken", broken);
      scalars_double(out, "plastic_strain", frame->rod_plastic_strain);
      files.emplace_back("rods", std::move(out));
    }
    for (std::size_t b = 0; b < constants->body_triangles.size(); ++b) {
      const auto& tri = constants->body_triangles[b];
      if (tri.empty() || frame->body_vertices[b].empty()) continue;
      std::string out;
      header(out, title + " body " + std::to_string(b), frame->body_vertices[b]);
      const std::size_t t = tri.size() / 3;
      out += "POLYGONS " + std::to_string(t) + " " + std::to_string(4 * t) + "\n";
      for (std::size_t i = 0; i < t; ++i) {
        put_be<std::int32_t>(out, 3);
        for (int c = 0; c < 3; ++c) put_be<std::int32_t>(out, tri[3 * i + static_cast<std::size_t>(c)]);
      }
      out += "\n";
      files.emplace_back("body_" + std::to_string(b), std::move(out));
    }
    for (std::size_t part = 0; part < files.size(); ++part) {
      const std::string name = files[part].first + "_" + tag + ".vtk";
      if (!write_file(fs::path(folder) / name, files[part].second)) {
        return "cannot write '" + (fs::path(folder) / name).string() + "'";
      }
      if (summary != nullptr) summary->files.push_back(name);
      pvd << "    <DataSet timestep=\"" << frame->time << "\" part=\"" << part << "\" name=\"" << files[part].first
          << "\" file=\"" << name << "\"/>\n";
    }
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  if (!write_file(fs::path(folder) / "snapshots.pvd", pvd.str())) return "cannot write snapshots.pvd";
  if (summary != nullptr) {
    summary->frames = index->time.size();
    summary->files.push_back("snapshots.pvd");
  }
  return "";
}

}  // namespace demcal::runner
