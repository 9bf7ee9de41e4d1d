#pragma once
// Numbers with units in study files: "0.2 mm", "8 deg", "53.1 GPa", "100 m/min".
// Everything is converted to SI (angles stay in degrees, the unit parameters declare).
#include <optional>
#include <string>
#include <string_view>

namespace demcal::studies {

struct UnitValue {
  double value = 0.0;  // in SI units (angles in degrees)
  std::string dimension;  // "length", "angle", "pressure", "velocity", ... ("" for a bare number)
};

// Parses "<number> [unit]". Returns nullopt and sets *error (if given) to a one-line reason
// for text that is not a finite number followed by a known unit.
std::optional<UnitValue> parse_unit_value(std::string_view text, std::string* error = nullptr);

}  // namespace demcal::studies
