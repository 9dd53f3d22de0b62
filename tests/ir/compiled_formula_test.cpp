// CompiledFormula equals evaluate() on random formulas and valuations, in
// both of its forms (the DNF masks and the flat program).
#include <gtest/gtest.h>

#include <random>

#include "gr1x/formula_evaluator.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {
namespace {

// Variables on both sides of a word boundary (two words).
constexpr VarId kVars[] = {0, 1, 2, 3, 62, 63, 64, 65, 100, 127};

FormulaId random_formula(FormulaStore& s, std::mt19937_64& rng, int depth) {
  const auto pick = rng() % 10;
  if (depth == 0 || pick < 3) {
    if (rng() % 16 == 0) return s.constant(rng() & 1);
    return s.var(kVars[rng() % std::size(kVars)], rng() & 1);
  }
  const int arity = 2 + static_cast<int>(rng() % 3);
  std::vector<FormulaId> kids;
  for (int i = 0; i < arity; ++i) kids.push_back(random_formula(s, rng, depth - 1));
  switch (pick) {
    case 3: return s.negate(kids[0]);
    case 4:
    case 5: return s.conj(kids);
    case 6:
    case 7: return s.disj(kids);
    default: return s.exclusive_or(kids[0], kids[1]);
  }
}

TEST(CompiledFormula, EqualsEvaluateOnRandomFormulas) {
  std::mt19937_64 rng(11);
  FormulaStore s;
  std::size_t as_dnf = 0, as_program = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const FormulaId f = random_formula(s, rng, 1 + trial % 5);
    const CompiledFormula dnf(s, f, 2), program(s, f, 2, 0);
    EXPECT_FALSE(program.is_dnf());
    (dnf.is_dnf() ? as_dnf : as_program)++;
    for (int i = 0; i < 64; ++i) {
      // Sparse and dense valuations, so that cubes of several literals hold sometimes.
      std::uint64_t cur[2], next[2];
      for (auto* w : {&cur[0], &cur[1], &next[0], &next[1]}) *w = i % 3 == 0 ? rng() & rng() : i % 3 == 1 ? rng() | rng() : rng();
      const bool want = evaluate(s, f, {cur, 2}, {next, 2});
      ASSERT_EQ(dnf({cur, 2}, {next, 2}), want) << "trial " << trial << " (dnf " << dnf.is_dnf() << ")";
      ASSERT_EQ(program({cur, 2}, {next, 2}), want) << "trial " << trial;
    }
  }
  // Both forms were exercised by the default compilation.
  EXPECT_GT(as_dnf, 100u);
  EXPECT_GT(as_program, 0u);
}

TEST(CompiledFormula, GoalShapesAreMasks) {
  FormulaStore s;
  // A letter goal: !l' | r' (one clause), and a region of two bits as a cube.
  const FormulaId letter = s.disj(s.negate(s.var(3, true)), s.var(70, true));
  const CompiledFormula c(s, letter, 2);
  EXPECT_TRUE(c.is_dnf());
  EXPECT_EQ(c.cubes(), 0u);
  const FormulaId region = s.disj(s.var(3, true), s.conj(s.var(5, true), s.negate(s.var(6, true))));
  const CompiledFormula r(s, region, 1);
  EXPECT_TRUE(r.is_dnf());
  EXPECT_EQ(r.cubes(), 1u);
  std::uint64_t v = 1u << 5;
  EXPECT_TRUE(r({&v, 1}, {&v, 1}));
  v |= 1u << 6;
  EXPECT_FALSE(r({&v, 1}, {&v, 1}));
  // Constants.
  EXPECT_TRUE(CompiledFormula(s, FormulaStore::kTrue, 1)({&v, 1}, {&v, 1}));
  EXPECT_FALSE(CompiledFormula(s, FormulaStore::kFalse, 1)({&v, 1}, {&v, 1}));
  EXPECT_FALSE(CompiledFormula()({&v, 1}, {&v, 1}));
  // A long xor has 2^(n-1) cubes: the program.
  FormulaId x = s.var(0);
  for (VarId i = 1; i < 12; ++i) x = s.exclusive_or(x, s.var(i));
  EXPECT_FALSE(CompiledFormula(s, x, 1).is_dnf());
  // A variable past the valuation is refused.
  EXPECT_THROW(CompiledFormula(s, s.var(64), 1), Error);
}

}  // namespace
}  // namespace gr1x
