// gr1x — the one error type of the library.
//
// Every failure that a user can cause (a malformed spec, an unknown option, a
// spec too large for the memory budget) is reported as gr1x::Error. Spec
// errors carry file:line:column; the CLI prints what() and exits with
// exit_code(). Messages quote input text, which may hold any bytes: the
// constructor passes message and file name through printable(), so a NUL or
// a stray byte can neither cut the message short nor garble a terminal.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gr1x {

struct SourceLocation {
  std::string file;  // empty when the input did not come from a file
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown

  // "file:line:column" with the unknown parts left out.
  std::string str() const;
};

enum class ErrorKind {
  Input,     // bad specification or strategy input: exit code 2
  Usage,     // bad command line: exit code 2
  Resource,  // would pass --max-memory or an id limit: exit code 3
  Internal,  // a bug in gr1x: exit code 4
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string message, SourceLocation where = {});

  ErrorKind kind() const { return kind_; }
  const SourceLocation& where() const { return where_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }
  int exit_code() const;

 private:
  ErrorKind kind_;
  SourceLocation where_;
  std::string message_;
};

// Shorthands for the common cases.
[[noreturn]] void throw_input_error(const SourceLocation& where, const std::string& message);
[[noreturn]] void throw_resource_error(const std::string& message);

// "1.5 GiB", "512 MiB", "300 B": sizes in messages and help texts.
std::string format_bytes(std::size_t bytes);

// Length of the well-formed UTF-8 sequence that starts at text[at] (1 to 4),
// or 0 when the bytes there are not one (a stray continuation byte, an
// overlong form, a surrogate, past U+10FFFF, or cut short).
std::size_t utf8_sequence_length(std::string_view text, std::size_t at);
// Whether the whole text is well-formed UTF-8.
bool is_utf8(std::string_view text);
// The text as it may appear in a message: well-formed UTF-8 is kept, and
// every other byte, like every control character but tab and newline
// (NUL included), becomes an escape `\xHH` (lower-case hex).
std::string printable(std::string_view text);

}  // namespace gr1x
