// Every registered engine on hand-made games whose winning region is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "brute_force_game.hpp"
#include "gr1x/solver.hpp"

namespace gr1x {
namespace {

using test::edge_goal;
using test::make_game;
using test::state_goal;
using States = std::vector<std::uint32_t>;

// W of every engine (the parallel one with 1 and 2 threads), as state lists
// for readable failures; all must equal `expected`. The reference engine is
// left out on long chains, where its cost is (chain length) × (edges).
void expect_winning(const GameGraph& game, const States& expected, bool with_reference = true) {
  ASSERT_EQ(test::game_invariant_violation(game), "");
  for (const EngineInfo& info : engines()) {
    if (!with_reference && std::string_view(info.name) == "reference") continue;
    for (unsigned threads : {1u, 2u}) {
      SolveOptions options;
      options.threads = threads;
      const Solution sol = info.make()->solve(game, options);
      ASSERT_EQ(sol.winning.size(), game.num_states()) << info.name;
      EXPECT_EQ(sol.winning.to_vector(), expected) << "engine " << info.name << ", " << threads << " threads";
      EXPECT_EQ(sol.stats.threads, threads) << info.name;
    }
    // The small-game path (Engine::solve_on_one_thread; parallel: its kernel
    // outside any arena, running its loops inline): the same W, on one thread.
    SolveOptions small;
    small.threads = 2;
    small.one_thread_below_edges = game.num_edges() + 1;
    const Solution sol = info.make()->solve(game, small);
    EXPECT_EQ(sol.winning.to_vector(), expected) << "engine " << info.name << " on its one-thread path";
    EXPECT_EQ(sol.stats.threads, 1u) << info.name;
  }
}

TEST(Registry, ListsTheFiveEngines) {
  const auto names = engine_names();
  for (const char* name : {"graphblas", "parallel", "recycling", "reference", "sequential"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  EXPECT_THROW(make_engine("no-such-engine"), Error);
  // graphblas is a plugin (engine_plugin.hpp): the registry loads it from
  // the build tree for this test binary, which lives elsewhere.
  EXPECT_NE(make_engine("graphblas"), nullptr);
}

// A state whose bundle has no choice is won at once (the environment has no
// legal move), even when the system goal can never hold.
TEST(Engines, EnvironmentDeadlockWins) {
  GameGraph g = make_game({
      {{1}},     // 0: forced into 1
      {},        // 1: environment stuck
      {{2}},     // 2: loops without the goal
      {{2}, {1}},  // 3: the environment picks 2
      {{1, 2}},  // 4: the system picks 1
  });
  g.sys_goals = {state_goal(g, {})};
  expect_winning(g, {0, 1, 4});
}

// A choice without successors (the system has no legal answer) loses, even
// when the goal holds everywhere.
TEST(Engines, SystemDeadlockLoses) {
  GameGraph g = make_game({
      {{1}},       // 0: forced into 1
      {{}},        // 1: the system is stuck after the only input
      {{2}},       // 2: loops, goal true
      {{1}, {2}},  // 3: the environment picks 1
      {{1, 2}},    // 4: the system picks 2
  });
  expect_winning(g, {2, 4});
}

TEST(Engines, OneBuchiGoal) {
  GameGraph g = make_game({
      {{3}, {4}},  // 0: both inputs lead to winning states
      {{0}, {5}},  // 1: the environment picks the trap
      {{1, 3}},    // 2: the system picks the goal
      {{4}},       // 3: goal
      {{3, 5}},    // 4: the system returns to the goal
      {{5}},       // 5: trap without the goal
  });
  g.sys_goals = {state_goal(g, {3})};
  expect_winning(g, {0, 2, 3, 4});
}

// From 0 the environment may stay in 0 forever, but only by giving up its
// assumption Je = {1, 4}: the system waits there. From 3 it can keep Je true
// (visiting 4) and still avoid the goal 2.
TEST(Engines, EnvironmentAssumptionIsWaitedOn) {
  GameGraph g = make_game({
      {{0}, {1}},  // 0: stay (violating Je) or go on
      {{2}},       // 1: Je
      {{0}},       // 2: goal
      {{3}, {4}},  // 3
      {{3}},       // 4: Je
  });
  g.sys_goals = {state_goal(g, {2})};
  g.env_goals = {state_goal(g, {1, 4})};
  expect_winning(g, {0, 1, 2});
  // Without the assumption the environment simply stays in 0 or 3.
  g.env_goals = {state_goal(g, {0, 1, 2, 3, 4})};
  expect_winning(g, {});
}

// Two env assumptions: staying in 0 violates the first, staying in 3 the
// second; each loop is fine for the system. Going around 0→1→3→2→0 satisfies
// both and reaches the goal 2.
TEST(Engines, TwoEnvironmentAssumptions) {
  GameGraph g = make_game({
      {{0}, {1}},  // 0: Je_2 only
      {{3}},       // 1: Je_1
      {{0}},       // 2: goal, Je_1 and Je_2
      {{3}, {2}},  // 3: Je_1 only
      {{4}},       // 4: Je_1 and Je_2, never the goal
  });
  g.sys_goals = {state_goal(g, {2})};
  g.env_goals = {state_goal(g, {1, 2, 3, 4}), state_goal(g, {0, 2, 4})};
  expect_winning(g, {0, 1, 2, 3});
}

// Both goals must recur: a loop that visits only one of them loses.
TEST(Engines, TwoSystemGoals) {
  GameGraph g = make_game({
      {{1, 2}},     // 0: the system alternates between 1 (A) and 2 (B)
      {{0}},        // 1: A
      {{0}},        // 2: B
      {{4}},        // 3
      {{3}},        // 4: A — the loop 3,4 visits A only
      {{6}},        // 5
      {{5}},        // 6: B — the loop 5,6 visits B only
      {{3, 5}},     // 7: either loop, neither enough
      {{1}, {3}},   // 8: the environment picks the A-only loop
      {{0, 7}},     // 9: the system picks 0
  });
  g.sys_goals = {state_goal(g, {1, 4}), state_goal(g, {2, 6})};
  expect_winning(g, {0, 1, 2, 9});
  // With A alone, the A-only loop is enough and 7, 8 win too; 5, 6 do not.
  g.sys_goals = {state_goal(g, {1, 4})};
  expect_winning(g, {0, 1, 2, 3, 4, 7, 8, 9});
}

// Edge goals: only the transition 1 → 0 counts, so the environment looping
// 0 → 0 avoids it; a state goal {0} would be met by that loop.
TEST(Engines, EdgeGoals) {
  GameGraph g = make_game({
      {{0}, {1}},  // 0: choice 0 stays, choice 1 moves to 1
      {{0}},       // 1: choice 2 back to 0
  });
  g.sys_goals = {edge_goal(g, {{2, 0}})};
  expect_winning(g, {});
  g.sys_goals = {state_goal(g, {0})};
  expect_winning(g, {0, 1});
  // An edge assumption the loop 0 → 0 violates: the system waits in it.
  g.sys_goals = {edge_goal(g, {{2, 0}})};
  g.env_goals = {edge_goal(g, {{2, 0}})};
  expect_winning(g, {0, 1});
  // An edge assumption the loop satisfies: no waiting.
  g.env_goals = {edge_goal(g, {{0, 0}})};
  expect_winning(g, {});
}

// States that share a bundle share its choices: they enter cpre together,
// and a bundle is good only if every choice has some good successor.
TEST(Engines, SharedBundles) {
  // Bundle 0 = {0, 1}: inputs lead to 2 or to {3, 4}; bundle 1 = {2}: loops;
  // bundle 2 = {3}: loops; bundle 3 = {4}: trap. Bundle 4 = {5}: one input
  // leads only to the trap.
  GameGraph g = make_game({0, 0, 1, 2, 3, 4}, {
      {{2}, {3, 4}},
      {{2}},
      {{3}},
      {{4}},
      {{2}, {4}},
  });
  g.sys_goals = {state_goal(g, {2, 3})};
  expect_winning(g, {0, 1, 2, 3});
}

// A graph with enough states and edges that the parallel engine leaves its
// single-threaded worklist: a long ladder whose states can reach the goal
// only by the rungs, with traps on every other rung.
TEST(Engines, LargeLadder) {
  constexpr StateId kRungs = 20000;
  // State 2k: the environment picks 2k+1 or 2k+2; state 2k+1: the system
  // picks 2k+3 or the trap T. The last states loop on the goal.
  const StateId trap = 2 * kRungs + 2;
  std::vector<std::vector<std::vector<StateId>>> moves(trap + 1);
  for (StateId k = 0; k < kRungs; ++k) {
    moves[2 * k] = {{2 * k + 1}, {2 * k + 2}};
    moves[2 * k + 1] = {{2 * k + 3, trap}};
  }
  moves[2 * kRungs] = {{2 * kRungs}};
  moves[2 * kRungs + 1] = {{2 * kRungs + 1}};
  moves[trap] = {{trap}};
  GameGraph g = make_game(moves);
  g.sys_goals = {state_goal(g, {2 * kRungs, 2 * kRungs + 1})};
  States expected;
  for (StateId s = 0; s < trap; ++s) expected.push_back(s);
  expect_winning(g, expected, /*with_reference=*/false);
}

// Engine::solve times the engine: within the wall time of the call.
TEST(Engines, ReportStats) {
  GameGraph g = make_game({{{1}}, {{0}}});
  g.sys_goals = {state_goal(g, {1})};
  for (const EngineInfo& info : engines()) {
    const auto engine = info.make();
    const auto start = std::chrono::steady_clock::now();
    const Solution sol = engine->solve(g, {});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // W is every state at once: the first νZ round changes nothing.
    EXPECT_EQ(sol.stats.outer_iterations, 1u) << info.name;
    EXPECT_GE(sol.stats.inner_iterations, 1u) << info.name;
    EXPECT_GE(sol.stats.edge_visits, 2u) << info.name;
    EXPECT_GT(sol.stats.seconds, 0.0) << info.name;
    EXPECT_LE(sol.stats.seconds, wall) << info.name;
  }
}

// A chain of goal states 0 → 1 → … → k-1 that ends in a sink k off the goal:
// each νZ round removes one more state from the end, so W is empty after k
// rounds.
GameGraph shrinking_chain(StateId k) {
  std::vector<std::vector<std::vector<StateId>>> moves(k + 1);
  for (StateId s = 0; s < k; ++s) moves[s] = {{s + 1}};
  moves[k] = {{k}};
  GameGraph g = make_game(moves);
  States goal(k);
  for (StateId s = 0; s < k; ++s) goal[s] = s;
  g.sys_goals = {state_goal(g, goal)};
  return g;
}

// Every engine reports through SolveOptions::progress: with the interval at
// 0, on every νZ round (the drivers report once a round, or once per system
// goal within it), with Z only shrinking and the last report the final W.
TEST(Engines, ReportProgressEveryRound) {
  constexpr StateId kChain = 12;
  const GameGraph g = shrinking_chain(kChain);
  for (const EngineInfo& info : engines()) {
    SCOPED_TRACE(info.name);
    std::size_t calls = 0;
    std::uint64_t last_done = 0;
    SolveOptions options;
    options.progress_interval = std::chrono::milliseconds(0);
    options.progress = [&](const char* phase, std::uint64_t done, std::uint64_t total) {
      ++calls;
      EXPECT_NE(std::string(phase).find("nu-Z"), std::string::npos) << phase;
      EXPECT_EQ(total, g.num_states());
      EXPECT_GE(done, last_done);  // states out of Z: Z only shrinks
      last_done = done;
    };
    const Solution sol = info.make()->solve(g, options);
    EXPECT_EQ(sol.winning.count(), 0u);
    EXPECT_GE(sol.stats.outer_iterations, std::uint64_t{kChain}) << "the chain needs a round per state";
    EXPECT_GE(calls, sol.stats.outer_iterations);
    EXPECT_EQ(last_done, g.num_states());
  }
}

// The same solves with an interval longer than any of them: no report.
TEST(Engines, ProgressWaitsForItsInterval) {
  const GameGraph g = shrinking_chain(12);
  for (const EngineInfo& info : engines()) {
    std::size_t calls = 0;
    SolveOptions options;
    options.progress_interval = std::chrono::hours(1);
    options.progress = [&](const char*, std::uint64_t, std::uint64_t) { ++calls; };
    EXPECT_EQ(info.make()->solve(g, options).winning.count(), 0u) << info.name;
    EXPECT_EQ(calls, 0u) << info.name;
  }
}

// μY needs two νX stages: G = 0 is the goal (and Je); A = 1 waits in ¬Je or
// is sent to G; C = 2 (Je) leads to A; B = 3 waits in ¬Je or is sent to C.
// Stage 0 adds A and C (A's waiting loop), stage 1 adds B (C is in Y only
// now). Every state wins. The recycling engine's mutation (each νX started
// from the same env goal's X one stage earlier, a set too small) stops after
// stage 0 and loses B: the check that a wrong recycling start is caught.
TEST(Engines, TwoStageGameCatchesAWrongRecyclingStart) {
  GameGraph g = make_game({{{0}}, {{1}, {0}}, {{1}}, {{3}, {2}}});
  g.sys_goals = {state_goal(g, {0})};
  g.env_goals = {state_goal(g, {0, 2})};
  expect_winning(g, {0, 1, 2, 3});
  const auto recycling = make_engine("recycling");
  // On TBB (two threads), and with its loops inline (one thread, and a small
  // game on two): each path must see the wrong start.
  SolveOptions on_tbb, one_thread, small;
  on_tbb.threads = 2;
  one_thread.threads = 1;
  small.threads = 2;
  small.one_thread_below_edges = g.num_edges() + 1;
  for (const SolveOptions* options : {&on_tbb, &one_thread, &small}) {
    detail::set_recycling_mutation(true);
    const Bitset mutated = recycling->solve(g, *options).winning;
    detail::set_recycling_mutation(false);
    EXPECT_EQ(mutated.to_vector(), (States{0, 1, 2})) << "the unsound start went unnoticed, "
                                                      << options->threads << " threads";
    const Solution sound = recycling->solve(g, *options);
    EXPECT_EQ(sound.winning.to_vector(), (States{0, 1, 2, 3}));
    EXPECT_EQ(sound.stats.threads, options == &on_tbb ? 2u : 1u);
  }
}

// The records of the recycling engine stay within the memory budget: with
// no room left after the game none is kept, and W is the same.
TEST(Engines, RecyclingRecordsStayWithinTheBudget) {
  GameGraph g = make_game({{{0}}, {{1}, {0}}, {{1}}, {{3}, {2}}});
  g.sys_goals = {state_goal(g, {0})};
  g.env_goals = {state_goal(g, {0, 2})};
  const auto recycling = make_engine("recycling");
  const Solution roomy = recycling->solve(g, {});
  EXPECT_GT(roomy.stats.recycled_bytes, 0u);
  SolveOptions tight;
  tight.max_memory = g.memory_bytes();
  const Solution none = recycling->solve(g, tight);
  EXPECT_EQ(none.stats.recycled_bytes, 0u);
  EXPECT_EQ(none.winning, roomy.winning);
}

TEST(Engines, EmptyGame) {
  GameGraph g = make_game(std::vector<std::vector<std::vector<StateId>>>{}, std::vector<StateId>{});
  g.env_goals = {state_goal(g, {})};
  g.sys_goals = {state_goal(g, {})};
  for (const EngineInfo& info : engines()) EXPECT_EQ(info.make()->solve(g, {}).winning.size(), 0u) << info.name;
}

// The brute-force game of small specs, solved and decided.
class BruteForceSpec : public ::testing::Test {
 protected:
  BruteForceSpec() {
    x = spec.add_input("x");
    y = spec.add_output("y");
  }
  bool realizable(Semantics semantics = Semantics::Standard) {
    const GameGraph g = test::brute_force_game(spec);
    EXPECT_EQ(test::game_invariant_violation(g), "");
    const Bitset w = make_engine("reference")->solve(g, {}).winning;
    return decide(g, w, semantics).realizable;
  }
  FormulaId var(VarId v, bool primed = false) { return spec.formulas.var(v, primed); }
  FormulaId neg(FormulaId f) { return spec.formulas.negate(f); }
  Spec spec;
  VarId x = 0, y = 0;
};

TEST_F(BruteForceSpec, EnumeratesEveryValuation) {
  const GameGraph g = test::brute_force_game(spec);
  EXPECT_EQ(g.num_states(), 4u);
  EXPECT_EQ(g.num_choices(), 8u);
  EXPECT_EQ(g.num_edges(), 16u);
  EXPECT_EQ(g.num_init_groups(), 2u);
  EXPECT_EQ(g.init_states.size(), 4u);
  EXPECT_TRUE(realizable());
}

// The system copies x into y one step late; it must make y true infinitely
// often, which it can only if the environment makes x true infinitely often.
TEST_F(BruteForceSpec, GoalNeedsTheAssumption) {
  spec.sys_safety.push_back(spec.formulas.iff(var(y, true), var(x)));
  spec.sys_liveness.push_back(var(y));
  EXPECT_FALSE(realizable());
  spec.env_liveness.push_back(var(x));
  EXPECT_TRUE(realizable());
  EXPECT_TRUE(realizable(Semantics::Robotics));
}

// A mixed goal (an Edge goal): y must change infinitely often, and ρs lets it
// change only when x' holds.
TEST_F(BruteForceSpec, MixedGoal) {
  spec.sys_safety.push_back(spec.formulas.implies(neg(var(x, true)), spec.formulas.iff(var(y, true), var(y))));
  spec.sys_liveness.push_back(spec.formulas.exclusive_or(var(y), var(y, true)));
  {
    const GameGraph g = test::brute_force_game(spec);
    ASSERT_EQ(g.sys_goals.size(), 1u);
    EXPECT_EQ(g.sys_goals[0].kind, Goal::Kind::Edge);
  }
  EXPECT_FALSE(realizable());
  spec.env_liveness.push_back(var(x, true));
  EXPECT_TRUE(realizable());
}

// The standard and robotics modes differ when θs leaves y free but only one
// value of y wins.
TEST_F(BruteForceSpec, SemanticsDiffer) {
  spec.sys_safety.push_back(spec.formulas.iff(var(y, true), var(y)));  // y never changes
  spec.sys_liveness.push_back(var(y));
  EXPECT_TRUE(realizable(Semantics::Standard));
  EXPECT_FALSE(realizable(Semantics::Robotics));
}

TEST_F(BruteForceSpec, DeadlocksAtTheStart) {
  spec.env_safety.push_back(spec.formulas.constant(false));
  spec.sys_liveness.push_back(spec.formulas.constant(false));
  EXPECT_TRUE(realizable());  // the environment cannot move
  spec.env_safety.clear();
  spec.sys_safety.push_back(spec.formulas.constant(false));
  spec.sys_liveness.clear();
  EXPECT_FALSE(realizable());  // the system cannot answer
}

}  // namespace
}  // namespace gr1x
