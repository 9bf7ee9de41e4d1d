#pragma once
// Plots by gnuplot (issue 8): the runner writes the data and a gnuplot script into a private
// temporary folder and runs `gnuplot` on it (Debian package gnuplot-nox; $DEMCAL_GNUPLOT names
// another binary). Why gnuplot: a maintained plotting program with SVG and PNG (cairo) output,
// labelled axes, log scales and colour maps, one small Debian package, no network, and its SVG
// (no mouse script) inlines into the report page as it is.
#include <string>
#include <vector>

namespace demcal::runner {

struct PlotLine {
  std::string title;             // legend entry
  std::vector<double> x, y;      // NaN: a gap
  std::vector<double> color;     // empty, or one value per point for a colour map
  bool points = false;           // markers instead of a line
};

struct PlotPanel {
  std::string title, x_label, y_label, color_label;  // labels carry their units: "time [s]"
  bool log_y = false;
  bool integer_x = false;  // x is a count (evaluations): whole-number tics
  std::vector<PlotLine> lines;
  std::vector<double> x_marks;  // dashed vertical lines at these x (a steady window's ends)
  std::string x_marks_title;    // written beside the first mark
  std::string note;             // a line of text in the panel's top left corner
  bool padded = false;          // 5 % of the range around the data (points, not curves to the edge)
  bool legend = false;          // a legend even for one line (its title says what the axes do not)
};

struct Plot {
  std::string title;
  std::vector<PlotPanel> panels;  // stacked top to bottom, sharing the page
  int width = 800, height = 0;    // pixels; height 0: 420 per panel (at most 1600)
};

// Renders to `output` (.svg or .png by its extension). Returns "" or an error message.
std::string render_plot(const Plot& plot, const std::string& output);

// "name [unit]", or the name alone for a dimensionless quantity.
std::string axis_label(const std::string& name, const std::string& unit);

}  // namespace demcal::runner
