// printable() (gr1x/error.hpp): what messages and origins quote of the input.
#include <gtest/gtest.h>

#include <string>

#include "gr1x/error.hpp"

namespace gr1x {
namespace {

TEST(Printable, KeepsPlainAsciiTabsNewlinesAndUtf8) {
  EXPECT_EQ(printable(""), "");
  EXPECT_EQ(printable("& a b' # comment\twith\ttabs\n"), "& a b' # comment\twith\ttabs\n");
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x86\x92 x"), "caf\xc3\xa9 \xe2\x86\x92 x");
}

TEST(Printable, EscapesControlBytesDeleteAndStrayBytesWherever) {
  using namespace std::string_literals;
  EXPECT_EQ(printable("\x01" "abc"), "\\x01abc");
  EXPECT_EQ(printable("abc"s + '\0' + "def"), "abc\\x00def");
  EXPECT_EQ(printable("abc\x7f"), "abc\\x7f");
  EXPECT_EQ(printable("ab\x1b[31m"), "ab\\x1b[31m");
  EXPECT_EQ(printable("ab\xff" "cd\xc3\xa9"), "ab\\xffcd\xc3\xa9");  // after the first escape, UTF-8 still kept
  EXPECT_EQ(printable("ab\xc3"), "ab\\xc3");                          // a sequence cut short
}

}  // namespace
}  // namespace gr1x
