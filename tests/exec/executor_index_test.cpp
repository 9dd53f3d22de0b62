// The executor's O(1) indexes agree with a scan of the game: ChoiceIndex
// with SystemRanks::find_choice (both of its layouts: ≤ 32 inputs and more),
// StateIndex with the valuations; with_initial_state gives one initial state.
#include <gtest/gtest.h>

#include <random>

#include "gr1x/executor.hpp"
#include "random_spec.hpp"

namespace gr1x {
namespace {

std::size_t expect_index_matches_scan(const Spec& spec) {
  const GameGraph g = build_game(spec);
  const Bitset all(g.num_states(), true);
  const ChoiceIndex index(g);
  std::vector<std::uint64_t> x(g.words_per_state);
  std::mt19937_64 rng(3);
  // Every choice is found from every state of its bundle; a few inputs that
  // are no choice of the bundle are not found.
  std::size_t found = 0, absent = 0;
  for (StateId s = 0; s < g.num_states(); ++s) {
    const BundleId b = g.state_bundle[s];
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c) {
      if (g.choice_edges[c] == g.choice_edges[c + 1]) continue;
      const Valuation v = g.valuation(g.successors[g.choice_edges[c]]);
      EXPECT_EQ(index.find(s, v), std::optional<ChoiceId>(c)) << "state " << s;
      ++found;
    }
    for (int k = 0; k < 4; ++k) {
      for (auto& w : x) w = rng();
      bool is_choice = false;
      for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1] && !is_choice; ++c) {
        if (g.choice_edges[c] == g.choice_edges[c + 1]) continue;
        const Valuation v = g.valuation(g.successors[g.choice_edges[c]]);
        bool same = true;
        for (VarId i = 0; i < g.num_inputs && same; ++i) same = value_of(v, i) == value_of(x, i);
        is_choice = same;
      }
      if (!is_choice) {
        EXPECT_FALSE(index.find(s, x)) << "state " << s;
        ++absent;
      }
    }
  }
  const StateIndex states(g);
  for (StateId s = 0; s < g.num_states(); ++s) EXPECT_EQ(states.find(g.valuation(s)), std::optional<StateId>(s));
  return found;
}

TEST(ExecutorIndex, ChoicesAndStatesOnRandomSpecs) {
  std::size_t found = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed);
    found += expect_index_matches_scan(test::random_spec(seed));
  }
  EXPECT_GT(found, 1000u);
}

TEST(ExecutorIndex, ChoicesWithMoreThan32Inputs) {
  // 40 inputs; all but x0 and x1 stay as they start, so a bundle has at most 4 choices.
  Spec spec;
  spec.name = "wide";
  for (int i = 0; i < 40; ++i) spec.add_input("x" + std::to_string(i));
  spec.add_output("y");
  FormulaStore& f = spec.formulas;
  for (VarId v = 2; v < 40; ++v) {
    spec.env_safety.push_back(f.iff(f.var(v, true), f.var(v)));
    spec.env_init.push_back(v % 3 ? f.negate(f.var(v)) : f.var(v));
  }
  spec.sys_safety.push_back(f.iff(f.var(40, true), f.var(0, true)));
  EXPECT_GT(expect_index_matches_scan(spec), 8u);
}

TEST(ExecutorIndex, TheInitialStateCubeGivesOneInitialState) {
  const Spec spec = test::random_spec(11);
  std::mt19937_64 rng(5);
  std::map<std::string, bool> values;
  for (VarId v = 0; v < spec.num_vars(); ++v) values[spec.var_name(v)] = rng() & 1;
  const Spec cube = with_initial_state(spec, [&](const std::string& n) { return values.at(n); }, "here");
  EXPECT_EQ(cube.env_init.size(), spec.num_inputs());
  EXPECT_EQ(cube.sys_init.size(), spec.num_outputs());
  EXPECT_EQ(cube.sys_init_origin.at(0).text, "here");
  EXPECT_EQ(cube.sys_safety, spec.sys_safety);
  const GameGraph g = build_game(cube);
  ASSERT_EQ(g.init_states.size(), 1u);
  for (VarId v = 0; v < spec.num_vars(); ++v) EXPECT_EQ(g.value(g.init_states[0], v), values[spec.var_name(v)]);
}

}  // namespace
}  // namespace gr1x
