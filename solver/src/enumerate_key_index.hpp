// The enumerator's hash tables: KeyIndex numbers fixed-width keys of packed
// words (states, bundle keys, memo keys) in the order they are first seen;
// SpanIndex numbers keys of varying length (lists of residuals, completion
// values, bundle shapes) the same way.
//
// A KeyIndex or SpanIndex is not thread-safe and needs none: each one is a member of the
// object of the one thread that uses it (the GraphBuilder's state and bundle
// tables on the consumer, the Producer's memo tables on the producer).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "gr1x/large_array.hpp"
#include "move_search.hpp"

namespace gr1x::enumeration {

using detail::Word;

inline std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  x ^= x >> 33;
  return x;
}

// One multiply per word, then a full mix: the tables use both the low bits
// (slot) and the high ones (tag). Keys are hashed millions of times (states,
// memo keys), so the chain of multiplies is what a lookup waits for.
inline std::uint64_t hash_key(const Word* key, std::size_t words) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ words;
  for (std::size_t w = 0; w < words; ++w) h = (h ^ key[w]) * 0xbf58476d1ce4e5b9ull + (h >> 29);
  return mix(h);
}

// The tables' slots: a hash's high 32 bits (the tag) over a 32-bit id, and
// a key's home slot, from the tag (of a hash or of a slot).
constexpr Word kTagMask = ~Word{0xffffffff};
inline Word slot_tag(std::uint64_t h) { return h & kTagMask; }
inline std::size_t home(Word tagged, std::size_t mask) { return static_cast<std::size_t>(tagged >> 32) & mask; }

// Moves the used slots of `from` to `to` (all empty, a power of two in
// size, `empty` marks an empty slot), each at the first free slot from its home.
template <class From, class To>
inline void rehome(const From& from, To& to, Word empty) {
  const std::size_t m = to.size() - 1;
  for (const Word slot : from) {
    if (slot == empty) continue;
    std::size_t i = home(slot, m);
    while (to[i] != empty) i = (i + 1) & m;
    to[i] = slot;
  }
}

// Open addressing over ids: a slot holds a 32-bit hash tag and the id, and
// the keys themselves stay in the caller's array (`keys`, W words per id,
// appended to as ids are handed out). Eight bytes a slot keep the table at a
// fifth of the size of one that holds the keys inline (the grid's 4-word
// states): less to zero, to fault in and to miss in cache; the tag makes a
// key compare almost always a hit. Big tables sit on huge pages.
//
// A key's probe starts at its home slot, the tag's low bits (home()), not
// at other bits of its hash: the tags are in the table, so a table that
// grows places its ids from the old table alone, where placing them by
// their keys read every key and hashed it again. Keys of one home slot
// still differ in the tag's bits above it.
class KeyIndex {
 public:
  // `capacity`: the first table's slots, a power of two, or 0: no table
  // until the first key comes (then kFirstSlots).
  explicit KeyIndex(std::size_t words, std::size_t capacity = 1024) : words_(words) { allocate(capacity); }
  static constexpr std::size_t kFirstSlots = 64;

  // Returns the id of `key`, adding it (appending to `keys`) when new.
  template <class Keys>
  std::pair<std::uint32_t, bool> find_or_add(const Word* key, Keys& keys) {
    reserve(1, keys);
    return find_or_add_hashed(key, hash(key), keys);
  }

  // Batched use: reserve room for `extra` new keys, hash them, prefetch
  // their slots and then their keys a few lookups ahead, then look them up:
  // the misses overlap.
  template <class Keys>
  void reserve(std::size_t extra, const Keys&) {
    while ((count_ + extra) * 4 > table_.size() * 3) grow();
  }
  std::uint64_t hash(const Word* key) const { return hash_key(key, words_); }
  void prefetch_slot(std::uint64_t h) const { __builtin_prefetch(table_.data() + home(h, mask_)); }
  // Once the slot is cached: the key its id names, when the tag matches.
  void prefetch_key(std::uint64_t h, const Word* keys) const {
    const Word slot = table_[home(h, mask_)];
    if (slot != kEmpty && (slot & kTagMask) == slot_tag(h))
      __builtin_prefetch(keys + (slot & 0xffffffffu) * words_);
  }
  // Requires room (reserve) for one more key.
  template <class Keys>
  std::pair<std::uint32_t, bool> find_or_add_hashed(const Word* key, std::uint64_t h, Keys& keys) {
    const Word tag = slot_tag(h);
    for (std::size_t i = home(h, mask_);; i = (i + 1) & mask_) {
      const Word slot = table_[i];
      if (slot == kEmpty) return {add_at(i, tag, key, keys), true};
      if ((slot & kTagMask) != tag) continue;
      const auto id = static_cast<std::uint32_t>(slot);
      const Word* k = keys.data() + std::size_t(id) * words_;
      if (words_ == 1) {  // most specs' states: one compare, no loop
        if (k[0] == key[0]) return {id, false};
        continue;
      }
      std::size_t w = 0;
      while (w < words_ && k[w] == key[w]) ++w;
      if (w == words_) return {id, false};
    }
  }
  // Out of line: most lookups (the state table's, one per edge) find their
  // key, and the append inlined into every caller made them slower (1 M of
  // networks' 300 M instructions).
  template <class Keys>
  [[gnu::noinline]] std::uint32_t add_at(std::size_t i, Word tag, const Word* key, Keys& keys) {
    const auto fresh = static_cast<std::uint32_t>(count_++);
    table_[i] = tag | fresh;
    // One word without insert()'s memmove call, which was half an append
    // (example_outermost: 2.9 k states, 2.9 k bundles, 5 k memo keys).
    if (words_ == 1) keys.push_back(key[0]);
    else keys.insert(keys.end(), key, key + words_);
    return fresh;
  }
  std::size_t bytes() const { return table_.capacity() * sizeof(Word); }
  // Gives up the table (the index is empty afterwards), for its memory.
  LargeArray<Word> release() {
    count_ = 0;
    LargeArray<Word> out = std::move(table_);
    allocate(1024);
    return out;
  }
  void clear() {
    if (count_ == 0) return;
    if (table_.size() > 4096) allocate(1024);
    else std::fill(table_.begin(), table_.end(), kEmpty);
    count_ = 0;
  }

 private:
  // An id is < 2^32 - 1, so an all-ones word never is a used slot.
  static constexpr Word kEmpty = ~Word{0};
  void allocate(std::size_t capacity) {
    table_ = LargeArray<Word>();  // free the old table before taking the new one
    table_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
  }
  // From the old table's slots (see home()).
  void grow() {
    LargeArray<Word> bigger(std::max(table_.size() * 2, kFirstSlots), kEmpty);
    rehome(table_, bigger, kEmpty);
    table_ = std::move(bigger);
    mask_ = table_.size() - 1;
  }
  std::size_t words_;
  std::size_t count_ = 0, mask_ = 0;
  LargeArray<Word> table_;
};

// Dense ids for keys of varying length, in the order first seen: the keys
// one after another in one array, and open addressing over ids (a 32-bit
// hash tag and the id per slot, at most half full). A std::unordered_map
// keyed by vectors was two allocations per new key and a free of each when
// the producer went (10 k frees, 2 % of example_outermost's enumeration),
// and its callers built a vector per lookup.
template <class T>
class SpanIndex {
 public:
  // `first_slots`: the first table's, a power of two (a table known to
  // grow large starts large: each doubling rehashes every key).
  explicit SpanIndex(std::size_t first_slots = 64) : first_slots_(first_slots) {}
  // Returns the id of `key` (`len` elements), adding it when new. Inline
  // in every caller, the append out of line: the shared lists look up a
  // key per choice, most of them found, and a call per lookup cost them
  // a fifth of it.
  [[gnu::always_inline]] std::pair<std::uint32_t, bool> find_or_add(const T* key, std::size_t len) {
    return find_or_add_probed<true>(key, len);
  }
  // The same for keys whose first element (len ≥ 1) determines their
  // length: keys that agree on it are compared element by element, with no
  // length check (the shared lists' keys, one lookup per choice).
  [[gnu::always_inline]] std::pair<std::uint32_t, bool> find_or_add_headed(const T* key, std::size_t len) {
    return find_or_add_probed<false>(key, len);
  }
  std::pair<std::uint32_t, bool> find_or_add(std::span<const T> key) { return find_or_add(key.data(), key.size()); }
  std::size_t size() const { return begin_.size() - 1; }
  std::span<const T> key(std::uint32_t id) const { return {keys_.data() + begin_[id], begin_[id + 1] - begin_[id]}; }
  void clear() {
    slots_.clear();
    keys_.clear();
    begin_.assign(1, 0);
  }
  std::size_t bytes() const {
    return slots_.capacity() * sizeof(Word) + keys_.capacity() * sizeof(T) + begin_.capacity() * sizeof(std::size_t);
  }
  // A multiply per element and one mix at the end (lists of residuals are
  // hashed three times per bundle); only the slots depend on it, not the ids.
  // The high 32 bits are the tag, and its low bits pick the slot.
  static std::uint64_t hash(const T* key, std::size_t len) {
    std::uint64_t h = len;
    for (std::size_t i = 0; i < len; ++i) h = (h ^ std::uint64_t(key[i])) * 0x9e3779b97f4a7c15ull + (h >> 29);
    return mix(h);
  }

 private:
  static constexpr Word kEmpty = ~Word{0};
  static constexpr std::uint32_t kAbsent = ~std::uint32_t{0};
  template <bool kCheckLength>
  [[gnu::always_inline]] std::pair<std::uint32_t, bool> find_or_add_probed(const T* key, std::size_t len) {
    if ((size() + 1) * 2 > slots_.size()) grow();
    const std::uint64_t h = hash(key, len);
    const auto [i, found] = probe<kCheckLength>(key, len, h);
    if (found != kAbsent) return {found, false};
    const auto id = static_cast<std::uint32_t>(size());
    slots_[i] = slot_tag(h) | id;
    keys_.insert(keys_.end(), key, key + len);
    begin_.push_back(keys_.size());
    return {id, true};
  }
  // The slot where `key` is, or the empty one where it would go, and its id
  // (kAbsent: not there). The key decides, not the tag: a loop, not
  // std::equal, whose memcmp call cost more than the compare of keys of a
  // few words.
  template <bool kCheckLength>
  [[gnu::always_inline]] std::pair<std::size_t, std::uint32_t> probe(const T* key, std::size_t len,
                                                                      std::uint64_t h) const {
    const Word tag = slot_tag(h);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = home(h, mask);; i = (i + 1) & mask) {
      const Word slot = slots_[i];
      if (slot == kEmpty) return {i, kAbsent};
      if ((slot & kTagMask) != tag) continue;
      const auto id = static_cast<std::uint32_t>(slot);
      const std::size_t b = begin_[id];
      const T* known = keys_.data() + b;
      std::size_t k = 0;
      if constexpr (kCheckLength) {
        if (begin_[id + 1] - b != len) continue;
      } else {
        if (known[0] != key[0]) continue;  // a key of another length, or another key
        k = 1;
      }
      while (k < len && known[k] == key[k]) ++k;
      if (k == len) return {i, id};
    }
  }
  // From the old table's slots (see home() above KeyIndex): the keys of
  // example_outermost's residual lists were hashed again at each doubling,
  // a seventh of what its list lookups cost.
  void grow() {
    std::vector<Word> bigger(std::max(first_slots_, slots_.size() * 2), kEmpty);
    rehome(slots_, bigger, kEmpty);
    slots_ = std::move(bigger);
  }
  std::size_t first_slots_;
  std::vector<Word> slots_;
  std::vector<T> keys_;
  std::vector<std::size_t> begin_{0};
};

}  // namespace gr1x::enumeration
