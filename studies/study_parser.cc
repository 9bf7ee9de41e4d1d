#include "studies/study_parser.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "studies/expansion.h"
#include "studies/json_failure.h"
#include "studies/nlopt_algorithms.h"
#include "studies/point.h"
#include "studies/sweep_sobol.h"
#include "studies/units.h"

namespace demcal::studies {
namespace {

// ordered_json keeps the file's key order: grid axes and free parameters follow it.
using Json = nlohmann::ordered_json;

// The validator refuses by throwing Refusal, caught in parse_study below: the first broken
// rule ends validation, and no exception leaves this file.
struct Refusal {
  StudyError error;
};

std::string type_name(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    default: return "a number";
  }
}

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) {
    if (!text.empty()) text += ", ";
    text += n;
  }
  return text;
}

std::string suggestion(std::string_view wanted, const std::vector<std::string>& known) {
  if (auto near = nearest_name(wanted, known)) return " (did you mean '" + *near + "'?)";
  return "";
}

// "a length", "an energy".
std::string a_or_an(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string_view("aeiou").find(noun.front()) != std::string_view::npos;
  return (vowel ? "an " : "a ") + noun;
}

bool is_dimensionless(const std::string& unit) { return unit.empty() || unit == "1"; }

// "0.0015 m" or "1.5" (dimensionless).
std::string with_unit(double x, const std::string& unit) {
  return is_dimensionless(unit) ? format_number(x) : format_number(x) + " " + unit;
}

class Parser {
 public:
  Parser(std::string file, const Catalog& catalog) : file_(std::move(file)), catalog_(catalog) {}

  Study parse(const Json& root);

 private:
  [[noreturn]] void refuse(const std::string& path, std::string rule) const {
    throw Refusal{StudyError{file_, path, std::move(rule), 0, 0}};
  }

  void check_keys(const Json& object, const std::string& path, const std::vector<std::string>& allowed) const;
  const Json& require_object(const Json& j, const std::string& path) const;
  std::int64_t integer(const Json& j, const std::string& path, std::int64_t min) const;
  double positive_number(const Json& j, const std::string& path, std::string_view dimension) const;
  const ScenarioSpec& scenario(const Json& j, const std::string& path) const;
  const ParamSpec& param(const ScenarioSpec& s, std::string_view name, const std::string& path) const;
  double number_in_unit(const Json& j, const std::string& unit, const std::string& what,
                        const std::string& path) const;
  void check_range(const ParamSpec& spec, double x, const std::string& path, const std::string& how = "") const;
  ParamValue value(const ParamSpec& spec, const Json& j, const std::string& path) const;
  ParamMap parameters(const ScenarioSpec& s, const Json& j, const std::string& path) const;

  void sweep(Study& study, const ScenarioSpec& s, const Json& j);
  SweepBlock block(Study& study, const ScenarioSpec& s, std::string_view kind, const Json& j,
                   const std::string& path);
  Axis axis(const ScenarioSpec& s, const std::string& name, const Json& j, const std::string& path) const;
  std::vector<SampleRange> ranges(const ScenarioSpec& s, const Json& j, const std::string& path);
  OneAtATimeBlock one_at_a_time(Study& study, const ScenarioSpec& s, const Json& j, const std::string& path);
  void claim(const std::string& name, const std::string& path);
  void repeat(Study& study, const ScenarioSpec& s, const Json& j);
  Calibration calibrate(const Study& study, const ScenarioSpec& s, const Json& j);
  void cheap_fidelity(Calibration& c, const Study& study, const ScenarioSpec& s, const Json& j) const;

  std::string file_;
  const Catalog& catalog_;
  std::map<std::string, std::string> swept_by_;
  std::size_t max_points_ = Limits{}.max_points;  // the study's limit, once limits is read  // parameter -> path of the block that sweeps it
};

void Parser::check_keys(const Json& object, const std::string& path, const std::vector<std::string>& allowed) const {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      refuse(child(path, key), "unknown key" + suggestion(key, allowed) + "; known keys: " + join(allowed));
    }
  }
}

const Json& Parser::require_object(const Json& j, const std::string& path) const {
  if (!j.is_object()) refuse(path, "expected an object, got " + type_name(j));
  return j;
}

std::int64_t Parser::integer(const Json& j, const std::string& path, std::int64_t min) const {
  if (j.is_number_integer()) {
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
      refuse(path, j.dump() + " is too large");
    }
    const auto n = j.get<std::int64_t>();
    if (n < min) refuse(path, std::to_string(n) + " is below the minimum " + std::to_string(min));
    return n;
  }
  if (j.is_number_float()) refuse(path, "expected a whole number, got " + format_number(j.get<double>()));
  refuse(path, "expected a whole number, got " + type_name(j));
}

// A number > 0, bare or with a unit of `dimension` ("" for dimensionless).
double Parser::positive_number(const Json& j, const std::string& path, std::string_view dimension) const {
  double x = 0.0;
  if (j.is_number() && !j.is_boolean()) {
    x = j.get<double>();
  } else if (j.is_string() && !dimension.empty()) {
    std::string why;
    auto v = parse_unit_value(j.get<std::string>(), &why, dimension);
    if (!v) refuse(path, why);
    if (!v->dimension.empty() && v->dimension != dimension) {
      refuse(path, "'" + j.get<std::string>() + "' is " + a_or_an(v->dimension) + ", expected " +
                       a_or_an(std::string(dimension)));
    }
    x = v->value;
  } else {
    refuse(path, std::string("expected a positive number") + (dimension.empty() ? "" : " or a string with a unit") +
                     ", got " + type_name(j));
  }
  if (!(x > 0.0)) refuse(path, format_number(x) + " is not positive");
  return x;
}

const ScenarioSpec& Parser::scenario(const Json& j, const std::string& path) const {
  if (!j.is_string()) refuse(path, "expected a scenario name (a string), got " + type_name(j));
  const std::string name = j.get<std::string>();
  if (const ScenarioSpec* s = catalog_.find(name)) return *s;
  refuse(path, "unknown scenario '" + name + "'" + suggestion(name, catalog_.names()) + "; known scenarios: " +
                   join(catalog_.names()));
}

const ParamSpec& Parser::param(const ScenarioSpec& s, std::string_view name, const std::string& path) const {
  if (const ParamSpec* p = s.find_param(name)) return *p;
  refuse(path, "unknown parameter of scenario " + s.name + suggestion(name, s.param_names()));
}

// A number (taken as already in `unit`) or a unit string converted into `unit`; `what`
// names the thing for messages ("particle_radius", "absorbed_energy").
double Parser::number_in_unit(const Json& j, const std::string& unit, const std::string& what,
                              const std::string& path) const {
  if (j.is_number() && !j.is_boolean()) return j.get<double>();
  if (!j.is_string()) refuse(path, "expected a number or a string with a unit, got " + type_name(j));
  const std::string text = j.get<std::string>();
  const std::optional<UnitInfo> declared = find_unit(unit);
  // A unit typo is answered with the units of what the value is for (a dimensionless value
  // takes only "%").
  const std::string expected = !declared ? "" : declared->dimension.empty() ? "ratio" : declared->dimension;
  std::string why;
  auto v = parse_unit_value(text, &why, expected);
  if (!v) refuse(path, why);
  if (v->dimension.empty()) return v->value;
  if (!declared) {
    refuse(path, "'" + text + "': " + what + " is declared in '" + unit + "', which has no conversions; write a bare number");
  }
  const bool fits = v->dimension == declared->dimension || (v->dimension == "ratio" && declared->dimension.empty());
  if (!fits) {
    const std::string declared_text =
        declared->dimension.empty() ? "dimensionless" : a_or_an(declared->dimension) + " (" + unit + ")";
    refuse(path, "'" + text + "' is " + a_or_an(v->dimension) + ", but " + what + " is " + declared_text);
  }
  return v->value / declared->factor;
}

void Parser::check_range(const ParamSpec& spec, double x, const std::string& path, const std::string& how) const {
  if (spec.kind == ParamSpec::Kind::Integer && x != std::floor(x)) {
    refuse(path, with_unit(x, spec.unit) + how + " is not a whole number, but " + spec.name + " is an integer");
  }
  if (x < spec.min) {
    refuse(path, with_unit(x, spec.unit) + how + " is below the minimum " + with_unit(spec.min, spec.unit) + " of " +
                     spec.name);
  }
  if (x > spec.max) {
    refuse(path, with_unit(x, spec.unit) + how + " is above the maximum " + with_unit(spec.max, spec.unit) + " of " +
                     spec.name);
  }
}

ParamValue Parser::value(const ParamSpec& spec, const Json& j, const std::string& path) const {
  if (spec.kind == ParamSpec::Kind::Choice) {
    if (!j.is_string()) refuse(path, "expected one of " + join(spec.choices) + " (a string), got " + type_name(j));
    const std::string choice = j.get<std::string>();
    if (std::find(spec.choices.begin(), spec.choices.end(), choice) == spec.choices.end()) {
      refuse(path, "'" + choice + "' is not one of " + join(spec.choices) + suggestion(choice, spec.choices));
    }
    return choice;
  }
  const double x = number_in_unit(j, spec.unit, spec.name, path);
  check_range(spec, x, path);
  return x;
}

ParamMap Parser::parameters(const ScenarioSpec& s, const Json& j, const std::string& path) const {
  require_object(j, path);
  ParamMap map;
  for (const auto& [name, v] : j.items()) {
    const std::string p = child(path, name);
    map[name] = value(param(s, name, p), v, p);
  }
  return map;
}

// ---- sweep ------------------------------------------------------------------------------

const std::vector<std::string> kBlockKinds{"grid", "zip", "lhs", "sobol", "one_at_a_time"};

// A name may be swept by one block only; a swept value overrides the same name in
// parameters (issue 5's own example fixes rod_modulus and sweeps it).
void Parser::claim(const std::string& name, const std::string& path) {
  if (auto it = swept_by_.find(name); it != swept_by_.end()) {
    refuse(path, name + " is already swept by " + it->second);
  }
}

Axis Parser::axis(const ScenarioSpec& s, const std::string& name, const Json& j, const std::string& path) const {
  const ParamSpec& spec = param(s, name, path);
  Axis axis{name, {}};
  if (j.is_array()) {
    if (j.empty()) refuse(path, "empty list of values");
    for (std::size_t i = 0; i < j.size(); ++i) axis.values.push_back(value(spec, j[i], element(path, i)));
    return axis;
  }
  if (!j.is_object()) {
    refuse(path, "expected a list of values or {\"from\", \"to\", \"steps\"}, got " + type_name(j));
  }
  if (spec.kind == ParamSpec::Kind::Choice) refuse(path, name + " is a choice parameter: list its values");
  check_keys(j, path, {"from", "to", "steps", "scale"});
  for (const char* key : {"from", "to", "steps"}) {
    if (!j.contains(key)) refuse(child(path, key), "missing required key");
  }
  const double from = std::get<double>(value(spec, j["from"], child(path, "from")));
  const double to = std::get<double>(value(spec, j["to"], child(path, "to")));
  const std::int64_t steps = integer(j["steps"], child(path, "steps"), 2);
  if (from == to) refuse(path, "from and to are both " + with_unit(from, spec.unit) + "; give a list for one value");
  Scale scale = Scale::Linear;
  if (j.contains("scale")) {
    const Json& sc = j["scale"];
    if (!sc.is_string() || (sc != "linear" && sc != "log")) {
      refuse(child(path, "scale"), "expected \"linear\" or \"log\", got " + (sc.is_string() ? "'" + sc.get<std::string>() + "'" : type_name(sc)));
    }
    if (sc == "log") scale = Scale::Log;
  }
  if (scale == Scale::Log && (from <= 0.0 || to <= 0.0)) {
    refuse(child(path, "scale"), "log scale needs from and to above 0, got from " + format_number(from) + " and to " +
                                     format_number(to));
  }
  if (static_cast<std::uint64_t>(steps) > max_points_) {
    refuse(child(path, "steps"), std::to_string(steps) + " steps, more than the limit " + std::to_string(max_points_) +
                                     " of points (limits.max_points)");
  }
  const auto n = static_cast<std::size_t>(steps);
  for (std::size_t i = 0; i < n; ++i) {
    // The ends are exact (written by the user); interior points by one formula each, snapped
    // to 15 significant digits: 0.1 + (4/6) 0.3 mm is 0.30000000000000003 mm in doubles, and a
    // point one ulp off the 0.3 mm a user writes by hand neither hits its cache entry nor, in
    // a chaotic cut, gives its numbers (measured: 0.6 % apart in F_c on the c45 slice).
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    double x = i == 0 ? from : i + 1 == n ? to
               : scale == Scale::Linear   ? from + t * (to - from)
                                          : std::exp(std::log(from) + t * (std::log(to) - std::log(from)));
    if (i != 0 && i + 1 != n) {
      char text[32];
      std::snprintf(text, sizeof text, "%.15g", x);
      x = std::strtod(text, nullptr);
    }
    if (spec.kind == ParamSpec::Kind::Integer) {
      if (x != std::floor(x)) {
        refuse(path, "step " + std::to_string(i) + " gives " + format_number(x) + ", not a whole number, but " + name +
                         " is an integer");
      }
    }
    axis.values.push_back(x);
  }
  return axis;
}

std::vector<SampleRange> Parser::ranges(const ScenarioSpec& s, const Json& j, const std::string& path) {
  require_object(j, path);
  if (j.empty()) refuse(path, "no ranges: give at least one {name: [low, high]}");
  std::vector<SampleRange> out;
  for (const auto& [name, r] : j.items()) {
    const std::string p = child(path, name);
    const ParamSpec& spec = param(s, name, p);
    if (spec.kind == ParamSpec::Kind::Choice) refuse(p, name + " is a choice parameter: sweep it with grid or zip");
    SampleRange range{name, 0.0, 0.0, Scale::Linear, spec.kind == ParamSpec::Kind::Integer};
    if (r.is_array()) {
      if (r.size() != 2) refuse(p, "expected [low, high], got " + std::to_string(r.size()) + " values");
      range.low = std::get<double>(value(spec, r[0], element(p, 0)));
      range.high = std::get<double>(value(spec, r[1], element(p, 1)));
    } else if (r.is_object()) {
      check_keys(r, p, {"low", "high", "scale"});
      for (const char* key : {"low", "high"}) {
        if (!r.contains(key)) refuse(child(p, key), "missing required key");
      }
      range.low = std::get<double>(value(spec, r["low"], child(p, "low")));
      range.high = std::get<double>(value(spec, r["high"], child(p, "high")));
      if (r.contains("scale")) {
        const Json& sc = r["scale"];
        if (!sc.is_string() || (sc != "linear" && sc != "log")) {
          refuse(child(p, "scale"), "expected \"linear\" or \"log\", got " + (sc.is_string() ? "'" + sc.get<std::string>() + "'" : type_name(sc)));
        }
        if (sc == "log") range.scale = Scale::Log;
      }
    } else {
      refuse(p, "expected [low, high] or {\"low\", \"high\", \"scale\"}, got " + type_name(r));
    }
    if (range.low >= range.high) {
      refuse(p, "low " + with_unit(range.low, spec.unit) + " is not below high " + with_unit(range.high, spec.unit));
    }
    if (range.scale == Scale::Log && range.low <= 0.0) {
      refuse(child(p, "scale"), "log scale needs low above 0, got low " + format_number(range.low));
    }
    out.push_back(range);
  }
  return out;
}

OneAtATimeBlock Parser::one_at_a_time(Study& study, const ScenarioSpec& s, const Json& j, const std::string& path) {
  require_object(j, path);
  check_keys(j, path, {"base", "vary"});
  if (!j.contains("vary")) refuse(child(path, "vary"), "missing required key");
  const Json& vary = require_object(j["vary"], child(path, "vary"));
  if (vary.empty()) refuse(child(path, "vary"), "nothing to vary: give at least one parameter");
  OneAtATimeBlock block;
  if (j.contains("base")) {
    const std::string bp = child(path, "base");
    block.base = parameters(s, j["base"], bp);
    for (const auto& [name, v] : block.base) {
      if (!vary.contains(name)) refuse(child(bp, name), name + " is not varied by this block; fix it in parameters");
    }
  }
  for (const auto& [name, entry] : vary.items()) {
    const std::string p = child(child(path, "vary"), name);
    const ParamSpec& spec = param(s, name, p);
    if (auto it = swept_by_.find(name); it != swept_by_.end()) refuse(p, name + " is already swept by " + it->second);
    if (block.base.count(name) == 0) {
      auto fixed = study.parameters.find(name);
      if (fixed == study.parameters.end()) {
        refuse(p, "no base value for " + name + ": set it in parameters or in " + child(path, "base"));
      }
      block.base[name] = fixed->second;
    }
    require_object(entry, p);
    check_keys(entry, p, {"step", "steps", "offsets", "values"});
    Axis axis{name, {}};
    const int forms = int(entry.contains("step")) + int(entry.contains("offsets")) + int(entry.contains("values"));
    if (forms != 1) refuse(p, "give exactly one of step (with steps), offsets or values");
    if (entry.contains("values")) {
      const Json& values = entry["values"];
      const std::string vp = child(p, "values");
      if (!values.is_array()) refuse(vp, "expected a list of values, got " + type_name(values));
      if (values.empty()) refuse(vp, "empty list of values");
      for (std::size_t i = 0; i < values.size(); ++i) {
        ParamValue v = value(spec, values[i], element(vp, i));
        if (v == block.base[name]) refuse(element(vp, i), "equals the base value; the base point is run anyway");
        axis.values.push_back(std::move(v));
      }
    } else {
      if (spec.kind == ParamSpec::Kind::Choice) refuse(p, name + " is a choice parameter: list its values");
      const double base = std::get<double>(block.base[name]);
      std::vector<double> offsets;
      if (entry.contains("step")) {
        if (!entry.contains("steps")) refuse(child(p, "steps"), "missing required key");
        const double step = number_in_unit(entry["step"], spec.unit, name, child(p, "step"));
        if (!(step > 0.0)) refuse(child(p, "step"), format_number(step) + " is not positive");
        const std::int64_t steps = integer(entry["steps"], child(p, "steps"), 1);
        if (steps > 1000) refuse(child(p, "steps"), std::to_string(steps) + " is above the maximum 1000");
        // Dakota's centred study: base - steps*step ... base - step, base + step ... base + steps*step.
        for (std::int64_t k = -steps; k <= steps; ++k) {
          if (k != 0) offsets.push_back(static_cast<double>(k) * step);
        }
      } else {
        if (entry.contains("steps")) refuse(child(p, "steps"), "steps belongs to step, not offsets");
        const Json& list = entry["offsets"];
        const std::string op = child(p, "offsets");
        if (!list.is_array()) refuse(op, "expected a list of offsets, got " + type_name(list));
        if (list.empty()) refuse(op, "empty list of offsets");
        for (std::size_t i = 0; i < list.size(); ++i) {
          const double d = number_in_unit(list[i], spec.unit, name, element(op, i));
          if (d == 0.0) refuse(element(op, i), "offset 0 is the base point, which is run anyway");
          offsets.push_back(d);
        }
      }
      for (const double d : offsets) {
        const double x = base + d;
        check_range(spec, x, p, " (base " + format_number(base) + (d < 0 ? " - " : " + ") + format_number(std::abs(d)) + ")");
        axis.values.emplace_back(std::in_place_index<0>, x);
      }
    }
    block.vary.push_back(std::move(axis));
  }
  for (const Axis& a : block.vary) swept_by_[a.name] = path;
  return block;
}

SweepBlock Parser::block(Study& study, const ScenarioSpec& s, std::string_view kind, const Json& j,
                         const std::string& path) {
  if (kind == "grid" || kind == "zip") {
    require_object(j, path);
    if (j.empty()) refuse(path, "empty " + std::string(kind) + ": give at least one parameter");
    std::vector<Axis> axes;
    for (const auto& [name, v] : j.items()) {
      const std::string p = child(path, name);
      param(s, name, p);
      claim(name, p);
      axes.push_back(axis(s, name, v, p));
      if (kind == "zip" && axes.back().values.size() != axes.front().values.size()) {
        refuse(p, std::to_string(axes.back().values.size()) + " values, but " + child(path, axes.front().name) +
                      " has " + std::to_string(axes.front().values.size()) + "; zip lists must have equal length");
      }
    }
    for (const Axis& a : axes) swept_by_[a.name] = path;
    if (kind == "grid") return GridBlock{std::move(axes)};
    return ZipBlock{std::move(axes)};
  }
  if (kind == "lhs" || kind == "sobol") {
    require_object(j, path);
    if (kind == "lhs") check_keys(j, path, {"samples", "seed", "ranges"});
    else check_keys(j, path, {"samples", "seed", "scramble", "ranges"});
    for (const char* key : {"samples", "ranges"}) {
      if (!j.contains(key)) refuse(child(path, key), "missing required key");
    }
    const auto samples = static_cast<std::size_t>(integer(j["samples"], child(path, "samples"), 1));
    const auto seed = j.contains("seed") ? static_cast<std::uint64_t>(integer(j["seed"], child(path, "seed"), 0)) : 0u;
    const std::string rp = child(path, "ranges");
    if (j["ranges"].is_object()) {
      for (const auto& [name, r] : j["ranges"].items()) {
        param(s, name, child(rp, name));
        claim(name, child(rp, name));
      }
    }
    std::vector<SampleRange> rs = ranges(s, j["ranges"], rp);
    for (const SampleRange& r : rs) swept_by_[r.name] = path;
    if (kind == "lhs") return LhsBlock{samples, seed, std::move(rs)};
    if (rs.size() > kSobolMaxDimensions) {
      refuse(rp, std::to_string(rs.size()) + " dimensions, more than the " + std::to_string(kSobolMaxDimensions) +
                     " this Sobol' sequence has direction numbers for");
    }
    bool scramble = false;
    if (j.contains("scramble")) {
      if (!j["scramble"].is_boolean()) refuse(child(path, "scramble"), "expected true or false, got " + type_name(j["scramble"]));
      scramble = j["scramble"].get<bool>();
    }
    return SobolBlock{samples, seed, scramble, std::move(rs)};
  }
  return one_at_a_time(study, s, j, path);
}

void Parser::sweep(Study& study, const ScenarioSpec& s, const Json& j) {
  auto add_blocks = [&](const Json& object, const std::string& path) {
    if (!object.is_object()) refuse(path, "expected a sweep block {\"grid\": ...}, got " + type_name(object));
    if (object.empty()) refuse(path, "empty sweep block: give one of " + join(kBlockKinds));
    check_keys(object, path, kBlockKinds);
    for (const auto& [kind, body] : object.items()) {
      study.sweep.push_back(block(study, s, kind, body, child(path, kind)));
    }
  };
  if (j.is_array()) {
    if (j.empty()) refuse("sweep", "empty sweep: give at least one block (" + join(kBlockKinds) + ")");
    for (std::size_t i = 0; i < j.size(); ++i) add_blocks(j[i], element("sweep", i));
  } else if (j.is_object()) {
    if (j.empty()) refuse("sweep", "empty sweep: give at least one block (" + join(kBlockKinds) + ")");
    add_blocks(j, "sweep");
  } else {
    refuse("sweep", "expected a sweep block or a list of them, got " + type_name(j));
  }
}

void Parser::repeat(Study& study, const ScenarioSpec& s, const Json& j) {
  const ParamSpec* seed = s.find_param("seed");
  if (seed == nullptr) refuse("repeat", "scenario " + s.name + " has no seed parameter to repeat with");
  if (auto it = swept_by_.find("seed"); it != swept_by_.end()) {
    refuse("repeat", "seed is already swept by " + it->second + "; repeat varies it");
  }
  if (j.is_object()) {
    check_keys(j, "repeat", {"seeds"});
    if (!j.contains("seeds")) refuse("repeat.seeds", "missing required key");
    const Json& list = j["seeds"];
    if (!list.is_array()) refuse("repeat.seeds", "expected a list of seeds, got " + type_name(list));
    if (list.empty()) refuse("repeat.seeds", "empty list of seeds");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = element("repeat.seeds", i);
      const std::int64_t n = integer(list[i], p, std::numeric_limits<std::int64_t>::min());
      check_range(*seed, static_cast<double>(n), p);
      if (std::find(study.repeat_seeds.begin(), study.repeat_seeds.end(), n) != study.repeat_seeds.end()) {
        refuse(p, "seed " + std::to_string(n) + " is listed twice");
      }
      study.repeat_seeds.push_back(n);
    }
    return;
  }
  const std::int64_t count = integer(j, "repeat", 1);
  if (static_cast<std::uint64_t>(count) > study.limits.max_points) {
    refuse("repeat", std::to_string(count) + " repeats, more than the limit " + std::to_string(study.limits.max_points) +
                         " of points (limits.max_points)");
  }
  // Consecutive seeds from the study's own seed, or the scenario's default.
  double first = seed->default_value;
  if (auto it = study.parameters.find("seed"); it != study.parameters.end()) first = std::get<double>(it->second);
  for (std::int64_t k = 0; k < count; ++k) {
    const double x = first + static_cast<double>(k);
    check_range(*seed, x, "repeat", " (seed " + format_number(first) + " + " + std::to_string(k) + ")");
    study.repeat_seeds.push_back(static_cast<std::int64_t>(x));
  }
}

// ---- calibrate --------------------------------------------------------------------------

Calibration Parser::calibrate(const Study& study, const ScenarioSpec& s, const Json& j) {
  const std::string path = "calibrate";
  require_object(j, path);
  check_keys(j, path, {"free", "targets", "experiments", "algorithm", "local_algorithm", "max_evaluations", "max_time",
                       "f_tolerance", "x_tolerance", "stop_value", "population", "seed", "starts", "noise",
                       "cheap_fidelity", "max_expensive_evaluations"});
  for (const char* key : {"free", "targets", "algorithm"}) {
    if (!j.contains(key)) refuse(child(path, key), "missing required key");
  }
  Calibration c;

  // free
  const std::string fp = child(path, "free");
  const Json& free = require_object(j["free"], fp);
  if (free.empty()) refuse(fp, "no free parameters: give at least one {name: {min, max, start}}");
  for (const auto& [name, entry] : free.items()) {
    const std::string p = child(fp, name);
    const ParamSpec& spec = param(s, name, p);
    if (spec.kind != ParamSpec::Kind::Real) {
      refuse(p, name + " is " + (spec.kind == ParamSpec::Kind::Integer ? "an integer" : "a choice") +
                    " parameter; only real parameters can be free");
    }
    if (study.parameters.count(name) != 0) refuse(p, name + " is also fixed in parameters; set it in one place");
    require_object(entry, p);
    check_keys(entry, p, {"min", "max", "start", "scale"});
    for (const char* key : {"min", "max"}) {
      if (!entry.contains(key)) refuse(child(p, key), "missing required key");
    }
    FreeParameter f{name, 0, 0, 0, Scale::Linear};
    f.min = std::get<double>(value(spec, entry["min"], child(p, "min")));
    f.max = std::get<double>(value(spec, entry["max"], child(p, "max")));
    if (f.min >= f.max) {
      refuse(p, "min " + with_unit(f.min, spec.unit) + " is not below max " + with_unit(f.max, spec.unit));
    }
    if (entry.contains("scale")) {
      const Json& sc = entry["scale"];
      if (!sc.is_string() || (sc != "linear" && sc != "log")) {
        refuse(child(p, "scale"), "expected \"linear\" or \"log\", got " + (sc.is_string() ? "'" + sc.get<std::string>() + "'" : type_name(sc)));
      }
      if (sc == "log") f.scale = Scale::Log;
    }
    if (f.scale == Scale::Log && f.min <= 0.0) {
      refuse(child(p, "scale"), "log scale needs min above 0, got min " + with_unit(f.min, spec.unit));
    }
    if (entry.contains("start")) {
      f.start = number_in_unit(entry["start"], spec.unit, name, child(p, "start"));
      if (f.start < f.min || f.start > f.max) {
        refuse(child(p, "start"), "start " + with_unit(f.start, spec.unit) + " is outside [" + format_number(f.min) +
                                      ", " + format_number(f.max) + "]");
      }
    } else {
      // The middle of the optimizer's scaled variable.
      f.start = f.scale == Scale::Log ? std::sqrt(f.min * f.max) : 0.5 * (f.min + f.max);
    }
    c.free.push_back(f);
  }

  // The experiment an object describes (a target's own, or a named one): its scenario and
  // preset (the study's by default) and its parameters over the study's, none of them free.
  struct ExperimentSource {
    const ScenarioSpec* spec = nullptr;
    std::optional<std::string> preset;
    ParamMap parameters;
  };
  auto experiment_source = [&](const Json& t, const std::string& p, const char* what) {
    ExperimentSource e;
    const ScenarioSpec& ts = t.contains("scenario") ? scenario(t["scenario"], child(p, "scenario")) : s;
    e.spec = &ts;
    if (t.contains("preset")) {
      const Json& pr = t["preset"];
      if (!pr.is_string()) refuse(child(p, "preset"), "expected a preset name (a string), got " + type_name(pr));
      e.preset = pr.get<std::string>();
      if (!ts.has_preset(*e.preset)) {
        refuse(child(p, "preset"), "scenario " + ts.name + " has no preset '" + *e.preset + "'" +
                                       suggestion(*e.preset, ts.presets) + "; its presets: " + join(ts.presets));
      }
    } else if (study.preset) {
      if (!ts.has_preset(*study.preset)) {
        refuse(p, "scenario " + ts.name + " has no preset '" + *study.preset + "' (the study's); set " +
                      child(p, "preset"));
      }
      e.preset = study.preset;
    }
    if (ts.name != s.name) {
      for (const auto& [name, v] : study.parameters) {
        if (ts.find_param(name) == nullptr) {
          refuse(child("parameters", name), "scenario " + ts.name + " of " + p + " has no parameter " + name +
                                                "; move it into the targets that need it");
        }
      }
      for (const FreeParameter& f : c.free) {
        if (ts.find_param(f.name) == nullptr) {
          refuse(child(fp, f.name), "scenario " + ts.name + " of " + p + " has no parameter " + f.name);
        }
      }
    }
    if (t.contains("parameters")) {
      e.parameters = parameters(ts, t["parameters"], child(p, "parameters"));
      for (const FreeParameter& f : c.free) {
        if (e.parameters.count(f.name) != 0) {
          refuse(child(child(p, "parameters"), f.name), f.name + " is free in " + fp + "; " + what + " cannot fix it");
        }
      }
    }
    return e;
  };

  // experiments (named, for "result@name")
  std::map<std::string, const ScenarioSpec*> experiment_specs;
  if (j.contains("experiments")) {
    const std::string ep = child(path, "experiments");
    const Json& experiments = require_object(j["experiments"], ep);
    if (experiments.empty()) refuse(ep, "no experiments: leave the key out, or name at least one");
    for (const auto& [name, entry] : experiments.items()) {
      const std::string p = child(ep, name);
      const bool word = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) != 0 || name[0] == '_') &&
                        std::all_of(name.begin(), name.end(), [](char ch) {
                          return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_';
                        });
      if (!word) refuse(p, "an experiment's name is a word of letters, digits and '_' (it is written result@" + name + ")");
      require_object(entry, p);
      check_keys(entry, p, {"scenario", "preset", "parameters", "note"});
      ExperimentSource e = experiment_source(entry, p, "an experiment");
      experiment_specs[name] = e.spec;
      c.experiments.push_back({name, e.spec->name, e.preset, std::move(e.parameters)});
    }
  }

  // targets
  const std::string tp = child(path, "targets");
  const Json& targets = j["targets"];
  if (!targets.is_array()) refuse(tp, "expected a list of targets, got " + type_name(targets));
  if (targets.empty()) refuse(tp, "no targets: give at least one {quantity, value, sigma}");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string p = element(tp, i);
    const Json& t = require_object(targets[i], p);
    check_keys(t, p, {"quantity", "value", "sigma", "weight", "scenario", "preset", "parameters", "note"});
    Target target;
    ExperimentSource own = experiment_source(t, p, "a target");
    const ScenarioSpec& ts = *own.spec;
    target.scenario = ts.name;
    target.preset = own.preset;
    target.parameters = std::move(own.parameters);
    if (!t.contains("quantity")) refuse(child(p, "quantity"), "missing required key");
    if (!t["quantity"].is_string()) {
      refuse(child(p, "quantity"), "expected a quantity name (a string), got " + type_name(t["quantity"]));
    }
    target.quantity = t["quantity"].get<std::string>();
    std::string why;
    auto expression = TargetExpression::parse(target.quantity, &why);
    if (!expression) refuse(child(p, "quantity"), "'" + target.quantity + "' " + why);
    target.expression = std::move(*expression);
    if (target.expression.refs().empty()) {
      refuse(child(p, "quantity"), "'" + target.quantity + "' reads no result: a target compares a simulated quantity "
                                   "with a measurement");
    }
    for (const ResultRef& ref : target.expression.refs()) {
      const ScenarioSpec* rs = &ts;
      if (!ref.experiment.empty()) {
        const auto it = experiment_specs.find(ref.experiment);
        if (it == experiment_specs.end()) {
          std::vector<std::string> names;
          for (const auto& [name, spec] : experiment_specs) names.push_back(name);
          refuse(child(p, "quantity"), ref.result + "@" + ref.experiment + ": no experiment '" + ref.experiment +
                                           "' in " + child(path, "experiments") +
                                           (names.empty() ? std::string(" (there is none)")
                                                          : suggestion(ref.experiment, names) + "; it has: " + join(names)));
        }
        rs = it->second;
      }
      const QuantitySpec* q = rs->find_result(ref.result);
      if (q == nullptr) {
        refuse(child(p, "quantity"), "scenario " + rs->name + " does not produce '" + ref.result + "'" +
                                         suggestion(ref.result, rs->result_names()) +
                                         "; it produces: " + join(rs->result_names()));
      }
      target.ref_units.push_back(q->unit);
    }
    auto unit = target.expression.unit(target.ref_units, &why);
    if (!unit) refuse(child(p, "quantity"), "'" + target.quantity + "': " + why);
    target.unit = *unit;
    // Values and sigmas: in the declared unit of a result (a unit string converts), else, for
    // an expression whose unit no result declares ("" or "N/(J m)"), bare numbers.
    const std::string what = target.expression.is_single_result() ? target.expression.refs()[0].result : target.quantity;
    auto measured = [&](const Json& v, const std::string& vp) { return number_in_unit(v, target.unit, what, vp); };
    if (!t.contains("value")) refuse(child(p, "value"), "missing required key");
    if (t.contains("sigma") && t.contains("weight")) refuse(p, "give sigma or weight, not both");
    const Json& value = t["value"];
    if (value.is_array()) {
      // Replicates, combined by the rule in study.h (and docs/study-format.md).
      const std::string vp = child(p, "value");
      if (value.empty()) refuse(vp, "no replicates: give at least one value");
      const Json* sigma = t.contains("sigma") ? &t["sigma"] : nullptr;
      if (sigma != nullptr && sigma->is_array() && sigma->size() != value.size()) {
        refuse(child(p, "sigma"), std::to_string(sigma->size()) + " sigmas for " + std::to_string(value.size()) +
                                      " replicate values: give one per value, or one for all");
      }
      for (std::size_t k = 0; k < value.size(); ++k) {
        Replicate r{measured(value[k], element(vp, k)), std::nullopt};
        if (sigma != nullptr) {
          const std::string sp = sigma->is_array() ? element(child(p, "sigma"), k) : child(p, "sigma");
          const double sk = measured(sigma->is_array() ? (*sigma)[k] : *sigma, sp);
          if (!(sk > 0.0)) refuse(sp, format_number(sk) + " is not positive");
          r.sigma = sk;
        }
        target.replicates.push_back(r);
      }
      const std::size_t n = target.replicates.size();
      double sum = 0, weights = 0, weighted = 0;
      for (const Replicate& r : target.replicates) {
        sum += r.value;
        if (r.sigma) weights += 1 / (*r.sigma * *r.sigma), weighted += r.value / (*r.sigma * *r.sigma);
      }
      const double mean = sum / static_cast<double>(n);
      double scatter2 = 0;  // S^2, the sample variance
      for (const Replicate& r : target.replicates) scatter2 += (r.value - mean) * (r.value - mean);
      scatter2 = n > 1 ? scatter2 / static_cast<double>(n - 1) : 0.0;
      if (sigma != nullptr) {
        target.value = weighted / weights;
        target.sigma = std::sqrt(1 / weights + scatter2);
      } else {
        target.value = mean;
        if (t.contains("weight")) {
          target.weight = positive_number(t["weight"], child(p, "weight"), "");
        } else if (n > 1 && scatter2 > 0) {
          target.sigma = std::sqrt(scatter2);
        } else {
          refuse(p, "give sigma (the measurement's standard deviation, in " +
                        (is_dimensionless(target.unit) ? std::string("1") : target.unit) +
                        ") or weight: the replicates' scatter cannot stand in for it (" +
                        (n > 1 ? "they are all equal" : "there is one") + ")");
        }
      }
    } else {
      target.value = measured(value, child(p, "value"));
      if (t.contains("sigma")) {
        const double sigma = measured(t["sigma"], child(p, "sigma"));
        if (!(sigma > 0.0)) refuse(child(p, "sigma"), format_number(sigma) + " is not positive");
        target.sigma = sigma;
      } else if (t.contains("weight")) {
        target.weight = positive_number(t["weight"], child(p, "weight"), "");
      } else {
        refuse(p, "give sigma (the measurement's standard deviation, in " +
                      (is_dimensionless(target.unit) ? std::string("1") : target.unit) + ") or weight");
      }
    }
    if (t.contains("note")) {
      if (!t["note"].is_string()) refuse(child(p, "note"), "expected a string, got " + type_name(t["note"]));
      target.note = t["note"].get<std::string>();
    }
    c.targets.push_back(std::move(target));
  }

  // algorithm
  const std::vector<std::string> names(nlopt_algorithm_names().begin(), nlopt_algorithm_names().end());
  auto algorithm = [&](const Json& a, const std::string& p) {
    if (!a.is_string()) refuse(p, "expected an NLopt algorithm name (a string), got " + type_name(a));
    std::string name = a.get<std::string>();
    if (name.starts_with("NLOPT_")) name = name.substr(6);
    if (!is_nlopt_algorithm(name)) refuse(p, "unknown NLopt algorithm '" + name + "'" + suggestion(name, names));
    if (nlopt_needs_gradient(name)) {
      refuse(p, name + " needs the objective's gradient, which a simulation does not give; use an LN_ or GN_ algorithm");
    }
    return name;
  };
  c.algorithm = algorithm(j["algorithm"], child(path, "algorithm"));
  if (j.contains("local_algorithm")) {
    const std::string lp = child(path, "local_algorithm");
    if (!nlopt_accepts_local(c.algorithm)) refuse(lp, c.algorithm + " takes no local algorithm");
    c.local_algorithm = algorithm(j["local_algorithm"], lp);
    if (!c.local_algorithm->starts_with("LN_")) {
      refuse(lp, *c.local_algorithm + " is not a local derivative-free algorithm (LN_...)");
    }
  } else if (nlopt_requires_local(c.algorithm)) {
    refuse(child(path, "local_algorithm"), c.algorithm + " needs a local algorithm, e.g. \"LN_BOBYQA\"");
  }

  // stopping criteria
  if (j.contains("max_evaluations")) {
    const std::int64_t n = integer(j["max_evaluations"], child(path, "max_evaluations"), 1);
    if (n > 1000000) refuse(child(path, "max_evaluations"), std::to_string(n) + " is above the maximum 1000000");
    c.max_evaluations = static_cast<int>(n);
  }
  if (j.contains("max_time")) c.max_time = positive_number(j["max_time"], child(path, "max_time"), "time");
  if (j.contains("f_tolerance")) c.f_tolerance = positive_number(j["f_tolerance"], child(path, "f_tolerance"), "");
  if (j.contains("x_tolerance")) c.x_tolerance = positive_number(j["x_tolerance"], child(path, "x_tolerance"), "");
  if (j.contains("stop_value")) {
    const Json& v = j["stop_value"];
    if (!v.is_number() || v.is_boolean()) refuse(child(path, "stop_value"), "expected a number, got " + type_name(v));
    c.stop_value = v.get<double>();
  }
  if (j.contains("population")) {
    const std::int64_t n = integer(j["population"], child(path, "population"), 1);
    if (n > 100000) refuse(child(path, "population"), std::to_string(n) + " is above the maximum 100000");
    c.population = static_cast<int>(n);
  }
  if (j.contains("seed")) c.seed = static_cast<std::uint64_t>(integer(j["seed"], child(path, "seed"), 0));
  if (j.contains("starts")) {
    const std::string sp = child(path, "starts");
    const std::int64_t n = integer(j["starts"], sp, 1);
    if (n > kMaxCalibrationStarts) {
      refuse(sp, std::to_string(n) + " is above the maximum " + std::to_string(kMaxCalibrationStarts));
    }
    if (n > 1 && !c.algorithm.starts_with("LN_")) {
      refuse(sp, std::to_string(n) + " starts need a local algorithm (LN_...): " + c.algorithm +
                     " searches the whole box itself, so several starts of it would only split its budget; "
                     "use starts 1 with it");
    }
    c.starts = static_cast<int>(n);
  }
  if (j.contains("noise")) {
    const std::string np = child(path, "noise");
    const Json& noise = require_object(j["noise"], np);
    check_keys(noise, np, {"replicates", "perturbation"});
    if (!noise.contains("replicates")) refuse(child(np, "replicates"), "missing required key");
    NoiseEstimate e;
    const std::int64_t n = integer(noise["replicates"], child(np, "replicates"), 2);
    if (n > kMaxNoiseReplicates) {
      refuse(child(np, "replicates"), std::to_string(n) + " is above the maximum " + std::to_string(kMaxNoiseReplicates));
    }
    e.replicates = static_cast<int>(n);
    if (noise.contains("perturbation")) {
      e.perturbation = positive_number(noise["perturbation"], child(np, "perturbation"), "");
      if (e.perturbation > 1e-3) {
        refuse(child(np, "perturbation"), format_number(e.perturbation) +
                                               " is above the maximum 0.001 (a share of each parameter's box: the "
                                               "replicates must sample the noise, not the trend)");
      }
    }
    c.noise = e;
  }
  cheap_fidelity(c, study, s, j);
  return c;
}

// calibrate.cheap_fidelity and calibrate.max_expensive_evaluations (multi-fidelity).
void Parser::cheap_fidelity(Calibration& c, const Study& study, const ScenarioSpec& s, const Json& j) const {
  const std::string path = "calibrate";
  const std::string mp = child(path, "max_expensive_evaluations");
  if (!j.contains("cheap_fidelity")) {
    if (j.contains("max_expensive_evaluations")) {
      refuse(mp, "only with cheap_fidelity: a calibration on one fidelity has max_evaluations as its budget");
    }
    return;
  }
  const std::string cp = child(path, "cheap_fidelity");
  const Json& entry = require_object(j["cheap_fidelity"], cp);
  check_keys(entry, cp, {"preset", "parameters", "note", "correction"});
  if (c.starts > 1) {
    refuse(child(path, "starts"), std::to_string(c.starts) +
                                      " starts: a multi-fidelity calibration runs one coarse search and one space "
                                      "mapping from its optimum; leave starts out (or 1) with cheap_fidelity");
  }
  // Every experiment the cheap fidelity changes: the study's scenario, each target's and
  // each named experiment's, with the preset each runs at today.
  struct Runs {
    const ScenarioSpec* spec;
    std::optional<std::string> preset;
    std::string where;
  };
  std::vector<Runs> runs{{&s, study.preset, "the study"}};
  for (std::size_t i = 0; i < c.targets.size(); ++i) {
    runs.push_back({catalog_.find(c.targets[i].scenario), c.targets[i].preset, element(child(path, "targets"), i)});
  }
  for (const NamedExperiment& e : c.experiments) {
    runs.push_back({catalog_.find(e.scenario), e.preset, child(child(path, "experiments"), e.name)});
  }
  CheapFidelity f;
  if (entry.contains("preset")) {
    const std::string pp = child(cp, "preset");
    const Json& pr = entry["preset"];
    if (!pr.is_string()) refuse(pp, "expected a preset name (a string), got " + type_name(pr));
    f.preset = pr.get<std::string>();
    for (const Runs& r : runs) {
      if (r.spec != nullptr && !r.spec->has_preset(*f.preset)) {
        refuse(pp, "scenario " + r.spec->name + " (of " + r.where + ") has no preset '" + *f.preset + "'" +
                       suggestion(*f.preset, r.spec->presets) + "; its presets: " + join(r.spec->presets));
      }
    }
  }
  if (entry.contains("parameters")) {
    const std::string pp = child(cp, "parameters");
    f.parameters = parameters(s, entry["parameters"], pp);
    for (const auto& [name, v] : entry["parameters"].items()) {
      const std::string p = child(pp, name);
      for (const FreeParameter& free : c.free) {
        if (free.name == name) {
          refuse(p, name + " is free in " + child(path, "free") +
                        "; the cheap fidelity cannot fix it (it changes how a run is resolved, not what is fitted)");
        }
      }
      for (const Runs& r : runs) {
        if (r.spec == nullptr || r.spec == &s) continue;
        const ParamSpec* spec = r.spec->find_param(name);
        if (spec == nullptr) refuse(p, "scenario " + r.spec->name + " (of " + r.where + ") has no parameter " + name);
        (void)value(*spec, v, p);  // in that scenario's range too
      }
    }
  }
  if (!f.preset && f.parameters.empty()) {
    refuse(cp, "give a preset or parameters: they are what makes the cheap model cheaper than the study's own");
  }
  if (f.parameters.empty()) {
    bool same = true;
    for (const Runs& r : runs) same = same && r.preset == f.preset;
    if (same) {
      refuse(child(cp, "preset"), "'" + *f.preset + "' is the preset every experiment runs at already: the cheap "
                                  "fidelity would be the expensive one; name a cheaper preset or coarser parameters");
    }
  }
  if (entry.contains("note")) {
    if (!entry["note"].is_string()) refuse(child(cp, "note"), "expected a string, got " + type_name(entry["note"]));
    f.note = entry["note"].get<std::string>();
  }
  if (entry.contains("correction")) {
    const std::string rp = child(cp, "correction");
    const Json& corr = entry["correction"];
    const std::string name = corr.is_string() ? corr.get<std::string>() : std::string();
    if (name == "space_mapping") f.correction = CheapFidelity::Correction::space_mapping;
    else if (name == "direct") f.correction = CheapFidelity::Correction::direct;
    else {
      refuse(rp, (corr.is_string() ? "'" + name + "' is no correction" : "expected a string, got " + type_name(corr)) +
                     "; one of: space_mapping (extraction on cheap runs after each expensive run), direct "
                     "(Gauss-Newton on the expensive runs with the cheap model's slopes)");
    }
  }
  if (j.contains("max_expensive_evaluations")) {
    const std::int64_t n = integer(j["max_expensive_evaluations"], mp, 1);
    if (n > kMaxExpensiveEvaluations) {
      refuse(mp, std::to_string(n) + " is above the maximum " + std::to_string(kMaxExpensiveEvaluations));
    }
    c.max_expensive_evaluations = static_cast<int>(n);
  }
  c.cheap_fidelity = std::move(f);
}

// ---- the whole study --------------------------------------------------------------------

const std::vector<std::string> kTopKeys{"$schema", "name", "description", "scenario", "preset", "parameters",
                                        "sweep", "repeat", "calibrate", "limits", "snapshots"};

Study Parser::parse(const Json& root) {
  if (!root.is_object()) refuse("", "a study is a JSON object, got " + type_name(root));
  check_keys(root, "", kTopKeys);
  Study study;
  study.file = file_;
  for (const char* key : {"name", "scenario"}) {
    if (!root.contains(key)) refuse(key, "missing required key");
  }
  const Json& name = root["name"];
  if (!name.is_string()) refuse("name", "expected a string, got " + type_name(name));
  study.name = name.get<std::string>();
  if (study.name.empty()) refuse("name", "empty name");
  for (const char c : study.name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    if (!ok) refuse("name", "'" + study.name + "' may hold only letters, digits, '-', '_' and '.'");
  }
  if (root.contains("description")) {
    if (!root["description"].is_string()) refuse("description", "expected a string, got " + type_name(root["description"]));
    study.description = root["description"].get<std::string>();
  }
  if (root.contains("$schema") && !root["$schema"].is_string()) {
    refuse("$schema", "expected a string, got " + type_name(root["$schema"]));
  }
  const ScenarioSpec& s = scenario(root["scenario"], "scenario");
  study.scenario = s.name;
  if (root.contains("preset")) {
    const Json& p = root["preset"];
    if (!p.is_string()) refuse("preset", "expected a preset name (a string), got " + type_name(p));
    const std::string preset = p.get<std::string>();
    if (!s.has_preset(preset)) {
      refuse("preset", "scenario " + s.name + " has no preset '" + preset + "'" + suggestion(preset, s.presets) +
                           "; its presets: " + join(s.presets));
    }
    study.preset = preset;
  }
  if (root.contains("limits")) {
    const Json& l = require_object(root["limits"], "limits");
    check_keys(l, "limits", {"max_points"});
    if (l.contains("max_points")) {
      study.limits.max_points = static_cast<std::size_t>(integer(l["max_points"], "limits.max_points", 1));
      if (study.limits.max_points > kMaxPointsCeiling) {
        refuse("limits.max_points", std::to_string(study.limits.max_points) + " is above the maximum " +
                                        std::to_string(kMaxPointsCeiling) +
                                        " (split the study: a service limit, not a study setting)");
      }
    }
    max_points_ = study.limits.max_points;
  }
  if (root.contains("parameters")) study.parameters = parameters(s, root["parameters"], "parameters");
  if (root.contains("snapshots")) {
    const Json& j = require_object(root["snapshots"], "snapshots");
    check_keys(j, "snapshots", {"every", "frames"});
    if (j.contains("every") == j.contains("frames")) {
      refuse("snapshots", "give exactly one of 'every' (steps between frames) and 'frames' (evenly spaced frames)");
    }
    if (j.contains("every")) {
      study.snapshots = "every=" + std::to_string(integer(j["every"], "snapshots.every", 1));
    } else {
      const std::int64_t frames = integer(j["frames"], "snapshots.frames", 2);
      if (frames > 100000) refuse("snapshots.frames", std::to_string(frames) + " is above the maximum 100000");
      study.snapshots = "frames=" + std::to_string(frames);
    }
  }

  if (root.contains("calibrate")) {
    if (root.contains("sweep")) refuse("calibrate", "a study has sweep or calibrate, not both");
    if (root.contains("repeat")) refuse("repeat", "a calibration does not repeat; give seeds in targets[].parameters");
    if (root.contains("snapshots")) {
      refuse("snapshots", "a calibration takes no snapshots; submit its best point as a sweep study with snapshots");
    }
    study.calibrate = calibrate(study, s, root["calibrate"]);
    return study;
  }
  if (root.contains("sweep")) sweep(study, s, root["sweep"]);
  if (root.contains("repeat")) repeat(study, s, root["repeat"]);
  const std::size_t n = count_points(study);
  if (n > study.limits.max_points) {
    const std::string n_text = n == SIZE_MAX ? "more than " + std::to_string(SIZE_MAX) : std::to_string(n);
    refuse(root.contains("sweep") ? "sweep" : "repeat",
           "expands to " + n_text + " points, more than the limit " + std::to_string(study.limits.max_points) +
               " (raise limits.max_points to allow it)");
  }
  study.point_count = n;
  return study;
}

// JSON lets a key appear twice and nlohmann keeps the last; a study file that does so is
// almost surely a mistake, so the parse callback tracks each object's keys and the path.
class DuplicateKeyFinder {
 public:
  std::optional<std::string> path;  // the first duplicated key's JSON path

  Json::parser_callback_t callback() {
    return [this](int /*depth*/, Json::parse_event_t event, Json& parsed) {
      switch (event) {
        case Json::parse_event_t::object_start: begin_element(); stack_.push_back(Frame{true, {}, {}, 0}); break;
        case Json::parse_event_t::array_start: begin_element(); stack_.push_back(Frame{false, {}, {}, 0}); break;
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end:
          if (!stack_.empty()) stack_.pop_back();
          break;
        case Json::parse_event_t::key: {
          Frame& top = stack_.back();
          top.key = parsed.get<std::string>();
          if (!top.keys.insert(top.key).second && !path) path = current_path();
          break;
        }
        case Json::parse_event_t::value: begin_element(); break;
      }
      return true;
    };
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;        // objects: the key being read
    std::size_t index;      // arrays: 1 + the index of the element being read
  };

  void begin_element() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }

  std::string current_path() const {
    std::string p;
    for (const Frame& f : stack_) p = f.object ? child(p, f.key) : element(p, f.index - 1);
    return p;
  }

  std::vector<Frame> stack_;
};

}  // namespace

Result<Study> parse_study(std::string_view text, std::string_view file, const Catalog& catalog) {
  const std::string file_name(file);
  Json root;
  DuplicateKeyFinder duplicates;
  try {
    root = Json::parse(text.begin(), text.end(), duplicates.callback());
  } catch (const nlohmann::json::exception& e) {
    // A syntax error, or a number beyond a double ("1e400", out_of_range.406): described by
    // a second reading that knows the position and the key.
    return json_failure(text, file_name, e.what());
  }
  if (duplicates.path) {
    return StudyError{file_name, *duplicates.path, "key given twice in one object (JSON would keep only the last)", 0, 0};
  }
  try {
    return Parser(file_name, catalog).parse(root);
  } catch (const Refusal& r) {
    return r.error;
  } catch (const nlohmann::json::exception& e) {
    // Not expected (every access is checked first); kept so that no exception escapes.
    return StudyError{file_name, "", std::string("internal JSON error: ") + e.what(), 0, 0};
  }
}

Result<std::string> read_study_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return StudyError{path, "", "cannot open the file for reading", 0, 0};
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxStudyFileBytes) {
    return StudyError{path, "",
                      std::to_string(size) + " bytes, larger than the " + std::to_string(kMaxStudyFileBytes) +
                          " bytes a study file may have",
                      0, 0};
  }
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) return StudyError{path, "", "cannot read the file", 0, 0};
  return content.str();
}

Result<Study> load_study(const std::string& path, const Catalog& catalog) {
  Result<std::string> text = read_study_file(path);
  if (!text) return text.error();
  return parse_study(*text, path, catalog);
}

}  // namespace demcal::studies
