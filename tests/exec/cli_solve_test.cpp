// `gr1x solve` end to end: usage errors, input errors, verdicts and exit
// codes on shipped specs, --stats, --help.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "gr1x/solver.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

using test::run_gr1x;

constexpr int kRealizable = 10, kUnrealizable = 20, kBadInput = 2, kResource = 3;

std::string slugs(const std::string& name) { return "'" + test::data_path("slugs/" + name + ".slugsin") + "'"; }

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A spec file in /tmp that is removed when the test ends.
class TempSpec {
 public:
  explicit TempSpec(const std::string& text, const std::string& extension = ".slugsin") {
    char name[] = "/tmp/gr1x-cli-solve-XXXXXX";
    const int fd = mkstemp(name);
    EXPECT_GE(fd, 0);
    if (fd >= 0) close(fd);
    std::remove(name);
    path_ = std::string(name) + extension;
    std::ofstream(path_) << text;
  }
  ~TempSpec() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// ---------------------------------------------------------------------------
// Usage errors: exit code 2 and a message naming the problem.

struct UsageCase {
  const char* args;
  const char* message;  // expected on stderr
};

class SolveUsageErrors : public testing::TestWithParam<UsageCase> {};

TEST_P(SolveUsageErrors, ExitsTwoWithAMessage) {
  const auto r = run_gr1x(std::string("solve ") + GetParam().args);
  EXPECT_EQ(r.exit_code, kBadInput) << r.err;
  EXPECT_TRUE(contains(r.err, GetParam().message)) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

const std::string kSmall = slugs("semantics_diference");

INSTANTIATE_TEST_SUITE_P(
    Cli, SolveUsageErrors,
    testing::Values(UsageCase{"", "missing FILE"}, UsageCase{"a.slugsin b.slugsin", "unexpected argument 'b.slugsin'"},
                    UsageCase{"x.slugsin --frobnicate", "unknown option '--frobnicate'; known options: --semantics"},
                    UsageCase{"x.slugsin --engine", "option --engine needs a value"},
                    UsageCase{"x.slugsin --engine=", "option --engine needs a non-empty value"},
                    UsageCase{"x.slugsin --engine fastest", "unknown engine 'fastest' (known: "},
                    UsageCase{"x.slugsin --semantics optimistic",
                              "--semantics expects one of standard, robotics, got 'optimistic'"},
                    UsageCase{"x.slugsin --semantics=", "needs a non-empty value"},
                    UsageCase{"x.slugsin --threads 0", "--threads expects a whole number from 1 to 4096, got '0'"},
                    UsageCase{"x.slugsin --threads two", "--threads expects a whole number"},
                    UsageCase{"x.slugsin --max-memory 4Q", "--max-memory expects a size such as 4096, 512M or 4G"},
                    UsageCase{"x.slugsin --max-memory=-1G", "--max-memory expects a size"},
                    UsageCase{"x.slugsin --max-memory 0", "--max-memory must be at least 1 byte"},
                    UsageCase{"x.slugsin --stats=xml", "--stats expects one of text, json, got 'xml'"},
                    UsageCase{"x.slugsin --format dot", "--format needs --strategy OUT or --counter-strategy OUT"},
                    UsageCase{"x.slugsin --strategy s.txt --format pdf",
                              "--format expects one of gr1x-json, slugs-json, aut, dot, got 'pdf'"}));

TEST(SolveUsage, UnknownEngineListsTheRegisteredOnes) {
  const auto r = run_gr1x("solve " + kSmall + " --engine nope");
  EXPECT_EQ(r.exit_code, kBadInput);
  for (const auto& name : engine_names()) EXPECT_TRUE(contains(r.err, name)) << r.err;
}

// ---------------------------------------------------------------------------
// Input errors: exit code 2 with file:line:column.

TEST(SolveInput, MissingFile) {
  const auto r = run_gr1x("solve /nonexistent/spec.slugsin");
  EXPECT_EQ(r.exit_code, kBadInput);
  EXPECT_TRUE(contains(r.err, "/nonexistent/spec.slugsin")) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(SolveInput, UnknownExtension) {
  const auto r = run_gr1x("solve spec.txt");
  EXPECT_EQ(r.exit_code, kBadInput);
  EXPECT_TRUE(contains(r.err, "expected a .slugsin or .spec file")) << r.err;
}

TEST(SolveInput, ParseErrorNamesFileLineColumn) {
  const TempSpec spec("[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\n| x' & y\n");
  const auto r = run_gr1x("solve '" + spec.path() + "'");
  EXPECT_EQ(r.exit_code, kBadInput) << r.err;
  EXPECT_TRUE(contains(r.err, spec.path() + ":6:9: expected the second operand of '&'")) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(SolveInput, UndeclaredVariable) {
  const TempSpec spec("[INPUT]\nx\n[ENV_INIT]\n! z\n");
  const auto r = run_gr1x("solve '" + spec.path() + "'");
  EXPECT_EQ(r.exit_code, kBadInput);
  EXPECT_TRUE(contains(r.err, spec.path() + ":4:3: undeclared variable 'z'")) << r.err;
}

// ---------------------------------------------------------------------------
// Verdicts and exit codes (docs/semantics.md §7, docs/formats.md "Exit codes").

struct VerdictCase {
  const char* spec;
  const char* engine;  // "" = default
  bool realizable_standard;
  bool realizable_robotics;
};

class SolveVerdicts : public testing::TestWithParam<VerdictCase> {};

TEST_P(SolveVerdicts, BothSemantics) {
  const auto& c = GetParam();
  const std::string engine = *c.engine ? std::string(" --engine ") + c.engine : "";
  for (const char* semantics : {"standard", "robotics"}) {
    SCOPED_TRACE(semantics);
    const bool realizable = std::string(semantics) == "standard" ? c.realizable_standard : c.realizable_robotics;
    const auto r = run_gr1x("solve " + slugs(c.spec) + " --semantics " + semantics + engine);
    EXPECT_EQ(r.exit_code, realizable ? kRealizable : kUnrealizable) << r.err;
    EXPECT_EQ(first_line(r.out), realizable ? "realizable" : "unrealizable") << r.out << r.err;
    EXPECT_TRUE(contains(r.out, std::string("\nsemantics: ") + semantics + "\n")) << r.out;
    EXPECT_EQ(contains(r.out, "losing initial"), !realizable) << r.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Cli, SolveVerdicts,
                         testing::Values(VerdictCase{"semantics_diference", "", true, false},
                                         VerdictCase{"semantics_diference", "reference", true, false},
                                         VerdictCase{"semantics_diference", "sequential", true, false},
                                         VerdictCase{"semantics_diference", "parallel", true, false},
                                         VerdictCase{"optimisticRecoveryTest", "", true, false},
                                         VerdictCase{"unrealizable1", "", false, false},
                                         VerdictCase{"unrealizable_waiter", "sequential", false, false},
                                         VerdictCase{"firefighting", "", true, true},
                                         VerdictCase{"single_robot_scenario", "reference", true, true}),
                         [](const testing::TestParamInfo<VerdictCase>& p) {
                           return std::string(p.param.spec) + "_" + (*p.param.engine ? p.param.engine : "default");
                         });

TEST(SolveVerdict, SlugsinDefaultsToStandard) {
  const auto r = run_gr1x("solve " + kSmall);
  EXPECT_EQ(r.exit_code, kRealizable) << r.err;
  EXPECT_EQ(r.out, "realizable\nsemantics: standard\n");
}

TEST(SolveVerdict, LtlmopSpecDefaultsToRobotics) {
  const auto r = run_gr1x("solve '" + test::data_path("ltlmop/firefighting/firefighting.spec") + "'");
  EXPECT_EQ(r.exit_code, kRealizable) << r.err;
  EXPECT_EQ(first_line(r.out), "realizable");
  EXPECT_TRUE(contains(r.out, "\nsemantics: robotics\n")) << r.out;
}

TEST(SolveVerdict, UnrealizableListsTheLosingInitialStates) {
  // Robotics: both initial states with bit0=0 lose (bit0 must hold from the
  // start). Only goals read person, so they count once (reduced choices).
  auto r = run_gr1x("solve " + kSmall + " --semantics=robotics");
  EXPECT_EQ(r.exit_code, kUnrealizable);
  EXPECT_TRUE(contains(r.out, "losing initial states: 1 of 2 (initial states that differ only in person, which only "
                              "goals read, count once)\n"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "  person=* bit0=0\n")) << r.out;
  r = run_gr1x("solve " + kSmall + " --semantics=robotics --full-states");
  EXPECT_TRUE(contains(r.out, "losing initial states: 2 of 4\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  person=0 bit0=0\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  person=1 bit0=0\n")) << r.out;
  // Standard: the losing initial inputs, by their input values.
  r = run_gr1x("solve " + slugs("unrealizable1"));
  EXPECT_EQ(r.exit_code, kUnrealizable);
  EXPECT_TRUE(contains(r.out, "losing initial inputs: 1 of 1")) << r.out;
  EXPECT_TRUE(contains(r.out, "  a=0 b=0\n")) << r.out;
}

// The sensor s is read only as s': states that differ only in s are merged,
// unless a strategy is asked for or --full-states says not to.
const char* const kUnreadSensor =
    "[INPUT]\ns\n[OUTPUT]\ny\n[SYS_TRANS]\n! ^ y' s'\n[SYS_LIVENESS]\ny\n";

TEST(SolveVerdict, StatesThatDifferOnlyInUnreadVariablesAreMerged) {
  const TempSpec spec(kUnreadSensor);
  auto r = run_gr1x("solve " + spec.path() + " --semantics=robotics --stats");
  EXPECT_EQ(r.exit_code, kUnrealizable) << r.err;
  EXPECT_TRUE(contains(r.out, "losing initial states: 2 of 2 (states that differ only in s, which nothing reads, count once)\n"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "  s=* y=0\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "states: 2 (merged: states that differ only in s count once)\n")) << r.out;

  r = run_gr1x("solve " + spec.path() + " --semantics=robotics --full-states --stats=json");
  EXPECT_EQ(r.exit_code, kUnrealizable) << r.err;
  EXPECT_TRUE(contains(r.out, "losing initial states: 4 of 4\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  s=1 y=0\n")) << r.out;
  const auto stats = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(stats.at("states").get<int>(), 4);
  EXPECT_TRUE(stats.at("merged_variables").empty());

  // Standard semantics lists the initial inputs whole, merged or not.
  r = run_gr1x("solve " + spec.path() + " --stats=json");
  EXPECT_EQ(r.exit_code, kUnrealizable) << r.err;
  EXPECT_TRUE(contains(r.out, "losing initial inputs: 2 of 2")) << r.out;
  EXPECT_TRUE(contains(r.out, "  s=0\n  s=1\n")) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out.substr(r.out.find('{'))).at("merged_variables"), nlohmann::json::array({"s"}));

  // A strategy needs every value: no merging.
  const TempSpec counter("", ".json");
  r = run_gr1x("solve " + spec.path() + " --counter-strategy '" + counter.path() + "' --stats=json");
  EXPECT_EQ(r.exit_code, kUnrealizable) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out.substr(r.out.find('{'))).at("states").get<int>(), 4);
}

TEST(SolveVerdict, OptionsAfterDoubleDashAreFiles) {
  const auto r = run_gr1x("solve --threads=1 -- " + kSmall);
  EXPECT_EQ(r.exit_code, kRealizable) << r.err;
}

TEST(SolveVerdict, StrategyOptionsAreHandedToTheWriterAfterTheVerdict) {
  const TempSpec strategy("", ".json"), counter("", ".txt");
  auto r = run_gr1x("solve " + slugs("firefighting") + " --strategy '" + strategy.path() + "' --stats=json");
  EXPECT_EQ(r.exit_code, kRealizable) << r.err;
  EXPECT_EQ(first_line(r.out), "realizable");
  EXPECT_TRUE(contains(r.err, strategy.path())) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(test::read_file(strategy.path())));
  // The writing is timed, as a phase of its own within the total.
  const auto seconds = nlohmann::json::parse(r.out.substr(r.out.find('{'))).at("seconds");
  EXPECT_GT(seconds.at("strategy").get<double>(), 0);
  EXPECT_LE(seconds.at("strategy").get<double>(), seconds.at("total").get<double>());
  // The format option is parsed here and passed on.
  r = run_gr1x("solve " + slugs("unrealizable1") + " --counter-strategy=" + counter.path() + " --format aut");
  EXPECT_EQ(r.exit_code, kUnrealizable) << r.err;
  EXPECT_TRUE(contains(test::read_file(counter.path()), "State 0")) << test::read_file(counter.path());
}

// ---------------------------------------------------------------------------
// Limits, stats, progress, help.

TEST(SolveLimits, MaxMemoryRefusesWithExitThree) {
  const auto r = run_gr1x("solve " + slugs("firefighting") + " --max-memory 1K");  // needs about 4 KiB
  EXPECT_EQ(r.exit_code, kResource) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "--max-memory")) << r.err;
  // A generous budget in either option form is accepted.
  EXPECT_EQ(run_gr1x("solve " + slugs("firefighting") + " --max-memory=512M").exit_code, kRealizable);
  EXPECT_EQ(run_gr1x("solve " + slugs("firefighting") + " --max-memory 1.5GiB").exit_code, kRealizable);
}

TEST(SolveStats, TextFollowsTheVerdict) {
  const auto r = run_gr1x("solve " + slugs("firefighting") + " --stats --engine sequential");
  EXPECT_EQ(r.exit_code, kRealizable) << r.err;
  EXPECT_EQ(first_line(r.out), "realizable");
  for (const char* key : {"\nstates: ", "\nbundles: ", "\nchoices: ", "\nedges: ", "\nbytes: ", " per state, ",
                          " per edge", "\nseconds: parse ", ", enumerate ", ", solve ", ", total ",
                          "\nfixpoint iterations: outer ", "\nedge visits: ", "\nengine: sequential\n", "\nthreads: "})
    EXPECT_TRUE(contains(r.out, key)) << key << " in\n" << r.out;
  EXPECT_FALSE(contains(r.out, "\nstates: 0\n")) << r.out;
}

// A game this small is solved on the calling thread (kOneThreadBelowEdges),
// and --stats says so rather than claiming the threads asked for.
TEST(SolveStats, SaysWhenTheEngineRanOnOneThread) {
  const auto r = run_gr1x("solve " + kSmall + " --stats --threads 2");
  EXPECT_TRUE(contains(r.out, "\nthreads: 2 (the engine ran on 1: ")) << r.out;
  const auto j = run_gr1x("solve " + kSmall + " --stats=json --threads 2");
  const std::size_t brace = j.out.find('{');
  ASSERT_NE(brace, std::string::npos) << j.out;
  const auto json = nlohmann::json::parse(j.out.substr(brace));
  EXPECT_EQ(json.at("threads"), 2);
  EXPECT_EQ(json.at("solve_threads"), 1);
}

TEST(SolveStats, JsonIsOneObjectAfterTheVerdict) {
  const auto r = run_gr1x("solve " + kSmall + " --semantics robotics --stats=json --threads 1");
  EXPECT_EQ(r.exit_code, kUnrealizable) << r.err;
  ASSERT_EQ(first_line(r.out), "unrealizable");
  const std::size_t brace = r.out.find('{');
  ASSERT_NE(brace, std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(brace));
  EXPECT_EQ(j.at("realizable"), false);
  EXPECT_EQ(j.at("semantics"), "robotics");
  EXPECT_EQ(j.at("engine"), "parallel");
  EXPECT_EQ(j.at("threads"), 1);
  EXPECT_EQ(j.at("solve_threads"), 1);
  EXPECT_EQ(j.at("states"), 4);
  EXPECT_EQ(j.at("initial_states"), 2);  // person is read by goals alone: θ leaves it free
  EXPECT_EQ(j.at("reduced").at("enabled"), true);
  EXPECT_EQ(j.at("winning_states"), 2);
  EXPECT_GT(j.at("edges").get<long>(), 0);
  EXPECT_GT(j.at("bytes").get<long>(), 0);
  EXPECT_GT(j.at("bytes_per_state").get<double>(), 0);
  // The phases ran one after the other within the total; no strategy was asked for.
  double phases = 0;
  for (const char* phase : {"parse", "enumerate", "solve"}) {
    EXPECT_GT(j.at("seconds").at(phase).get<double>(), 0) << phase;
    phases += j.at("seconds").at(phase).get<double>();
  }
  EXPECT_EQ(j.at("seconds").at("strategy").get<double>(), 0);
  EXPECT_LE(phases, j.at("seconds").at("total").get<double>() * (1 + 1e-9));
  EXPECT_GE(j.at("iterations").at("outer").get<long>(), 1);
  EXPECT_TRUE(j.contains("edge_visits"));
  EXPECT_TRUE(j.contains("bundles"));
  EXPECT_TRUE(j.contains("choices"));
}

TEST(SolveProgress, NothingOnStderrWhenItIsNotATerminal) {
  const auto r = run_gr1x("solve " + slugs("firefighting"));
  EXPECT_EQ(r.exit_code, kRealizable);
  EXPECT_EQ(r.err, "");
}

TEST(SolveHelp, ListsEveryOptionEngineAndExitCode) {
  const auto r = run_gr1x("solve --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* text : {"usage: gr1x solve FILE",
                           "--semantics standard|robotics",
                           "--engine NAME",
                           "--threads N",
                           "--stats",
                           "--stats=json",
                           "--max-memory SIZE",
                           "half of physical memory",
                           "--strategy OUT",
                           "--counter-strategy OUT",
                           "--format gr1x-json|slugs-json|aut|dot",
                           "default: parallel",
                           "default: standard for",
                           "robotics for .spec",
                           "  10  realizable",
                           "  20  unrealizable",
                           "  2   bad input or usage",
                           "  3   resource limit",
                           "  4   internal error",
                           "only when stderr is a terminal"})
    EXPECT_TRUE(contains(r.out, text)) << text;
  for (const auto& e : engines()) {
    EXPECT_TRUE(contains(r.out, e.name)) << e.name;
    EXPECT_TRUE(contains(r.out, e.description)) << e.description;
  }
  EXPECT_EQ(run_gr1x("help solve").out, r.out);
}

}  // namespace
}  // namespace gr1x
