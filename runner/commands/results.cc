// demcal results STUDY [--format table|csv|json]
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "db/rows.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/plot_data.h"

namespace demcal::runner {
namespace {

struct ResultsOptions {
  std::string db, format, study;
};

int run_results(const ResultsOptions& o) {
  auto id = parse_id(o.study, "study");
  if (!id) return kExitUsage;
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  auto rows = store->study_results(*id);
  if (!rows) {
    std::cerr << "demcal: " << rows.error().message << "\n";
    return kExitUsage;
  }
  // Columns: id, state, every parameter (those that vary first would be nicer; all, sorted),
  // every scalar result.
  std::set<std::string> parameter_names, result_names;
  std::vector<nlohmann::json> parameters;
  for (const auto& r : *rows) {
    parameters.push_back(nlohmann::json::parse(r.parameters_json, nullptr, false));
    if (parameters.back().is_object()) {
      for (const auto& [k, v] : parameters.back().items()) parameter_names.insert(k);
    }
    for (const auto& [k, v] : r.results) result_names.insert(k);
  }
  // The aligned table shows the parameters that vary between points (the fixed ones would push
  // the results off the screen); csv and json carry every parameter, for scripts.
  if (o.format == "table" && rows->size() > 1) {
    std::set<std::string> fixed;
    for (const auto& name : parameter_names) {
      bool same = true;
      for (const auto& j : parameters) {
        same &= j.is_object() && parameters[0].is_object() && j.value(name, nlohmann::json()) == parameters[0].value(name, nlohmann::json());
      }
      if (same) fixed.insert(name);
    }
    for (const auto& name : fixed) parameter_names.erase(name);
    if (!fixed.empty()) std::cout << "(" << fixed.size() << " parameters are the same for every point: 'demcal show POINT' or --format csv lists them)\n";
  }
  Table table;
  table.columns = {"point", "state"};
  table.units = {"", ""};
  // Units: the parameters' as their scenario declares them, the results' as stored with them.
  std::string scenario;
  if (auto study = store->study(*id)) scenario = study->scenario;
  for (const auto& p : parameter_names) table.columns.push_back(p), table.units.push_back(parameter_unit(scenario, p));
  for (const auto& name : result_names) {
    std::string unit;
    for (const auto& r : *rows) {
      if (const auto it = r.results.find(name); it != r.results.end() && unit.empty()) unit = it->second.unit;
    }
    table.columns.push_back(name), table.units.push_back(unit);
  }
  // Failed points say why, in a last column that is there only when a point failed.
  bool any_error = false;
  for (const auto& r : *rows) any_error |= !r.error.empty();
  if (any_error) table.columns.push_back("error"), table.units.push_back("");
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const auto& r = (*rows)[i];
    std::vector<Cell> cells{r.point_id, std::string(db::to_string(r.state))};
    for (const auto& p : parameter_names) {
      const auto& j = parameters[i];
      if (!j.is_object() || !j.contains(p)) cells.emplace_back(std::monostate{});
      else if (j[p].is_number_integer()) cells.emplace_back(j[p].get<std::int64_t>());
      else if (j[p].is_number()) cells.emplace_back(j[p].get<double>());
      else cells.emplace_back(j[p].is_string() ? j[p].get<std::string>() : j[p].dump());
    }
    for (const auto& name : result_names) {
      const auto it = r.results.find(name);
      cells.emplace_back(it == r.results.end() ? Cell{std::monostate{}} : Cell{it->second.value});
    }
    if (any_error) cells.emplace_back(r.error.empty() ? Cell{std::monostate{}} : Cell{r.error});
    table.rows.push_back(std::move(cells));
  }
  print_table(std::cout, table, o.format);
  return kExitOk;
}

}  // namespace

void add_results_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<ResultsOptions>();
  sub.add_option("STUDY", o->study, "the study id")->required();
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"table", "csv", "json"});
  sub.footer("One row per point: id, state, every parameter, every scalar result (SI units), and\n"
             "the error of failed points.\n"
             "Example:\n  demcal results 1 --format csv > results.csv");
  sub.callback([o, &result] { result.exit_status = run_results(*o); });
}

}  // namespace demcal::runner
