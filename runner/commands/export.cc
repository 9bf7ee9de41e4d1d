// demcal export POINT --series NAME [--format csv|json]
// demcal export POINT --vtk DIR
#include <iostream>
#include <nlohmann/json.hpp>

#include "db/series_file.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/vtk_export.h"

namespace demcal::runner {
namespace {

struct ExportOptions {
  std::string db, format, point, series, vtk;
};

int run_export(const ExportOptions& o) {
  auto id = parse_id(o.point, "point");
  if (!id) return kExitUsage;
  if (o.series.empty() && o.vtk.empty()) {
    std::cerr << "demcal export: give --series NAME or --vtk DIR\n";
    return kExitUsage;
  }
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  auto point = store->point(*id);
  if (!point) {
    std::cerr << "demcal: " << point.error().message << "\n";
    return kExitUsage;
  }
  if (point->series_path.empty()) {
    std::cerr << "demcal: point " << *id << " has no series (state " << db::to_string(point->state) << ")\n";
    return kExitUsage;
  }
  if (!o.vtk.empty()) {
    VtkExportSummary summary;
    if (std::string e = export_vtk(point->series_path, o.vtk, &summary); !e.empty()) {
      std::cerr << "demcal: point " << *id << ": " << e
                << " (run it with snapshots: the study key \"snapshots\", docs/study-format.md)\n";
      return kExitUsage;
    }
    std::cout << "wrote " << summary.files.size() << " files for " << summary.frames << " frames to " << o.vtk
              << " (open snapshots.pvd in ParaView)\n";
    return kExitOk;
  }
  auto series = db::read_series(point->series_path, o.series);
  if (!series) {
    std::string known;
    if (auto names = db::list_series(point->series_path)) {
      for (const auto& n : *names) known += (known.empty() ? "" : ", ") + n;
    }
    std::cerr << "demcal: point " << *id << ": " << series.error().message
              << (known.empty() ? "" : " (its series: " + known + ")") << "\n";
    return kExitUsage;
  }
  Table table;
  std::size_t rows = 0;
  for (const auto& c : series->columns) {
    table.columns.push_back(c.unit.empty() ? c.name : c.name + " [" + c.unit + "]");
    rows = std::max(rows, c.values.size());
  }
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<Cell> cells;
    for (const auto& c : series->columns) cells.emplace_back(r < c.values.size() ? Cell{c.values[r]} : Cell{});
    table.rows.push_back(std::move(cells));
  }
  print_table(std::cout, table, o.format);
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<ExportOptions>();
  sub.add_option("POINT", o->point, "the point id")->required();
  auto* series = sub.add_option("--series", o->series, "the series name (demcal show POINT lists them)");
  auto* vtk = sub.add_option("--vtk", o->vtk, "write the point's snapshots as legacy VTK files into this folder");
  series->excludes(vtk);
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"csv", "json", "table"});
  sub.footer("Writes one series of a point to stdout, a column per quantity with its unit, or (--vtk)\n"
             "its snapshot frames as VTK files (particles, rods, rigid bodies per frame, snapshots.pvd).\n"
             "Examples:\n  demcal export 12 --series forces --format csv > forces.csv\n"
             "  demcal export 12 --vtk point-12-vtk");
  sub.callback([o, &result] { result.exit_status = run_export(*o); });
}

}  // namespace demcal::runner
