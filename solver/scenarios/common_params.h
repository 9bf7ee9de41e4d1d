#pragma once
// The flat parameter names shared by the scenarios (issue 4): one declaration per name, with
// its SI unit (angles in degrees), default, allowed range and one-line meaning. A scenario
// picks the ones that apply and may give a name its own default (the Charpy specimen's
// rod_modulus is not the cutting workpiece's), never its own unit, range or meaning, so a name
// means the same thing in every scenario. Units are symbols the study parser knows.
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "solver/scenarios/param_spec.h"
#include "solver/scenarios/scenario.h"

namespace demcal::solver {

// Every shared declaration, in the order `demcal scenarios --describe` lists them.
[[nodiscard]] const std::vector<ParamSpec>& shared_parameters();

// One row of a scenario's parameter list: a shared name, optionally with the scenario's own
// default (for a choice, the index into its choices).
struct ParamPick {
  std::string_view name;
  bool has_default = false;
  double default_value = 0.0;
  // Implicit, so that a list reads {"seed", {"rod_damping", 0.1}, ...}.
  ParamPick(const char* n) : name(n) {}  // NOLINT(google-explicit-constructor)
  ParamPick(const char* n, double d) : name(n), has_default(true), default_value(d) {}
};

// The declarations for the picked names, in the given order. A name that is not shared is a
// programming error of the scenario; it comes back as a spec whose meaning says so, which the
// registry's conformance test catches (scenario_conformance_test.cc).
[[nodiscard]] std::vector<ParamSpec> pick_parameters(std::initializer_list<ParamPick> picks);

// Read access to a resolved parameter set (resolve_parameters guarantees every declared name
// is present with the right type). A missing name reads as NaN / "", which the scenario's
// own checks then refuse, so nothing here throws.
class ParamValues {
 public:
  explicit ParamValues(const ParameterSet& values) : values_(values) {}
  [[nodiscard]] double real(const std::string& name) const;
  [[nodiscard]] long long integer(const std::string& name) const;
  [[nodiscard]] std::string choice(const std::string& name) const;

 private:
  const ParameterSet& values_;
};

}  // namespace demcal::solver
