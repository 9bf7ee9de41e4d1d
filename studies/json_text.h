#pragma once
// JSON text helpers shared by the canonical forms (internal to studies/).
#include <string>
#include <string_view>

namespace demcal::studies {

// `text` as a JSON string literal: quotes, \" \\ \b \f \n \r \t, other control bytes as
// \u00XX; every other byte (UTF-8 included) as it is, so the form is one byte sequence.
std::string json_quote(std::string_view text);

}  // namespace demcal::studies
