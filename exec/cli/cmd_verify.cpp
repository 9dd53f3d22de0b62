// gr1x verify SPEC STRATEGY: the independent verifier (gr1x/verify.hpp).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gr1x/error.hpp"
#include "gr1x/strategy_io.hpp"
#include "gr1x/verify.hpp"

namespace gr1x::cli {

namespace {

// "gr1x-json, slugs-json or aut": the readable rows of the format table.
std::string readable_formats() {
  std::vector<std::string> names;
  for (const auto& f : strategy_formats())
    if (f.read) names.emplace_back(f.name);
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k)
    text += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return text;
}

std::string verify_help() {
  return "usage: gr1x verify SPEC STRATEGY [--semantics standard|robotics]\n"
         "                   [--max-memory SIZE]\n"
         "\n"
         "Checks that STRATEGY (" + readable_formats() + ", detected from the contents)\n"
         "implements SPEC, without using the solver: it evaluates the\n"
         "spec's formulas on the strategy's nodes and edges. For a system strategy:\n"
         "initial coverage (robotics: every initial state; standard: every initial\n"
         "input), exactly one successor per input the environment may give, every edge\n"
         "satisfies the safety guarantees, and no cycle on which every assumption\n"
         "recurs misses a guarantee. A counter-strategy (environment) is checked\n"
         "dually. slugs' formats do not mark initial nodes: every node satisfying the\n"
         "initial conditions counts as one.\n"
         "\n"
         "options:\n"
         "  --semantics standard|robotics\n"
         "      initial-condition semantics (default: the one recorded in a gr1x-json\n"
         "      strategy, else the spec format's default: standard for slugsin,\n"
         "      robotics for LTLMoP .spec)\n"
         "  --max-memory SIZE\n"
         "      refuse, with exit code 3 and the counts reached, a strategy file, or a\n"
         "      strategy and the verifier's arrays, that would take more than SIZE\n"
         "      bytes; SIZE as for gr1x solve (default: half of physical memory)\n"
         "  -h, --help\n"
         "      show this help\n"
         "\n"
         "exit codes:\n"
         "  0   valid\n"
         "  1   invalid: the offending node and the reason are printed\n"
         "  2   bad input or usage (unreadable or malformed files, variables that\n"
         "      differ from the spec's)\n"
         "  3   resource limit (--max-memory), or a condition reads too many\n"
         "      variables to enumerate\n"
         "  4   internal error\n";
}

}  // namespace

// Built once at start-up from the format table.
const char* const kVerifyHelp = [] {
  static const std::string text = verify_help();
  return text.c_str();
}();

int cmd_verify(const Args& args) {
  static const OptionSpec kOptions[] = {{"--semantics", OptionSpec::Value::Required},
                                         {"--max-memory", OptionSpec::Value::Required}};
  const ParsedArgs parsed = parse_args("gr1x verify", args, kOptions);
  expect_positional("gr1x verify", parsed, 2, "SPEC STRATEGY");
  std::optional<Semantics> semantics_option;
  if (const auto* o = parsed.last("--semantics")) semantics_option = parse_semantics("--semantics", *o->value);
  std::size_t budget = default_memory_budget();
  if (const auto* o = parsed.last("--max-memory")) budget = parse_size("--max-memory", *o->value);
  // A line on a terminal while a phase runs longer than about a second.
  ProgressLine progress;
  progress.begin("reading " + parsed.positional[0]);
  const LoadedSpec loaded = load_spec_file(parsed.positional[0]);
  StrategyReadOptions read;
  read.spec = &loaded.spec;
  read.max_memory = budget;
  progress.begin("reading " + parsed.positional[1]);
  const Strategy st = read_strategy_file(parsed.positional[1], read);
  const Semantics semantics = semantics_option.value_or(st.marks_initial ? st.semantics : loaded.default_semantics);
  progress.begin("verifying the strategy");
  const VerifyResult r = verify_strategy(loaded.spec, st, semantics, budget);
  progress.end();
  const char* what = st.player == Player::System ? "strategy" : "counter-strategy";
  if (r.valid) {
    std::printf("valid: %s with %zu nodes and %zu edges implements %s (%s semantics)\n", what, r.nodes, r.edges,
                parsed.positional[0].c_str(), to_string(semantics));
    return 0;
  }
  if (r.node != VerifyResult::kNoNode) std::printf("invalid: node %u: %s\n", r.node, r.reason.c_str());
  else std::printf("invalid: %s\n", r.reason.c_str());
  return 1;
}

}  // namespace gr1x::cli
