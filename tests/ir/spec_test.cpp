#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "gr1x/spec.hpp"

namespace gr1x {
namespace {

TEST(FormulaStore, HashConsesAndSimplifies) {
  FormulaStore s;
  FormulaId a = s.var(0), b = s.var(1, true);
  EXPECT_EQ(s.conj(a, b), s.conj(b, a));
  EXPECT_EQ(s.negate(s.negate(a)), a);
  EXPECT_EQ(s.conj(a, s.negate(a)), FormulaStore::kFalse);
  EXPECT_EQ(s.disj(a, s.negate(a)), FormulaStore::kTrue);
  EXPECT_EQ(s.exclusive_or(a, a), FormulaStore::kFalse);
  EXPECT_EQ(s.exclusive_or(s.negate(a), b), s.negate(s.exclusive_or(a, b)));
  EXPECT_NE(s.var(1, false), b);
}

// nary() skips the sort when its operands come increasing and the search
// for complements when none is a negation (a flattened operand's kids
// count as unknown). Each shortcut must leave the result as it was: the
// same node for the operands in any order, with duplicates or nested, and
// the absorbing constant for a complement pair wherever it sits.
TEST(FormulaStore, NaryShortcutsKeepTheSimplifications) {
  FormulaStore s;
  const FormulaId a = s.var(0), b = s.var(1), c = s.var(2);
  const FormulaId abc = s.conj(std::vector<FormulaId>{a, b, c});
  EXPECT_EQ(s.children(abc).size(), 3u);
  EXPECT_EQ(s.conj(std::vector<FormulaId>{c, b, a}), abc);     // unsorted
  EXPECT_EQ(s.conj(std::vector<FormulaId>{a, b, b, c}), abc);  // a duplicate, in order
  EXPECT_EQ(s.conj(std::vector<FormulaId>{b, a, c, a}), abc);
  EXPECT_EQ(s.conj(a, s.conj(b, c)), abc);  // flattened, increasing
  EXPECT_EQ(s.conj(s.conj(b, c), a), abc);  // flattened, not
  const FormulaId not_a = s.negate(a);
  EXPECT_EQ(s.conj(a, not_a), FormulaStore::kFalse);
  EXPECT_EQ(s.conj(not_a, a), FormulaStore::kFalse);
  EXPECT_EQ(s.disj(std::vector<FormulaId>{a, b, not_a}), FormulaStore::kTrue);
  // The negation comes from a flattened operand.
  EXPECT_EQ(s.conj(a, s.conj(b, not_a)), FormulaStore::kFalse);
  EXPECT_EQ(s.disj(s.disj(b, not_a), a), FormulaStore::kTrue);
  // A negation without its complement stays.
  const FormulaId a_not_b = s.conj(a, s.negate(b));
  EXPECT_EQ(s.children(a_not_b).size(), 2u);
  EXPECT_EQ(s.conj(s.negate(b), a), a_not_b);
}

// nary() sorts few operands (up to 16) by insertion, dropping duplicates
// as it goes, and more through std::sort: either way the node's kids are
// its operands sorted and unique, the same node for any order.
TEST(FormulaStore, NaryKidsAreSortedAndUniqueAtEverySize) {
  FormulaStore s;
  std::vector<FormulaId> vars;
  for (VarId v = 0; v < 48; ++v) vars.push_back(s.var(v));
  std::mt19937 rng(5);
  for (int k = 0; k < 4000; ++k) {
    std::vector<FormulaId> operands;
    for (std::size_t n = 2 + rng() % 30; operands.size() < n;) operands.push_back(vars[rng() % (k % 2 ? 48 : 12)]);
    std::vector<FormulaId> expected = operands;
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    const FormulaId f = k % 3 ? s.conj(operands) : s.disj(operands);
    if (expected.size() == 1) {
      EXPECT_EQ(f, expected[0]);
      continue;
    }
    const auto kids = s.children(f);
    ASSERT_EQ(std::vector<FormulaId>(kids.begin(), kids.end()), expected) << "operands " << operands.size();
    std::shuffle(operands.begin(), operands.end(), rng);
    EXPECT_EQ(k % 3 ? s.conj(operands) : s.disj(operands), f);
  }
}

TEST(Evaluate, ReadsCurrentAndNext) {
  FormulaStore s;
  FormulaId f = s.conj(s.var(0), s.negate(s.var(0, true)));
  std::uint64_t cur = 1, nxt = 0;
  EXPECT_TRUE(evaluate(s, f, {&cur, 1}, {&nxt, 1}));
  nxt = 1;
  EXPECT_FALSE(evaluate(s, f, {&cur, 1}, {&nxt, 1}));
  FormulaId x = s.exclusive_or(s.var(0), s.var(1));
  cur = 0b10;
  EXPECT_TRUE(evaluate(s, x, {&cur, 1}, {&cur, 1}));
}

// nary() writes its operands into a buffer sized for them and kept between
// calls, making more room when a nested operand brings its kids: a call
// after a longer one, and nested nodes with more kids than operands around
// them, still give the operands' flattened set, sorted and unique.
TEST(FormulaStore, NaryFlattensIntoItsBufferAtEverySize) {
  FormulaStore s;
  std::vector<FormulaId> vars;
  for (VarId v = 0; v < 40; ++v) vars.push_back(s.var(v));
  std::mt19937 rng(11);
  for (int k = 0; k < 3000; ++k) {
    const bool is_and = k % 2 == 0;
    std::vector<FormulaId> operands, expected;
    for (std::size_t n = 1 + rng() % 6; operands.size() < n;) {
      if (rng() % 3 == 0) {
        operands.push_back(is_and ? FormulaStore::kTrue : FormulaStore::kFalse);  // the unit, dropped
        continue;
      }
      std::vector<FormulaId> kids;
      for (std::size_t m = rng() % 3 == 0 ? 2 + rng() % 24 : 1; kids.size() < m;) kids.push_back(vars[rng() % 40]);
      const FormulaId f = kids.size() == 1 ? kids[0] : is_and ? s.conj(kids) : s.disj(kids);
      operands.push_back(f);
      if (s.node(f).op == Op::Var) expected.push_back(f);
      else for (FormulaId c : s.children(f)) expected.push_back(c);
    }
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    const FormulaId f = is_and ? s.conj(operands) : s.disj(operands);
    if (expected.empty()) {
      EXPECT_EQ(f, is_and ? FormulaStore::kTrue : FormulaStore::kFalse);
    } else if (expected.size() == 1) {
      EXPECT_EQ(f, expected[0]);
    } else {
      const auto kids = s.children(f);
      ASSERT_EQ(std::vector<FormulaId>(kids.begin(), kids.end()), expected) << "call " << k;
    }
  }
}

// nary() searches for a negation's operand only when some operand has the
// same id modulo 64 (a bit per operand, set for a flattened operand's kids
// too). Over 150 variables and their negations, ids collide modulo 64 and
// complements come from operands and from flattened kids alike: a
// complement pair gives the absorbing constant, and no pair leaves the
// flattened set, sorted and unique.
TEST(FormulaStore, NaryFindsEveryComplementPair) {
  FormulaStore s;
  std::vector<FormulaId> literals;
  for (VarId v = 0; v < 150; ++v) {
    literals.push_back(s.var(v));
    literals.push_back(s.negate(literals.back()));
  }
  std::mt19937 rng(17);
  std::size_t pairs = 0;
  for (int k = 0; k < 4000; ++k) {
    const bool is_and = k % 2 == 0;
    std::vector<FormulaId> operands, flat;
    const std::size_t span = k % 3 == 0 ? 20 : literals.size();  // few variables: pairs are frequent
    for (std::size_t n = 2 + rng() % 8; operands.size() < n;) {
      std::vector<FormulaId> kids;
      for (std::size_t m = rng() % 4 == 0 ? 2 + rng() % 5 : 1; kids.size() < m;) kids.push_back(literals[rng() % span]);
      const FormulaId f = kids.size() == 1 ? kids[0] : is_and ? s.conj(kids) : s.disj(kids);
      if (f == FormulaStore::kTrue || f == FormulaStore::kFalse) continue;
      operands.push_back(f);
      if (s.node(f).op == (is_and ? Op::And : Op::Or)) flat.insert(flat.end(), s.children(f).begin(), s.children(f).end());
      else flat.push_back(f);
    }
    std::sort(flat.begin(), flat.end());
    flat.erase(std::unique(flat.begin(), flat.end()), flat.end());
    bool pair = false;
    for (FormulaId f : flat)
      pair = pair || (s.node(f).op == Op::Not && std::binary_search(flat.begin(), flat.end(), s.children(f)[0]));
    pairs += pair;
    const FormulaId f = is_and ? s.conj(operands) : s.disj(operands);
    if (pair) {
      EXPECT_EQ(f, is_and ? FormulaStore::kFalse : FormulaStore::kTrue) << "call " << k;
    } else if (flat.size() == 1) {
      EXPECT_EQ(f, flat[0]);
    } else {
      const auto kids = s.children(f);
      ASSERT_EQ(std::vector<FormulaId>(kids.begin(), kids.end()), flat) << "call " << k;
    }
  }
  EXPECT_GT(pairs, 500u);
}

}  // namespace
}  // namespace gr1x
