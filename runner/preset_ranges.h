#pragma once
// The ranges a preset implies (issue 21): a parameter declared over [min, max] may run only over
// part of it under a preset, because the preset fixes other parameters (the quick Charpy bar's
// 2 mm notch admits spheres up to 1 mm). Found from the scenario's own check() (the refusals a
// run makes before its first step), so `scenarios --describe` says what submit will accept.
#include <string>
#include <vector>

#include "solver/scenarios/scenario.h"

namespace demcal::runner {

struct ImpliedRange {
  std::string parameter;
  double low = 0, high = 0;  // check() passes on [low, high] (to 1e-9 of the range), with every
                             // other parameter at the preset's value
};

// For each real parameter whose range under `preset` ("" for the defaults) is narrower than its
// declaration: the interval around the preset's value where check() passes (64 samples towards
// each declared end, geometric where the range spans decades, then bisection at the first
// refused sample). A refused stretch narrower than a sample's step can be missed.
[[nodiscard]] std::vector<ImpliedRange> implied_ranges(const solver::Scenario& scenario, const std::string& preset);

}  // namespace demcal::runner
