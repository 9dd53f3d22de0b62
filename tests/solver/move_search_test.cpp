// MoveSearch (solver/src/move_search.cpp). Emission: the decision slots a
// solution leaves free take every value, in the order of a counter whose
// bit i is the i-th free slot, slots increasing across words. The order is
// part of the graph (state ids follow it), so a carry that skips a word or
// a subset stepped in the wrong order fails the comparison below. And the
// one-word clause pass (slot masks) must find what the literal loop of
// wider valuations finds, down to the branching literal: the same clauses
// over 12 slots searched with one word and with two give the same
// solutions in the same order; also for clauses whose literals do not
// increase (a PieceSource's renumbering), which the masks cannot order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "../../solver/src/move_search.hpp"

namespace gr1x {
namespace {

using detail::MoveSearch;
using detail::PieceCompiler;
using detail::Word;

TEST(MoveSearchEmit, FreeSlotsCountAcrossWordsInSlotOrder) {
  constexpr std::size_t kSlots = 200;
  const std::size_t W = (kSlots + 63) / 64;
  FormulaStore store;
  PieceCompiler compiler(store, kSlots);
  MoveSearch search(compiler, kSlots);
  // Slot 5 is fixed by a unit; the rest are free, spread over four words.
  search.add_static(compiler.pieces(store.var(5)));
  const std::vector<std::uint32_t> free = {0, 3, 63, 64, 100, 127, 128, 199};
  std::vector<std::uint32_t> decision = free;
  decision.push_back(5);
  search.set_decision_slots(decision);
  std::vector<std::vector<Word>> got;
  search.enumerate(nullptr, nullptr, [&](const Word* v) {
    got.emplace_back(v, v + W);
    return true;
  });
  ASSERT_EQ(got.size(), std::size_t{1} << free.size());
  for (std::size_t m = 0; m < got.size(); ++m) {
    std::vector<Word> want(W, 0);
    want[0] |= Word{1} << 5;
    for (std::size_t i = 0; i < free.size(); ++i)
      if ((m >> i) & 1u) want[free[i] / 64] |= Word{1} << (free[i] % 64);
    ASSERT_EQ(got[m], want) << "solution " << m;
  }
}

// Every solution of random clauses over slots 0..11, in order, with
// valuations of `slots` slots: static clauses, and dynamic ones loaded per round.
// With `unordered`, the dynamic clauses are pieces made by hand, each with
// distinct slots in a random order. Three rounds in a row load the same
// pieces alone: their first, second and third load (the masks made for
// the search, then kept with the pieces, then copied from them).
std::vector<std::vector<Word>> solutions(std::size_t slots, std::uint32_t seed, bool unordered = false) {
  std::mt19937 rng(seed);
  FormulaStore store;
  PieceCompiler compiler(store, slots);
  MoveSearch search(compiler, slots);
  auto clause = [&](std::size_t length) {
    std::vector<FormulaId> lits;
    for (std::size_t i = 0; i < length; ++i) {
      const FormulaId v = store.var(static_cast<VarId>(rng() % 12));
      lits.push_back(rng() % 2 ? store.negate(v) : v);
    }
    return store.disj(lits);
  };
  std::vector<FormulaId> fixed;
  for (int i = 0; i < 6; ++i) fixed.push_back(clause(2 + rng() % 3));
  search.add_static(compiler.pieces(store.conj(fixed)));
  std::vector<std::uint32_t> decision;
  for (std::uint32_t s = 0; s < 12; ++s) decision.push_back(s);
  search.set_decision_slots(decision);
  std::vector<std::vector<Word>> out;
  constexpr std::size_t kPieces = 20;
  std::vector<FormulaId> residuals;
  std::vector<detail::Pieces> made(kPieces);  // never moved: the pieces keep their masks
  for (std::size_t round = 0; round < 3 * kPieces; ++round) {
    search.reset_dynamic();
    const std::size_t at = round / 3;
    if (round % 3) {
      search.add_dynamic(unordered ? made[at] : compiler.pieces(residuals[at]));
    } else if (unordered) {
      detail::Pieces& p = made[at];
      p.unit_pos.assign((slots + 63) / 64, 0);
      p.unit_neg = p.unit_pos;
      for (int i = 0; i < 5; ++i) {
        std::vector<std::uint32_t> picked;
        for (std::uint32_t s = 0; s < 12; ++s) picked.push_back(s);
        std::shuffle(picked.begin(), picked.end(), rng);
        const auto length = static_cast<std::uint32_t>(3 + rng() % 3);
        p.clauses.push_back(length);
        for (std::uint32_t j = 0; j < length; ++j) p.clauses.push_back(picked[j] * 2 + static_cast<std::uint32_t>(rng() % 2));
      }
      search.add_dynamic(p);
    } else {
      std::vector<FormulaId> dynamic;
      for (int i = 0; i < 5; ++i) dynamic.push_back(clause(2 + rng() % 4));
      residuals.push_back(store.conj(dynamic));
      search.add_dynamic(compiler.pieces(residuals[at]));
    }
    search.enumerate(nullptr, nullptr, [&](const Word* v) {
      out.emplace_back(1, v[0]);
      return true;
    });
    out.emplace_back(1, ~Word{0});  // the round's end
  }
  return out;
}

TEST(MoveSearchClauses, OneWordMasksSearchAsTheLiteralLoop) {
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    for (bool unordered : {false, true}) {
      const auto one_word = solutions(12, seed, unordered), two_words = solutions(100, seed, unordered);
      ASSERT_EQ(one_word, two_words) << "seed " << seed << (unordered ? ", unordered clauses" : "");
      total += one_word.size();
    }
  }
  EXPECT_GT(total, 2000u);  // enough solutions that the order says something
}

}  // namespace
}  // namespace gr1x
