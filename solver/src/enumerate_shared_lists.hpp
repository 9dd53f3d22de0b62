// Shared successor lists: the producer names a choice's list of successor
// states without building it, so that a list seen before travels to the
// consumer as an id alone (BundleMoves::lists).
//
// A choice's successors, as states, are a function of the bundle's core
// solutions and their patterns (its shape), of x' and of the completions'
// values, all masked to the state's variables. Merged states make many
// choices alike: the grid's (region, pending) bundles with input x' give
// the successors of (region, pending ∪ x'), 51 k lists for 1.29 M choices.
// Lists pay only when they repeat: after kProbeChoices choices with fewer
// than 1 in 4 repeated, sharing stops. The graph is the same either way.
// Edge labels depend on the full x', y': with edge goals lists are never shared.
//
// Owned by the Producer: one thread at a time. The consumer keeps its own
// copy of each list's states (GraphBuilder), filled in the same order.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "enumerate_context.hpp"
#include "enumerate_key_index.hpp"

namespace gr1x::enumeration {

// No shape id (ids are dense from 0).
constexpr std::uint32_t kNoShape = ~std::uint32_t{0};

class SharedLists {
 public:
  explicit SharedLists(const EnumerationContext& ctx);
  SharedLists(const SharedLists&) = delete;
  SharedLists& operator=(const SharedLists&) = delete;

  bool active() const { return active_; }

  // A dense id per distinct vector of words (the completions' masked values).
  std::uint32_t intern_value(const Word* v, std::size_t size);
  // The id of a bundle's shape: its core solutions (W words each, masked to
  // the core's slots) with the pattern of each.
  std::uint32_t shape_id(const Word* core, const std::uint32_t* pattern_of, std::size_t num_core);
  // The list id of (shape, masked x', a completion value per pattern:
  // values[p · stride] for pattern p), and whether it is new (kNoList when
  // no more ids are left). Counts the choices and the repeats for
  // should_stop(). The values are read where the memos keep them (with the
  // stride of their ranges), not copied out first.
  std::pair<std::uint32_t, bool> list_for(std::uint32_t shape, const Word* xv, const std::uint32_t* values,
                                          std::size_t stride, std::size_t num_values);
  // A choice whose list the caller knows already (the move memo remembers
  // what list_for() said): counted as list_for() would count it.
  void count_known_list(std::size_t count = 1) {
    choices_produced_ += count;
    list_hits_ += count;
  }
  // After a bundle: whether sharing stopped paying, or its tables grew past
  // their share of the budget (the producer's tables count against no
  // budget the consumer checks: keep them small).
  bool should_stop() const;
  // Stops sharing for the rest of the build and frees the tables.
  void stop();

 private:
  const EnumerationContext& ctx_;
  const std::size_t W_;
  bool active_;
  // The inputs a state keeps, of which x' names its lists; when they all lie
  // in bits 0..62 of word 0, x' masked to them is its own key part, always.
  std::vector<Word> kept_inputs_;
  bool small_x_always_ = false;
  std::size_t choices_produced_ = 0, list_hits_ = 0;
  SpanIndex<Word> values_, shapes_;
  std::vector<Word> scratch_;  // shape_id()'s key, list_for()'s x' masked
  std::size_t value_bytes_ = 0;
  // The lists by their whole key, one lookup per choice: [shape and the
  // number of values, x' part, the values two to a word]. A chain of
  // fixed-width parts, one per pattern, cost a cache miss per pattern: on
  // the evasion family, with a pattern per robot move, most of the build.
  SpanIndex<Word> lists_;
  std::vector<Word> list_key_;  // list_for()'s scratch
};

}  // namespace gr1x::enumeration
