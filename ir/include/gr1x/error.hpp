// gr1x — the one error type of the library.
//
// Every failure that a user can cause (a malformed spec, an unknown option, a
// spec too large for the memory budget) is reported as gr1x::Error. Spec
// errors carry file:line:column; the CLI prints what() and exits with
// exit_code().
#pragma once

#include <stdexcept>
#include <string>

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

}  // namespace gr1x
