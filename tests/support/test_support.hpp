// Helpers shared by the test binaries.
#pragma once

#include <cstddef>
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

// run_gr1x, also measuring the gr1x process's peak resident set size
// (getrusage's ru_maxrss of the child, through wait4: the shell execs gr1x).
struct MeasuredRun {
  CommandResult result;
  std::size_t peak_rss_bytes = 0;
};
MeasuredRun run_gr1x_measured(const std::string& args);

}  // namespace gr1x::test
