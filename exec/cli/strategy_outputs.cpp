// `gr1x solve --strategy/--counter-strategy/--format`: extraction and files.
#include <cstdio>

#include "commands.hpp"
#include "gr1x/error.hpp"
#include "gr1x/strategy.hpp"
#include "gr1x/strategy_io.hpp"

namespace gr1x::cli {

namespace {

void report(const char* what, const std::string& path, const Strategy& st, StrategyFormat format,
            const ExtractStats& stats) {
  std::fprintf(stderr, "gr1x solve: wrote %s to %s (%s): %zu nodes, %zu edges, %.3f s\n", what, path.c_str(),
               to_string(format), st.num_nodes(), st.num_edges(), stats.rank_seconds + stats.extract_seconds);
  for (const auto& note : st.notes) std::fprintf(stderr, "gr1x solve: note: %s\n", note.c_str());
}

}  // namespace

void write_strategy_outputs(const LoadedSpec& spec, const GameGraph& game, const Solution& solution,
                            const Verdict& verdict, const std::string& engine_name, const StrategyOutputs& outputs) {
  StrategyOptions options;
  options.spec = &spec.spec;
  options.max_memory = outputs.max_memory;
  if (!outputs.strategy_path.empty()) {
    const StrategyFormat format = outputs.strategy_format;
    if (!verdict.realizable) {
      std::fprintf(stderr,
                   "gr1x solve: no strategy written to %s: the specification is unrealizable (%s semantics); "
                   "--counter-strategy OUT writes the environment's winning strategy\n",
                   outputs.strategy_path.c_str(), to_string(verdict.semantics));
    } else {
      ExtractStats stats;
      const Strategy st = extract_strategy(game, solution.winning, verdict.semantics, engine_name, options, &stats);
      write_strategy_file(outputs.strategy_path, st, format);
      report("strategy", outputs.strategy_path, st, format, stats);
    }
  }
  if (!outputs.counter_strategy_path.empty()) {
    const StrategyFormat format = outputs.counter_strategy_format;
    if (verdict.realizable) {
      std::fprintf(stderr,
                   "gr1x solve: no counter-strategy written to %s: the specification is realizable (%s semantics)\n",
                   outputs.counter_strategy_path.c_str(), to_string(verdict.semantics));
    } else {
      ExtractStats stats;
      const Strategy st =
          extract_counter_strategy(game, solution.winning, verdict.semantics, engine_name, options, &stats);
      write_strategy_file(outputs.counter_strategy_path, st, format);
      report("counter-strategy", outputs.counter_strategy_path, st, format, stats);
    }
  }
}

}  // namespace gr1x::cli
