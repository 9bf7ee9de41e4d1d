#pragma once
// A scenario's declaration of one parameter: the single source for the study validator,
// `demcal scenarios --describe NAME` and the docs (issue 4's contract).
#include <string>
#include <variant>
#include <vector>

namespace demcal::solver {

enum class ParamKind { kReal, kInteger, kChoice };

struct ParamSpec {
  std::string name;     // flat, shared across scenarios where it means the same: "rod_modulus"
  std::string unit;     // SI symbol, angles in "deg"; "" for dimensionless, "1/s" for a rate
  ParamKind kind = ParamKind::kReal;
  double default_value = 0.0;  // for kChoice: index into choices
  double min = 0.0;            // allowed range, inclusive (ignored for kChoice)
  double max = 0.0;
  std::vector<std::string> choices;  // for kChoice, e.g. {"fcc", "inflated"}
  std::string meaning;               // one line: what it is and where it acts
};

// A parameter's value as a scenario receives it: a number in SI (angles in degrees), or a
// choice by name ("fcc").
using ParamValue = std::variant<double, std::string>;

}  // namespace demcal::solver
