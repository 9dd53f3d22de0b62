// SharedLists: names of repeated successor lists (see enumerate_shared_lists.hpp).
// Runs on whichever thread holds the Producer.
#include "enumerate_shared_lists.hpp"

#include "enumerate_moves.hpp"

namespace gr1x::enumeration {

namespace {
constexpr std::size_t kProbeChoices = std::size_t{1} << 16;
// Most builds that share lists make thousands.
constexpr std::size_t kFirstListSlots = 1024;
}  // namespace

SharedLists::SharedLists(const EnumerationContext& ctx)
    : ctx_(ctx),
      W_(ctx.words),
      active_(ctx.edge_goals.empty() && ctx.label_only.empty() && ctx.label_only_outputs.empty()),
      lists_(kFirstListSlots) {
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

std::pair<std::uint32_t, bool> SharedLists::list_for(std::uint32_t shape, const Word* xv, const std::uint32_t* values,
                                                     std::size_t stride, std::size_t num_values) {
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
    key[2 + p / 2] = Word{values[p * stride]} | (p + 1 < num_values ? Word{values[(p + 1) * stride]} << 32 : 0);
  // The first word names the number of values, hence the key's length.
  const auto [id, fresh] = lists_.find_or_add_headed(key, len);
  // Ids leave bit 31 to kFreshList: a list past that is not shared
  // (kNoList | kFreshList == kNoList).
  if (id >= kFreshList - 1) return {kNoList, true};
  list_hits_ += !fresh;
  return {id, fresh};
}

bool SharedLists::should_stop() const {
  return active_ && ((choices_produced_ >= kProbeChoices && list_hits_ * 4 < choices_produced_) ||
                     value_bytes_ + lists_.bytes() > ctx_.budget / 16);
}

void SharedLists::stop() {
  active_ = false;
  value_bytes_ = 0;
  values_ = SpanIndex<Word>();
  shapes_ = SpanIndex<Word>();
  lists_ = SpanIndex<Word>(kFirstListSlots);
}

}  // namespace gr1x::enumeration
