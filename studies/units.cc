#include "studies/units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

#include "studies/catalog.h"

namespace demcal::studies {
namespace {

// One unit: SI value = number * 10^exp10 * multiplier / divisor. The power of ten is applied
// to the decimal text and the divisor by a division, so each conversion rounds at most once
// where it can ("100 m/min" is 100/60 correctly rounded, not 100 * 0.01666...).
struct UnitRow {
  std::string_view symbol;
  int exp10;
  double multiplier;
  double divisor;
  std::string_view dimension;
};

// Angles stay in degrees (the unit every angle parameter declares), so "rad" converts to deg.
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

constexpr std::array kUnits{
    UnitRow{"m", 0, 1, 1, "length"},
    UnitRow{"cm", -2, 1, 1, "length"},
    UnitRow{"mm", -3, 1, 1, "length"},
    UnitRow{"um", -6, 1, 1, "length"},
    UnitRow{"µm", -6, 1, 1, "length"},
    UnitRow{"nm", -9, 1, 1, "length"},
    UnitRow{"deg", 0, 1, 1, "angle"},
    UnitRow{"°", 0, 1, 1, "angle"},
    UnitRow{"rad", 0, kDegPerRad, 1, "angle"},
    UnitRow{"Pa", 0, 1, 1, "pressure"},
    UnitRow{"kPa", 3, 1, 1, "pressure"},
    UnitRow{"MPa", 6, 1, 1, "pressure"},
    UnitRow{"GPa", 9, 1, 1, "pressure"},
    UnitRow{"N/m^2", 0, 1, 1, "pressure"},
    UnitRow{"N/mm^2", 6, 1, 1, "pressure"},
    UnitRow{"m/s", 0, 1, 1, "velocity"},
    UnitRow{"mm/s", -3, 1, 1, "velocity"},
    UnitRow{"m/min", 0, 1, 60, "velocity"},
    UnitRow{"mm/min", -3, 1, 60, "velocity"},
    UnitRow{"s", 0, 1, 1, "time"},
    UnitRow{"ms", -3, 1, 1, "time"},
    UnitRow{"us", -6, 1, 1, "time"},
    UnitRow{"µs", -6, 1, 1, "time"},
    UnitRow{"ns", -9, 1, 1, "time"},
    UnitRow{"min", 0, 60, 1, "time"},
    UnitRow{"h", 0, 3600, 1, "time"},
    UnitRow{"kg", 0, 1, 1, "mass"},
    UnitRow{"g", -3, 1, 1, "mass"},
    UnitRow{"kg/m^3", 0, 1, 1, "density"},
    UnitRow{"g/cm^3", 3, 1, 1, "density"},
    UnitRow{"J", 0, 1, 1, "energy"},
    UnitRow{"mJ", -3, 1, 1, "energy"},
    UnitRow{"kJ", 3, 1, 1, "energy"},
    UnitRow{"N", 0, 1, 1, "force"},
    UnitRow{"kN", 3, 1, 1, "force"},
    UnitRow{"N/m", 0, 1, 1, "force per length"},
    UnitRow{"N/mm", 3, 1, 1, "force per length"},
    UnitRow{"K", 0, 1, 1, "temperature difference"},
    UnitRow{"W/(m K)", 0, 1, 1, "thermal conductivity"},
    UnitRow{"W/m/K", 0, 1, 1, "thermal conductivity"},
    UnitRow{"J/(kg K)", 0, 1, 1, "specific heat capacity"},
    UnitRow{"J/kg/K", 0, 1, 1, "specific heat capacity"},
    UnitRow{"kJ/(kg K)", 3, 1, 1, "specific heat capacity"},
    UnitRow{"kJ/kg/K", 3, 1, 1, "specific heat capacity"},
    UnitRow{"1/s", 0, 1, 1, "inverse time"},  // strain rates and frequencies alike
    UnitRow{"Hz", 0, 1, 1, "inverse time"},
    UnitRow{"%", -2, 1, 1, "ratio"},
    UnitRow{"N m/rad", 0, 1, 1, "rotational stiffness"},
    UnitRow{"N m s/rad", 0, 1, 1, "rotational damping"},
    UnitRow{"kg m^2", 0, 1, 1, "moment of inertia"},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

const UnitRow* find_row(std::string_view symbol) {
  for (const UnitRow& row : kUnits) {
    if (row.symbol == symbol) return &row;
  }
  return nullptr;
}

// The decimal text `number` (as from_chars read it) times 10^exp10, read again as one
// correctly rounded double: "0.2" and -3 read "0.2e-3".
bool shift_decimal(std::string_view number, int exp10, double* out) {
  std::string_view mantissa = number;
  long long exponent = 0;
  const std::size_t e = number.find_first_of("eE");
  if (e != std::string_view::npos) {
    mantissa = number.substr(0, e);
    std::string_view digits = number.substr(e + 1);
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), exponent);
    if (ec != std::errc() || p != digits.data() + digits.size()) return false;
  }
  const std::string text = std::string(mantissa) + "e" + std::to_string(exponent + exp10);
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return ec == std::errc() && p == text.data() + text.size();
}

// `text` as a message may quote it: control bytes escaped (a newline would break the one-line
// reason; found by fuzz/units_fuzzer) and at most 64 bytes.
std::string shown(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i == 64) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += text[i];
    }
  }
  return out;
}

// What follows "unknown unit 'X' in 'T'": the likeliest meant symbol among those of the
// dimension the value is for (all symbols when it is not known), or those symbols listed
// ("length units: m, cm, mm, um, µm, nm").
// Units are short, so the distance of a typo is 1 to several symbols at once ("mn": m, mm,
// nm); the one of the typo's own length wins (a slip of a finger, not a dropped prefix),
// then the earlier in the table, the more common spelling.
std::string unknown_unit_hint(std::string_view unit, std::string_view dimension) {
  const std::size_t limit = std::max<std::size_t>(2, unit.size() / 3);
  const UnitRow* best = nullptr;
  std::size_t best_distance = 0;
  std::size_t best_length_gap = 0;
  std::string listed;
  for (const UnitRow& row : kUnits) {
    if (!dimension.empty() && row.dimension != dimension) continue;
    if (!listed.empty()) listed += ", ";
    listed += row.symbol;
    const std::size_t d = edit_distance(unit, row.symbol);
    const std::size_t gap =
        unit.size() > row.symbol.size() ? unit.size() - row.symbol.size() : row.symbol.size() - unit.size();
    if (d <= limit && (best == nullptr || d < best_distance || (d == best_distance && gap < best_length_gap))) {
      best = &row;
      best_distance = d;
      best_length_gap = gap;
    }
  }
  if (best != nullptr) return "did you mean '" + std::string(best->symbol) + "'?";
  if (listed.empty() || dimension.empty()) {
    // No symbol of that dimension (a parameter in a unit without conversions): all of them.
    if (!dimension.empty()) return unknown_unit_hint(unit, "");
    return "known: " + listed;
  }
  return std::string(dimension) + " units: " + listed;
}

}  // namespace

std::optional<UnitValue> parse_unit_value(std::string_view text, std::string* error,
                                          std::string_view expected_dimension) {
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
  if (ec == std::errc::result_out_of_range) {
    return fail("'" + shown(text) + "' is out of the range of a double");
  }
  if (ec != std::errc() || ptr == begin) {
    return fail("'" + shown(text) + "' does not start with a number");
  }
  if (!std::isfinite(number)) return fail("'" + shown(text) + "' is not a finite number");
  const std::string_view unit = trim(std::string_view(ptr, static_cast<std::size_t>(end - ptr)));
  if (unit.empty()) return UnitValue{number, ""};
  const UnitRow* row = find_row(unit);
  if (row == nullptr) {
    return fail("unknown unit '" + shown(unit) + "' in '" + shown(text) + "' (" +
                unknown_unit_hint(unit, expected_dimension) + ")");
  }
  double value = number;
  if (row->exp10 != 0) {
    const std::string_view digits(begin, static_cast<std::size_t>(ptr - begin));
    if (!shift_decimal(digits, row->exp10, &value) || !std::isfinite(value)) {
      return fail("'" + shown(text) + "' is out of the range of a double");
    }
  }
  if (row->multiplier != 1.0) value *= row->multiplier;
  if (row->divisor != 1.0) value /= row->divisor;
  // "1e308 h" is finite as written but not in seconds (found by fuzz/units_fuzzer).
  if (!std::isfinite(value)) return fail("'" + shown(text) + "' is out of the range of a double in SI units");
  return UnitValue{value, std::string(row->dimension)};
}

std::optional<UnitInfo> find_unit(std::string_view symbol) {
  if (symbol.empty() || symbol == "1") return UnitInfo{"", 1.0};
  const UnitRow* row = find_row(symbol);
  if (row == nullptr) return std::nullopt;
  return UnitInfo{std::string(row->dimension), std::pow(10.0, row->exp10) * row->multiplier / row->divisor};
}

std::vector<std::string> known_unit_symbols() {
  std::vector<std::string> symbols;
  for (const UnitRow& row : kUnits) symbols.emplace_back(row.symbol);
  return symbols;
}

}  // namespace demcal::studies
