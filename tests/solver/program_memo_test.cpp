// Program::evaluate3's table (solver/src/move_search.cpp): past a few calls,
// a general program of at most Program::kMemoSlots slots answers from a
// table keyed by which of its slots are assigned and their values. The law:
// on every partial assignment of its slots, asked in any order and any
// number of times, the table answers what the Kleene evaluation answers,
// and so does the program's own evaluation, both against a plain recursive
// Kleene evaluation of the formula. A key that loses the value bits
// (assigned slots only) breaks the comparison below, and so does a wrong
// lane of Program::fill_block(), which fills the table 64 keys at a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "../../solver/src/move_search.hpp"

namespace gr1x {
namespace {

using detail::Program;
using detail::Word;

// Bit i of x + k, x = slots 0..i (with slot offset `at`): a carry chain of
// And/Or/Xor, water_reservoir's level adders, the general programs of the
// move search.
FormulaId sum_bit(FormulaStore& s, unsigned k, std::size_t i, VarId at) {
  FormulaId carry = s.constant(false);
  FormulaId bit = s.constant(false);
  for (std::size_t j = 0; j <= i; ++j) {
    const FormulaId x = s.var(static_cast<VarId>(at + j));
    const FormulaId c = s.constant((k >> j) & 1u);
    bit = s.exclusive_or(s.exclusive_or(x, c), carry);
    const FormulaId pairs[3] = {s.conj(x, c), s.conj(x, carry), s.conj(c, carry)};
    carry = s.disj(pairs);
  }
  return bit;
}

// Kleene's three-valued logic on the formula itself: 0 false, 1 true, 2 unknown.
std::uint8_t kleene(const FormulaStore& s, FormulaId f, Word assigned, Word value) {
  const FormulaNode& n = s.node(f);
  const auto kids = s.children(f);
  switch (n.op) {
    case Op::False: return 0;
    case Op::True: return 1;
    case Op::Var: return ((assigned >> n.var) & 1u) ? static_cast<std::uint8_t>((value >> n.var) & 1u) : std::uint8_t{2};
    case Op::Not: {
      const std::uint8_t k = kleene(s, kids[0], assigned, value);
      return k == 2 ? 2 : static_cast<std::uint8_t>(1 - k);
    }
    case Op::And:
    case Op::Or: {
      const std::uint8_t absorbing = n.op == Op::And ? 0 : 1;
      std::uint8_t r = static_cast<std::uint8_t>(1 - absorbing);
      for (FormulaId k : kids) {
        const std::uint8_t x = kleene(s, k, assigned, value);
        if (x == absorbing) return absorbing;
        if (x == 2) r = 2;
      }
      return r;
    }
    case Op::Xor: {
      std::uint8_t r = 0;
      for (FormulaId k : kids) {
        const std::uint8_t x = kleene(s, k, assigned, value);
        if (x == 2) return 2;
        r ^= x;
      }
      return r;
    }
  }
  return 2;
}

// The slots a program reads, increasing.
std::vector<std::uint32_t> slots_read(const Program& p) {
  std::vector<std::uint32_t> out;
  for (const auto& in : p.code)
    if (in.op == Op::Var) out.push_back(in.arg);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Every assignment of `slots` to unassigned, false or true (3^k of them),
// shuffled: (assigned, value), one word each.
std::vector<std::pair<Word, Word>> partial_assignments(const std::vector<std::uint32_t>& slots, std::mt19937& rng) {
  std::vector<std::pair<Word, Word>> out;
  std::size_t total = 1;
  for (std::size_t i = 0; i < slots.size(); ++i) total *= 3;
  for (std::size_t code = 0; code < total; ++code) {
    Word assigned = 0, value = 0;
    std::size_t c = code;
    for (std::uint32_t slot : slots) {
      if (c % 3) assigned |= Word{1} << slot;
      if (c % 3 == 2) value |= Word{1} << slot;
      c /= 3;
    }
    // Values of unassigned slots must not matter: set some at random.
    value |= ~assigned & rng();
    out.push_back({assigned, value});
  }
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

// The key's PEXT (BMI2 builds, a support within one word at an offset)
// must gather the values below and the assigned bits above, as the slot
// loop does: with the mutation (halves swapped) some answer is wrong.
TEST(ProgramMemo, GatheredKeyIsTheSlotLoopsKey) {
#if defined(__BMI2__)
  FormulaStore s;
  std::mt19937 rng(15);
  const FormulaId f = sum_bit(s, 43, 7, 4);
  std::size_t wrong = 0;
  for (bool mutation : {false, true}) {
    Program p = detail::compile_program(s, f);
    p.key_mutation = mutation;
    const std::vector<std::uint32_t> slots = slots_read(p);
    for (const auto& [assigned, value] : partial_assignments(slots, rng))
      if (p.evaluate3(&assigned, &value) != kleene(s, f, assigned, value)) {
        ASSERT_TRUE(mutation) << "assigned " << assigned << ", value " << value;
        ++wrong;
      }
    EXPECT_FALSE(p.memo3.empty());
    EXPECT_NE(p.support_bits, Word{0});
  }
  EXPECT_GT(wrong, 0u);
#else
  GTEST_SKIP() << "no BMI2: the key is gathered slot by slot";
#endif
}

TEST(ProgramMemo, TableAnswersAsKleeneEvaluationOnEveryPartialAssignment) {
  FormulaStore s;
  std::mt19937 rng(14);
  std::vector<FormulaId> formulas;
  // Supports of 7 and 8 slots (tabled), offset within the word, and 9 (not).
  for (unsigned k : {5u, 43u, 201u})  // odd: every lower slot reaches bit i through the carry
    for (std::size_t i : {6u, 7u, 8u}) formulas.push_back(sum_bit(s, k, i, static_cast<VarId>(3 + k % 5)));
  // Two sums over the same slots, one negated: where Kleene logic says
  // unknown and the exact answer is known, the table must say unknown too.
  formulas.push_back(s.conj(sum_bit(s, 9, 6, 0), s.negate(sum_bit(s, 10, 6, 0))));
  std::size_t tabled = 0, checked = 0;
  for (FormulaId f : formulas) {
    const Program p = detail::compile_program(s, f);
    const std::vector<std::uint32_t> slots = slots_read(p);
    ASSERT_FALSE(slots.empty());
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& [assigned, value] : partial_assignments(slots, rng)) {
        const std::uint8_t expected = kleene(s, f, assigned, value);
        ASSERT_EQ(p.evaluate3_uncached(&assigned, &value), expected)
            << "support " << slots.size() << ", assigned " << assigned << ", value " << value;
        ASSERT_EQ(p.evaluate3(&assigned, &value), expected)
            << "support " << slots.size() << ", assigned " << assigned << ", value " << value;
        ++checked;
      }
    EXPECT_EQ(p.support, slots);
    if (!p.memo3.empty()) ++tabled;
    EXPECT_EQ(!p.memo3.empty(), slots.size() <= Program::kMemoSlots);
  }
  EXPECT_EQ(tabled, 7u);  // 3 formulas of 7 slots, 3 of 8, and the pair of sums (7)
  EXPECT_GT(checked, 40000u);
}

}  // namespace
}  // namespace gr1x
