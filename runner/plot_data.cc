#include "runner/plot_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "db/series_file.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {
namespace {

std::string join(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// A number from a point's parameter JSON; NaN for a choice or a missing name.
double number_of(const nlohmann::json& p, const std::string& name) {
  if (!p.is_object() || !p.contains(name) || !p[name].is_number()) return std::nan("");
  return p[name].get<double>();
}

}  // namespace

std::string parameter_unit(const std::string& scenario, const std::string& name) {
  const solver::ScenarioEntry* entry = solver::ScenarioRegistry::builtin().find(scenario);
  if (entry == nullptr) return "";
  const std::unique_ptr<solver::Scenario> s = entry->factory();
  for (const auto& spec : s->parameters()) {
    if (spec.name == name) return spec.unit;
  }
  return "";
}

std::variant<Plot, std::string> series_plot(db::Store& store, std::int64_t point_id, const std::string& name) {
  auto point = store.point(point_id);
  if (!point) return point.error().message;
  if (point->series_path.empty()) {
    return "point " + std::to_string(point_id) + " has no series (state " + db::to_string(point->state) + ")";
  }
  auto series = db::read_series(point->series_path, name);
  if (!series) {
    std::set<std::string> known;
    if (auto names = db::list_series(point->series_path)) known.insert(names->begin(), names->end());
    return "point " + std::to_string(point_id) + ": " + series.error().message + " (its series: " + join(known) + ")";
  }
  const auto& columns = series->columns;
  // One panel per unit (in the order the units first appear), so that quantities of one unit
  // share an axis that carries it: "cutting_force, passive_force [N/m]" over "tool_travel [m]".
  std::vector<std::string> units;
  for (std::size_t c = 1; c < columns.size(); ++c) {
    if (std::find(units.begin(), units.end(), columns[c].unit) == units.end()) units.push_back(columns[c].unit);
  }
  std::vector<PlotPanel> panels;
  for (const std::string& unit : units) {
    PlotPanel panel;
    panel.x_label = axis_label(columns[0].name, columns[0].unit);
    std::string names;
    for (std::size_t c = 1; c < columns.size(); ++c) {
      if (columns[c].unit != unit) continue;
      names += (names.empty() ? "" : ", ") + columns[c].name;
      PlotLine line;
      line.title = columns[c].name;
      line.x = columns[0].values;
      line.y = columns[c].values;
      panel.lines.push_back(std::move(line));
    }
    panel.title = names;
    panel.y_label = axis_label(names, unit);
    panels.push_back(std::move(panel));
  }
  Plot plot;
  plot.title = "point " + std::to_string(point_id) + " (" + point->scenario + "): " + series->name;
  plot.panels = std::move(panels);
  return plot;
}

std::variant<Plot, std::string> study_plot(db::Store& store, std::int64_t study_id, const std::string& x,
                                           const std::string& y, const std::string& color) {
  auto study = store.study(study_id);
  if (!study) return study.error().message;
  auto rows = store.study_results(study_id);
  if (!rows) return rows.error().message;
  std::set<std::string> parameters, results;
  std::string y_unit;
  PlotLine line;
  line.points = true;
  for (const auto& r : *rows) {
    const auto p = nlohmann::json::parse(r.parameters_json, nullptr, false);
    if (p.is_object()) {
      for (const auto& [k, v] : p.items()) {
        if (v.is_number()) parameters.insert(k);
      }
    }
    for (const auto& [k, v] : r.results) results.insert(k);
    if (r.state != db::PointState::done) continue;
    auto it = r.results.find(y);
    if (it == r.results.end()) continue;
    y_unit = it->second.unit;
    line.x.push_back(number_of(p, x));
    line.y.push_back(it->second.value);
    if (!color.empty()) line.color.push_back(number_of(p, color));
  }
  const std::string where = "study " + std::to_string(study_id);
  if (!parameters.count(x)) return where + ": --x: no numeric parameter '" + x + "' (its parameters: " + join(parameters) + ")";
  if (!color.empty() && !parameters.count(color)) {
    return where + ": --color: no numeric parameter '" + color + "' (its parameters: " + join(parameters) + ")";
  }
  if (!results.count(y)) return where + ": --y: no result '" + y + "' (its results: " + join(results) + ")";
  // Points in parameter order, so that a one-parameter sweep reads as a curve.
  std::vector<std::size_t> order(line.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return line.x[a] < line.x[b]; });
  PlotLine sorted = line;
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.x[i] = line.x[order[i]];
    sorted.y[i] = line.y[order[i]];
    if (!line.color.empty()) sorted.color[i] = line.color[order[i]];
  }
  sorted.title = std::to_string(sorted.x.size()) + " done points";
  PlotPanel panel;
  panel.x_label = axis_label(x, parameter_unit(study->scenario, x));
  panel.y_label = axis_label(y, y_unit);
  if (!color.empty()) panel.color_label = axis_label(color, parameter_unit(study->scenario, color));
  panel.lines.push_back(std::move(sorted));
  Plot plot;
  plot.title = "study " + std::to_string(study_id) + ": " + y + " against " + x;
  plot.panels.push_back(std::move(panel));
  return plot;
}

std::variant<Plot, std::string> calibration_plot(db::Store& store, std::int64_t calibration_id) {
  auto calibration = store.calibration(calibration_id);
  if (!calibration) return calibration.error().message;
  auto history = store.calibration_history(calibration_id);
  if (!history) return history.error().message;
  if (history->empty()) return "calibration " + std::to_string(calibration_id) + " has no evaluations yet";
  auto study = store.study(calibration->study_id);
  const std::string scenario = study ? study->scenario : "";
  PlotLine objective, best;
  objective.title = "objective";
  objective.points = true;
  best.title = "best so far";
  std::vector<std::string> names;
  std::map<std::string, PlotLine> parameters;
  double best_value = INFINITY;
  for (const auto& e : *history) {
    const double it = static_cast<double>(e.iteration);
    const double f = e.objective ? *e.objective : std::nan("");
    objective.x.push_back(it);
    objective.y.push_back(f);
    if (std::isfinite(f)) best_value = std::min(best_value, f);
    best.x.push_back(it);
    best.y.push_back(std::isfinite(best_value) ? best_value : std::nan(""));
    const auto p = nlohmann::json::parse(e.parameters_json, nullptr, false);
    if (names.empty() && p.is_object()) {
      for (const auto& [k, v] : p.items()) names.push_back(k);
    }
    for (const auto& n : names) {
      PlotLine& line = parameters[n];
      line.x.push_back(it);
      line.y.push_back(number_of(p, n));
    }
  }
  Plot plot;
  plot.title = "calibration " + std::to_string(calibration_id) + " (" + calibration->algorithm + ")";
  PlotPanel top;
  top.title = "objective";
  top.x_label = "evaluation";
  top.y_label = "objective (weighted sum of squared residuals)";
  top.log_y = true;
  top.integer_x = true;
  for (double v : objective.y) top.log_y = top.log_y && (!std::isfinite(v) || v > 0);
  top.lines = {objective, best};
  plot.panels.push_back(std::move(top));
  for (const auto& n : names) {
    PlotPanel panel;
    panel.title = n;
    panel.x_label = "evaluation";
    panel.integer_x = true;
    panel.y_label = axis_label(n, parameter_unit(scenario, n));
    PlotLine line = parameters[n];
    line.title = n;
    line.points = true;
    panel.lines.push_back(std::move(line));
    plot.panels.push_back(std::move(panel));
  }
  return plot;
}

}  // namespace demcal::runner
