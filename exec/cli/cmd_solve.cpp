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
#include "gr1x/resolve.hpp"
#include "gr1x/strategy_io.hpp"
#include "gr1x/structured_english.hpp"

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
    {"--grow", OptionSpec::Value::Required},
    {"--resolve", OptionSpec::Value::Required},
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
  // Growth replay: one entry per --grow, each a list of (group, member, add).
  struct GroupEdit {
    std::string group, member;
    bool add = true;
  };
  std::vector<std::vector<GroupEdit>> grow;
  ResolveMode resolve = ResolveMode::Local;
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
  for (const auto& o : parsed.options) {
    if (o.name != "--grow") continue;
    std::vector<SolveConfig::GroupEdit> step;
    std::string_view rest = *o.value;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      std::string_view item = rest.substr(0, comma);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      SolveConfig::GroupEdit edit;
      if (!item.empty() && item.front() == '-') edit.add = false, item.remove_prefix(1);
      const std::size_t eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0 || eq + 1 == item.size())
        throw Error(ErrorKind::Usage, "--grow expects GROUP=MEMBER[,GROUP=MEMBER...] (-GROUP=MEMBER removes), not '" +
                                          *o.value + "'");
      edit.group = std::string(item.substr(0, eq));
      edit.member = std::string(item.substr(eq + 1));
      step.push_back(std::move(edit));
    }
    if (step.empty()) throw Error(ErrorKind::Usage, "--grow expects GROUP=MEMBER[,GROUP=MEMBER...]");
    c.grow.push_back(std::move(step));
  }
  if (const auto* o = parsed.last("--resolve")) {
    if (c.grow.empty()) throw Error(ErrorKind::Usage, "--resolve needs --grow (see 'gr1x solve --help')");
    parse_choice("--resolve", *o->value, {"local", "global"});
    c.resolve = *resolve_mode_from_name(*o->value);
  }
  c.outputs.strategy_path = parsed.value_or("--strategy", "");
  c.outputs.counter_strategy_path = parsed.value_or("--counter-strategy", "");
  std::optional<StrategyFormat> format;
  if (!c.grow.empty() && (parsed.has("--strategy") || parsed.has("--counter-strategy")))
    throw Error(ErrorKind::Usage, "--grow replays a growth sequence; it writes no strategy");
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
// Whether an initial state's value of v stands for every value: a merged
// variable, or an input (output) only goals read that θ leaves free
// (reduce_choices, reduce_outputs).
bool initially_free(const GameGraph& game, VarId v) {
  return !game.keeps(v) ||
         (!game.initial_free_inputs.empty() && value_of({game.initial_free_inputs.data(), game.words_per_state}, v)) ||
         (!game.initial_free_outputs.empty() && value_of({game.initial_free_outputs.data(), game.words_per_state}, v));
}

std::string valuation_text(const Spec& spec, const GameGraph& game, Valuation val, std::size_t num_vars) {
  if (num_vars == 0) return "(no inputs)";
  std::string text;
  for (VarId v = 0; v < num_vars; ++v)
    text += (v ? " " : "") + spec.var_name(v) + "=" + (initially_free(game, v) ? "*" : value_of(val, v) ? "1" : "0");
  return text;
}

std::vector<std::string> label_only_names(const Spec& spec, const GameGraph& game) {
  std::vector<std::string> names;
  if (game.label_only_inputs.empty()) return names;
  for (VarId v = 0; v < spec.num_inputs(); ++v)
    if (value_of({game.label_only_inputs.data(), game.words_per_state}, v)) names.push_back(spec.var_name(v));
  return names;
}

std::vector<std::string> label_only_output_names(const Spec& spec, const GameGraph& game) {
  std::vector<std::string> names;
  if (game.label_only_outputs.empty()) return names;
  for (VarId v = VarId(spec.num_inputs()); v < spec.num_vars(); ++v)
    if (value_of({game.label_only_outputs.data(), game.words_per_state}, v)) names.push_back(spec.var_name(v));
  return names;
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
        text += (v ? " " : "") + spec.var_name(v) + "=" + (initially_free(game, v) && game.keeps(v) ? "*" : value_of(x, v) ? "1" : "0");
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
    std::string free_inputs;
    for (VarId v = 0; v < spec.num_inputs(); ++v)
      if (game.keeps(v) && initially_free(game, v)) free_inputs += (free_inputs.empty() ? "" : ", ") + spec.var_name(v);
    if (!free_inputs.empty())
      std::printf(" (initial states that differ only in %s, which only goals read, count once)", free_inputs.c_str());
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
                 const BuildStats& build, const Solution& solution, const Verdict& verdict, const RunFigures& run) {
  const std::size_t bytes = game.memory_bytes();
  const SolveStats& s = solution.stats;
  if (format == StatsFormat::Json) {
    const nlohmann::json j = {
        {"file", config.path},
        {"realizable", verdict.realizable},
        {"semantics", to_string(verdict.semantics)},
        {"engine", config.engine},
        {"threads", run.threads},
        {"solve_threads", s.threads},
        {"states", game.num_states()},
        {"merged_variables", merged_names(spec, game)},
        {"label_only_inputs", label_only_names(spec, game)},
        {"reduced",
         {{"enabled", game.reduces_choices},
          {"label_search_leaves", build.label_search_leaves},
          {"label_assignments_dropped", build.label_assignments_dropped},
          {"identical_choices_removed", build.identical_choices_removed},
          {"dominated_choices_removed", build.dominated_choices_removed}}},
        {"label_only_outputs", label_only_output_names(spec, game)},
        {"reduced_outputs",
         {{"enabled", game.reduces_outputs},
          {"output_search_leaves", build.output_search_leaves},
          {"outputs_fixed", build.label_outputs_fixed},
          {"output_assignments_dropped", build.output_assignments_dropped}}},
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
  std::printf("choices: %zu", game.num_choices());
  if (game.reduces_choices)
    std::printf(" (reduced: %zu identical and %zu dominated choices removed)", build.identical_choices_removed,
                build.dominated_choices_removed);
  std::printf("\n");
  if (game.reduces_choices && build.label_only_inputs) {
    std::string names;
    for (const std::string& n : label_only_names(spec, game)) names += (names.empty() ? "" : ", ") + n;
    std::printf("goal-only inputs: %zu (%s), searched per move: %zu assignments reached, %zu beaten\n",
                build.label_only_inputs, names.c_str(), build.label_search_leaves, build.label_assignments_dropped);
  }
  if (game.reduces_outputs && build.label_only_outputs) {
    std::string names;
    for (const std::string& n : label_only_output_names(spec, game)) names += (names.empty() ? "" : ", ") + n;
    std::printf("goal-only outputs: %zu (%s), searched per successor: %zu assignments reached, %zu fixed, %zu beaten\n",
                build.label_only_outputs, names.c_str(), build.output_search_leaves, build.label_outputs_fixed,
                build.output_assignments_dropped);
  }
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
  if (s.threads && s.threads != run.threads)
    // Engine::solve kept a small game on the calling thread (SolveOptions::one_thread_below_edges).
    std::printf("threads: %u (the engine ran on %u: %zu edges, fewer than the %zu worth starting threads for)\n",
                run.threads, s.threads, game.num_edges(), kOneThreadBelowEdges);
  else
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
             "and names those variables; a losing state shows them as name=*. Environment\n"
             "choices that cannot change the verdict (identical ones, ones another choice\n"
             "beats for the environment, and the values of inputs only goals read) are\n"
             "dropped too; --stats counts them. --full-states keeps the full game.\n"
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
         "      that run in parallel (the others use one; a game of fewer than " +
         std::to_string(kOneThreadBelowEdges) + " edges\n"
         "      is solved on one thread, without starting any), and for enumerating the game\n"
         "      (with 2 or more, one thread searches moves while another numbers states;\n"
         "      the game is the same for every N)\n"
         "  --max-memory SIZE\n"
         "      refuse, with exit code 3 and the counts reached, a game graph that would\n"
         "      take more than SIZE bytes, or a strategy that would take the game past\n"
         "      it (before the file is written); SIZE is a number with an optional K,\n"
         "      M, G or T (powers of 1024), e.g. 512M or 4G\n"
         "      (default: half of physical memory)\n"
         "  --full-states\n"
         "      keep every valuation as its own state and every environment choice (no\n"
         "      merging, no reduction; as with --strategy)\n"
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
         "  --grow GROUP=MEMBER[,GROUP=MEMBER...]\n"
         "      replay a growth sequence (a .spec mission only): solve the mission as\n"
         "      declared, then once per --grow, in order, with those members added to\n"
         "      their groups (-GROUP=MEMBER removes one; members of corresponding groups\n"
         "      pair by position, so grow both in one step: Letters=l1,Offices=r1).\n"
         "      Prints one line per step instead of the verdict lines:\n"
         "        step K [changes]: states S, choices C, edges E, seconds T (label/\n"
         "        enumerate L, solve V), path P, realizable|unrealizable\n"
         "      where P is global, local, or local-fallback-global (reason); with\n"
         "      --stats, the warm start and attractor counts too. Exit code: the last\n"
         "      step's verdict. States are those of the game solved: a local step\n"
         "      solves on the previous graph, which may hold more than the new\n"
         "      initial states reach\n"
         "  --resolve local|global\n"
         "      with --grow: how each step is solved. local (default): reuse the\n"
         "      previous step's game when the variables and safety formulas are the\n"
         "      same (region and action members), warm-started from its winning\n"
         "      region when goals were only added; global: build and solve anew\n"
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

namespace {

std::string edits_text(const std::vector<SolveConfig::GroupEdit>& edits) {
  std::string text;
  for (const auto& e : edits)
    text += (text.empty() ? "" : ",") + std::string(e.add ? "+" : "-") + e.group + "=" + e.member;
  return text;
}

// gr1x solve FILE --grow ...: the growth replay.
int replay_growth(const SolveConfig& config) {
  if (!config.path.ends_with(".spec"))
    throw Error(ErrorKind::Usage, "--grow needs a .spec mission (groups), not '" + config.path + "'");
  ProgressLine progress;
  progress.begin("reading " + config.path);
  const Mission mission = load_mission(config.path);
  for (const auto& edits : config.grow)  // before any work
    for (const auto& e : edits)
      if (!mission.find_group(e.group))
        throw Error(ErrorKind::Usage, "--grow: the mission declares no group '" + e.group + "'");
  GroupContents groups = mission.initial_groups();
  SolveRequest request;
  request.semantics = config.semantics.value_or(Semantics::Robotics);
  request.engine = config.engine;
  request.threads = config.threads;
  request.max_memory = config.max_memory;
  request.merge_unread_variables = !config.full_states;
  request.progress = progress.callback();
  request.phase_started = [&](const std::string& phase) { progress.begin(phase); };
  std::shared_ptr<const SolveResult> previous;
  bool realizable = false;
  for (std::size_t step = 0; step <= config.grow.size(); ++step) {
    std::string changes = "as declared";
    if (step > 0) {
      const auto& edits = config.grow[step - 1];
      for (const auto& e : edits) {
        const GroupDecl* decl = mission.find_group(e.group);
        if (!decl) throw Error(ErrorKind::Usage, "--grow: the mission declares no group '" + e.group + "'");
        if (e.add) groups.add_to_group(decl->name, e.member);
        else if (!groups.remove_from_group(decl->name, e.member))
          throw Error(ErrorKind::Usage, "--grow: '" + e.member + "' is not a member of " + decl->name);
      }
      changes = edits_text(edits);
    }
    const auto t = Clock::now();
    const Spec spec = translate(mission, groups);
    const double translate_seconds = seconds_since(t);
    Resynthesis r = resolve(previous, spec, request, step == 0 ? ResolveMode::Global : config.resolve);
    progress.end();
    const SolveResult& res = *r.result;
    const GameGraph& g = res.game;
    realizable = res.verdict.realizable;
    std::string path = to_string(r.stats.path);
    if (!r.stats.fallback.empty()) path += " (" + r.stats.fallback + ")";
    std::printf("step %zu [%s]: states %zu, choices %zu, edges %zu, seconds %.6f "
                "(translate %.6f, %s %.6f, solve %.6f), path %s, %s\n",
                step, changes.c_str(), g.num_states(), g.num_choices(), g.num_edges(),
                translate_seconds + res.seconds.enumerate + res.seconds.solve, translate_seconds,
                r.path == ResolveMode::Local ? "label" : "enumerate", res.seconds.enumerate, res.seconds.solve,
                path.c_str(), realizable ? "realizable" : "unrealizable");
    if (config.stats != StatsFormat::None)
      std::printf("  winning %zu, warm start %s%s, goals copied %zu, labelled %zu, attractors %llu, edge visits %llu\n",
                  res.solution.winning.count(), r.stats.warm_start ? "yes" : "no",
                  r.stats.warm_start ? (r.stats.z_changed ? " (W shrank)" : " (W unchanged)") : "",
                  r.stats.goals_copied, r.stats.goals_labelled, static_cast<unsigned long long>(r.stats.attractors),
                  static_cast<unsigned long long>(res.solution.stats.edge_visits));
    if (config.stats != StatsFormat::None && r.stats.path == ResolvePath::LocalProduct)
      std::printf("  memory members %zu, product built in %.6f s (of the label time)\n", r.stats.memory_members,
                  r.stats.product_seconds);
    std::fflush(stdout);
    previous = std::move(r.result);
  }
  return realizable ? 10 : 20;
}

}  // namespace

int cmd_solve(const Args& args) {
  const auto start = Clock::now();
  const SolveConfig config = parse_config(args);
  if (!config.grow.empty()) return replay_growth(config);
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
  // Likewise, a strategy answers every input: only a verdict drops choices.
  request.reduce_choices = request.merge_unread_variables;
  request.reduce_outputs = request.merge_unread_variables;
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
    print_stats(config.stats, config, loaded.spec, game, result.build, result.solution, verdict, run);
  std::fflush(stdout);
  return verdict.realizable ? 10 : 20;
}

}  // namespace gr1x::cli
