#pragma once
// What studies/ knows about scenarios: their names, parameters, result quantities and
// presets, as plain data. runner/ fills a Catalog from the solver's scenario registry
// (studies/ may not link solver/), and the study validator checks every name, unit and range
// against it, suggesting the nearest known name for a misspelt one.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace demcal::studies {

// One parameter a scenario declares (issue 4): the validator, `demcal scenarios --describe`
// and docs all read this one declaration.
struct ParamSpec {
  enum class Kind { Real, Integer, Choice };

  std::string name;     // flat and shared across scenarios: "rod_modulus", "rake_angle", ...
  std::string unit;     // SI symbol the solver expects: "Pa", "m", "deg" (angles in degrees),
                        // "m/s", "kg", "kg/m^3", "1/s", "J/(kg K)", "W/(m K)", "s"; "1" or ""
                        // for a dimensionless number. Must be a symbol units.h knows.
  std::string meaning;  // one line
  double default_value = 0.0;  // Real/Integer: in `unit`
  double min = -std::numeric_limits<double>::infinity();  // inclusive, in `unit`
  double max = std::numeric_limits<double>::infinity();   // inclusive, in `unit`
  Kind kind = Kind::Real;
  std::vector<std::string> choices;  // Kind::Choice only, e.g. {"fcc", "inflated"} for packing
  std::string default_choice;        // Kind::Choice only
};

// A scalar result a scenario produces ("absorbed_energy" in "J").
struct QuantitySpec {
  std::string name;
  std::string unit;  // a symbol units.h knows, or "1" / "" for dimensionless
  std::string meaning;
};

struct ScenarioSpec {
  std::string name;  // registry key: "charpy"
  std::string description;
  std::vector<ParamSpec> params;
  std::vector<QuantitySpec> results;
  std::vector<std::string> presets;  // "quick", "paper"

  [[nodiscard]] const ParamSpec* find_param(std::string_view param) const;     // nullptr if none
  [[nodiscard]] const QuantitySpec* find_result(std::string_view quantity) const;
  [[nodiscard]] bool has_preset(std::string_view preset) const;
  [[nodiscard]] std::vector<std::string> param_names() const;   // declaration order
  [[nodiscard]] std::vector<std::string> result_names() const;
};

class Catalog {
 public:
  // A second spec with the same name replaces the first.
  void add(ScenarioSpec spec);
  [[nodiscard]] const ScenarioSpec* find(std::string_view scenario) const;  // nullptr if none
  [[nodiscard]] const std::vector<ScenarioSpec>& scenarios() const { return scenarios_; }
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::vector<ScenarioSpec> scenarios_;
};

// Levenshtein distance (insert, delete, substitute: cost 1 each), on bytes.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The known name closest to `wanted` by edit_distance, if it is close enough to be a likely
// misspelling: distance <= max(2, wanted.size() / 3). Ties go to the earlier name in `known`.
std::optional<std::string> nearest_name(std::string_view wanted, const std::vector<std::string>& known);

}  // namespace demcal::studies
