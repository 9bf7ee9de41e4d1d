#include "studies/units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

namespace demcal::studies {
namespace {

struct UnitRow {
  std::string_view symbol;
  double factor;  // SI value of one of this unit
  std::string_view dimension;
};

// Angles stay in degrees (the unit every angle parameter declares), so "rad" converts to deg.
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

constexpr std::array kUnits{
    UnitRow{"m", 1.0, "length"},          UnitRow{"cm", 1e-2, "length"},
    UnitRow{"mm", 1e-3, "length"},        UnitRow{"um", 1e-6, "length"},
    UnitRow{"µm", 1e-6, "length"},        UnitRow{"nm", 1e-9, "length"},
    UnitRow{"deg", 1.0, "angle"},         UnitRow{"°", 1.0, "angle"},
    UnitRow{"rad", kDegPerRad, "angle"},  UnitRow{"Pa", 1.0, "pressure"},
    UnitRow{"kPa", 1e3, "pressure"},      UnitRow{"MPa", 1e6, "pressure"},
    UnitRow{"GPa", 1e9, "pressure"},      UnitRow{"N/m^2", 1.0, "pressure"},
    UnitRow{"N/mm^2", 1e6, "pressure"},   UnitRow{"m/s", 1.0, "velocity"},
    UnitRow{"mm/s", 1e-3, "velocity"},    UnitRow{"m/min", 1.0 / 60.0, "velocity"},
    UnitRow{"mm/min", 1e-3 / 60.0, "velocity"}, UnitRow{"s", 1.0, "time"},
    UnitRow{"ms", 1e-3, "time"},          UnitRow{"us", 1e-6, "time"},
    UnitRow{"µs", 1e-6, "time"},          UnitRow{"ns", 1e-9, "time"},
    UnitRow{"min", 60.0, "time"},         UnitRow{"h", 3600.0, "time"},
    UnitRow{"kg", 1.0, "mass"},           UnitRow{"g", 1e-3, "mass"},
    UnitRow{"kg/m^3", 1.0, "density"},    UnitRow{"g/cm^3", 1e3, "density"},
    UnitRow{"J", 1.0, "energy"},          UnitRow{"mJ", 1e-3, "energy"},
    UnitRow{"kJ", 1e3, "energy"},         UnitRow{"N", 1.0, "force"},
    UnitRow{"kN", 1e3, "force"},          UnitRow{"N/m", 1.0, "force per length"},
    UnitRow{"N/mm", 1e3, "force per length"}, UnitRow{"K", 1.0, "temperature difference"},
    UnitRow{"W/(m K)", 1.0, "thermal conductivity"}, UnitRow{"W/m/K", 1.0, "thermal conductivity"},
    UnitRow{"J/(kg K)", 1.0, "specific heat capacity"}, UnitRow{"J/kg/K", 1.0, "specific heat capacity"},
    UnitRow{"1/s", 1.0, "strain rate"},   UnitRow{"Hz", 1.0, "frequency"},
    UnitRow{"%", 1e-2, "ratio"},          UnitRow{"N m/rad", 1.0, "rotational stiffness"},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::optional<UnitValue> parse_unit_value(std::string_view text, std::string* error) {
  auto fail = [&](std::string why) -> std::optional<UnitValue> {
    if (error != nullptr) *error = std::move(why);
    return std::nullopt;
  };
  const std::string_view s = trim(text);
  if (s.empty()) return fail("empty string, expected a number with an optional unit");
  double number = 0.0;
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (*begin == '+') ++begin;  // from_chars refuses a leading '+', people write it
  const auto [ptr, ec] = std::from_chars(begin, end, number);
  if (ec != std::errc() || ptr == begin) {
    return fail("'" + std::string(text) + "' does not start with a number");
  }
  if (!std::isfinite(number)) return fail("'" + std::string(text) + "' is not a finite number");
  const std::string_view unit = trim(std::string_view(ptr, static_cast<std::size_t>(end - ptr)));
  if (unit.empty()) return UnitValue{number, ""};
  for (const UnitRow& row : kUnits) {
    if (row.symbol == unit) return UnitValue{number * row.factor, std::string(row.dimension)};
  }
  std::string known;
  for (const UnitRow& row : kUnits) {
    if (!known.empty()) known += ", ";
    known += row.symbol;
  }
  return fail("unknown unit '" + std::string(unit) + "' in '" + std::string(text) + "' (known: " + known + ")");
}

}  // namespace demcal::studies
