// demcal submit STUDY.json [--dry-run] [--format table|json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/study_submission.h"

namespace demcal::runner {
namespace {

struct SubmitOptions {
  std::string file, db, format;
  bool dry_run = false;
};

int run_submit(const SubmitOptions& o) {
  auto prepared = prepare_study(o.file, solver::ScenarioRegistry::builtin());
  if (const auto* error = std::get_if<InputError>(&prepared)) {
    std::cerr << "demcal: " << error->message << "\n";
    return kExitUsage;
  }
  const PreparedStudy& study = std::get<PreparedStudy>(prepared);
  if (o.dry_run) {
    if (o.format == "json") {
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : study.points) {
        points.push_back({{"index", p.idx}, {"scenario", p.scenario},
                          {"parameters", nlohmann::json::parse(p.parameters_json)}, {"config_hash", p.config_hash}});
      }
      std::cout << nlohmann::json{{"study", study.row.name}, {"points", points}}.dump(2) << "\n";
    } else {
      std::cout << "study '" << study.row.name << "' (" << study.row.scenario << "): " << study.points.size()
                << " point(s); nothing written\n";
      for (const auto& p : study.points) std::cout << p.idx << "  " << p.parameters_json << "\n";
    }
    return kExitOk;
  }
  auto store = open_store_or_report(resolve_db_path(o.db), /*must_exist=*/false);
  if (!store) return kExitUsage;
  auto receipt = store_study(*store, study);
  if (const auto* error = std::get_if<InputError>(&receipt)) {
    std::cerr << "demcal: " << error->message << "\n";
    return kExitUsage;
  }
  const auto& r = std::get<SubmitReceiptView>(receipt);
  if (o.format == "json") {
    std::cout << nlohmann::json{{"study", r.study_id}, {"points", r.points}}.dump() << "\n";
  } else {
    std::cout << "study " << r.study_id << " '" << study.row.name << "': " << r.points << " point(s) queued\n";
  }
  return kExitOk;
}

}  // namespace

void add_submit_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<SubmitOptions>();
  sub.add_option("STUDY", o->file, "the study file (JSON)")->required();
  sub.add_flag("--dry-run", o->dry_run, "validate and print the expansion; write nothing");
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"table", "json"});
  sub.footer("Example:\n  demcal submit studies/examples/charpy-max-strain-quick.json\n"
             "  demcal submit study.json --dry-run");
  sub.callback([o, &result] { result.exit_status = run_submit(*o); });
}

}  // namespace demcal::runner
