#pragma once
// A calibration target's quantity as an expression of simulated results: a result name
// ("cutting_force"), a result of a named experiment ("cutting_force@thick"), numbers, + - * /,
// unary minus and parentheses. "passive_force / cutting_force" is Table 14.2's width-free
// F_p/F_c; "cutting_force@thick / cutting_force@thin" the rise of the force with depth.
//
// The expression is parsed once at submit into reverse Polish form (no tree, no allocation to
// evaluate), its unit derived from the results' declared units (sums need equal units; a
// product or quotient multiplies them), and evaluated per calibration evaluation on the
// experiments' results.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace demcal::studies {

// One result the expression reads: `result` of experiment `experiment` ("" = the target's own).
struct ResultRef {
  std::string result;
  std::string experiment;
  bool operator==(const ResultRef&) const = default;
};

class TargetExpression {
 public:
  enum class Op { kNumber, kRef, kNegate, kAdd, kSubtract, kMultiply, kDivide };
  struct Instruction {
    Op op = Op::kNumber;
    double number = 0.0;   // kNumber
    std::size_t ref = 0;   // kRef: index into refs()
  };

  // Parses `text`. On a syntax error returns nullopt and sets *error to a one-line reason
  // with the character position ("at 15: expected a result name or a number, got ')'").
  static std::optional<TargetExpression> parse(std::string_view text, std::string* error);

  // The distinct results read, in order of first appearance.
  [[nodiscard]] const std::vector<ResultRef>& refs() const noexcept { return refs_; }
  // True for a lone result name with no experiment: the plain target of before.
  [[nodiscard]] bool is_single_result() const noexcept;

  // The unit of the value from the refs' units (one per ref, as declared: "N/m", "J", "" ...).
  // Units are products of symbols with integer powers; "N/m" / "N/m" is "" (dimensionless).
  // nullopt and *error on a sum or difference of unequal units ("cutting_force + absorbed_energy:
  // N/m + J").
  [[nodiscard]] std::optional<std::string> unit(const std::vector<std::string>& ref_units, std::string* error) const;

  // The value from one value per ref. NaN when any is NaN or a division is by zero.
  [[nodiscard]] double evaluate(const std::vector<double>& ref_values) const;

 private:
  std::vector<Instruction> program_;
  std::vector<ResultRef> refs_;
};

// A unit string as symbol -> power ("N/m" -> {N: 1, m: -1}; "J/(kg K)" -> {J: 1, K: -1, kg: -1};
// "" and "1" -> {}), and back in a canonical spelling ("N/m", "J/(kg K)", "m^2/s").
using UnitPowers = std::map<std::string, int>;
std::optional<UnitPowers> parse_unit_powers(std::string_view unit);
std::string format_unit_powers(const UnitPowers& powers);

}  // namespace demcal::studies
