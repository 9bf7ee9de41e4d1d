#pragma once
// One unit of work of a study, its canonical JSON form and the hash the result cache keys on.
//
// A Point holds what the study sets (parameters + swept values) and the preset's name, not
// the scenario defaults nor the preset's values: presets belong to the scenario, so runner/
// resolves defaults < preset < point.parameters when it runs the point. For the cache the
// runner should hash the fully resolved map (canonical_config + config_hash on it), so that
// the same run reached by different studies, or with and without a preset, hashes the same.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "studies/param_value.h"

namespace demcal::studies {

struct Point {
  std::size_t index = 0;  // 0-based position in its study's expansion
  std::string scenario;
  std::optional<std::string> preset;
  ParamMap parameters;
};

// Shortest text that reads back to exactly `x` (std::to_chars), -0 written as 0;
// whichever of fixed and scientific is shorter: 0.08 -> "0.08", 5.31e10 -> "5.31e+10",
// 2e-4 -> "2e-04", 1500 -> "1500", 3.0 -> "3".
// Precondition: x is finite (the parser refuses anything else).
std::string format_number(double x);

// {"a":1,"b":"fcc"}: sorted keys, no spaces, format_number numbers, JSON-escaped strings.
std::string canonical_json(const ParamMap& parameters);

// {"parameters":{...},"preset":"quick","scenario":"charpy"} ("preset" left out when absent).
// The index is not part of it: the same point in two studies has the same canonical form.
std::string canonical_json(const Point& point);

// The same form for any scenario / preset / parameter map (e.g. the runner's resolved one).
std::string canonical_config(std::string_view scenario, const std::optional<std::string>& preset,
                             const ParamMap& parameters);

// SHA-256 (FIPS 180-4) of `canonical + "\n" + version`, as 64 lowercase hex digits.
// `version` is the caller's solver/scenario version string, so a new solver misses the cache.
std::string config_hash(std::string_view canonical, std::string_view version);
std::string config_hash(const Point& point, std::string_view version);  // of canonical_json(point)

// SHA-256 of arbitrary bytes, 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace demcal::studies
