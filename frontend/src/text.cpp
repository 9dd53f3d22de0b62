#include "text.hpp"

#include <cstdio>

#include "gr1x/error.hpp"

namespace gr1x::text {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::size_t character_length(std::string_view text, std::size_t at) {
  const std::size_t n = utf8_sequence_length(text, at);
  return n == 0 ? 1 : n;
}

std::string describe_character(std::string_view text, std::size_t at) {
  const std::size_t n = utf8_sequence_length(text, at);
  const std::string quoted = "'" + printable(text.substr(at, n == 0 ? 1 : n)) + "'";
  if (n <= 1) return quoted;  // ASCII, or a byte printable() escaped
  // Decode for the code point.
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[at + i]); };
  unsigned cp = byte(0) & (n == 2 ? 0x1Fu : n == 3 ? 0x0Fu : 0x07u);
  for (std::size_t i = 1; i < n; ++i) cp = (cp << 6) | (byte(i) & 0x3Fu);
  char buf[16];
  std::snprintf(buf, sizeof buf, " (U+%04X)", cp);
  return quoted + buf;
}

}  // namespace gr1x::text
