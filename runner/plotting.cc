#include "runner/plotting.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace demcal::runner {
namespace {

namespace fs = std::filesystem;

// A gnuplot single-quoted string: nothing is special in it but '' for a quote.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

struct TempDir {
  std::string path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "demcal-plot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) != nullptr) path = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string axis_label(const std::string& name, const std::string& unit) {
  return unit.empty() || unit == "1" ? name : name + " [" + unit + "]";
}

std::string render_plot(const Plot& plot, const std::string& output) {
  const std::string ext = lower_extension(output);
  if (ext != ".svg" && ext != ".png") return "plot file '" + output + "': the name must end in .svg or .png";
  if (plot.panels.empty()) return "nothing to plot";
  TempDir dir;
  if (dir.path.empty()) return "cannot create a temporary folder for gnuplot";
  const int height = plot.height > 0 ? plot.height
                                     : std::min(1600, 60 + 380 * static_cast<int>(plot.panels.size()));
  std::ostringstream script;
  script.precision(17);
  if (ext == ".svg") {
    script << "set terminal svg size " << plot.width << "," << height
           << " dynamic noenhanced font 'DejaVu Sans,12' background rgb 'white'\n";
  } else {
    script << "set terminal pngcairo size " << plot.width << "," << height << " noenhanced font 'DejaVu Sans,10'\n";
  }
  script << "set output " << quoted(fs::absolute(output).string()) << "\n"
         << "set datafile missing 'NaN'\nset grid\n"
         << "set palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')\n";
  const bool multi = plot.panels.size() > 1;
  if (multi) {
    script << "set multiplot layout " << plot.panels.size() << ",1 title " << quoted(plot.title) << "\n";
  }
  // The right margin, in characters, that the widest legend of any panel needs (its title, the
  // line sample and the box), so that stacked panels share it.
  bool any_legend = false;
  std::size_t legend_margin = 0;
  for (const PlotPanel& panel : plot.panels) {
    if (panel.lines.size() < 2 && !panel.legend) continue;
    any_legend = true;
    for (const PlotLine& line : panel.lines) legend_margin = std::max(legend_margin, line.title.size() + 10);
  }
  int file_no = 0;
  for (const PlotPanel& panel : plot.panels) {
    script << "unset logscale\nunset colorbox\nunset cblabel\nunset arrow\nunset label\n";
    for (const double x : panel.x_marks) {
      script << "set arrow from " << x << ", graph 0 to " << x << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#555555'\n";
    }
    if (!panel.x_marks.empty() && !panel.x_marks_title.empty()) {
      script << "set label " << quoted(" " + panel.x_marks_title) << " at " << panel.x_marks.front()
             << ", graph 0.06 left front\n";
    }
    if (!panel.note.empty()) script << "set label " << quoted(panel.note) << " at graph 0.02, graph 0.93 left front\n";
    // A single line needs no legend (the axis labels say what it is); several get one right of
    // the axes, where it cannot hide a point (inside, the box covered the calibration's last
    // evaluations beside the measured band, and the top of a sweep's lines; below, gnuplot puts
    // it over the x label). Panels stacked in one plot keep the same margins, so that their x
    // axes line up whichever of them has a legend.
    script << (panel.lines.size() > 1 || panel.legend ? "set key outside right top vertical box\n" : "unset key\n");
    if (multi && any_legend) script << "set lmargin 12\nset rmargin " << legend_margin << "\n";
    script << "set title " << quoted(multi ? panel.title : (plot.title.empty() ? panel.title : plot.title)) << "\n";
    script << "set xlabel " << quoted(panel.x_label) << "\nset ylabel " << quoted(panel.y_label) << "\n";
    // Log axes as powers of ten, 1e-6 (the terminals are noenhanced, so no superscripts):
    // gnuplot's own format writes that decade as "0.0000010".
    script << (panel.log_y ? "set logscale y\nset format y '1e%L'\n" : "set format y '%g'\n");
    script << (panel.padded ? "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n" : "set offsets 0, 0, 0, 0\n");
    double x_max = 0;
    for (const PlotLine& line : panel.lines) {
      for (double x : line.x) x_max = std::isfinite(x) ? std::max(x_max, x) : x_max;
    }
    if (panel.integer_x) {
      script << (x_max <= 15 ? "set xtics 1 norotate\n" : "set xtics autofreq norotate\n") << "set format x '%.0f'\n";
    } else {
      // Rotated, so that long tick labels (0.00012) do not run into each other.
      script << "set xtics autofreq rotate by 30 right\nset format x '%g'\n";
    }
    std::string plots;
    for (const PlotLine& line : panel.lines) {
      const std::string data = dir.path + "/line" + std::to_string(file_no++) + ".dat";
      std::ofstream out(data);
      out.precision(17);
      std::size_t finite = 0;
      for (std::size_t i = 0; i < line.x.size() && i < line.y.size(); ++i) {
        const bool ok = std::isfinite(line.x[i]) && std::isfinite(line.y[i]) && (!panel.log_y || line.y[i] > 0);
        if (!ok) {
          out << "\n";  // a gap in a line
          continue;
        }
        ++finite;
        out << line.x[i] << " " << line.y[i];
        if (!line.color.empty()) out << " " << (i < line.color.size() ? line.color[i] : std::nan(""));
        out << "\n";
      }
      if (!out) return "cannot write gnuplot data in " + dir.path;
      if (finite == 0) continue;
      if (!plots.empty()) plots += ", ";
      plots += quoted(data);
      if (!line.color.empty()) {
        plots += " using 1:2:3 with points pt 7 ps 1.2 palette";
        script << "set colorbox\nset cblabel " << quoted(panel.color_label) << "\n";
      } else {
        plots += line.points ? " using 1:2 with linespoints pt 7 ps 0.8 lw 1.5" : " using 1:2 with lines lw 1.5";
      }
      plots += " title " + quoted(line.title);
    }
    if (plots.empty()) {
      script << "set label 'no finite values to plot' at graph 0.5,0.5 center\n"
             << "plot [0:1][0:1] NaN notitle\n";
    } else {
      script << "plot " << plots << "\n";
    }
  }
  if (multi) script << "unset multiplot\n";
  script << "set output\n";
  const std::string script_path = dir.path + "/plot.gp";
  {
    std::ofstream f(script_path);
    f << script.str();
    if (!f) return "cannot write the gnuplot script in " + dir.path;
  }
  const char* program_env = std::getenv("DEMCAL_GNUPLOT");
  const std::string program = program_env != nullptr && *program_env != '\0' ? program_env : "gnuplot";
  const std::string log = dir.path + "/gnuplot.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv{const_cast<char*>(program.c_str()), const_cast<char*>(script_path.c_str()), nullptr};
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    return "cannot run '" + program + "' (install Debian's gnuplot-nox: scripts/install-deps.sh)";
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string messages = read_text(log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
      return "cannot run '" + program + "' (install Debian's gnuplot-nox: scripts/install-deps.sh)";
    }
    return "gnuplot failed: " + messages.substr(0, 2000);
  }
  std::error_code ec;
  if (!fs::is_regular_file(output, ec) || fs::file_size(output, ec) == 0) {
    return "gnuplot wrote no '" + output + "': " + messages.substr(0, 2000);
  }
  return "";
}

}  // namespace demcal::runner
