#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "../../solver/src/enumerate_finish.hpp"
#include "brute_force_game.hpp"
#include "gr1x/game.hpp"
#include "gr1x/ltlmop.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/solver.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

// The predecessor index (pred_begin, pred_choices) read back against the
// edges: per state, the choices with an edge into it, one entry per edge,
// in choice order.
std::string predecessor_difference(const GameGraph& g) {
  std::vector<std::vector<ChoiceId>> expected(g.num_states());
  for (ChoiceId c = 0; c < g.num_choices(); ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) expected[g.successors[e]].push_back(c);
  if (g.pred_begin.size() != g.num_states() + 1) return "pred_begin has " + std::to_string(g.pred_begin.size());
  for (StateId t = 0; t < g.num_states(); ++t) {
    const std::vector<ChoiceId> got(g.pred_choices.begin() + g.pred_begin[t], g.pred_choices.begin() + g.pred_begin[t + 1]);
    if (got != expected[t])
      return "state " + std::to_string(t) + ": " + std::to_string(got.size()) + " predecessors, expected " +
             std::to_string(expected[t].size());
  }
  return "";
}

// Most of this game's edges come from successor lists that earlier choices
// made (GraphBuilder counts their in-degrees per list use, at finish()):
// an in-degree left out or counted twice misplaces every list after it.
TEST(GraphBuilder, PredecessorsOfSharedListsAreCounted) {
  const Spec s =
      read_slugsin_file(test::data_path("slugs/example_outermost_fixed_point_unrealizability.slugsin"));
  for (unsigned threads : {1u, 2u}) {
    BuildOptions opt;
    opt.threads = threads;
    const GameGraph g = build_game(s, opt);
    EXPECT_EQ(g.num_edges(), 804192u);
    EXPECT_EQ(predecessor_difference(g), "") << threads << " threads";
  }
}

// Every choice of these games takes a shared successor list. CleanRooms'
// states are all in one list but the two initial ones, and its lists are
// taken 60 times each on average: build_indexes() copies their
// predecessors from the lists' uses instead of sorting the edges
// (example_outermost, above, has both kinds of states). water_reservoir's
// lists are taken a few times each: sorted.
TEST(GraphBuilder, PredecessorsCopiedFromSharedListsMatchTheEdges) {
  for (const char* file : {"ltlmop/CleanRooms/iRobotCreatewithpickup.spec", "slugs/water_reservoir.slugsin"}) {
    const std::string path = test::data_path(file);
    const Spec s = path.ends_with(".spec") ? load_ltlmop_spec(path) : read_slugsin_file(path);
    for (unsigned threads : {1u, 2u}) {
      BuildOptions opt;
      opt.threads = threads;
      opt.parallel_from_edges = 0;
      const GameGraph g = build_game(s, opt);
      EXPECT_GT(g.num_edges(), 3000u) << file;
      EXPECT_EQ(predecessor_difference(g), "") << file << ", " << threads << " threads";
    }
  }
}

// A graph built by hand for build_indexes(): 30 choices of bundles 0 (the
// first 15) and 1 take lists[0], except every fifth from the second, which
// takes lists[1], and every fifth from the fourth, lists[2]. With
// `with_lists`, the builder's lists are handed over as well.
enumeration::BuiltGraph hand_built_graph(const std::vector<std::vector<StateId>>& lists,
                                          std::initializer_list<BundleId> state_bundle, bool with_lists) {
  enumeration::BuiltGraph built;
  GameGraph& g = built.graph;
  const std::size_t n = state_bundle.size();
  g.state_bundle = state_bundle;
  g.bundle_choices = {0, 15, 30};
  g.choice_edges.push_back(0);
  g.pred_begin.resize(n + 1, 0);  // in-degrees at t + 1
  for (std::uint32_t c = 0; c < 30; ++c) {
    const std::uint32_t l = c % 5 == 1 ? 1 : c % 5 == 3 ? 2 : 0;
    for (StateId t : lists[l]) {
      g.successors.push_back(t);
      ++g.pred_begin[t + 1];
    }
    g.choice_edges.push_back(static_cast<EdgeId>(g.successors.size()));
    g.choice_bundle.push_back(c < 15 ? 0 : 1);
    if (with_lists) built.choice_lists.push_back(l);
  }
  if (with_lists) {
    built.list_begin.push_back(0);
    for (const auto& list : lists) {
      built.list_states.insert(built.list_states.end(), list.begin(), list.end());
      built.list_begin.push_back(static_cast<std::uint32_t>(built.list_states.size()));
    }
  }
  return built;
}

// build_indexes() on a graph built by hand: 30 choices take lists {1, 2},
// {2, 3} and {3}, the first 18 times. State 1 is in one list (its
// predecessors are copied from that list's uses), 2 and 3 in two (counted
// edge by edge), 0 in none. Without the lists the edges are sorted.
TEST(GraphBuilder, PredecessorsFromSharedListsOfAHandBuiltGraph) {
  const std::vector<std::vector<StateId>> lists = {{1, 2}, {2, 3}, {3}};
  for (const bool with_lists : {true, false}) {
    enumeration::BuiltGraph built = hand_built_graph(lists, {0, 0, 1, 1}, with_lists);
    GameGraph& g = built.graph;
    EXPECT_EQ(enumeration::build_indexes(built, 1), with_lists);
    EXPECT_EQ(predecessor_difference(g), "") << with_lists;
    EXPECT_EQ(g.pred_begin[4], 54u);
    EXPECT_TRUE(built.choice_lists.empty());
  }
}

// States in the same lists have the same predecessors: build_indexes()
// counts them for the first such state and copies them to the others.
// Lists {0, 1, 2, 3, 4}, {2, 3, 4} and {4}, interleaved over 30 choices:
// 0 and 1 are in one list (copied from its uses), 2 and 3 in the same two
// (3 takes 2's), 4 in all three (counted; not 2's, though it shares their
// first two lists).
TEST(GraphBuilder, PredecessorsOfStatesInTheSameListsAreCopied) {
  const std::vector<std::vector<StateId>> lists = {{0, 1, 2, 3, 4}, {2, 3, 4}, {4}};
  // With the lists' reuses as the builder passes them (18, 6 and 6 uses),
  // and without (counted from the choices).
  for (const bool with_reuses : {true, false}) {
    enumeration::BuiltGraph built = hand_built_graph(lists, {0, 0, 1, 1, 1}, true);
    GameGraph& g = built.graph;
    if (with_reuses) built.list_reuses = {17, 5, 5};
    EXPECT_TRUE(enumeration::build_indexes(built, 1));
    EXPECT_EQ(predecessor_difference(g), "") << with_reuses;
    EXPECT_EQ(g.pred_begin[5], 114u);
    EXPECT_EQ(g.pred_begin[5] - g.pred_begin[4], 30u);  // 4: every choice
    EXPECT_EQ(g.pred_begin[4] - g.pred_begin[3], 24u);  // 3: lists 0 and 1
    EXPECT_TRUE(built.list_reuses.empty());
  }
}

// A bundle is the states of one key (the valuation masked to
// bundle_variables): same bundle exactly when same key. When every state
// variable is in the key (example_outermost, water_reservoir) the builder
// gives each new state a new bundle without looking its key up; robotWaiter
// merges states into bundles (448 of 784) through the bundle table.
TEST(GraphBuilder, BundlesAreTheStatesOfOneKey) {
  for (const char* file : {"slugs/example_outermost_fixed_point_unrealizability.slugsin",
                           "slugs/water_reservoir.slugsin", "ltlmop/robotWaiter/robotWaiter.spec"}) {
    const std::string path = test::data_path(file);
    const Spec s = path.ends_with(".spec") ? load_ltlmop_spec(path) : read_slugsin_file(path);
    const GameGraph g = build_game(s);
    const std::size_t W = g.words_per_state;
    std::map<std::vector<std::uint64_t>, BundleId> bundle_of_key;
    std::set<BundleId> bundles;
    for (StateId t = 0; t < g.num_states(); ++t) {
      std::vector<std::uint64_t> key(W);
      for (std::size_t w = 0; w < W; ++w) key[w] = g.valuations[t * W + w] & g.bundle_variables[w];
      const auto [it, fresh] = bundle_of_key.emplace(key, g.state_bundle[t]);
      EXPECT_EQ(it->second, g.state_bundle[t]) << file << ": state " << t << " has its key's bundle";
      if (fresh) {
        EXPECT_TRUE(bundles.insert(g.state_bundle[t]).second) << file << ": bundle of two keys";
      }
    }
    EXPECT_EQ(bundle_of_key.size(), g.num_bundles()) << file;
    if (path.ends_with(".spec")) {
      EXPECT_LT(g.num_bundles(), g.num_states()) << file;
    } else {
      EXPECT_EQ(g.num_bundles(), g.num_states()) << file;
    }
  }
}

// ρs's part that reads x' (y3' ↔ a') is searched once per pattern of core
// solutions (y1' ⊕ y2'), and both core solutions make one pattern, as that
// part reads neither y1 nor y2. Its answers must keep only the slots it
// decides: an answer that kept the pattern's core bits would give the other
// core solution both, a state with y1 = y2 = 1 that ρs forbids.
TEST(BuildGame, OneWordAnswersKeepOnlyTheSlotsTheyDecide) {
  Spec s;
  const VarId a = s.add_input("a");
  const VarId y1 = s.add_output("y1"), y2 = s.add_output("y2"), y3 = s.add_output("y3");
  auto& f = s.formulas;
  s.env_init.push_back(f.negate(f.var(a)));
  s.sys_init.push_back(f.negate(f.var(y3)));
  s.sys_init.push_back(f.negate(f.iff(f.var(y1), f.var(y2))));
  s.sys_safety.push_back(f.negate(f.iff(f.var(y1, true), f.var(y2, true))));
  s.sys_safety.push_back(f.iff(f.var(y3, true), f.var(a, true)));
  s.sys_liveness.push_back(f.var(y1));  // keeps y1 (and so y2) in the states
  const GameGraph fast = build_game(s);
  const GameGraph slow = test::brute_force_game(s);
  EXPECT_EQ(test::game_invariant_violation(fast), "");
  EXPECT_EQ(fast.num_states(), slow.num_states());
  for (StateId t = 0; t < fast.num_states(); ++t) {
    const std::uint64_t v = fast.valuation(t)[0];
    EXPECT_NE((v >> y1) & 1u, (v >> y2) & 1u) << "state " << t;
  }
}

}  // namespace
}  // namespace gr1x
