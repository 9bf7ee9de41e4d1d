#pragma once
// Numbers with units in study files: "0.2 mm", "8 deg", "53.1 GPa", "100 m/min".
// Everything is converted to SI (angles stay in degrees, the unit parameters declare).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace demcal::studies {

struct UnitValue {
  double value = 0.0;  // in SI units (angles in degrees)
  std::string dimension;  // "length", "angle", "pressure", "velocity", ... ("" for a bare number)
};

// Parses "<number> [unit]". Returns nullopt and sets *error (if given) to a one-line reason
// for text that is not a finite number followed by a known unit.
// Powers of ten are applied to the decimal text ("0.2 mm" reads as 0.2e-3), so a value
// written with a prefix is the same double as the same value written in SI.
// `expected_dimension` (the dimension of what the value is for, "" when not known) only
// shapes the message for an unknown unit: the nearest symbol of that dimension is suggested
// ("unknown unit 'mn' in '0.2 mn' (did you mean 'mm'?)"), else that dimension's symbols are
// listed; without a dimension the nearest of all symbols, else all of them.
std::optional<UnitValue> parse_unit_value(std::string_view text, std::string* error = nullptr,
                                          std::string_view expected_dimension = "");

struct UnitInfo {
  std::string dimension;  // as UnitValue::dimension; "" for "1" and "" (dimensionless)
  double factor = 1.0;    // SI value of one of this unit
};

// The dimension and SI factor of a unit symbol as parse_unit_value knows it ("GPa": pressure,
// 1e9); nullopt for an unknown symbol. "" and "1" mean dimensionless.
std::optional<UnitInfo> find_unit(std::string_view symbol);

// Every known symbol, in table order (for messages and docs).
std::vector<std::string> known_unit_symbols();

}  // namespace demcal::studies
