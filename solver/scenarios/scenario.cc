#include "solver/scenarios/scenario.h"

#include <cmath>
#include <optional>

namespace demcal::solver {
namespace {

ScenarioError refused(std::string name, std::string rule) {
  ScenarioError e;
  e.kind = ScenarioError::Kind::kRefusedParameters;
  e.parameters = {name};
  e.message = name + ": " + rule;
  return e;
}

const ParamSpec* find_spec(const std::vector<ParamSpec>& specs, const std::string& name) {
  for (const ParamSpec& s : specs) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

// Checks one value against its declaration; returns an empty string when it is acceptable.
std::string check_value(const ParamSpec& spec, const ParamValue& value) {
  if (spec.kind == ParamKind::kChoice) {
    const auto* text = std::get_if<std::string>(&value);
    if (text == nullptr) return "expects one of its choices by name, got a number";
    for (const std::string& c : spec.choices) {
      if (c == *text) return "";
    }
    std::string known;
    for (const std::string& c : spec.choices) known += (known.empty() ? "" : ", ") + c;
    return "'" + *text + "' is not one of " + known;
  }
  const auto* number = std::get_if<double>(&value);
  if (number == nullptr) return "expects a number, got text";
  if (!std::isfinite(*number)) return "must be a finite number";
  if (spec.kind == ParamKind::kInteger && std::floor(*number) != *number) {
    return num(*number) + " must be a whole number";
  }
  if (*number < spec.min) return num(*number) + " is below the minimum " + num(spec.min);
  if (*number > spec.max) return num(*number) + " is above the maximum " + num(spec.max);
  return "";
}

}  // namespace

Result<ParameterSet, ScenarioError> resolve_parameters(const Scenario& scenario, const std::string& preset,
                                                       const ParameterSet& given) {
  const std::vector<ParamSpec>& specs = scenario.parameters();
  ParameterSet resolved;
  for (const ParamSpec& s : specs) {
    if (s.kind == ParamKind::kChoice) {
      resolved[s.name] = s.choices.at(static_cast<std::size_t>(s.default_value));
    } else {
      resolved[s.name] = s.default_value;
    }
  }
  auto apply = [&](const ParameterSet& values, const std::string& origin) -> std::optional<ScenarioError> {
    for (const auto& [name, value] : values) {
      const ParamSpec* spec = find_spec(specs, name);
      if (spec == nullptr) return refused(name, "unknown parameter" + origin);
      if (std::string rule = check_value(*spec, value); !rule.empty()) return refused(name, rule + origin);
      resolved[name] = value;
    }
    return std::nullopt;
  };
  if (!preset.empty()) {
    const auto& presets = scenario.presets();
    const auto it = presets.find(preset);
    if (it == presets.end()) {
      std::string known;
      for (const auto& [name, values] : presets) known += (known.empty() ? "" : ", ") + name;
      return refused("preset", "unknown preset '" + preset + "' (known: " + known + ")");
    }
    if (auto error = apply(it->second, " (in preset '" + preset + "')")) return *error;
  }
  if (auto error = apply(given, "")) return *error;
  return resolved;
}

}  // namespace demcal::solver
