// PrintableText and gf::Error: every message one printable line, whatever
// the input quoted in it. Expected strings are written out by hand.
#include "guidefield/core/error.h"

#include <string>

#include <gtest/gtest.h>

namespace gf {
namespace {

TEST(PrintableText, KeepsPrintableAsciiAndValidUtf8) {
  EXPECT_EQ(PrintableText("scene.json: bounds"), "scene.json: bounds");
  // ä (2 bytes), € (3), 😀 (4): valid UTF-8 is shown as it is.
  EXPECT_EQ(PrintableText("\xc3\xa4 \xe2\x82\xac \xf0\x9f\x98\x80"), "\xc3\xa4 \xe2\x82\xac \xf0\x9f\x98\x80");
}

TEST(PrintableText, EscapesControlCharacters) {
  EXPECT_EQ(PrintableText("10\x1b[31m"), "10\\x1b[31m");
  EXPECT_EQ(PrintableText("a\nb\rc\td"), "a\\x0ab\\x0dc\\x09d");
  EXPECT_EQ(PrintableText(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(PrintableText("\x7f"), "\\x7f");
  EXPECT_EQ(PrintableText("\xc2\x9b"), "\\xc2\\x9b");  // U+009B, the C1 control sequence introducer
}

TEST(PrintableText, EscapesBytesThatAreNotUtf8) {
  EXPECT_EQ(PrintableText("\xff"), "\\xff");
  EXPECT_EQ(PrintableText("\x80"), "\\x80");              // a continuation byte alone
  EXPECT_EQ(PrintableText("\xc0\x80"), "\\xc0\\x80");     // an overlong NUL
  EXPECT_EQ(PrintableText("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");  // an overlong '/'
  EXPECT_EQ(PrintableText("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate, U+D800
  EXPECT_EQ(PrintableText("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
  EXPECT_EQ(PrintableText("\xe2\x82"), "\\xe2\\x82");     // truncated €
  EXPECT_EQ(PrintableText("\xe2\x82x"), "\\xe2\\x82x");
}

TEST(PrintableText, CutsLongTextNeverInsideASequence) {
  EXPECT_EQ(PrintableText("abcdef", 4), "abcd...");
  EXPECT_EQ(PrintableText("abcd", 4), "abcd");
  // € is bytes 3-5; a cut at 4 bytes stops before it.
  EXPECT_EQ(PrintableText("abc\xe2\x82\xac", 4), "abc...");
  EXPECT_EQ(PrintableText("abc\xe2\x82\xac", 6), "abc\xe2\x82\xac");
}

TEST(Error, WhatIsAlwaysOnePrintableLineOfBoundedLength) {
  const Error escaped("walk.csv:2: \"10\x1b[31m\" is\nnot a number");
  EXPECT_STREQ(escaped.what(), "walk.csv:2: \"10\\x1b[31m\" is\\x0anot a number");
  const InputError long_message(std::string(5000, 'x'));
  EXPECT_EQ(std::string(long_message.what()), std::string(kMaxMessageBytes, 'x') + "...");
}

}  // namespace
}  // namespace gf
