// The enumerator's one-word paths (TransitionMemos::completion_entry's
// answers, KeyIndex::add_at's keys) against the brute-force oracle.
#include <gtest/gtest.h>

#include "brute_force_game.hpp"
#include "gr1x/game.hpp"

namespace gr1x {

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

}  // namespace gr1x
