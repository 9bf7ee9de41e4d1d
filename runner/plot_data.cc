#include "runner/plot_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "db/series_file.h"
#include "runner/calibration_analysis.h"
#include "runner/command_support.h"
#include "runner/display_units.h"
#include "runner/study_submission.h"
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

namespace {

// The abscissa a series reads best against, when it has one beside time: the tool's travel
// (cutting), the striker's displacement (Charpy), the gauge strain (tensile). Time is then
// left out: against time those columns are straight lines (prescribed motion).
constexpr const char* kAbscissae[] = {"tool_travel", "displacement", "gauge_strain"};

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::isfinite(x) ? std::max(m, std::abs(x)) : m;
  return m;
}

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v);
  for (double& x : out) x *= factor;
  return out;
}

}  // namespace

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
  std::size_t xc = 0;
  for (const char* preferred : kAbscissae) {
    for (std::size_t c = 1; c < columns.size() && xc == 0; ++c) {
      if (columns[c].name == preferred) xc = c;
    }
  }
  const auto is_y = [&](std::size_t c) { return c != xc && !(xc != 0 && columns[c].name == "time"); };
  // The point's scalar results: the steady window of a cut, the energy a Charpy bar absorbed.
  std::map<std::string, double> results;
  if (auto detail = store.show_point(point_id)) {
    for (const auto& r : detail->results) results[r.name] = r.value;
  }
  const DisplayUnit x_shown = display_unit(columns[xc].unit, max_abs(columns[xc].values));
  // One panel per unit (in the order the units first appear), so that quantities of one unit
  // share an axis that carries it: "cutting_force, passive_force [N/mm]" over "tool_travel [mm]".
  std::vector<std::string> units;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (is_y(c) && std::find(units.begin(), units.end(), columns[c].unit) == units.end()) units.push_back(columns[c].unit);
  }
  std::vector<PlotPanel> panels;
  for (const std::string& unit : units) {
    PlotPanel panel;
    panel.x_label = axis_label(columns[xc].name, x_shown.unit);
    double y_max = 0;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (is_y(c) && columns[c].unit == unit) y_max = std::max(y_max, max_abs(columns[c].values));
    }
    const DisplayUnit y_shown = display_unit(unit, y_max);
    std::string names;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (!is_y(c) || columns[c].unit != unit) continue;
      names += (names.empty() ? "" : ", ") + columns[c].name;
      PlotLine line;
      line.title = columns[c].name;
      line.x = scaled(columns[xc].values, x_shown.factor);
      line.y = scaled(columns[c].values, y_shown.factor);
      panel.lines.push_back(std::move(line));
    }
    panel.title = names;
    panel.y_label = axis_label(names, y_shown.unit);
    if (columns[xc].name == "tool_travel" && results.count("steady_window_start") && results.count("steady_window_end")) {
      panel.x_marks = {results["steady_window_start"] * x_shown.factor, results["steady_window_end"] * x_shown.factor};
      panel.x_marks_title = "steady window (the results' means)";
    }
    if (results.count("absorbed_energy") && unit == "N") {
      panel.note = "absorbed energy " + number_text(results["absorbed_energy"], Digits::shown) + " J";
    }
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
  // Engineering units for the axes (display_units.h).
  const std::string x_unit = parameter_unit(study->scenario, x);
  const DisplayUnit x_shown = display_unit(x_unit, max_abs(line.x));
  const DisplayUnit y_shown = display_unit(y_unit, max_abs(line.y));
  const std::string color_unit = color.empty() ? "" : parameter_unit(study->scenario, color);
  const DisplayUnit c_shown = display_unit(color_unit, max_abs(line.color));
  line.x = scaled(line.x, x_shown.factor);
  line.y = scaled(line.y, y_shown.factor);
  line.color = scaled(line.color, c_shown.factor);
  // Points in parameter order, so that a one-parameter sweep reads as a curve.
  const auto sorted_by_x = [](const PlotLine& in) {
    std::vector<std::size_t> order(in.x.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return in.x[a] < in.x[b]; });
    PlotLine out = in;
    for (std::size_t i = 0; i < order.size(); ++i) {
      out.x[i] = in.x[order[i]];
      out.y[i] = in.y[order[i]];
      if (!in.color.empty()) out.color[i] = in.color[order[i]];
    }
    return out;
  };
  PlotPanel panel;
  panel.padded = true;
  panel.x_label = axis_label(x, x_shown.unit);
  panel.y_label = axis_label(y, y_shown.unit);
  // Coloured by a parameter of a few values (a grid's other axis): one line per value with a
  // legend, not a colour bar; many values (a Latin hypercube): points on a colour map.
  std::set<double> levels(line.color.begin(), line.color.end());
  constexpr std::size_t kMostLines = 8;
  if (!color.empty() && levels.size() <= kMostLines && std::all_of(levels.begin(), levels.end(), [](double v) { return std::isfinite(v); })) {
    for (const double level : levels) {
      PlotLine part;
      part.points = true;
      for (std::size_t i = 0; i < line.x.size(); ++i) {
        if (line.color[i] == level) part.x.push_back(line.x[i]), part.y.push_back(line.y[i]);
      }
      part = sorted_by_x(part);
      part.title = color + " = " + number_text(level, Digits::shown) + (c_shown.unit.empty() ? "" : " " + c_shown.unit);
      panel.lines.push_back(std::move(part));
    }
  } else {
    PlotLine sorted = sorted_by_x(line);
    sorted.title = std::to_string(sorted.x.size()) + " done points";
    if (!color.empty()) panel.color_label = axis_label(color, c_shown.unit);
    panel.lines.push_back(std::move(sorted));
  }
  Plot plot;
  plot.title = "study " + std::to_string(study_id) + ": " + y + " against " + x;
  plot.panels.push_back(std::move(panel));
  return plot;
}

// A multi-fidelity calibration's points drawn per fidelity, each its own legend entry and
// colour: the cheap model's runs (hundreds, on another model) and the expensive ones (the
// handful that count) must not read as one cloud. `fidelity[k]` belongs to `line`'s point k.
std::vector<PlotLine> split_by_fidelity(const PlotLine& line, const std::vector<std::string>& fidelity) {
  bool several = false;
  for (const auto& f : fidelity) several = several || f != fidelity.front();
  if (!several) return {line};
  std::vector<PlotLine> out;
  for (const char* which : {"cheap", "expensive"}) {
    PlotLine part;
    part.title = line.title + ", " + which + " model";
    part.points = line.points;
    for (std::size_t k = 0; k < line.x.size() && k < fidelity.size(); ++k) {
      if (fidelity[k] != which) continue;
      part.x.push_back(line.x[k]);
      part.y.push_back(line.y[k]);
    }
    if (!part.x.empty()) out.push_back(std::move(part));
  }
  return out;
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
  std::vector<std::string> fidelity;  // per evaluation: "cheap" or "expensive"
  for (const auto& e : *history) {
    fidelity.push_back(e.fidelity == "cheap" ? "cheap" : "expensive");
    const double it = static_cast<double>(e.iteration + 1);  // evaluations from 1, as the progress lines count them
    const double f = e.objective ? *e.objective : std::nan("");
    objective.x.push_back(it);
    objective.y.push_back(f);
    // The best so far is the study's own model's: a multi-fidelity calibration's cheap runs
    // are drawn, but their objective is the cheap model's.
    if (std::isfinite(f) && e.fidelity != "cheap") best_value = std::min(best_value, f);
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
  top.lines = split_by_fidelity(objective, fidelity);
  top.lines.push_back(best);
  plot.panels.push_back(std::move(top));
  for (const auto& n : names) {
    PlotPanel panel;
    panel.title = n;
    panel.x_label = "evaluation";
    panel.integer_x = true;
    PlotLine line = parameters[n];
    const DisplayUnit shown = display_unit(parameter_unit(scenario, n), max_abs(line.y));
    line.y = scaled(line.y, shown.factor);
    panel.y_label = axis_label(n, shown.unit);
    line.title = n;
    line.points = true;
    panel.lines = split_by_fidelity(line, fidelity);
    plot.panels.push_back(std::move(panel));
  }

  // One panel per target: the simulated value of each evaluation against the measurement as a
  // line with its 1-sigma band, in the target's engineering unit.
  const std::optional<studies::Calibration> settings =
      study ? stored_calibration_settings(*calibration, *study, nullptr) : std::nullopt;
  if (settings) {
    const double first = 1, last = static_cast<double>(history->back().iteration + 1);
    std::vector<nlohmann::json> residuals;  // each evaluation's, parsed once
    for (const auto& e : *history) residuals.push_back(nlohmann::json::parse(e.residuals_json, nullptr, false));
    for (std::size_t t = 0; t < settings->targets.size(); ++t) {
      const studies::Target& target = settings->targets[t];
      PlotLine simulated;
      simulated.title = "simulated";
      simulated.points = true;
      for (std::size_t k = 0; k < history->size(); ++k) {
        const auto& e = (*history)[k];
        const nlohmann::json& r = residuals[k];
        const bool ok = r.is_array() && t < r.size() && r[t].contains("simulated") && r[t]["simulated"].is_number();
        simulated.x.push_back(static_cast<double>(e.iteration + 1));
        simulated.y.push_back(ok ? r[t]["simulated"].get<double>() : std::nan(""));
      }
      const double sigma = target.sigma.value_or(0.0);
      const DisplayUnit shown =
          display_unit(target.unit, std::max(max_abs(simulated.y), std::abs(target.value) + sigma));
      simulated.y = scaled(simulated.y, shown.factor);
      PlotPanel panel;
      panel.title = target.quantity;
      panel.x_label = "evaluation";
      panel.integer_x = true;
      panel.padded = true;
      panel.y_label = axis_label(target.quantity, shown.unit);
      auto level = [&](const std::string& title, double v) {
        PlotLine l;
        l.title = title;
        l.x = {first, last};
        l.y = {v * shown.factor, v * shown.factor};
        return l;
      };
      panel.lines = split_by_fidelity(simulated, fidelity);
      panel.lines.push_back(level("measured", target.value));
      if (sigma > 0) {
        panel.lines.push_back(level("measured + sigma", target.value + sigma));
        panel.lines.push_back(level("measured - sigma", target.value - sigma));
      }
      plot.panels.push_back(std::move(panel));
    }
  }
  return plot;
}

std::variant<Plot, std::string> uncertainty_plot(db::Store& store, std::int64_t calibration_id) {
  auto calibration = store.calibration(calibration_id);
  if (!calibration) return calibration.error().message;
  auto history = store.calibration_history(calibration_id);
  if (!history) return history.error().message;
  auto study = store.study(calibration->study_id);
  if (!study) return study.error().message;
  std::string why;
  const std::optional<studies::Calibration> settings = stored_calibration_settings(*calibration, *study, &why);
  if (!settings) return "no uncertainty: " + why;
  const std::vector<double> best_x = stored_best_x(*settings, calibration->best_parameters_json);
  for (double x : best_x) {
    if (!std::isfinite(x)) return "no uncertainty: calibration " + std::to_string(calibration_id) + " has no best point yet";
  }
  const StoredAnalysis a = analyse_history(*settings, *history, best_x, calibration->space_mapping_json);
  if (!a.uncertainty.available) return "no uncertainty: " + a.uncertainty.reason;
  PlotPanel panel;
  panel.title = "parameters at the best point, +- 1 sigma";
  panel.x_label = "parameter";
  panel.y_label = "relative to the best value [%]";
  panel.integer_x = true;
  panel.padded = true;
  panel.legend = true;
  // Where the slopes come from, in a few words (calibration ID prints the whole sentence).
  switch (a.slope_source) {
    case StoredAnalysis::SlopeSource::stored_plane: panel.note = "slopes: a plane through the stored evaluations"; break;
    case StoredAnalysis::SlopeSource::cheap_through_mapping: panel.note = "slopes: the cheap model's, through the mapping"; break;
    case StoredAnalysis::SlopeSource::expensive_secants: panel.note = "slopes: the expensive runs' secants"; break;
  }
  for (std::size_t i = 0; i < settings->free.size(); ++i) {
    const std::string& name = settings->free[i].name;
    const double x = static_cast<double>(i + 1);
    const double relative = best_x[i] != 0 ? 100.0 * a.uncertainty.sigma[i] / std::abs(best_x[i]) : std::nan("");
    const DisplayUnit shown = display_unit(parameter_unit(study->scenario, name), std::abs(best_x[i]));
    PlotLine bar;
    bar.title = name + " = " + number_text(best_x[i] * shown.factor, Digits::shown) + " +- " +
                number_text(a.uncertainty.sigma[i] * shown.factor, Digits::shown) +
                (shown.unit.empty() ? "" : " " + shown.unit);
    bar.x = {x, x, x};
    bar.y = {-relative, 0.0, relative};
    bar.points = true;
    panel.lines.push_back(std::move(bar));
  }
  Plot plot;
  plot.title = "calibration " + std::to_string(calibration_id) + ": parameter uncertainty";
  plot.panels.push_back(std::move(panel));
  return plot;
}

}  // namespace demcal::runner
