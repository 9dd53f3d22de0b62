#include "gr1x/error.hpp"

#include <cstdint>
#include <cstring>

#include <cstdio>
#include <iterator>

namespace gr1x {

std::string SourceLocation::str() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  return out;
}

namespace {
std::string format(const std::string& message, const SourceLocation& where) {
  if (!where.file.empty() || where.line > 0) return where.str() + ": " + message;
  return message;
}
SourceLocation printable_location(SourceLocation where) {
  where.file = printable(where.file);
  return where;
}
}  // namespace

Error::Error(ErrorKind kind, std::string message, SourceLocation where)
    : std::runtime_error(format(printable(message), printable_location(where))),
      kind_(kind),
      where_(printable_location(std::move(where))),
      message_(printable(message)) {}

int Error::exit_code() const {
  switch (kind_) {
    case ErrorKind::Input:
    case ErrorKind::Usage: return 2;
    case ErrorKind::Resource: return 3;
    case ErrorKind::Internal: return 4;
  }
  return 4;
}

void throw_input_error(const SourceLocation& where, const std::string& message) {
  throw Error(ErrorKind::Input, message, where);
}

void throw_resource_error(const std::string& message) {
  throw Error(ErrorKind::Resource, message);
}

std::string format_bytes(std::size_t bytes) {
  static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (value >= 1024 && unit + 1 < std::size(units)) {
    value /= 1024;
    ++unit;
  }
  char buf[32];
  if (unit == 0)
    std::snprintf(buf, sizeof buf, "%zu B", bytes);
  else
    std::snprintf(buf, sizeof buf, "%.1f %s", value, units[unit]);
  return buf;
}

std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
  if (at >= text.size()) return 0;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char b0 = byte(at);
  if (b0 < 0x80) return 1;
  std::size_t length;
  unsigned char low = 0x80, high = 0xBF;  // the allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    length = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    length = 3;
    if (b0 == 0xE0) low = 0xA0;   // overlong
    if (b0 == 0xED) high = 0x9F;  // surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    length = 4;
    if (b0 == 0xF0) low = 0x90;   // overlong
    if (b0 == 0xF4) high = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  if (byte(at + 1) < low || byte(at + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(at + k) < 0x80 || byte(at + k) > 0xBF) return 0;
  return length;
}

bool is_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string printable(std::string_view text) {
  // Plain ASCII (tab and newline allowed) comes back as it is, in one copy:
  // the slugsin reader quotes every formula line through here (530 KB for
  // the 1000-region mailbot), and a byte-by-byte append was 4% of its solve.
  // Eight bytes at a time while none is below 0x20 or above 0x7E (a tab
  // or a newline, allowed, stops the word test; the byte loop then decides).
  std::size_t i = 0;
  constexpr std::uint64_t kOnes = 0x0101010101010101ull, kHigh = 0x8080808080808080ull;
  while (i + 8 <= text.size()) {
    std::uint64_t w;
    std::memcpy(&w, text.data() + i, 8);
    // A byte < 0x20 or >= 0x7F: (b - 0x20) or (b + 1) sets its high bit, or b has it.
    if (((w - 0x20 * kOnes) | (w + kOnes) | w) & kHigh) break;
    i += 8;
  }
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x7F || (c < 0x20 && c != '\t' && c != '\n')) break;
    ++i;
  }
  std::string out(text.substr(0, i));
  if (i == text.size()) return out;
  out.reserve(text.size());
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0 || (n == 1 && ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7F))) {
      static const char* const hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

}  // namespace gr1x
