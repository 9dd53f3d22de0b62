// The enumerator against the brute-force oracle: on seeded random specs both
// must give the same game, state by state (matched by valuation): the same
// initial groups, the same environment choices with the same successor sets,
// and the same goal labels.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "brute_force_game.hpp"
#include "gr1x/game.hpp"
#include "random_spec.hpp"

namespace gr1x {
namespace {

using Val = std::vector<std::uint64_t>;

Val val(const GameGraph& g, StateId s) { auto v = g.valuation(s); return {v.begin(), v.end()}; }

// Everything observable about a state: per choice, its successors with their
// goal labels (state goals as the successor's membership, edge goals per edge).
using Successor = std::pair<Val, std::vector<bool>>;
using ChoiceView = std::set<Successor>;

struct GameView {
  std::map<Val, std::multiset<ChoiceView>> moves;
  std::set<std::set<Val>> init_groups;
  std::size_t empty_init_groups = 0;
};

GameView view(const GameGraph& g) {
  GameView out;
  for (StateId s = 0; s < g.num_states(); ++s) {
    std::multiset<ChoiceView> choices;
    const BundleId b = g.state_bundle[s];
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c) {
      ChoiceView cv;
      for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
        std::vector<bool> labels;
        for (const auto* goals : {&g.env_goals, &g.sys_goals})
          for (const Goal& goal : *goals) labels.push_back(g.goal_holds(goal, e));
        cv.insert({val(g, g.successors[e]), labels});
      }
      choices.insert(cv);
    }
    out.moves[val(g, s)] = choices;
  }
  for (std::size_t k = 0; k < g.num_init_groups(); ++k) {
    std::set<Val> group;
    for (auto i = g.init_groups[k]; i < g.init_groups[k + 1]; ++i) group.insert(val(g, g.init_states[i]));
    if (group.empty()) ++out.empty_init_groups;
    else out.init_groups.insert(group);
  }
  return out;
}

TEST(EnumerateDifferential, SameGameAsBruteForceOnRandomSpecs) {
  std::size_t nonempty = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const Spec spec = test::random_spec(seed);
    const GameGraph fast = build_game(spec);
    const GameGraph slow = test::brute_force_game(spec);
    ASSERT_EQ(test::game_invariant_violation(fast), "") << "seed " << seed;
    ASSERT_EQ(fast.num_states(), slow.num_states()) << "seed " << seed;
    const GameView a = view(fast), b = view(slow);
    ASSERT_EQ(a.init_groups, b.init_groups) << "seed " << seed;
    ASSERT_EQ(a.empty_init_groups, b.empty_init_groups) << "seed " << seed;
    ASSERT_TRUE(a.moves == b.moves) << "seed " << seed;
    // Bundles share choices: never more bundles than states, and states of a
    // bundle really do have identical moves (checked above through `moves`).
    EXPECT_LE(fast.num_bundles(), fast.num_states());
    nonempty += fast.num_states() > 1;
  }
  EXPECT_GT(nonempty, 150u);  // the corpus exercises real games, not only deadlocks
}

// The same build on one and two threads, id for id. These games are small
// enough to stay on one thread (the first 1,024 bundles always do); the
// grids of grid_spec_test and the counter of enumerate_test go past that.
TEST(EnumerateDifferential, SameGraphOnOneAndTwoThreads) {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const Spec spec = test::random_spec(seed);
    BuildOptions one, two;
    one.threads = 1;
    two.threads = 2;
    ASSERT_EQ(test::graph_difference(build_game(spec, one), build_game(spec, two)), "") << "seed " << seed;
  }
}

}  // namespace
}  // namespace gr1x
