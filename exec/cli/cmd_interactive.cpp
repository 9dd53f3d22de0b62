// gr1x interactive FILE: slugs' --interactiveStrategy machine protocol.
#include <cstdio>
#include <iostream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gr1x/error.hpp"
#include "gr1x/interactive.hpp"
#include "gr1x/pipeline.hpp"
#include "gr1x/strategy.hpp"

namespace gr1x::cli {

const char* const kInteractiveHelp =
    "usage: gr1x interactive FILE [--semantics standard|robotics] [--engine NAME]\n"
    "                             [--seed N]\n"
    "\n"
    "Solves FILE and then speaks the machine part of slugs' --interactiveStrategy\n"
    "protocol on stdin/stdout, so executors written against slugs work unchanged.\n"
    "Each command is answered after the prompt '> ':\n"
    "  XPRINTINPUTS, XPRINTOUTPUTS      variable names, one a line, then a blank line\n"
    "  XGETNOFLIVENESSPROPERTIES        number of assumptions, then of guarantees\n"
    "  XGETINIT                         a winning initial state 'bits,0' (inputs then\n"
    "                                   outputs); it becomes the current position\n"
    "  XMAKETRANS BITS                  the strategy's move for the next inputs:\n"
    "                                   'bits,goal', or ERROR if not allowed here\n"
    "  XMAKETRANSRANDOM BITS            the same, a random (seeded) allowed move\n"
    "  XCOMPLETEINIT BITS               complete forced initial values ('.' = free)\n"
    "  XSTRATEGYTRANSITION PRE POST I J one transition from PRE with forced POST\n"
    "  QUIT, EXIT                       end (so does end of input)\n"
    "The bits follow the command on the next line (or after whitespace), as slugs\n"
    "reads them. Malformed commands get an error line; the session goes on.\n"
    "XCOMPLETEINIT and XSTRATEGYTRANSITION answer ERROR for unrealizable specs.\n"
    "The verdict is printed on stderr as slugs does ('RESULT: ...').\n"
    "\n"
    "options:\n"
    "  --semantics standard|robotics   initial-condition semantics (default: the\n"
    "                                  spec format's)\n"
    "  --engine NAME                   the engine that solves it (default: parallel)\n"
    "  --seed N                        seed for XMAKETRANSRANDOM and tie-breaks\n"
    "  -h, --help                      show this help\n"
    "\n"
    "exit codes: 0 after QUIT or end of input, 2 bad input or usage, 3 resource\n"
    "limit, 4 internal error.\n";

int cmd_interactive(const Args& args) {
  static const OptionSpec kOptions[] = {{"--semantics", OptionSpec::Value::Required},
                                        {"--engine", OptionSpec::Value::Required},
                                        {"--seed", OptionSpec::Value::Required}};
  const ParsedArgs parsed = parse_args("gr1x interactive", args, kOptions);
  expect_positional("gr1x interactive", parsed, 1, "FILE");
  const LoadedSpec loaded = load_spec_file(parsed.positional[0]);
  Semantics semantics = loaded.default_semantics;
  if (const auto* o = parsed.last("--semantics")) semantics = parse_semantics("--semantics", *o->value);
  InteractiveOptions options;
  if (const auto* o = parsed.last("--seed")) options.seed = parse_unsigned("--seed", *o->value, 0, 4294967295u);
  SolveRequest request;
  request.semantics = semantics;
  request.engine = parsed.value_or("--engine", kDefaultEngine);
  ProgressLine progress;  // on a terminal, while solving takes long
  request.progress = progress.callback();
  request.phase_started = [&](const std::string& phase) { progress.begin(phase); };
  const SolveResult result = solve_spec(loaded.spec, request);
  progress.end();
  const GameGraph& game = result.game;
  const Solution& solution = result.solution;
  const Verdict& verdict = result.verdict;
  std::fprintf(stderr, "RESULT: Specification is %s.\n", verdict.realizable ? "realizable" : "unrealizable");
  progress.begin("ranking the strategy's moves");
  const SystemRanks ranks(game, solution.winning);
  progress.end();
  std::ios::sync_with_stdio(false);
  serve_interactive(std::cin, std::cout, std::cerr, loaded.spec, ranks, verdict.realizable, options);
  std::cout.flush();
  return 0;
}

}  // namespace gr1x::cli
