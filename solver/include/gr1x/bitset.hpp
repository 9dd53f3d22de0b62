// A fixed-size bit set over dense ids (states, choices, edges), word-addressable
// so that engines can sweep it 64 ids at a time and update it atomically.
#pragma once

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gr1x/large_array.hpp"

namespace gr1x {

class Bitset {
 public:
  using Word = std::uint64_t;
  static constexpr std::size_t kBits = 64;

  Bitset() = default;
  explicit Bitset(std::size_t size, bool value = false)
      : size_(size), words_((size + kBits - 1) / kBits, value ? ~Word{0} : Word{0}) {
    trim();
  }

  std::size_t size() const { return size_; }
  std::size_t num_words() const { return words_.size(); }
  bool test(std::size_t i) const { return (words_[i / kBits] >> (i % kBits)) & 1u; }
  bool operator[](std::size_t i) const { return test(i); }
  void set(std::size_t i) { words_[i / kBits] |= Word{1} << (i % kBits); }
  void reset(std::size_t i) { words_[i / kBits] &= ~(Word{1} << (i % kBits)); }
  void assign(std::size_t i, bool v) { v ? set(i) : reset(i); }
  // Sets bit i atomically; returns true when this call changed it.
  bool atomic_set(std::size_t i) {
    std::atomic_ref<Word> w(words_[i / kBits]);
    const Word bit = Word{1} << (i % kBits);
    return (w.fetch_or(bit, std::memory_order_relaxed) & bit) == 0;
  }
  bool atomic_test(std::size_t i) const {
    std::atomic_ref<const Word> w(words_[i / kBits]);
    return (w.load(std::memory_order_relaxed) >> (i % kBits)) & 1u;
  }

  void fill(bool value) {
    for (auto& w : words_) w = value ? ~Word{0} : Word{0};
    trim();
  }
  std::size_t count() const {
    std::size_t n = 0;
    for (Word w : words_) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
  bool any() const {
    for (Word w : words_) if (w) return true;
    return false;
  }
  bool none() const { return !any(); }

  Bitset& operator&=(const Bitset& o) { for (std::size_t i = 0; i < words_.size(); ++i) words_[i] &= o.words_[i]; return *this; }
  Bitset& operator|=(const Bitset& o) { for (std::size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i]; return *this; }
  // this &= ~o
  Bitset& subtract(const Bitset& o) { for (std::size_t i = 0; i < words_.size(); ++i) words_[i] &= ~o.words_[i]; return *this; }
  Bitset operator~() const { Bitset r(*this); for (auto& w : r.words_) w = ~w; r.trim(); return r; }
  friend Bitset operator&(Bitset a, const Bitset& b) { return a &= b; }
  friend Bitset operator|(Bitset a, const Bitset& b) { return a |= b; }
  bool operator==(const Bitset& o) const = default;
  bool is_subset_of(const Bitset& o) const {
    for (std::size_t i = 0; i < words_.size(); ++i) if (words_[i] & ~o.words_[i]) return false;
    return true;
  }

  Word* data() { return words_.data(); }
  const Word* data() const { return words_.data(); }
  Word word(std::size_t i) const { return words_[i]; }
  Word& word(std::size_t i) { return words_[i]; }

  // Calls f(i) for every set bit in increasing order.
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t wi = 0; wi < words_.size(); ++wi) {
      Word w = words_[wi];
      while (w) {
        f(wi * kBits + static_cast<std::size_t>(std::countr_zero(w)));
        w &= w - 1;
      }
    }
  }
  std::vector<std::uint32_t> to_vector() const {
    std::vector<std::uint32_t> out;
    for_each([&](std::size_t i) { out.push_back(static_cast<std::uint32_t>(i)); });
    return out;
  }

 private:
  void trim() {
    if (size_ % kBits && !words_.empty()) words_.back() &= (Word{1} << (size_ % kBits)) - 1;
  }
  std::size_t size_ = 0;
  LargeArray<Word> words_;
};

}  // namespace gr1x
