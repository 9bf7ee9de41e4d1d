#include "runner/commands/commands.h"

#include <array>

namespace demcal::runner {

std::span<const CommandEntry> command_table() {
  // The order `demcal --help` lists them in: the study life cycle first.
  static const std::array table{
      CommandEntry{"submit", "validate a study file and queue its points", add_submit_command},
      CommandEntry{"run", "run queued points with parallel workers, then exit", add_run_command},
      CommandEntry{"work", "run queued points and keep waiting for new ones (a batch service)", add_work_command},
      CommandEntry{"status", "counts of points by state, per study", add_status_command},
      CommandEntry{"results", "one row per point: parameters and scalar results", add_results_command},
      CommandEntry{"show", "one point: parameters, results, provenance, series", add_show_command},
      CommandEntry{"export", "one series of a point as CSV or JSON, or its snapshots as VTK", add_export_command},
      CommandEntry{"plot", "plot a point's series, a study's results or a calibration (gnuplot)", add_plot_command},
      CommandEntry{"report", "one self-contained HTML page of a study: table, plots, errors, provenance", add_report_command},
      CommandEntry{"query", "run a read-only SQL query on the database", add_query_command},
      CommandEntry{"cancel", "cancel a study's queued and running points", add_cancel_command},
      CommandEntry{"retry", "queue a study's failed points again", add_retry_command},
      CommandEntry{"calibrate", "fit free parameters to measured targets with NLopt", add_calibrate_command},
      CommandEntry{"calibrations", "list the calibrations", add_calibrations_command},
      CommandEntry{"calibration", "one calibration's history of evaluations", add_calibration_command},
      CommandEntry{"scenarios", "list the scenarios, or describe one's parameters", add_scenarios_command},
      CommandEntry{"demo", "run a tiny built-in solver problem and print its run report", add_demo_command},
  };
  return table;
}

}  // namespace demcal::runner
