#include <gtest/gtest.h>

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

}  // namespace
}  // namespace gr1x
