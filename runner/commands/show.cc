// demcal show POINT [--format table|json]
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "db/series_file.h"
#include "db/snapshot_file.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"

namespace demcal::runner {
namespace {

struct ShowOptions {
  std::string db, format, point;
};

int run_show(const ShowOptions& o) {
  auto id = parse_id(o.point, "point");
  if (!id) return kExitUsage;
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  auto detail = store->show_point(*id);
  if (!detail) {
    std::cerr << "demcal: " << detail.error().message << "\n";
    return kExitUsage;
  }
  const db::PointRow& p = detail->point;
  std::vector<std::string> series;
  std::string series_error;
  if (!p.series_path.empty()) {
    if (auto names = db::list_series(p.series_path)) series = *names;
    else series_error = names.error().message;
  }
  // Snapshots (issue 8): their frame count and the XDMF file beside the series file.
  std::string snapshots;
  std::size_t frames = 0;
  if (!p.series_path.empty() && series_error.empty()) {
    if (auto has = db::has_snapshots(p.series_path); has && *has) {
      if (auto index = db::read_snapshot_index(p.series_path)) {
        frames = index->time.size();
        snapshots = std::filesystem::path(p.series_path).replace_extension(".xdmf").string();
      }
    }
  }
  if (o.format == "json") {
    nlohmann::json j;
    j["point"] = p.id;
    j["study"] = p.study_id;
    j["index"] = p.idx;
    j["scenario"] = p.scenario;
    j["state"] = db::to_string(p.state);
    j["attempts"] = p.attempts;
    j["parameters"] = nlohmann::json::parse(p.parameters_json, nullptr, false);
    j["config_hash"] = p.config_hash;
    j["error"] = p.error;
    j["results"] = nlohmann::json::object();
    for (const auto& r : detail->results) j["results"][r.name] = {{"value", r.value}, {"unit", r.unit}};
    if (detail->provenance) {
      const auto& v = *detail->provenance;
      j["provenance"] = {{"demcal_version", v.demcal_version}, {"git_commit", v.git_commit}, {"host", v.host},
                         {"wall_time_s", v.wall_time_s}, {"particles", v.particle_count}, {"rods", v.rod_count},
                         {"dt", v.dt}, {"steps", v.steps}, {"energy_error", v.energy_error},
                         {"stop_reason", v.stop_reason}};
    }
    if (p.cached_from) j["cached_from"] = *p.cached_from;
    j["series_file"] = p.series_path;
    j["series"] = series;
    if (!series_error.empty()) j["series_error"] = series_error;
    j["snapshots"] = p.snapshots.empty() ? nlohmann::json() : nlohmann::json(p.snapshots);
    if (!snapshots.empty()) j["snapshot_frames"] = frames, j["xdmf_file"] = snapshots;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "point " << p.id << " (study " << p.study_id << ", #" << p.idx << ", " << p.scenario << "): "
            << db::to_string(p.state) << ", attempts " << p.attempts << "\n";
  if (p.cached_from) std::cout << "  results copied from point " << *p.cached_from << " (same configuration)\n";
  if (!p.error.empty()) std::cout << "  error: " << p.error << "\n";
  std::cout << "parameters:\n";
  const auto params = nlohmann::json::parse(p.parameters_json, nullptr, false);
  if (params.is_object()) {
    for (const auto& [k, v] : params.items()) std::cout << "  " << k << " = " << shown_json(v) << "\n";
  }
  std::cout << "results:\n";
  for (const auto& r : detail->results)
    std::cout << "  " << r.name << " = " << number_text(r.value, Digits::shown) << " " << r.unit << "\n";
  if (detail->provenance) {
    const auto& v = *detail->provenance;
    std::cout << "provenance:\n  demcal " << v.demcal_version << " (commit " << v.git_commit << ") on " << v.host
              << "\n  " << v.particle_count << " particles, " << v.rod_count
              << " rods, dt = " << number_text(v.dt, Digits::shown) << " s, " << v.steps << " steps, wall "
              << number_text(v.wall_time_s, Digits::shown) << " s\n  energy-balance error "
              << number_text(v.energy_error, Digits::shown) << ", stopped: " << v.stop_reason << "\n";
  }
  std::cout << "series:";
  for (const auto& s : series) std::cout << " " << s;
  if (series.empty()) std::cout << " (none)";
  std::cout << "\n";
  if (!series_error.empty()) std::cout << "  series file problem: " << series_error << "\n";
  if (!snapshots.empty()) {
    std::cout << "snapshots: " << frames << " frames (" << p.snapshots << "): open " << snapshots
              << " in ParaView, or demcal export " << p.id << " --vtk DIR\n";
  }
  return kExitOk;
}

}  // namespace

void add_show_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<ShowOptions>();
  sub.add_option("POINT", o->point, "the point id")->required();
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"table", "json"});
  sub.footer("Parameters, results, provenance and series names of one point.\nExample:\n  demcal show 12");
  sub.callback([o, &result] { result.exit_status = run_show(*o); });
}

}  // namespace demcal::runner
