// gr1x solve FILE: load → build_game → engine → decide → report.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gr1x/error.hpp"
#include "gr1x/pipeline.hpp"
#include "gr1x/strategy_io.hpp"

namespace gr1x::cli {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr std::size_t kListedLosing = 5;  // losing initial states/inputs shown by name

const OptionSpec kSolveOptions[] = {
    {"--semantics", OptionSpec::Value::Required},
    {"--engine", OptionSpec::Value::Required},
    {"--threads", OptionSpec::Value::Required},
    {"--stats", OptionSpec::Value::Optional},
    {"--max-memory", OptionSpec::Value::Required},
    {"--strategy", OptionSpec::Value::Required},
    {"--counter-strategy", OptionSpec::Value::Required},
    {"--format", OptionSpec::Value::Required},
    {"--full-states", OptionSpec::Value::None},
};

enum class StatsFormat { None, Text, Json };

struct SolveConfig {
  std::string path;
  std::optional<Semantics> semantics;  // absent: the format's default
  std::string engine = kDefaultEngine;
  unsigned threads = 0;  // 0: all hardware threads
  StatsFormat stats = StatsFormat::None;
  std::size_t max_memory = 0;  // 0: default_memory_budget()
  bool full_states = false;    // never merge unread variables
  StrategyOutputs outputs;
};

// Validates every option before any work is done.
SolveConfig parse_config(const Args& args) {
  const ParsedArgs parsed = parse_args("solve", args, kSolveOptions);
  expect_positional("solve", parsed, 1, "FILE");
  SolveConfig c;
  c.path = parsed.positional[0];
  if (const auto* o = parsed.last("--semantics")) c.semantics = parse_semantics("--semantics", *o->value);
  c.engine = parsed.value_or("--engine", kDefaultEngine);
  engine_info(c.engine);  // an unknown name is a Usage error that lists the known engines
  if (const auto* o = parsed.last("--threads")) c.threads = parse_unsigned("--threads", *o->value, 1, 4096);
  if (const auto* o = parsed.last("--stats"))
    c.stats =
        !o->value || parse_choice("--stats", *o->value, {"text", "json"}) == 0 ? StatsFormat::Text : StatsFormat::Json;
  if (const auto* o = parsed.last("--max-memory")) c.max_memory = parse_size("--max-memory", *o->value);
  c.full_states = parsed.has("--full-states");
  c.outputs.strategy_path = parsed.value_or("--strategy", "");
  c.outputs.counter_strategy_path = parsed.value_or("--counter-strategy", "");
  std::optional<StrategyFormat> format;
  if (const auto* o = parsed.last("--format")) {
    std::vector<std::string_view> names;
    for (const auto& f : strategy_formats()) names.emplace_back(f.name);
    format = strategy_formats()[parse_choice("--format", *o->value, names)].format;
    if (!c.outputs.any())
      throw Error(ErrorKind::Usage,
                  "--format needs --strategy OUT or --counter-strategy OUT (see 'gr1x solve --help')");
  }
  // Resolved now, so that a file name with no known extension fails before the work.
  auto format_for = [&](const std::string& path) { return format ? *format : strategy_format_for_path(path); };
  if (!c.outputs.strategy_path.empty()) c.outputs.strategy_format = format_for(c.outputs.strategy_path);
  if (!c.outputs.counter_strategy_path.empty())
    c.outputs.counter_strategy_format = format_for(c.outputs.counter_strategy_path);
  return c;
}

// name=0/1 per variable; `*` for a variable the (merged) state does not keep.
std::string valuation_text(const Spec& spec, const GameGraph& game, Valuation val, std::size_t num_vars) {
  if (num_vars == 0) return "(no inputs)";
  std::string text;
  for (VarId v = 0; v < num_vars; ++v)
    text += (v ? " " : "") + spec.var_name(v) + "=" + (!game.keeps(v) ? "*" : value_of(val, v) ? "1" : "0");
  return text;
}

// The variables that merged states drop, by name.
std::vector<std::string> merged_names(const Spec& spec, const GameGraph& game) {
  std::vector<std::string> names;
  for (VarId v = 0; v < spec.num_vars(); ++v)
    if (!game.keeps(v)) names.push_back(spec.var_name(v));
  return names;
}
std::string dropped_variables(const Spec& spec, const GameGraph& game) {
  std::string text;
  for (const std::string& name : merged_names(spec, game)) text += (text.empty() ? "" : ", ") + name;
  return text;
}

// A merged state can start several initial groups: count it once.
std::size_t distinct_initial_states(const GameGraph& game) {
  Bitset initial(game.num_states());
  for (StateId s : game.init_states) initial.set(s);
  return initial.count();
}

// The lines after the verdict for an unrealizable spec: how many initial
// inputs (standard) or initial states (robotics) lose, and the first few.
void print_losing(const Spec& spec, const GameGraph& game, const Verdict& verdict) {
  std::vector<std::string> listed;
  std::size_t losing = 0;
  if (verdict.semantics == Semantics::Standard) {
    losing = verdict.losing_init_groups.size();
    std::printf("losing initial inputs: %zu of %zu (no initial output allowed by SYS_INIT wins for them)\n", losing,
                game.num_init_groups());
    for (std::size_t i = 0; i < losing && i < kListedLosing; ++i) {
      const std::uint32_t g = verdict.losing_init_groups[i];
      std::string text;
      const Valuation x = game.init_input(g);
      for (VarId v = 0; v < spec.num_inputs(); ++v)
        text += (v ? " " : "") + spec.var_name(v) + "=" + (value_of(x, v) ? "1" : "0");
      if (spec.num_inputs() == 0) text = "(no inputs)";
      if (game.init_groups[g] == game.init_groups[g + 1]) text += " (no output satisfies SYS_INIT)";
      listed.push_back(text);
    }
  } else {
    losing = verdict.losing_init_states.size();
    std::printf("losing initial states: %zu of %zu", losing, distinct_initial_states(game));
    if (game.merges_unread_variables)
      std::printf(" (states that differ only in %s, which nothing reads, count once)",
                  dropped_variables(spec, game).c_str());
    std::printf("\n");
    for (std::size_t i = 0; i < losing && i < kListedLosing; ++i)
      listed.push_back(valuation_text(spec, game, game.valuation(verdict.losing_init_states[i]), spec.num_vars()));
  }
  for (const auto& line : listed) std::printf("  %s\n", line.c_str());
  if (losing > listed.size()) std::printf("  ... and %zu more\n", losing - listed.size());
}

struct RunFigures {
  double parse = 0, enumerate = 0, solve = 0, strategy = 0, total = 0;
  unsigned threads = 0;  // resolved
  std::size_t budget = 0;
};

double per(std::size_t bytes, std::size_t count) {
  return count ? static_cast<double>(bytes) / static_cast<double>(count) : 0.0;
}

void print_stats(StatsFormat format, const SolveConfig& config, const Spec& spec, const GameGraph& game,
                 const Solution& solution, const Verdict& verdict, const RunFigures& run) {
  const std::size_t bytes = game.memory_bytes();
  const SolveStats& s = solution.stats;
  if (format == StatsFormat::Json) {
    const nlohmann::json j = {
        {"file", config.path},
        {"realizable", verdict.realizable},
        {"semantics", to_string(verdict.semantics)},
        {"engine", config.engine},
        {"threads", run.threads},
        {"states", game.num_states()},
        {"merged_variables", merged_names(spec, game)},
        {"bundles", game.num_bundles()},
        {"choices", game.num_choices()},
        {"edges", game.num_edges()},
        {"initial_groups", game.num_init_groups()},
        {"initial_states", distinct_initial_states(game)},
        {"winning_states", solution.winning.count()},
        {"bytes", bytes},
        {"bytes_per_state", per(bytes, game.num_states())},
        {"bytes_per_edge", per(bytes, game.num_edges())},
        {"memory_budget", run.budget},
        {"seconds",
         {{"parse", run.parse},
          {"enumerate", run.enumerate},
          {"solve", run.solve},
          {"strategy", run.strategy},
          {"total", run.total}}},
        {"iterations", {{"outer", s.outer_iterations}, {"inner", s.inner_iterations}}},
        {"edge_visits", s.edge_visits},
    };
    // A name or path that is not UTF-8 is shown with U+FFFD, never an exception.
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return;
  }
  std::printf("states: %zu", game.num_states());
  if (game.merges_unread_variables)
    std::printf(" (merged: states that differ only in %s count once)", dropped_variables(spec, game).c_str());
  std::printf("\n");
  std::printf("bundles: %zu\n", game.num_bundles());
  std::printf("choices: %zu\n", game.num_choices());
  std::printf("edges: %zu\n", game.num_edges());
  std::printf("initial: %zu states in %zu groups\n", distinct_initial_states(game), game.num_init_groups());
  std::printf("winning states: %zu\n", solution.winning.count());
  std::printf("bytes: %zu (%s; %.1f per state, %.1f per edge; budget %s)\n", bytes, format_bytes(bytes).c_str(),
              per(bytes, game.num_states()), per(bytes, game.num_edges()), format_bytes(run.budget).c_str());
  std::printf("seconds: parse %.3f, enumerate %.3f, solve %.3f, strategy %.3f, total %.3f\n", run.parse, run.enumerate,
              run.solve, run.strategy, run.total);
  std::printf("fixpoint iterations: outer %llu, inner %llu\n", static_cast<unsigned long long>(s.outer_iterations),
              static_cast<unsigned long long>(s.inner_iterations));
  std::printf("edge visits: %llu\n", static_cast<unsigned long long>(s.edge_visits));
  std::printf("engine: %s\n", config.engine.c_str());
  std::printf("threads: %u\n", run.threads);
}

std::string solve_help() {
  std::string engines_text;
  for (const auto& e : engines()) {
    char line[256];
    std::snprintf(line, sizeof line, "      %-11s %s\n", e.name, e.description);
    engines_text += line;
  }
  std::string formats_text;
  for (const auto& f : strategy_formats()) {
    std::string extensions;
    for (const char* ext : f.extensions) extensions += (extensions.empty() ? "" : " ") + std::string(ext);
    char line[256];
    std::snprintf(line, sizeof line, "        %-11s %-12s %s\n", f.name, extensions.c_str(), f.description);
    formats_text += line;
  }
  return std::string(
             "usage: gr1x solve FILE [OPTIONS]\n"
             "\n"
             "Decides whether the GR(1) specification in FILE is realizable and, on request,\n"
             "writes a strategy for the system or a counter-strategy for the environment.\n"
             "FILE is slugsin (.slugsin, .slugs) or an LTLMoP mission (.spec, with its\n"
             ".regions file).\n"
             "\n"
             "Output: the first line on stdout is exactly 'realizable' or 'unrealizable', the\n"
             "second 'semantics: standard' or 'semantics: robotics'. For an unrealizable spec\n"
             "the next lines say how many initial inputs (standard) or initial states\n"
             "(robotics) lose, and list the first few as name=0/1 lists.\n"
             "\n"
             "Unless a strategy is asked for, states that differ only in variables whose\n"
             "current value ENV_TRANS and SYS_TRANS never read and that no liveness goal\n"
             "mentions (a sensor read only as its next value, say) are solved as one: they\n"
             "win or lose together, so the verdict is the same. --stats counts them once\n"
             "and names those variables; a losing state shows them as name=*.\n"
             "\n"
             "options (each VALUE may also be given as --option=VALUE):\n"
             "  --semantics standard|robotics\n"
             "      which initial states the system must win from (default: standard for\n"
             "      slugsin, robotics for .spec):\n"
             "        standard  for every initial input allowed by ENV_INIT, some initial\n"
             "                  output allowed by SYS_INIT is winning (slugs' default)\n"
             "        robotics  every initial state allowed by ENV_INIT and SYS_INIT is\n"
             "                  winning (slugs --sysInitRoboticsSemantics, LTLMoP)\n"
             "  --engine NAME\n"
             "      the solver (default: parallel); all compute the same winning region:\n") +
         engines_text +
         "  --threads N\n"
         "      worker threads, 1..4096 (default: all hardware threads): for the engines\n"
         "      that run in parallel (the others use one), and for enumerating the game\n"
         "      (with 2 or more, one thread searches moves while another numbers states;\n"
         "      the game is the same for every N)\n"
         "  --max-memory SIZE\n"
         "      refuse, with exit code 3 and the counts reached, a game graph that would\n"
         "      take more than SIZE bytes, or a strategy that would take the game past\n"
         "      it (before the file is written); SIZE is a number with an optional K,\n"
         "      M, G or T (powers of 1024), e.g. 512M or 4G\n"
         "      (default: half of physical memory)\n"
         "  --full-states\n"
         "      keep every valuation as its own state (no merging; as with --strategy)\n"
         "  --stats, --stats=text\n"
         "      after the verdict, print the game's size (states, bundles, choices, edges,\n"
         "      bytes, bytes per state and per edge), seconds per phase (parse,\n"
         "      enumerate, solve, strategy, total), fixpoint iterations (outer, inner),\n"
         "      edge visits, engine and threads\n"
         "  --stats=json\n"
         "      the same as one JSON object on one line\n"
         "  --strategy OUT\n"
         "      write the system's winning strategy to OUT\n"
         "  --counter-strategy OUT\n"
         "      write the environment's counter-strategy to OUT\n"
         "  --format " + strategy_format_names("|") + "\n" +
         "      format of OUT (default: chosen from OUT's extension, as listed):\n" + formats_text +
         "  -h, --help\n"
         "      show this help\n"
         "\n"
         "While a phase runs longer than about a second, a progress line is shown on\n"
         "stderr, only when stderr is a terminal.\n"
         "\n"
         "exit codes:\n"
         "  10  realizable\n"
         "  20  unrealizable (the SYNTCOMP convention)\n"
         "  2   bad input or usage (spec errors name file:line:column)\n"
         "  3   resource limit (--max-memory, or more than 2^32 states or edges)\n"
         "  4   internal error\n";
}

}  // namespace

// Built once at start-up: the engine list comes from the registry's table.
const char* const kSolveHelp = [] {
  static const std::string text = solve_help();
  return text.c_str();
}();

int cmd_solve(const Args& args) {
  const auto start = Clock::now();
  const SolveConfig config = parse_config(args);
  ProgressLine progress;

  progress.begin("reading " + config.path);
  const auto parse_start = Clock::now();
  const LoadedSpec loaded = load_spec_file(config.path);
  RunFigures run;
  run.parse = seconds_since(parse_start);
  // A name the strategy's format cannot hold is refused before the work.
  const StrategyOutputs& outputs = config.outputs;
  if (!outputs.strategy_path.empty())
    check_names_writable(loaded.spec.inputs, loaded.spec.outputs, outputs.strategy_format);
  if (!outputs.counter_strategy_path.empty())
    check_names_writable(loaded.spec.inputs, loaded.spec.outputs, outputs.counter_strategy_format);

  SolveRequest request;
  request.semantics = config.semantics.value_or(loaded.default_semantics);
  request.engine = config.engine;
  request.threads = config.threads;
  request.max_memory = config.max_memory;
  // A strategy names every variable's value; a verdict needs only the classes.
  request.merge_unread_variables = !config.full_states && !config.outputs.any();
  request.progress = progress.callback();
  request.phase_started = [&](const std::string& phase) { progress.begin(phase); };
  const SolveResult result = solve_spec(loaded.spec, request);
  progress.end();
  run.enumerate = result.seconds.enumerate;
  run.solve = result.seconds.solve;
  run.threads = result.threads;
  run.budget = result.memory_budget;
  const GameGraph& game = result.game;
  const Verdict& verdict = result.verdict;

  std::printf("%s\nsemantics: %s\n", verdict.realizable ? "realizable" : "unrealizable", to_string(verdict.semantics));
  if (!verdict.realizable) print_losing(loaded.spec, game, verdict);
  std::fflush(stdout);

  if (config.outputs.any()) {
    const auto strategy_start = Clock::now();
    StrategyOutputs outputs_with_budget = config.outputs;
    outputs_with_budget.max_memory = result.memory_budget;
    progress.begin("extracting and writing the strategy");
    write_strategy_outputs(loaded, game, result.solution, verdict, result.engine, outputs_with_budget);
    progress.end();
    run.strategy = seconds_since(strategy_start);
  }
  run.total = seconds_since(start);
  if (config.stats != StatsFormat::None)
    print_stats(config.stats, config, loaded.spec, game, result.solution, verdict, run);
  std::fflush(stdout);
  return verdict.realizable ? 10 : 20;
}

}  // namespace gr1x::cli
