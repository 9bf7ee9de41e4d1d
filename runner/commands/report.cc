// demcal report STUDY -o report.html
#include <filesystem>
#include <fstream>
#include <iostream>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/report.h"

namespace demcal::runner {
namespace {

struct ReportCommandOptions {
  std::string db, study, output;
};

int run_report(const ReportCommandOptions& o) {
  auto id = parse_id(o.study, "study");
  if (!id) return kExitUsage;
  const std::string db_path = resolve_db_path(o.db);
  auto store = open_store_or_report(db_path, true);
  if (!store) return kExitUsage;
  ReportOptions options;
  options.study_id = *id;
  options.database = std::filesystem::absolute(db_path).string();
  std::string error;
  const std::string page = build_report(*store, options, &error);
  if (!error.empty()) {
    std::cerr << "demcal: " << error << "\n";
    return kExitUsage;
  }
  const std::string output = o.output.empty() ? "report-study-" + o.study + ".html" : o.output;
  const std::string temp = output + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << page;
    if (!out) {
      std::cerr << "demcal: cannot write '" << temp << "'\n";
      return kExitUsage;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, output, ec);
  if (ec) {
    std::cerr << "demcal: cannot rename '" << temp << "' to '" << output << "': " << ec.message() << "\n";
    return kExitUsage;
  }
  std::cout << "wrote " << output << "\n";
  return kExitOk;
}

}  // namespace

void add_report_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<ReportCommandOptions>();
  sub.add_option("STUDY", o->study, "the study id (demcal status lists them)")->required();
  sub.add_option("-o,--output", o->output, "the HTML file to write (default report-study-<id>.html)");
  add_db_option(sub, &o->db);
  sub.footer("One self-contained HTML page (opens without network): the study file, a sortable table of\n"
             "the points with parameters and results, plots (gnuplot SVG), failed points with their\n"
             "errors, provenance, and for a calibration its targets against the simulated values.\n"
             "Example:\n  demcal report 1 -o report.html");
  sub.callback([o, &result] { result.exit_status = run_report(*o); });
}

}  // namespace demcal::runner
