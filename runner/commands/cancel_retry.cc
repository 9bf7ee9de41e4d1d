// demcal cancel STUDY   and   demcal retry STUDY
#include <iostream>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"

namespace demcal::runner {
namespace {

struct StudyCommandOptions {
  std::string db, study;
  bool include_cancelled = false;
};

int run_cancel(const StudyCommandOptions& o) {
  auto id = parse_id(o.study, "study");
  if (!id) return kExitUsage;
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  auto n = store->cancel(*id);
  if (!n) {
    std::cerr << "demcal: " << n.error().message << "\n";
    return kExitUsage;
  }
  std::cout << "study " << *id << ": " << *n << " point(s) cancelled\n";
  return kExitOk;
}

int run_retry(const StudyCommandOptions& o) {
  auto id = parse_id(o.study, "study");
  if (!id) return kExitUsage;
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  auto n = store->retry_failed(*id, o.include_cancelled);
  if (!n) {
    std::cerr << "demcal: " << n.error().message << "\n";
    return kExitUsage;
  }
  std::cout << "study " << *id << ": " << *n << " point(s) queued again\n";
  return kExitOk;
}

}  // namespace

void add_cancel_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<StudyCommandOptions>();
  sub.add_option("STUDY", o->study, "the study id")->required();
  add_db_option(sub, &o->db);
  sub.footer("Queued and running points of the study become cancelled; finished results stay.\n"
             "Example:\n  demcal cancel 3");
  sub.callback([o, &result] { result.exit_status = run_cancel(*o); });
}

void add_retry_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<StudyCommandOptions>();
  sub.add_option("STUDY", o->study, "the study id")->required();
  sub.add_flag("--cancelled", o->include_cancelled, "queue cancelled points again too");
  add_db_option(sub, &o->db);
  sub.footer("Puts the study's failed points back in the queue.\nExample:\n  demcal retry 3 && demcal run --study 3");
  sub.callback([o, &result] { result.exit_status = run_retry(*o); });
}

}  // namespace demcal::runner
