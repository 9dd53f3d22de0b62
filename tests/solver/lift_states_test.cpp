// lift_states (solver/src/resolve_product.cpp): a set of the previous
// game's states as the set of the memory product's states over them. It
// copies each old bit to its pairs and packs the reached ones a word at a
// time; the product's id of pair q is its rank among the reached pairs.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "../../solver/src/resolve_product.hpp"

namespace gr1x::enumeration {
namespace {

// How many (memory bits, size) cases lift_states gets wrong.
std::size_t wrong_lifts(bool mutation_plain_ends) {
  std::size_t wrong = 0;
  std::mt19937_64 rng(12);
  for (std::size_t mb = 1; mb <= 4; ++mb)
    for (const std::size_t n0 : {std::size_t{1}, std::size_t{37}, std::size_t{5000}, std::size_t{200000}}) {
      ProductGame product;
      product.memory_bits = mb;
      product.pairs = Bitset(n0 << mb);
      Bitset states(n0);
      // Stretches of pairs all reached, 7 in 8 and 1 in 2 reached, so that
      // words of the lifted set are shared by several words of pairs.
      for (std::size_t q = 0; q < (n0 << mb); ++q) {
        const std::size_t stretch = (q / 4096) % 3;
        if (stretch == 2 || rng() % (stretch == 0 ? 8 : 2) != 0) product.pairs.set(q);
      }
      for (std::size_t s = 0; s < n0; ++s)
        if (rng() % 3 == 0) states.set(s);
      product.rank.assign(product.pairs.num_words() + 1, 0);
      for (std::size_t w = 0; w < product.pairs.num_words(); ++w)
        product.rank[w + 1] = product.rank[w] + static_cast<std::uint32_t>(std::popcount(product.pairs.word(w)));
      Bitset expected(product.rank.back());
      std::size_t id = 0;
      for (std::size_t q = 0; q < (n0 << mb); ++q)
        if (product.pairs.test(q)) {
          if (states.test(q >> mb)) expected.set(id);
          ++id;
        }
      const Bitset lifted = lift_states(states, product, mutation_plain_ends);
      EXPECT_EQ(lifted.size(), expected.size()) << "mb " << mb << ", n0 " << n0;
      bool same = lifted.size() == expected.size();
      for (std::size_t p = 0; same && p < expected.size(); ++p) same = lifted.test(p) == expected.test(p);
      wrong += same ? 0 : 1;
    }
  return wrong;
}

TEST(LiftStates, EqualsTheLiftPairByPair) { EXPECT_EQ(wrong_lifts(false), 0u); }

// A range of words of pairs writes the words of the lifted set it fills
// alone by plain stores and the two at its ends by atomic or: plain stores
// there too lose a neighbour's bits, on one thread as on several.
TEST(LiftStates, MutationPlainStoresAtTheEndsOfARangeAreCaught) { EXPECT_GT(wrong_lifts(true), 0u); }

}  // namespace
}  // namespace gr1x::enumeration
