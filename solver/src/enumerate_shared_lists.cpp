// SharedLists: names of repeated successor lists (see enumerate_shared_lists.hpp).
// Runs on whichever thread holds the Producer.
#include "enumerate_shared_lists.hpp"

#include "enumerate_moves.hpp"

namespace gr1x::enumeration {

namespace {
constexpr std::size_t kProbeChoices = std::size_t{1} << 16;
}  // namespace

SharedLists::SharedLists(const EnumerationContext& ctx)
    : ctx_(ctx), W_(ctx.words), active_(ctx.edge_goals.empty() && ctx.label_only.empty() && ctx.label_only_outputs.empty()) {
  kept_inputs_.resize(W_);
  small_x_always_ = true;
  for (std::size_t w = 0; w < W_; ++w) {
    kept_inputs_[w] = ctx.input_mask[w] & ctx.state_mask[w];
    small_x_always_ = small_x_always_ && (w == 0 ? kept_inputs_[w] >> 63 : kept_inputs_[w]) == 0;
  }
}

// value_bytes_ counts what a hash map's node and vector took, roughly, for
// every call (should_stop() is judged by it: the bound stays where it was).
std::uint32_t SharedLists::intern_value(const Word* v, std::size_t size) {
  value_bytes_ += 64 + size * sizeof(Word);
  return values_.find_or_add(v, size).first;
}

std::uint32_t SharedLists::shape_id(const Word* core, const std::uint32_t* pattern_of, std::size_t num_core) {
  std::vector<Word>& key = scratch_;
  key.resize(num_core * (W_ + 1));
  Word* at = key.data();
  for (std::size_t k = 0; k < num_core; ++k) {
    *at++ = pattern_of[k];
    for (std::size_t w = 0; w < W_; ++w) *at++ = core[k * W_ + w] & ctx_.state_mask[w];
  }
  value_bytes_ += 64 + key.size() * sizeof(Word);
  return shapes_.find_or_add(key.data(), key.size()).first;
}

namespace {
constexpr Word kEmptySlot = ~Word{0};
}  // namespace

std::pair<std::uint32_t, bool> SharedLists::list_for(std::uint32_t shape, const Word* xv, const std::uint32_t* values,
                                                     std::size_t num_values) {
  const Word* kept = kept_inputs_.data();
  ++choices_produced_;
  Word x_part = 0;  // the masked x' itself when it fits one word, else a value id
  bool small_x = small_x_always_;
  if (!small_x) {
    small_x = ((xv[0] & kept[0]) >> 63) == 0;
    for (std::size_t w = 1; w < W_; ++w) small_x = small_x && (xv[w] & kept[w]) == 0;
  }
  if (small_x) {
    x_part = xv[0] & kept[0];
  } else {
    scratch_.resize(W_);
    for (std::size_t w = 0; w < W_; ++w) scratch_[w] = xv[w] & kept[w];
    x_part = Word{1} << 63 | intern_value(scratch_.data(), W_);
  }
  // Written in place (a push_back per word was a third of the lookup).
  const std::size_t len = 2 + (num_values + 1) / 2;
  if (list_key_.size() < len) list_key_.resize(len);
  Word* key = list_key_.data();
  key[0] = Word{shape} << 32 | Word(num_values);
  key[1] = x_part;
  for (std::size_t p = 0; p < num_values; p += 2)
    key[2 + p / 2] = Word{values[p]} | (p + 1 < num_values ? Word{values[p + 1]} << 32 : 0);
  const std::uint64_t h = hash_key(key, len);
  if (list_slots_.empty()) list_slots_.assign(1024, kEmptySlot);
  const std::size_t lists = list_key_begin_.size() - 1;
  if ((lists + 1) * 2 > list_slots_.size()) grow_lists();
  const std::size_t mask = list_slots_.size() - 1;
  const Word tag = (h >> 32) << 32;
  std::size_t i = h & mask;
  for (;; i = (i + 1) & mask) {
    const Word slot = list_slots_[i];
    if (slot == kEmptySlot) break;
    if ((slot & ~Word{0xffffffff}) != tag) continue;
    const auto id = static_cast<std::uint32_t>(slot);
    const std::size_t b = list_key_begin_[id];
    if (list_key_begin_[id + 1] - b != len) continue;
    const Word* known = list_keys_.data() + b;
    std::size_t w = 0;
    while (w < len && known[w] == key[w]) ++w;
    if (w == len) {
      ++list_hits_;
      return {id, false};
    }
  }
  // Ids leave bit 31 to kFreshList; past that, new lists are not shared (kNoList | kFreshList == kNoList).
  if (lists >= kFreshList - 1) return {kNoList, true};
  const auto id = static_cast<std::uint32_t>(lists);
  list_slots_[i] = tag | id;
  list_keys_.insert(list_keys_.end(), key, key + len);
  list_key_begin_.push_back(list_keys_.size());
  return {id, true};
}

// Rehashes from the keys, in id order.
void SharedLists::grow_lists() {
  std::vector<Word> bigger(list_slots_.size() * 2, kEmptySlot);
  const std::size_t mask = bigger.size() - 1;
  for (std::size_t id = 0; id + 1 < list_key_begin_.size(); ++id) {
    const std::size_t b = list_key_begin_[id];
    const std::uint64_t h = hash_key(list_keys_.data() + b, list_key_begin_[id + 1] - b);
    std::size_t i = h & mask;
    while (bigger[i] != kEmptySlot) i = (i + 1) & mask;
    bigger[i] = ((h >> 32) << 32) | id;
  }
  list_slots_ = std::move(bigger);
}

bool SharedLists::should_stop() const {
  return active_ && ((choices_produced_ >= kProbeChoices && list_hits_ * 4 < choices_produced_) ||
                     value_bytes_ + (list_slots_.capacity() + list_keys_.capacity()) * sizeof(Word) +
                             list_key_begin_.capacity() * sizeof(std::size_t) >
                         ctx_.budget / 16);
}

void SharedLists::stop() {
  active_ = false;
  value_bytes_ = 0;
  values_ = SpanIndex<Word>();
  shapes_ = SpanIndex<Word>();
  list_slots_ = {};
  list_keys_ = {};
  list_key_begin_ = {0};
}

}  // namespace gr1x::enumeration
