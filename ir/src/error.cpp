#include "gr1x/error.hpp"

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
std::string format(ErrorKind kind, const std::string& message, const SourceLocation& where) {
  if (kind == ErrorKind::Input && (!where.file.empty() || where.line > 0))
    return where.str() + ": " + message;
  return message;
}
}  // namespace

Error::Error(ErrorKind kind, std::string message, SourceLocation where)
    : std::runtime_error(format(kind, message, where)),
      kind_(kind),
      where_(std::move(where)),
      message_(std::move(message)) {}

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

}  // namespace gr1x
