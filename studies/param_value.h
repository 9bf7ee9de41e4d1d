#pragma once
// A parameter's value as studies/ holds it: a number in the unit its ParamSpec declares
// (SI, angles in degrees; Integer parameters hold a whole number), or the name of a choice
// ("fcc"). Maps are sorted by name, which is also the canonical order.
#include <functional>
#include <map>
#include <string>
#include <variant>

namespace demcal::studies {

using ParamValue = std::variant<double, std::string>;
using ParamMap = std::map<std::string, ParamValue, std::less<>>;

// The canonical text of a value: a number in format_number's form, a choice quoted as JSON.
std::string to_canonical_text(const ParamValue& value);

}  // namespace demcal::studies
