// demcal plot POINT --series NAME [-o FILE]
// demcal plot STUDY --x PARAM --y RESULT [--color PARAM] [-o FILE]
// demcal plot CALIBRATION [-o FILE]
#include <iostream>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/plot_data.h"

namespace demcal::runner {
namespace {

struct PlotOptions {
  std::string db, id, series, x, y, color, output;
};

int run_plot(const PlotOptions& o) {
  const bool point = !o.series.empty();
  const bool study = !o.x.empty() || !o.y.empty() || !o.color.empty();
  if (point && study) {
    std::cerr << "demcal plot: --series (a point) and --x/--y/--color (a study) do not go together\n";
    return kExitUsage;
  }
  if (study && (o.x.empty() || o.y.empty())) {
    std::cerr << "demcal plot: a study plot needs both --x PARAM and --y RESULT\n";
    return kExitUsage;
  }
  auto id = parse_id(o.id, point ? "point" : study ? "study" : "calibration");
  if (!id) return kExitUsage;
  auto store = open_store_or_report(resolve_db_path(o.db), true);
  if (!store) return kExitUsage;
  std::variant<Plot, std::string> plot = point   ? series_plot(*store, *id, o.series)
                                         : study ? study_plot(*store, *id, o.x, o.y, o.color)
                                                 : calibration_plot(*store, *id);
  if (const auto* e = std::get_if<std::string>(&plot)) {
    // A bare ID is a calibration's; when there is none but there is a study of that id, the
    // user most likely wanted the study's plot and left out its axes.
    if (!point && !study && !store->calibration(*id) && store->study(*id)) {
      std::cerr << "demcal plot: " << o.id << " is a study, not a calibration: a study plot needs --x PARAM and --y "
                << "RESULT ('demcal results " << o.id << "' lists its columns)\n";
      return kExitUsage;
    }
    std::cerr << "demcal: " << *e << "\n";
    return kExitUsage;
  }
  const std::string output = !o.output.empty() ? o.output
                             : point           ? "point-" + o.id + "-" + o.series + ".svg"
                             : study           ? "study-" + o.id + "-" + o.y + "-" + o.x + ".svg"
                                               : "calibration-" + o.id + ".svg";
  if (std::string e = render_plot(std::get<Plot>(plot), output); !e.empty()) {
    std::cerr << "demcal: " << e << "\n";
    return kExitUsage;
  }
  std::cout << "wrote " << output << "\n";
  return kExitOk;
}

}  // namespace

void add_plot_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<PlotOptions>();
  sub.add_option("ID", o->id, "a point (with --series), a study (with --x/--y) or a calibration id")->required();
  sub.add_option("--series", o->series, "plot this series of the point against its first column (time)");
  sub.add_option("--x", o->x, "study plot: the parameter on the x axis");
  sub.add_option("--y", o->y, "study plot: the result on the y axis");
  sub.add_option("--color", o->color, "study plot: colour the points by this parameter");
  sub.add_option("-o,--output", o->output, "the file to write, .svg or .png (default: a name from the plot)");
  add_db_option(sub, &o->db);
  sub.footer("Plots with gnuplot (Debian's gnuplot-nox): axes labelled with their units.\n"
             "Examples:\n  demcal plot 12 --series forces -o forces.svg\n"
             "  demcal plot 1 --x depth_of_cut --y cutting_force --color rake_angle -o sweep.png\n"
             "  demcal plot 2 -o convergence.svg        (calibration 2: objective and parameters)");
  sub.callback([o, &result] { result.exit_status = run_plot(*o); });
}

}  // namespace demcal::runner
