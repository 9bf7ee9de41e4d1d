// demcal scenarios [--describe NAME] [--format table|json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"
#include "runner/preset_ranges.h"
#include "solver/scenarios/scenario_registry.h"

namespace demcal::runner {
namespace {

struct ScenariosOptions {
  std::string describe, format;
};

std::string kind_name(solver::ParamKind k) {
  switch (k) {
    case solver::ParamKind::kReal: return "real";
    case solver::ParamKind::kInteger: return "integer";
    case solver::ParamKind::kChoice: return "choice";
  }
  return "?";
}

int run_scenarios(const ScenariosOptions& o) {
  const auto& registry = solver::ScenarioRegistry::builtin();
  if (o.describe.empty()) {
    Table table{{"scenario", "version", "description"}, {}, {}};
    for (const auto& e : registry.entries()) table.rows.push_back({e.name, e.version, e.description});
    print_table(std::cout, table, o.format);
    return kExitOk;
  }
  const solver::ScenarioEntry* entry = registry.find(o.describe);
  if (entry == nullptr) {
    std::string known;
    for (const auto& e : registry.entries()) known += (known.empty() ? "" : ", ") + e.name;
    std::cerr << "demcal: unknown scenario '" << o.describe << "' (known: " << (known.empty() ? "none" : known)
              << ")\n";
    return kExitUsage;
  }
  const auto scenario = entry->factory();
  Table params{{"parameter", "unit", "kind", "default", "min", "max", "meaning"}, {}, {}};
  for (const auto& p : scenario->parameters()) {
    if (p.kind == solver::ParamKind::kChoice) {
      std::string choices;
      for (const auto& c : p.choices) choices += (choices.empty() ? "" : "|") + c;
      params.rows.push_back({p.name, p.unit, "choice " + choices,
                             p.choices.at(static_cast<std::size_t>(p.default_value)), Cell{}, Cell{}, p.meaning});
    } else {
      params.rows.push_back({p.name, p.unit, kind_name(p.kind), p.default_value, p.min, p.max, p.meaning});
    }
  }
  if (o.format == "json") {
    nlohmann::json j;
    j["scenario"] = entry->name;
    j["description"] = entry->description;
    j["version"] = entry->version;
    j["parameters"] = nlohmann::json::array();
    for (const auto& p : scenario->parameters()) {
      nlohmann::json q{{"name", p.name}, {"unit", p.unit}, {"kind", kind_name(p.kind)}, {"meaning", p.meaning}};
      if (p.kind == solver::ParamKind::kChoice) {
        q["choices"] = p.choices;
        q["default"] = p.choices.at(static_cast<std::size_t>(p.default_value));
      } else {
        q["default"] = p.default_value, q["min"] = p.min, q["max"] = p.max;
      }
      j["parameters"].push_back(q);
    }
    j["results"] = nlohmann::json::object();
    for (const auto& [name, unit] : scenario->results()) j["results"][name] = unit;
    j["presets"] = nlohmann::json::object();
    for (const auto& [name, values] : scenario->presets()) {
      nlohmann::json v = nlohmann::json::object();
      for (const auto& [k, value] : values) {
        std::visit([&](const auto& x) { v[k] = x; }, value);
      }
      j["presets"][name] = v;
      nlohmann::json implied = nlohmann::json::object();
      for (const ImpliedRange& r : implied_ranges(*scenario, name)) implied[r.parameter] = {r.low, r.high};
      j["preset_ranges"][name] = implied;
    }
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << entry->name << " (version " << entry->version << "): " << entry->description << "\n\n";
  print_table(std::cout, params, "table");
  std::cout << "\nresults:";
  for (const auto& [name, unit] : scenario->results()) std::cout << " " << name << (unit.empty() ? "" : " [" + unit + "]");
  // Each preset with the values it sets (the defaults above fill the rest), so that a user
  // sees what "quick" means before running it: the Charpy presets' bond model, for one.
  std::cout << "\npresets (values they set over the defaults):\n";
  for (const auto& [name, values] : scenario->presets()) {
    std::cout << "  " << name << ":";
    const char* separator = " ";
    for (const auto& [k, value] : values) {
      const auto* number = std::get_if<double>(&value);
      std::cout << separator << k << " = " << (number ? number_text(*number, Digits::shown) : std::get<std::string>(value));
      separator = ", ";
    }
    std::cout << "\n";
    // What submit will accept around it (preset_ranges.h): narrower than the table above.
    const auto implied = implied_ranges(*scenario, name);
    if (!implied.empty()) {
      std::cout << "    accepts:";
      separator = " ";
      for (const ImpliedRange& r : implied) {
        std::cout << separator << r.parameter << " in [" << number_text(r.low, Digits::shown) << ", "
                  << number_text(r.high, Digits::shown) << "]";
        separator = ", ";
      }
      std::cout << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

void add_scenarios_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<ScenariosOptions>();
  sub.add_option("--describe", o->describe, "one scenario's parameters, results and presets");
  add_format_option(sub, &o->format, {"table", "json"});
  sub.footer("Example:\n  demcal scenarios\n  demcal scenarios --describe charpy");
  sub.callback([o, &result] { result.exit_status = run_scenarios(*o); });
}

}  // namespace demcal::runner
