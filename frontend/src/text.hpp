// Small text helpers that every reader of the front end shares: case, blanks,
// and how a character of the input is named in a message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace gr1x::text {

// ASCII lower case (names are matched case-insensitively, as LTLMoP does).
std::string lower(std::string_view s);
// Without the leading and trailing spaces, tabs and line breaks.
std::string trim(std::string_view s);

// The character that starts at text[at], for "unexpected character …":
// `'é' (U+00E9)` for a whole UTF-8 character, `'\xfe'` for a byte that
// starts none, `'x'` for printable ASCII.
std::string describe_character(std::string_view text, std::size_t at);
// Bytes that describe_character's character spans (at least 1).
std::size_t character_length(std::string_view text, std::size_t at);

}  // namespace gr1x::text
