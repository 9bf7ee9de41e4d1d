#include "runner/report.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "db/series_file.h"
#include "db/xml_escape.h"
#include "demcal_version.h"
#include "runner/command_support.h"
#include "runner/plot_data.h"

namespace demcal::runner {
namespace {

namespace fs = std::filesystem;

// Text for the page, in element content or in either kind of attribute quote.
std::string html(const std::string& s) { return db::xml_escape(s, db::EscapedQuotes::double_and_single); }

// A number a person reads (command_support's Digits::shown); empty if not finite.
std::string number(double v) { return std::isfinite(v) ? number_text(v, Digits::shown) : ""; }

// A table cell with a number: shown to 6 significant digits, sorted by the exact value.
std::string number_cell(double v) {
  if (!std::isfinite(v)) return "<td></td>";
  return "<td data-value=\"" + number_text(v, Digits::exact) + "\">" + number(v) + "</td>";
}

// Renders the plot to a temporary SVG and returns it ready to inline (no XML prologue), or a
// paragraph with the error.
std::string inline_svg(Plot plot) {
  plot.width = 640;
  if (plot.panels.size() == 1) plot.height = 400;
  char pattern[] = "/tmp/demcal-report-XXXXXX";
  if (::mkdtemp(pattern) == nullptr) return "<p class=\"error\">cannot create a temporary folder</p>";
  const std::string file = std::string(pattern) + "/plot.svg";
  const std::string e = render_plot(plot, file);
  std::string svg;
  if (e.empty()) {
    std::ifstream in(file);
    std::ostringstream s;
    s << in.rdbuf();
    svg = s.str();
  }
  std::error_code ec;
  fs::remove_all(pattern, ec);
  if (!e.empty()) return "<p class=\"error\">plot failed: " + html(e) + "</p>";
  const auto start = svg.find("<svg");
  if (start == std::string::npos) return "<p class=\"error\">gnuplot wrote no SVG element</p>";
  return "<figure class=\"plot\">" + svg.substr(start) + "</figure>\n";
}

std::string format_time(double unix_seconds) {
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

constexpr const char* kStyle = R"css(
body{font-family:"DejaVu Sans",Arial,sans-serif;margin:1.5em auto;max-width:1200px;color:#222;padding:0 1em}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;font-size:.85em;margin:.5em 0}
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:right;white-space:nowrap}
th{background:#eef;cursor:pointer;user-select:none}th.sorted-asc::after{content:" \25B2"}th.sorted-desc::after{content:" \25BC"}
td.text{text-align:left}tr.failed td{background:#fee}tr.cancelled td,tr.queued td,tr.running td{background:#f6f6f6}
.scroll{overflow-x:auto}pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:.85em}
.plots{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:1em}
figure.plot{margin:0}figure.plot svg{width:100%;height:auto}
.error{color:#a00}dl.meta{display:grid;grid-template-columns:max-content auto;gap:.2em 1em}dl.meta dt{font-weight:bold}
)css";

// Click a header to sort by it (numbers as numbers, empty cells last); "#sort=N" or
// "#sort=-N" in the address sorts by column N (0-based) on load. Any script error is shown
// in #js-errors (the browser test reads it).
constexpr const char* kScript = R"js(
function demcalSort(table, col, descending) {
  var body = table.tBodies[0];
  var rows = Array.prototype.slice.call(body.rows);
  var key = function (row) {
    var cell = row.cells[col];
    var text = cell ? (cell.getAttribute('data-value') || cell.textContent) : '';
    var x = parseFloat(text);
    return { empty: text === '', num: isNaN(x) ? null : x, text: text };
  };
  rows.sort(function (a, b) {
    var ka = key(a), kb = key(b);
    if (ka.empty !== kb.empty) return ka.empty ? 1 : -1;
    var r = (ka.num !== null && kb.num !== null) ? ka.num - kb.num : ka.text.localeCompare(kb.text);
    return descending ? -r : r;
  });
  rows.forEach(function (row) { body.appendChild(row); });
  var heads = table.tHead.rows[0].cells;
  for (var i = 0; i < heads.length; ++i) heads[i].className = '';
  heads[col].className = descending ? 'sorted-desc' : 'sorted-asc';
  table.setAttribute('data-sorted', (descending ? '-' : '') + col);
}
document.addEventListener('DOMContentLoaded', function () {
  var tables = document.querySelectorAll('table.sortable');
  Array.prototype.forEach.call(tables, function (table) {
    var heads = table.tHead.rows[0].cells;
    Array.prototype.forEach.call(heads, function (th, col) {
      th.addEventListener('click', function () {
        demcalSort(table, col, table.getAttribute('data-sorted') === String(col));
      });
    });
  });
  var m = /sort=(-?)(\d+)/.exec(location.hash);
  var points = document.getElementById('points');
  if (m && points) demcalSort(points, parseInt(m[2], 10), m[1] === '-');
  document.body.setAttribute('data-ready', 'yes');
});
)js";

}  // namespace

std::string build_report(db::Store& store, const ReportOptions& options, std::string* error) {
  auto study = store.study(options.study_id);
  if (!study) {
    *error = study.error().message;
    return "";
  }
  auto rows = store.study_results(options.study_id);
  if (!rows) {
    *error = rows.error().message;
    return "";
  }
  auto points = store.points_of(options.study_id);
  if (!points) {
    *error = points.error().message;
    return "";
  }
  std::map<std::int64_t, db::PointRow> point_rows;
  for (auto& p : *points) point_rows[p.id] = p;

  // Parameters: all names; those that vary come first in the table and drive the plots.
  std::vector<nlohmann::json> parameters;
  std::set<std::string> names;
  std::map<std::string, std::string> result_units;
  for (const auto& r : *rows) {
    parameters.push_back(nlohmann::json::parse(r.parameters_json, nullptr, false));
    if (parameters.back().is_object()) {
      for (const auto& [k, v] : parameters.back().items()) names.insert(k);
    }
    for (const auto& [k, v] : r.results) result_units[k] = v.unit;
  }
  std::vector<std::string> varying, fixed;
  for (const auto& n : names) {
    std::set<std::string> values;
    for (const auto& p : parameters) values.insert(p.is_object() && p.contains(n) ? p[n].dump() : "");
    (values.size() > 1 ? varying : fixed).push_back(n);
  }
  std::vector<std::string> numeric_varying;
  for (const auto& n : varying) {
    bool numeric = true;
    for (const auto& p : parameters) numeric &= p.is_object() && p.contains(n) && p[n].is_number();
    if (numeric) numeric_varying.push_back(n);
  }
  db::StateCounts counts;
  for (const auto& r : *rows) {
    switch (r.state) {
      case db::PointState::queued: ++counts.queued; break;
      case db::PointState::running: ++counts.running; break;
      case db::PointState::done: ++counts.done; break;
      case db::PointState::failed: ++counts.failed; break;
      case db::PointState::cancelled: ++counts.cancelled; break;
    }
  }

  std::ostringstream page;
  const std::string title = "demcal report: study " + std::to_string(study->id) + " " + study->name;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << html(title)
       << "</title>\n<style>" << kStyle << "</style>\n"
       << "<script>window.demcalErrors=[];window.addEventListener('error',function(e){window.demcalErrors.push("
          "String(e.message));var d=document.getElementById('js-errors');if(d)d.textContent=window.demcalErrors.join('; ');});"
          "</script>\n<script>"
       << kScript << "</script>\n</head>\n<body>\n<div id=\"js-errors\" class=\"error\"></div>\n";
  page << "<h1>" << html(title) << "</h1>\n<dl class=\"meta\">"
       << "<dt>scenario</dt><dd>" << html(study->scenario) << "</dd>"
       << "<dt>kind</dt><dd>" << db::to_string(study->kind) << "</dd>"
       << "<dt>points</dt><dd id=\"counts\">" << counts.total() << " (" << counts.done << " done, " << counts.failed
       << " failed, " << counts.queued + counts.running << " queued or running, " << counts.cancelled
       << " cancelled)</dd>"
       << "<dt>submitted</dt><dd>" << html(format_time(study->submitted_at)) << " by " << html(study->submitted_by)
       << " on " << html(study->host) << " from " << html(study->file_name) << "</dd></dl>\n";

  // ---- calibration: targets against simulated values ----
  if (study->kind == db::StudyKind::calibration) {
    auto calibrations = store.list_calibrations();
    if (calibrations) {
      for (const auto& c : *calibrations) {
        if (c.study_id != study->id) continue;
        page << "<h2 id=\"calibration-" << c.id << "\">Calibration " << c.id << " (" << html(c.algorithm) << ", "
             << db::to_string(c.state) << ")</h2>\n<dl class=\"meta\"><dt>best objective</dt><dd>"
             << (c.best_objective ? number(*c.best_objective) : "none") << "</dd><dt>best parameters</dt><dd>"
             << html(shown_parameters(c.best_parameters_json)) << "</dd><dt>stop</dt><dd>" << html(c.stop_reason)
             << "</dd></dl>\n";
        auto history = store.calibration_history(c.id);
        if (!history || history->empty()) continue;
        // The evaluation with the best objective: its residuals hold measured and simulated.
        // Only the study's own model counts: a multi-fidelity calibration's cheap runs meet the
        // measurements at the cheap optimum, which is not the result.
        const db::EvaluationRow* best = nullptr;
        for (const auto& e : *history) {
          if (e.fidelity == "cheap") continue;
          if (e.objective && (best == nullptr || *e.objective < *best->objective)) best = &e;
        }
        if (best != nullptr) {
          page << "<table class=\"targets\" id=\"targets-" << c.id << "\"><thead><tr><th>target</th><th>measured</th>"
               << "<th>simulated (best, evaluation " << best->iteration + 1 << ")</th><th>residual</th><th>unit</th></tr>"
               << "</thead><tbody>\n";
          const auto r = nlohmann::json::parse(best->residuals_json, nullptr, false);
          if (r.is_array()) {
            for (const auto& t : r) {
              const std::string q = t.value("quantity", std::string("?"));
              auto get = [&](const char* k) {
                return t.contains(k) && t[k].is_number() ? number_cell(t[k].get<double>()) : std::string("<td></td>");
              };
              page << "<tr><td class=\"text\">" << html(q) << "</td>" << get("measured") << get("simulated")
                   << get("residual") << "<td class=\"text\">"
                   << html(result_units.count(q) ? result_units[q] : "") << "</td></tr>\n";
            }
          }
          page << "</tbody></table>\n";
        }
        if (auto plot = calibration_plot(store, c.id); std::holds_alternative<Plot>(plot)) {
          page << inline_svg(std::get<Plot>(plot));
        } else {
          page << "<p class=\"error\">" << html(std::get<std::string>(plot)) << "</p>\n";
        }
        // How well the targets pin the parameters down: a calibration whose uncertainty the
        // stored evaluations cannot give says why, as a note, not as an error.
        if (auto plot = uncertainty_plot(store, c.id); std::holds_alternative<Plot>(plot)) {
          page << "<h3>Parameter uncertainty</h3>\n" << inline_svg(std::get<Plot>(plot));
        } else {
          page << "<p>" << html(std::get<std::string>(plot)) << "</p>\n";
        }
      }
    }
  }

  // ---- the points ----
  page << "<h2>Points</h2>\n<p>Click a column header to sort.";
  if (!fixed.empty()) page << " Parameters equal for every point are listed below the table.";
  page << "</p>\n<div class=\"scroll\"><table id=\"points\" class=\"sortable\"><thead><tr><th>point</th><th>idx</th>"
       << "<th>state</th>";
  for (const auto& n : varying) page << "<th>" << html(axis_label(n, parameter_unit(study->scenario, n))) << "</th>";
  for (const auto& [n, unit] : result_units) page << "<th>" << html(axis_label(n, unit)) << "</th>";
  page << "<th>cached from</th></tr></thead><tbody>\n";
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const auto& r = (*rows)[i];
    page << "<tr class=\"" << db::to_string(r.state) << "\"><td>" << r.point_id << "</td><td>" << r.idx
         << "</td><td class=\"text\">" << db::to_string(r.state) << "</td>";
    for (const auto& n : varying) {
      const auto& p = parameters[i];
      if (p.is_object() && p.contains(n) && p[n].is_number()) {
        page << number_cell(p[n].get<double>());
      } else {
        const std::string text = !p.is_object() || !p.contains(n) ? "" : p[n].is_string() ? p[n].get<std::string>() : p[n].dump();
        page << "<td class=\"text\">" << html(text) << "</td>";
      }
    }
    for (const auto& [n, unit] : result_units) {
      auto it = r.results.find(n);
      page << (it != r.results.end() ? number_cell(it->second.value) : "<td></td>");
    }
    page << "<td>" << (r.cached_from ? std::to_string(*r.cached_from) : "") << "</td></tr>\n";
  }
  page << "</tbody></table></div>\n";
  if (!fixed.empty() && !parameters.empty() && parameters[0].is_object()) {
    page << "<details><summary>" << fixed.size() << " parameters equal for every point</summary><table><tbody>\n";
    for (const auto& n : fixed) {
      const auto& v = parameters[0][n];
      page << "<tr><td class=\"text\">" << html(n) << "</td><td>"
           << html(v.is_string() ? v.get<std::string>() : shown_json(v)) << "</td><td class=\"text\">"
           << html(parameter_unit(study->scenario, n)) << "</td></tr>\n";
    }
    page << "</tbody></table></details>\n";
  }

  // ---- plots: each result against the first varying parameter, coloured by the second ----
  if (study->kind == db::StudyKind::sweep) {
    page << "<h2>Plots</h2>\n<div class=\"plots\">\n";
    int plotted = 0;
    if (!numeric_varying.empty() && counts.done > 0) {
      for (const auto& [n, unit] : result_units) {
        if (plotted >= options.max_plots) break;
        const std::string color = numeric_varying.size() > 1 ? numeric_varying[1] : "";
        auto plot = study_plot(store, study->id, numeric_varying[0], n, color);
        if (std::holds_alternative<Plot>(plot)) {
          page << inline_svg(std::get<Plot>(plot));
          ++plotted;
        }
      }
    }
    // The series of the first done point, for a look at a single run.
    for (const auto& r : *rows) {
      if (r.state != db::PointState::done) continue;
      const auto& row = point_rows[r.point_id];
      if (row.series_path.empty()) break;
      if (auto names_in_file = db::list_series(row.series_path)) {
        for (const auto& s : *names_in_file) {
          if (auto plot = series_plot(store, r.point_id, s); std::holds_alternative<Plot>(plot)) {
            page << inline_svg(std::get<Plot>(plot));
            ++plotted;
          }
        }
      }
      break;
    }
    page << "</div>\n";
    if (plotted == 0) page << "<p>No plots: no done point with a numeric varying parameter or a series.</p>\n";
  }

  // ---- failed points ----
  page << "<h2>Failed points</h2>\n";
  bool any_failed = false;
  for (const auto& r : *rows) {
    if (r.state != db::PointState::failed) continue;
    if (!any_failed) page << "<table id=\"failed\"><thead><tr><th>point</th><th>idx</th><th>error</th></tr></thead><tbody>\n";
    any_failed = true;
    page << "<tr><td>" << r.point_id << "</td><td>" << r.idx << "</td><td class=\"text\">" << html(r.error)
         << "</td></tr>\n";
  }
  page << (any_failed ? "</tbody></table>\n" : "<p>None.</p>\n");

  // ---- provenance ----
  page << "<h2>Provenance</h2>\n<dl class=\"meta\"><dt>report by</dt><dd>demcal " << html(DEMCAL_VERSION) << " ("
       << html(DEMCAL_GIT_COMMIT) << ")</dd><dt>database</dt><dd>" << html(options.database) << "</dd>"
       << "<dt>written</dt><dd>"
       << html(format_time(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()))
       << "</dd></dl>\n<div class=\"scroll\"><table id=\"provenance\" class=\"sortable\"><thead><tr><th>point</th>"
       << "<th>demcal</th><th>commit</th><th>host</th><th>wall time [s]</th><th>particles</th><th>rods</th>"
       << "<th>dt [s]</th><th>steps</th><th>energy error</th><th>stop</th><th>snapshots</th></tr></thead><tbody>\n";
  for (const auto& r : *rows) {
    if (r.state != db::PointState::done) continue;
    auto detail = store.show_point(r.point_id);
    if (!detail || !detail->provenance) continue;
    const db::Provenance& p = *detail->provenance;
    const auto& row = point_rows[r.point_id];
    page << "<tr><td>" << r.point_id << "</td><td class=\"text\">" << html(p.demcal_version) << "</td><td class=\"text\">"
         << html(p.git_commit.substr(0, 12)) << "</td><td class=\"text\">" << html(p.host) << "</td><td>"
         << number(p.wall_time_s) << "</td><td>" << p.particle_count << "</td><td>" << p.rod_count << "</td><td>"
         << number(p.dt) << "</td><td>" << p.steps << "</td><td>" << number(p.energy_error) << "</td><td class=\"text\">"
         << html(p.stop_reason) << "</td><td class=\"text\">" << html(row.snapshots) << "</td></tr>\n";
  }
  page << "</tbody></table></div>\n";

  // ---- the study file ----
  page << "<h2>Study file</h2>\n<p>" << html(study->file_name) << " as submitted:</p>\n<pre id=\"study-file\">"
       << html(study->submitted_text) << "</pre>\n</body>\n</html>\n";
  return page.str();
}

}  // namespace demcal::runner
