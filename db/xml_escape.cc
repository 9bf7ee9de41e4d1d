#include "db/xml_escape.h"

namespace demcal::db {

std::string xml_escape(std::string_view text, EscapedQuotes quotes) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'':
        if (quotes == EscapedQuotes::double_and_single) {
          out += "&#39;";
        } else {
          out += c;
        }
        break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace demcal::db
