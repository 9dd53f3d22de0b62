// The gr1x subcommands. Each lives in its own cmd_*.cpp and returns the
// process exit code; main.cpp dispatches on the first argument and turns
// gr1x::Error into a message and its exit code.
#pragma once

#include <string>
#include <vector>

#include "gr1x/frontend.hpp"
#include "gr1x/game.hpp"
#include "gr1x/solver.hpp"
#include "gr1x/strategy_io.hpp"

namespace gr1x::cli {

using Args = std::vector<std::string>;  // arguments after the subcommand name

int cmd_solve(const Args& args);        // cmd_solve.cpp
int cmd_compile(const Args& args);      // cmd_compile.cpp
int cmd_interactive(const Args& args);  // cmd_interactive.cpp
int cmd_verify(const Args& args);       // cmd_verify.cpp
int cmd_run(const Args& args);          // cmd_run.cpp

// `gr1x solve --strategy OUT --counter-strategy OUT --format F`: cmd_solve
// parses the options (each file's format: F, else from its extension) and,
// after solving, calls write_strategy_outputs() (strategy_outputs.cpp), which
// extracts and writes what was asked for and prints a line per file written
// to stderr.
struct StrategyOutputs {
  std::string strategy_path;
  std::string counter_strategy_path;
  StrategyFormat strategy_format = StrategyFormat::Gr1xJson;
  StrategyFormat counter_strategy_format = StrategyFormat::Gr1xJson;
  // The memory budget for the game, the ranks and the strategy together
  // (the resolved --max-memory): a strategy past it is refused before it
  // is written.
  std::size_t max_memory = 0;
  bool any() const { return !strategy_path.empty() || !counter_strategy_path.empty(); }
};
void write_strategy_outputs(const LoadedSpec& spec, const GameGraph& game, const Solution& solution,
                            const Verdict& verdict, const std::string& engine_name,
                            const StrategyOutputs& outputs);

// One-paragraph help of each subcommand, printed by `gr1x help CMD` and
// `gr1x CMD --help`.
extern const char* const kSolveHelp;
extern const char* const kCompileHelp;
extern const char* const kInteractiveHelp;
extern const char* const kVerifyHelp;
extern const char* const kRunHelp;

}  // namespace gr1x::cli
