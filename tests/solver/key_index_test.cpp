// KeyIndex (solver/src/enumerate_key_index.hpp): a slot whose 32-bit tag
// matches is only a candidate, and the key decides (one compare for a
// one-word key, word by word for longer ones). Each pair below shares its
// slot in a 1,024-slot table and its tag, so a lookup that trusted the tag
// would hand the second key the first one's id.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../../solver/src/enumerate_key_index.hpp"

namespace gr1x::enumeration {
namespace {

TEST(KeyIndex, KeysSharingSlotAndTagStayDistinct) {
  struct Pair {
    std::vector<Word> a, b;
  };
  // Found by search over hash_key: one-word keys, and two-word keys that
  // differ in their second word only.
  for (const Pair& p : {Pair{{36856}, {511223}}, Pair{{7, 6423936}, {7, 8272790}}}) {
    const std::size_t words = p.a.size();
    SCOPED_TRACE(std::to_string(words) + " words");
    const std::uint64_t ha = hash_key(p.a.data(), words), hb = hash_key(p.b.data(), words);
    // The pair still collides (else the test below proves nothing).
    ASSERT_EQ(ha >> 32, hb >> 32);
    ASSERT_EQ(ha & 1023, hb & 1023);
    KeyIndex index(words, 1024);
    std::vector<Word> keys;
    using Found = std::pair<std::uint32_t, bool>;
    EXPECT_EQ(index.find_or_add(p.a.data(), keys), (Found{0, true}));
    EXPECT_EQ(index.find_or_add(p.b.data(), keys), (Found{1, true}));
    EXPECT_EQ(index.find_or_add(p.a.data(), keys), (Found{0, false}));
    EXPECT_EQ(index.find_or_add(p.b.data(), keys), (Found{1, false}));
  }
}

}  // namespace
}  // namespace gr1x::enumeration
