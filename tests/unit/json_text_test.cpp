// Every JSON text dem2d stores comes from nlohmann::json and stays valid whatever it carries: a
// detail that must fit a cell is shortened at a character boundary, never cut mid-escape.
#include "libdem/format/json_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

// Guards fitStringWithin: a message full of bytes that escaping inflates six-fold (control
// characters) and quotes, then four-byte characters, ends up within the limit, parses back, keeps
// its other keys, and is marked as cut. Without the search (subtracting the excess in raw bytes)
// the result was a tenth of the room; without the boundary rule it was not valid UTF-8.
TEST(UnitJsonText, ALongMessageIsShortenedToFitAndStillParses) {
    std::string message;
    for (int k = 0; k < 300; ++k)
        message += std::string("\x01") + "\"";
    for (int k = 0; k < 1201; ++k)
        message += "\xf0\x9f\x98\x80"; // U+1F600, four bytes
    dem::Json detail{{"reason", "error"}, {"message", message}};
    ASSERT_GT(dem::jsonText(detail).size(), 4095u);
    dem::fitStringWithin(detail, "message", 4095);
    const std::string text = dem::jsonText(detail);
    EXPECT_LE(text.size(), 4095u);
    EXPECT_GT(text.size(), 4095u - 12u);           // the longest prefix that fits, not far less
    const dem::Json back = dem::Json::parse(text); // throws on invalid JSON or UTF-8
    EXPECT_EQ(back.at("reason"), "error");
    const std::string kept = back.at("message").get<std::string>();
    const std::size_t mark = kept.rfind(" [... ");
    ASSERT_NE(mark, std::string::npos);
    EXPECT_EQ(kept.substr(mark), " [... " + std::to_string(message.size() - mark) + " bytes cut]");
    // What is kept is the message's own first bytes, no character cut into a replacement one.
    EXPECT_EQ(kept.substr(0, mark), message.substr(0, mark));
}

TEST(UnitJsonText, AShortMessageIsLeftWhole) {
    dem::Json detail{{"reason", "error"}, {"message", "small"}};
    dem::fitStringWithin(detail, "message", 4095);
    EXPECT_EQ(dem::jsonText(detail), R"({"reason":"error","message":"small"})");
}

TEST(UnitJsonText, WhatCannotFitThrows) {
    dem::Json detail{{"reason", std::string(5000, 'x')}, {"message", "m"}};
    EXPECT_THROW(dem::fitStringWithin(detail, "message", 4095), std::length_error);
}

// Bytes that are not UTF-8 (a path from a foreign file system) are stored replaced, not refused:
// the error that carries them must still reach the event log.
TEST(UnitJsonText, InvalidUtf8IsReplacedNotRefused) {
    const dem::Json detail{{"message", std::string("bad \xff byte")}};
    const std::string text = dem::jsonText(detail);
    EXPECT_TRUE(dem::Json::accept(text));
    EXPECT_NE(text.find("\xef\xbf\xbd"), std::string::npos); // U+FFFD
}

} // namespace
