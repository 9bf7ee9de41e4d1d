#include "db/xml_escape.h"

#include <gtest/gtest.h>

namespace demcal::db {
namespace {

TEST(XmlEscape, MarkupCharactersBecomeReferencesAndTheRestPassesThrough) {
  EXPECT_EQ(xml_escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
  EXPECT_EQ(xml_escape("point-4.h5"), "point-4.h5");
  EXPECT_EQ(xml_escape("gr\xC3\xBC\xC3\x9F"), "gr\xC3\xBC\xC3\x9F");  // UTF-8 bytes untouched
  EXPECT_EQ(xml_escape(""), "");
}

// The XDMF files keep ' as it is (their text sits between double quotes); the report page escapes
// it, since its text may land inside a single-quoted attribute.
TEST(XmlEscape, SingleQuoteIsEscapedOnlyWhenAsked) {
  EXPECT_EQ(xml_escape("it's"), "it's");
  EXPECT_EQ(xml_escape("it's", EscapedQuotes::double_and_single), "it&#39;s");
  EXPECT_EQ(xml_escape("<'&'>", EscapedQuotes::double_and_single), "&lt;&#39;&amp;&#39;&gt;");
}

}  // namespace
}  // namespace demcal::db
