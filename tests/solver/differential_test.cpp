// Differential tests: on thousands of seeded random specs every engine
// computes the same winning region as `reference`, on the brute-force graph
// and (once the enumerator exists) on build_game's graph.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

#include "brute_force_game.hpp"
#include "gr1x/solver.hpp"
#include "gr1x/strategy.hpp"
#include "random_spec.hpp"
#include "../../solver/src/fixpoint.hpp"

namespace gr1x {
namespace {

std::string describe(const Spec& spec) {
  std::ostringstream out;
  out << spec.name << ": " << spec.num_inputs() << " inputs, " << spec.num_outputs() << " outputs\n";
  auto part = [&](const char* name, const std::vector<FormulaId>& fs) {
    for (FormulaId f : fs) out << "  " << name << ' ' << to_infix(spec, f) << '\n';
  };
  part("env_init", spec.env_init);
  part("sys_init", spec.sys_init);
  part("env_safety", spec.env_safety);
  part("sys_safety", spec.sys_safety);
  part("env_liveness", spec.env_liveness);
  part("sys_liveness", spec.sys_liveness);
  return out.str();
}

struct Tally {
  int realizable = 0, unrealizable = 0;
  int w_empty = 0, w_full = 0, w_partial = 0;
  int edge_goals = 0, multi_env_goals = 0;
  void add(const GameGraph& g, const Bitset& w) {
    (decide(g, w, Semantics::Standard).realizable ? realizable : unrealizable)++;
    const std::size_t n = w.count();
    (n == 0 ? w_empty : n == g.num_states() ? w_full : w_partial)++;
    for (const auto* side : {&g.env_goals, &g.sys_goals})
      for (const Goal& goal : *side) edge_goals += goal.kind == Goal::Kind::Edge;
    multi_env_goals += g.env_goals.size() > 1;
  }
};

// Solves g with every engine but the reference (the parallel one with 1 and
// 2 threads), and with each engine's small-game path (solve_on_one_thread:
// parallel's kernel outside any arena), and compares against `expected`.
void expect_engines_agree(const GameGraph& g, const Bitset& expected, const Spec& spec) {
  ASSERT_EQ(expected.size(), g.num_states());
  for (const EngineInfo& info : engines()) {
    if (std::string_view(info.name) == "reference") continue;
    for (unsigned threads : {0u, 1u, 2u}) {  // 0: two threads asked for, the game taken as small
      if (threads == 2 && std::string_view(info.name) != "parallel" && std::string_view(info.name) != "recycling")
        continue;
      SolveOptions options;
      options.threads = threads == 0 ? 2 : threads;
      if (threads == 0) options.one_thread_below_edges = g.num_edges() + 1;
      const Bitset w = info.make()->solve(g, options).winning;
      ASSERT_EQ(w, expected) << "engine " << info.name << " ("
                             << (threads == 0 ? std::string("small-game path") : std::to_string(threads) + " threads")
                             << ") on\n" << describe(spec) << "W = " << ::testing::PrintToString(w.to_vector())
                             << "\nreference = " << ::testing::PrintToString(expected.to_vector());
    }
  }
}

TEST(Differential, EnginesMatchReferenceOnRandomSpecs) {
  constexpr std::uint64_t kSpecs = 3000;
  const auto reference = make_engine("reference");
  Tally tally;
  for (std::uint64_t seed = 0; seed < kSpecs; ++seed) {
    const Spec spec = test::random_spec(seed);
    const GameGraph g = test::brute_force_game(spec);
    ASSERT_EQ(test::game_invariant_violation(g), "") << describe(spec);
    const Bitset w = reference->solve(g, {}).winning;
    tally.add(g, w);
    expect_engines_agree(g, w, spec);
    if (HasFatalFailure()) return;
  }
  // The generator must exercise both verdicts and every shape of W, or the
  // comparison proves little.
  EXPECT_GT(tally.realizable, int(kSpecs / 10));
  EXPECT_GT(tally.unrealizable, int(kSpecs / 10));
  EXPECT_GT(tally.w_empty, int(kSpecs / 20));
  EXPECT_GT(tally.w_full, int(kSpecs / 20));
  EXPECT_GT(tally.w_partial, int(kSpecs / 10));
  EXPECT_GT(tally.edge_goals, int(kSpecs / 10));
  EXPECT_GT(tally.multi_env_goals, int(kSpecs / 10));
}

// Fewer, larger specs (up to 11 variables): longer fixpoint chains and
// graphs in which the parallel engine runs real sweeps.
TEST(Differential, EnginesMatchReferenceOnLargerSpecs) {
  test::RandomSpecOptions options;
  options.max_vars = 11;
  options.max_inputs = 5;
  const auto reference = make_engine("reference");
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Spec spec = test::random_spec(1'000'000 + seed, options);
    const GameGraph g = test::brute_force_game(spec);
    const Bitset w = reference->solve(g, {}).winning;
    expect_engines_agree(g, w, spec);
    if (HasFatalFailure()) return;
  }
}

// One of six random graphs of 3,000–5,500 states, half of them with a
// window on their successors.
GameGraph large_random_game(std::uint64_t seed) {
  test::RandomGameOptions options;
  options.states = 3000 + 500 * static_cast<std::uint32_t>(seed);
  options.window = seed % 2 ? 0 : 1000;
  return test::random_game(seed, options);
}

// Random graphs of thousands of states: frontiers large enough that the
// parallel engine runs its push and its pull levels (measured: both occur
// dozens of times over these six), not only its single-threaded worklist.
TEST(Differential, EnginesMatchReferenceOnRandomGraphs) {
  const auto reference = make_engine("reference");
  const Spec no_spec;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const GameGraph g = large_random_game(seed);
    ASSERT_EQ(test::game_invariant_violation(g), "");
    const Bitset w = reference->solve(g, {}).winning;
    const std::size_t n = w.count();
    EXPECT_GT(n, 0u) << "seed " << seed;
    EXPECT_LT(n, g.num_states()) << "seed " << seed;
    expect_engines_agree(g, w, no_spec);
    if (HasFatalFailure()) return;
  }
}

// Flagged bundles (parallel_kernel.hpp: in bundle sweeps a large bundle
// enters Y by one flag, not a mark per state) are taken only where bundles
// are large, as in the building missions; with every bundle flagged, the
// random specs and graphs above must still give the reference's W.
TEST(Differential, FlaggedBundlesMatchReference) {
  struct Restore {
    ~Restore() { detail::set_flagged_bundle_states(0); }
  } restore;
  detail::set_flagged_bundle_states(1);
  const auto reference = make_engine("reference");
  test::RandomSpecOptions larger;
  larger.max_vars = 11;
  larger.max_inputs = 5;
  for (std::uint64_t seed = 0; seed < 1040; ++seed) {
    const Spec spec = seed < 1000 ? test::random_spec(seed) : test::random_spec(1'000'000 + seed, larger);
    const GameGraph g = test::brute_force_game(spec);
    expect_engines_agree(g, reference->solve(g, {}).winning, spec);
    if (HasFatalFailure()) return;
  }
  const Spec no_spec;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const GameGraph g = large_random_game(seed);
    expect_engines_agree(g, reference->solve(g, {}).winning, no_spec);
    if (HasFatalFailure()) return;
  }
}

// The recycling engine starts νX rounds from recorded sets on these games,
// so the comparisons above test recycled starts, not only plain ones. (Few:
// about 70 over these 606 games, since random games rarely take several νZ
// rounds with νX stages in them. A wrong start, detail::set_recycling_mutation,
// changed no W here; the hand-made game of engines_test catches it.)
TEST(Differential, RecyclingStartsAreUsed) {
  const auto reference = make_engine("reference");
  const auto recycling = make_engine("recycling");
  std::uint64_t recycled = 0;
  auto check = [&](const GameGraph& g, const Spec& spec) {
    const Solution sound = recycling->solve(g, {});
    ASSERT_EQ(sound.winning, reference->solve(g, {}).winning) << describe(spec);
    recycled += sound.stats.recycled_nu_x;
  };
  test::RandomSpecOptions larger;
  larger.max_vars = 11;
  larger.max_inputs = 5;
  for (std::uint64_t seed = 0; seed < 600; ++seed) {
    const Spec spec = seed < 500 ? test::random_spec(seed) : test::random_spec(1'000'000 + seed, larger);
    check(test::brute_force_game(spec), spec);
    if (HasFatalFailure()) return;
  }
  const Spec no_spec;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    test::RandomGameOptions options;
    options.states = 3000;
    options.window = seed % 2 ? 0 : 1000;
    check(test::random_game(100 + seed, options), no_spec);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(recycled, 20u);
}

// System goals with equal sets (the reduced mailbot's letters for one
// office): every engine's W is the W without the repeats, the fixpoint
// settles a repeat with its first copy instead of recomputing it, and the
// ranks of a repeat are its first copy's.
TEST(Differential, RepeatedGoalsShareTheirAttractorsAndRanks) {
  const auto reference = make_engine("reference");
  std::uint64_t attractors_once = 0, attractors_repeated = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    test::RandomGameOptions options;
    options.states = 400;
    options.window = seed % 2 ? 0 : 100;
    const GameGraph g = test::random_game(500 + seed, options);
    GameGraph repeated = test::random_game(500 + seed, options);
    // Goals 0, 1, 0, 1, 0 (or 0, 0, 0): each repeat's first copy comes first.
    std::vector<std::uint32_t> first;
    repeated.sys_goals.clear();
    for (std::uint32_t k = 0; k < 5; ++k) {
      first.push_back(static_cast<std::uint32_t>(k % g.sys_goals.size()));
      repeated.sys_goals.push_back(g.sys_goals[first.back()]);
    }
    ASSERT_EQ(test::game_invariant_violation(repeated), "");
    const Bitset w = reference->solve(g, {}).winning;
    for (const EngineInfo& info : engines()) {
      const Solution sol = info.make()->solve(repeated, {});
      ASSERT_EQ(sol.winning, w) << "engine " << info.name << ", seed " << seed;
      if (std::string_view(info.name) == "sequential") {
        attractors_repeated += sol.stats.goal_attractors;
        attractors_once += info.make()->solve(g, {}).stats.goal_attractors;
      }
    }
    if (!w.any()) continue;
    const SystemRanks once(g, w), shared(repeated, w);
    for (StateId s = 0; s < g.num_states(); ++s) {
      if (!w.test(s)) continue;
      const BundleId b = g.state_bundle[s];
      for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c)
        for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e)
          for (std::uint32_t j = 0; j < first.size(); ++j)
            ASSERT_EQ(shared.move_class(s, j, e), once.move_class(s, first[j], e))
                << "seed " << seed << ", state " << s << ", goal " << j;
    }
  }
  // Recomputing every repeat would take about 5 / 2 times the attractors.
  EXPECT_GT(attractors_once, 0u);
  EXPECT_LT(attractors_repeated, attractors_once * 3 / 2);
}

TEST(Differential, RandomSpecsAreReproducible) {
  const Spec a = test::random_spec(42), b = test::random_spec(42);
  EXPECT_EQ(describe(a), describe(b));
  EXPECT_NE(describe(a), describe(test::random_spec(43)));
}

// build_game's graph against the brute-force one: the same reachable
// valuations, the same W state by state, the same verdicts.
TEST(Differential, BuildGameMatchesBruteForce) {
  try {
    build_game(test::random_spec(0));
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Internal && std::string(e.what()).find("not implemented") != std::string::npos)
      GTEST_SKIP() << "build_game is not implemented yet";
    throw;
  }
  constexpr std::uint64_t kSpecs = 1500;
  const auto engine = make_engine("sequential");
  for (std::uint64_t seed = 0; seed < kSpecs; ++seed) {
    const Spec spec = test::random_spec(seed);
    const GameGraph expected = test::brute_force_game(spec);
    const GameGraph actual = build_game(spec);
    ASSERT_EQ(test::game_invariant_violation(actual), "") << describe(spec);
    ASSERT_EQ(actual.num_states(), expected.num_states()) << describe(spec);
    std::map<std::uint64_t, StateId> by_valuation;
    for (StateId s = 0; s < expected.num_states(); ++s) by_valuation[expected.valuations[s]] = s;
    const Bitset w_expected = engine->solve(expected, {}).winning;
    const Bitset w_actual = engine->solve(actual, {}).winning;
    for (StateId s = 0; s < actual.num_states(); ++s) {
      auto it = by_valuation.find(actual.valuations[s * actual.words_per_state]);
      ASSERT_NE(it, by_valuation.end()) << "state " << s << " is not reachable by brute force in\n" << describe(spec);
      ASSERT_EQ(w_actual.test(s), w_expected.test(it->second))
          << "W differs at valuation " << actual.valuations[s * actual.words_per_state] << " in\n" << describe(spec);
    }
    for (Semantics sem : {Semantics::Standard, Semantics::Robotics})
      ASSERT_EQ(decide(actual, w_actual, sem).realizable, decide(expected, w_expected, sem).realizable)
          << to_string(sem) << " verdict in\n" << describe(spec);
  }
}

// fixpoint::predecessor_edges gives entry k of state t's predecessor list
// the edge of choice pred_choices[k] into t: in one checked pass when every
// list is in choice order (as the enumerator and random_game build them),
// else by sorting. With the lists reversed the sort must answer, and the
// engines' W stays the reference's; the mutation (the one pass unchecked)
// must get the reversed lists wrong.
TEST(Differential, PredecessorEdgesFollowTheirLists) {
  auto wrong_entries = [](const GameGraph& g) {
    const std::vector<EdgeId> edges = fixpoint::predecessor_edges(g);
    std::size_t wrong = edges.size() == g.num_edges() ? 0 : 1;
    for (StateId t = 0; t < g.num_states() && !wrong; ++t)
      for (std::uint32_t k = g.pred_begin[t]; k < g.pred_begin[t + 1]; ++k) {
        const EdgeId e = edges[k];
        const ChoiceId c = g.pred_choices[k];
        wrong += e < g.choice_edges[c] || e >= g.choice_edges[c + 1] || g.successors[e] != t;
      }
    return wrong;
  };
  const auto reference = make_engine("reference");
  std::size_t reordered = 0, edge_goal_games = 0, mutation_caught = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    test::RandomGameOptions options;
    options.states = 500;
    options.window = seed % 2 ? 0 : 50;
    const GameGraph g = test::random_game(900 + seed, options);
    EXPECT_EQ(wrong_entries(g), 0u) << "seed " << seed;
    GameGraph reversed = g;
    for (StateId t = 0; t < g.num_states(); ++t) {
      const auto begin = reversed.pred_choices.begin() + g.pred_begin[t];
      const auto end = reversed.pred_choices.begin() + g.pred_begin[t + 1];
      reordered += end - begin > 1 && *begin != *(end - 1);
      std::reverse(begin, end);
    }
    ASSERT_EQ(test::game_invariant_violation(reversed), "");
    EXPECT_EQ(wrong_entries(reversed), 0u) << "seed " << seed;
    const bool edge_goals = std::any_of(g.env_goals.begin(), g.env_goals.end(),
                                        [](const Goal& goal) { return goal.kind == Goal::Kind::Edge; });
    edge_goal_games += edge_goals;
    if (edge_goals) expect_engines_agree(reversed, reference->solve(reversed, {}).winning, Spec{});
    detail::set_predecessor_edges_mutation(true);
    mutation_caught += wrong_entries(reversed) > 0;
    detail::set_predecessor_edges_mutation(false);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(reordered, 100u);
  EXPECT_GT(edge_goal_games, 3u);
  EXPECT_EQ(mutation_caught, 20u) << "the unchecked order went unnoticed";
}

}  // namespace
}  // namespace gr1x
