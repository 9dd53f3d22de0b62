// MoveSearch's emission (solver/src/move_search.cpp): the decision slots a
// solution leaves free take every value, in the order of a counter whose
// bit i is the i-th free slot, slots increasing across words. The order is
// part of the graph (state ids follow it), so a carry that skips a word or
// a subset stepped in the wrong order fails the comparison below.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace gr1x
