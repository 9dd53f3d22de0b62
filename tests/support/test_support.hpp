// Helpers shared by the test binaries.
#pragma once

#include <string>

#include "gr1x/spec.hpp"

namespace gr1x::test {

// Absolute path of a file under the project's data/ folder.
std::string data_path(const std::string& relative);
std::string read_file(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs the built gr1x binary with the given argument string (shell-quoted by
// the caller) and optional stdin text.
// f and g agree on every valuation of their joint support (at most 20 variables).
bool equivalent(const Spec& spec, FormulaId f, FormulaId g);

CommandResult run_gr1x(const std::string& args, const std::string& stdin_text = "");

}  // namespace gr1x::test
