// The partial evaluator's gather without pext (gather_portable in
// solver/src/enumerate_partial_eval.hpp), which indexes its tables and
// selectors in builds without BMI2: a mask of one run of bits takes a
// shift, any other a step per bit. Both are checked here against the
// definition (bit i of the result is v's bit under the i-th set bit of the
// mask), in every build, on runs at every offset and length (the top bit
// and all 64 included) and on random masks of a few runs.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "../../solver/src/enumerate_partial_eval.hpp"

namespace gr1x {
namespace {

std::uint64_t by_definition(std::uint64_t v, std::uint64_t mask) {
  std::uint64_t bits = 0;
  unsigned i = 0;
  for (unsigned b = 0; b < 64; ++b)
    if ((mask >> b) & 1u) bits |= ((v >> b) & 1u) << i++;
  return bits;
}

TEST(PortableGather, OneRunIsAShift) {
  std::mt19937_64 rng(11);
  std::size_t checked = 0;
  for (unsigned low = 0; low < 64; ++low)
    for (unsigned length = 1; low + length <= 64; ++length) {
      const std::uint64_t run = length == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << length) - 1) << low;
      for (int k = 0; k < 4; ++k) {
        const std::uint64_t v = rng();
        ASSERT_EQ(enumeration::gather_portable(v, run), by_definition(v, run)) << low << " " << length;
        ++checked;
      }
    }
  EXPECT_EQ(checked, 4u * 64 * 65 / 2);
  EXPECT_EQ(enumeration::gather_portable(~std::uint64_t{0}, 0), 0u);
}

TEST(PortableGather, ScatteredMasks) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 20000; ++k) {
    // A few runs, or random bits.
    std::uint64_t mask = 0;
    if (k % 2) {
      mask = rng() & rng();
    } else {
      for (int r = 0, runs = 2 + k % 4; r < runs; ++r) {
        const unsigned low = rng() % 64, length = 1 + rng() % 8;
        mask |= (length >= 64 - low ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1) << low;
      }
    }
    const std::uint64_t v = rng();
    ASSERT_EQ(enumeration::gather_portable(v, mask), by_definition(v, mask)) << std::hex << mask;
  }
}

}  // namespace
}  // namespace gr1x
