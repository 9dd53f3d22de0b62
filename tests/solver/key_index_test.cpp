// KeyIndex (solver/src/enumerate_key_index.hpp): a slot whose 32-bit tag
// matches is only a candidate, and the key decides (one compare for a
// one-word key, word by word for longer ones). Each pair below shares its
// slot in a 1,024-slot table and its tag, so a lookup that trusted the tag
// would hand the second key the first one's id.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <span>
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

// SpanIndex: ids dense in first-seen order, as the hash maps it replaced
// gave (the memos' and shared lists' ids are those maps' sizes), for keys
// that are prefixes of one another, empty, or repeated, across growth and
// after clear(); key(id) gives the key back.
TEST(SpanIndex, NumbersKeysInFirstSeenOrderAsAMapWould) {
  std::mt19937_64 rng(14);
  SpanIndex<std::uint32_t> index;
  for (int round = 0; round < 2; ++round) {
    std::map<std::vector<std::uint32_t>, std::uint32_t> reference;
    for (int i = 0; i < 20000; ++i) {
      std::vector<std::uint32_t> key(rng() % 6);
      for (auto& x : key) x = static_cast<std::uint32_t>(rng() % 5);
      const auto [it, fresh] = reference.try_emplace(key, static_cast<std::uint32_t>(reference.size()));
      const auto [id, added] = index.find_or_add(key.data(), key.size());
      ASSERT_EQ(id, it->second) << "key " << i;
      ASSERT_EQ(added, fresh) << "key " << i;
    }
    ASSERT_EQ(index.size(), reference.size());
    for (const auto& [key, id] : reference) {
      const std::span<const std::uint32_t> back = index.key(id);
      EXPECT_EQ(std::vector<std::uint32_t>(back.begin(), back.end()), key);
    }
    index.clear();
    EXPECT_EQ(index.size(), 0u);
  }
}

// find_or_add_headed(): keys whose first element determines their length
// (the shared lists') are told apart by their elements alone, with no
// length check. The pair below (found by search over SpanIndex::hash)
// shares its slot in the first, 64-slot table and its tag, so a probe that
// trusted the tag would hand the second key the first one's id. Random keys
// of that kind (first element = length) are numbered as a map would,
// across growth.
TEST(SpanIndex, HeadedKeysDifferingInTheirFirstElementStayDistinct) {
  const std::vector<Word> a{7, 3689240}, b{9, 53899};
  const std::uint64_t ha = SpanIndex<Word>::hash(a.data(), 2), hb = SpanIndex<Word>::hash(b.data(), 2);
  ASSERT_EQ(ha >> 32, hb >> 32);
  ASSERT_EQ(ha & 63, hb & 63);
  using Found = std::pair<std::uint32_t, bool>;
  SpanIndex<Word> pair;
  EXPECT_EQ(pair.find_or_add_headed(a.data(), 2), (Found{0, true}));
  EXPECT_EQ(pair.find_or_add_headed(b.data(), 2), (Found{1, true}));
  EXPECT_EQ(pair.find_or_add_headed(a.data(), 2), (Found{0, false}));
  EXPECT_EQ(pair.find_or_add_headed(b.data(), 2), (Found{1, false}));

  std::mt19937_64 rng(14);
  SpanIndex<Word> index;
  std::map<std::vector<Word>, std::uint32_t> reference;
  for (int i = 0; i < 20000; ++i) {
    std::vector<Word> key(1 + rng() % 4);
    key[0] = key.size();
    for (std::size_t k = 1; k < key.size(); ++k) key[k] = rng() % 5;
    const auto [it, fresh] = reference.try_emplace(key, static_cast<std::uint32_t>(reference.size()));
    const auto [id, added] = index.find_or_add_headed(key.data(), key.size());
    ASSERT_EQ(id, it->second) << "key " << i;
    ASSERT_EQ(added, fresh) << "key " << i;
  }
}

// A growing table places its ids from the old table's tags alone (home()),
// reading no key: ids stay in first-seen order and every key is found again
// after each doubling, for one-word keys (the states of most specs) and
// longer ones, in a KeyIndex from 16 slots or from none (a table made at
// the first key) and a SpanIndex from its default. A grow that put a slot
// anywhere but on its key's probe path would make a later lookup of that
// key miss and hand it a fresh id.
TEST(KeyIndex, GrowthKeepsEveryKeyFindable) {
  std::mt19937_64 rng(12);
  for (const std::size_t slots : {std::size_t{16}, std::size_t{0}}) {
    for (const std::size_t words : {std::size_t{1}, std::size_t{3}}) {
      SCOPED_TRACE(std::to_string(words) + " words, " + std::to_string(slots) + " slots");
      KeyIndex index(words, slots);
      EXPECT_EQ(index.bytes(), slots * sizeof(Word));
      std::vector<Word> keys;
      std::map<std::vector<Word>, std::uint32_t> reference;
      std::vector<Word> key(words);
      for (int i = 0; i < 30000; ++i) {
        for (Word& w : key) w = rng() % 20000;
        const auto [it, fresh] = reference.try_emplace(key, static_cast<std::uint32_t>(reference.size()));
        const auto [id, added] = index.find_or_add(key.data(), keys);
        ASSERT_EQ(id, it->second) << "key " << i;
        ASSERT_EQ(added, fresh) << "key " << i;
      }
      ASSERT_GT(index.bytes(), std::size_t{16} * sizeof(Word) * 1024);  // it grew, many times
      for (const auto& [k, id] : reference) {
        const auto [found, added] = index.find_or_add(k.data(), keys);
        ASSERT_EQ(found, id);
        ASSERT_FALSE(added);
      }
    }
  }
}

TEST(SpanIndex, GrowthKeepsEveryKeyFindable) {
  std::mt19937_64 rng(12);
  SpanIndex<std::uint32_t> index;
  std::map<std::vector<std::uint32_t>, std::uint32_t> reference;
  for (int i = 0; i < 30000; ++i) {
    std::vector<std::uint32_t> key(1 + rng() % 8);
    for (auto& x : key) x = static_cast<std::uint32_t>(rng());
    reference.try_emplace(key, static_cast<std::uint32_t>(reference.size()));
    const auto [id, added] = index.find_or_add(key.data(), key.size());
    ASSERT_EQ(id, reference[key]) << "key " << i;
    ASSERT_EQ(added, id + 1 == reference.size()) << "key " << i;
  }
  for (const auto& [key, id] : reference) {
    const auto [found, added] = index.find_or_add(key.data(), key.size());
    ASSERT_EQ(found, id);
    ASSERT_FALSE(added);
  }
}

}  // namespace
}  // namespace gr1x::enumeration
