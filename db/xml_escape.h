#pragma once
// Text made safe to stand inside XML or HTML, for the XDMF files db/ writes and the report page
// the runner writes: one escaper, so both agree on what a character reference is.
#include <string>
#include <string_view>

namespace demcal::db {

// Which quotes become character references besides & < >. The XDMF files put text only between
// double quotes or in element content, where ' may stand as it is; the report's text may land in
// either kind of HTML attribute, so it needs both.
enum class EscapedQuotes { double_only, double_and_single };

// & < > and " (and ' with double_and_single, as &#39;) as character references; every other
// byte as it is, so UTF-8 passes through.
std::string xml_escape(std::string_view text, EscapedQuotes quotes = EscapedQuotes::double_only);

}  // namespace demcal::db
