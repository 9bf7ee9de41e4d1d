// demcal export POINT --series NAME [--format csv|json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "db/series_file.h"
#include "runner/cli.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"

namespace demcal::runner {
namespace {

struct ExportOptions {
  std::string db, format, point, series;
};

int run_export(const ExportOptions& o) {
  auto id = parse_id(o.point, "point");
  if (!id) return kExitUsage;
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
  sub.add_option("--series", o->series, "the series name (demcal show POINT lists them)")->required();
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"csv", "json", "table"});
  sub.footer("Writes one series of a point to stdout, a column per quantity with its unit.\n"
             "Example:\n  demcal export 12 --series striker_force --format csv > force.csv");
  sub.callback([o, &result] { result.exit_status = run_export(*o); });
}

}  // namespace demcal::runner
