// The HTML escaping of the report page, character by character.
#include "reports/html.h"

#include <gtest/gtest.h>

#include <string>

#include "reports/criteria.h"

namespace corridor::reports {
namespace {

TEST(HtmlEscape, ReplacesTheFiveMarkupCharacters) {
  EXPECT_EQ(HtmlEscape("a & b < c > d \" e ' f"), "a &amp; b &lt; c &gt; d &quot; e &#39; f");
  EXPECT_EQ(HtmlEscape("plain text, 100 %"), "plain text, 100 %");
  EXPECT_EQ(HtmlEscape(""), "");
  // Escaping is not idempotent: an entity is text like any other.
  EXPECT_EQ(HtmlEscape("&amp;"), "&amp;amp;");
  // Bytes of UTF-8 and control characters pass unchanged.
  EXPECT_EQ(HtmlEscape("\xc2\xb0\t\n"), "\xc2\xb0\t\n");
}

TEST(XmlEscape, IsHtmlEscapeWithoutTheCharactersXmlForbids) {
  EXPECT_EQ(XmlEscape("a & b < c > d \" e ' f"), HtmlEscape("a & b < c > d \" e ' f"));
  // XML 1.0 allows tab, LF and CR below 0x20; the others become spaces.
  EXPECT_EQ(XmlEscape(std::string("x\x01y\x1fz\t\n\r", 8)), "x y z\t\n\r");
}

}  // namespace
}  // namespace corridor::reports
