// The gr1x subcommands. Each lives in its own cmd_*.cpp and returns the
// process exit code; main.cpp dispatches on the first argument and turns
// gr1x::Error into a message and its exit code.
#pragma once

#include <string>
#include <vector>

namespace gr1x::cli {

using Args = std::vector<std::string>;  // arguments after the subcommand name

int cmd_solve(const Args& args);        // cmd_solve.cpp
int cmd_compile(const Args& args);      // cmd_compile.cpp
int cmd_interactive(const Args& args);  // cmd_interactive.cpp
int cmd_verify(const Args& args);       // cmd_verify.cpp

// One-paragraph help of each subcommand, printed by `gr1x help CMD` and
// `gr1x CMD --help`.
extern const char* const kSolveHelp;
extern const char* const kCompileHelp;
extern const char* const kInteractiveHelp;
extern const char* const kVerifyHelp;

}  // namespace gr1x::cli
