// SPDX-License-Identifier: MIT
#include "wardtone/core/text.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace wardtone {
namespace {

const std::string replacement = "\xEF\xBF\xBD";

TEST(ValidUtf8, KeepsWellFormedTextAsItIs) {
  for (const std::string text : {"", "office.hdr", "cd/m\xC2\xB2", "\xE2\x80\x93 dash", "\xF0\x9F\x8C\x9E sun",
                                 "\xF4\x8F\xBF\xBF", "tab\there"})
    EXPECT_EQ(valid_utf8(text), text);
}

TEST(ValidUtf8, ReplacesEachInvalidByteAndMarksIt) {
  EXPECT_EQ(valid_utf8("bad\xFFname"), "bad" + replacement + "name");
  EXPECT_EQ(valid_utf8("\xC0\xAF"), replacement + replacement);          // overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), replacement + replacement + replacement);  // a surrogate
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), std::string(4 * 3, ' ').replace(0, 12, replacement + replacement +
                                                                                      replacement + replacement));
  EXPECT_EQ(valid_utf8("cut \xE2\x80"), "cut " + replacement + replacement);  // truncated at the end
  EXPECT_EQ(valid_utf8("\x80x"), replacement + "x");                           // a lone continuation byte
  // Whatever the bytes, the JSON library takes the result.
  std::string every_byte;
  for (int b = 0; b < 256; ++b) every_byte += static_cast<char>(b);
  EXPECT_NO_THROW((void)nlohmann::json(valid_utf8(every_byte)).dump());
}

TEST(TerminalText, EscapesEveryControlSequence) {
  // An OSC that sets the title, a CSI colour, a C1 CSI and DEL.
  EXPECT_EQ(terminal_text("a\x1B]0;pwn\x07z"), "a\\x1b]0;pwn\\x07z");
  EXPECT_EQ(terminal_text("\x1B[31mred"), "\\x1b[31mred");
  EXPECT_EQ(terminal_text("\xC2\x9B" "2J"), "\\u009b2J");
  EXPECT_EQ(terminal_text("del\x7F"), "del\\x7f");
  EXPECT_EQ(terminal_text("line\nbreak\r"), "line\\x0abreak\\x0d");
  EXPECT_EQ(terminal_text("tab\tand \xC2\xB2"), "tab\tand \xC2\xB2");
  EXPECT_EQ(terminal_text("x\xFF"), "x" + replacement);
}

}  // namespace
}  // namespace wardtone
