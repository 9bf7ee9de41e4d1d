// demcal status [STUDY] [--format table|json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"

namespace demcal::runner {
namespace {

struct StatusOptions {
  std::string db, format, study;
};

nlohmann::json counts_json(const db::StateCounts& c) {
  return {{"queued", c.queued}, {"running", c.running}, {"done", c.done},
          {"failed", c.failed}, {"cancelled", c.cancelled}, {"total", c.total()}};
}

int run_status(const StatusOptions& o) {
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  std::vector<db::StudyRow> studies;
  if (!o.study.empty()) {
    auto id = parse_id(o.study, "study");
    if (!id) return kExitUsage;
    auto s = store->study(*id);
    if (!s) {
      std::cerr << "demcal: " << s.error().message << "\n";
      return kExitUsage;
    }
    studies.push_back(*s);
  } else {
    auto all = store->list_studies();
    if (!all) {
      std::cerr << "demcal: " << all.error().message << "\n";
      return kExitUsage;
    }
    studies = *all;
  }
  nlohmann::json list = nlohmann::json::array();
  Table table{{"study", "name", "scenario", "queued", "running", "done", "failed", "cancelled", "total"}, {}, {}};
  for (const auto& s : studies) {
    auto c = store->counts(s.id);
    if (!c) {
      std::cerr << "demcal: " << c.error().message << "\n";
      return kExitUsage;
    }
    nlohmann::json row = counts_json(*c);
    row["study"] = s.id;
    row["name"] = s.name;
    list.push_back(row);
    table.rows.push_back({s.id, s.name, s.scenario, c->queued, c->running, c->done, c->failed, c->cancelled,
                          c->total()});
  }
  if (o.format == "json") {
    std::cout << (o.study.empty() ? list : list.at(0)).dump(2) << "\n";
  } else {
    print_table(std::cout, table, "table");
  }
  return kExitOk;
}

}  // namespace

void add_status_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<StatusOptions>();
  sub.add_option("STUDY", o->study, "a study id (default: every study)");
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"table", "json"});
  sub.footer("Counts of points by state.\nExample:\n  demcal status 1 --format json");
  sub.callback([o, &result] { result.exit_status = run_status(*o); });
}

}  // namespace demcal::runner
