// solve_spec(): the one pipeline from a spec to a verdict resolves each
// option once, reports what it used, and gives what the steps give alone.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "gr1x/pipeline.hpp"
#include "gr1x/slugsin.hpp"
#include "brute_force_game.hpp"
#include "evasion_spec.hpp"
#include "mailbot_spec.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

Spec slugs(const std::string& name) { return read_slugsin_file(test::data_path("slugs/" + name + ".slugsin")); }

TEST(SolveSpec, GivesWhatTheStepsGiveAlone) {
  const Spec spec = slugs("optimisticRecoveryTest");  // realizable in standard semantics only
  for (Semantics semantics : {Semantics::Standard, Semantics::Robotics})
    for (const std::string& engine : engine_names()) {
      SCOPED_TRACE(engine + ", " + to_string(semantics));
      SolveRequest request;
      request.semantics = semantics;
      request.engine = engine;
      request.threads = 1;
      const SolveResult r = solve_spec(spec, request);
      BuildOptions build;
      build.threads = 1;
      const GameGraph game = build_game(spec, build);
      EXPECT_EQ(test::graph_difference(r.game, game), "");
      const Bitset w = make_engine("reference")->solve(game, {}).winning;
      EXPECT_TRUE(r.solution.winning == w);
      EXPECT_EQ(r.verdict.realizable, decide(game, w, semantics).realizable);
      EXPECT_EQ(r.verdict.realizable, semantics == Semantics::Standard);
      EXPECT_EQ(r.verdict.semantics, semantics);
      EXPECT_EQ(r.engine, engine);
    }
}

TEST(SolveSpec, ResolvesEachOptionOnce) {
  SolveRequest request;  // every option at its default
  const SolveResult r = solve_spec(slugs("firefighting"), request);
  EXPECT_EQ(r.engine, kDefaultEngine);
  EXPECT_EQ(r.threads, resolve_threads(0));
  EXPECT_GE(r.threads, 1u);
  EXPECT_EQ(r.memory_budget, default_memory_budget());
  request.threads = 2;
  request.max_memory = std::size_t{64} << 20;
  const SolveResult two = solve_spec(slugs("firefighting"), request);
  EXPECT_EQ(two.threads, 2u);
  EXPECT_EQ(two.memory_budget, std::size_t{64} << 20);
  EXPECT_EQ(test::graph_difference(r.game, two.game), "");
}

// A game below kOneThreadBelowEdges is solved on the calling thread (no TBB
// started); a bigger one on the threads asked for. The same W either way.
TEST(SolveSpec, SolvesSmallGamesOnOneThread) {
  SolveRequest request;
  request.threads = 2;
  request.semantics = Semantics::Robotics;
  request.merge_unread_variables = request.reduce_choices = request.reduce_outputs = true;  // as gr1x solve
  bench::MailbotSpecOptions mailbot;
  mailbot.letters = 8;
  mailbot.regions = 300;
  bench::EvasionSpecOptions evasion;  // 1.17 M edges
  evasion.width = 8;
  evasion.doors = 10;
  const std::vector<std::pair<Spec, bool>> specs = {{bench::make_mailbot_spec(mailbot), true},
                                                    {bench::make_evasion_spec(evasion), false}};
  for (const auto& [spec, expect_small] : specs) {
    const SolveResult r = solve_spec(spec, request);
    const bool small = r.game.num_edges() < kOneThreadBelowEdges;
    EXPECT_EQ(small, expect_small) << r.game.num_edges() << " edges";
    EXPECT_EQ(r.threads, 2u);
    EXPECT_EQ(r.solution.stats.threads, small ? 1u : 2u) << r.game.num_edges() << " edges";
    EXPECT_TRUE(r.verdict.realizable);
    SolveOptions threaded;  // one_thread_below_edges 0: parallel's own kernel, in an arena of 2
    threaded.threads = 2;
    const Solution direct = make_engine("parallel")->solve(r.game, threaded);
    EXPECT_EQ(direct.stats.threads, 2u);
    EXPECT_TRUE(r.solution.winning == direct.winning) << r.game.num_edges() << " edges";
  }
}

TEST(SolveSpec, MergesWhenAsked) {
  SolveRequest request;
  request.merge_unread_variables = true;
  const SolveResult merged = solve_spec(slugs("firefighting"), request);
  request.merge_unread_variables = false;
  const SolveResult full = solve_spec(slugs("firefighting"), request);
  EXPECT_TRUE(merged.game.merges_unread_variables);
  EXPECT_FALSE(full.game.merges_unread_variables);
  EXPECT_LT(merged.game.num_states(), full.game.num_states());
  EXPECT_EQ(merged.verdict.realizable, full.verdict.realizable);
}

// The phases are announced in order, and each is timed around the step it names.
TEST(SolveSpec, AnnouncesAndTimesItsPhases) {
  std::vector<std::string> phases;
  SolveRequest request;
  request.engine = "sequential";
  request.phase_started = [&](const std::string& phase) { phases.push_back(phase); };
  const SolveResult r = solve_spec(slugs("networks"), request);
  EXPECT_EQ(phases, (std::vector<std::string>{"enumerating the game", "solving (sequential engine)"}));
  EXPECT_GT(r.build.seconds, 0);
  EXPECT_LE(r.build.seconds, r.seconds.enumerate);
  EXPECT_GT(r.solution.stats.seconds, 0);
  EXPECT_LE(r.solution.stats.seconds, r.seconds.solve);
  EXPECT_GT(r.build.search_nodes, 0u);
  EXPECT_GT(r.build.bundle_support, 0u);
}

TEST(SolveSpec, RefusesAnUnknownEngineBeforeAnyWork) {
  bool started = false;
  SolveRequest request;
  request.engine = "no-such-engine";
  request.phase_started = [&](const std::string&) { started = true; };
  try {
    solve_spec(slugs("firefighting"), request);
    FAIL() << "expected a usage error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("no-such-engine"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(started);
}

TEST(SolveSpec, RefusesPastTheBudget) {
  SolveRequest request;
  request.max_memory = 1024;
  try {
    solve_spec(slugs("networks"), request);
    FAIL() << "expected a resource error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource) << e.what();
  }
}

}  // namespace
}  // namespace gr1x
