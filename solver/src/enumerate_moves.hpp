// BundleMoves: what the producer computes for one bundle and hands to the
// consumer, the only data that crosses between the pipeline's two threads
// (besides the bundle keys going the other way). The producer fills it from
// the bundle's key alone; the consumer (GraphBuilder::add_bundle) turns it
// into states, choices and edges.
//
// The steps a bundle's moves go through in the producer, in order:
//   successors   per choice (x'), its successor valuations, or a shared list's id
//   labels       edge-goal labels, from the full valuations (x', y')
//   finish       masked to what a state keeps, repeats dropped
// A step that changes the choices of a bundle (e.g. merging choices that
// are the same move) belongs between labels and finish: it sees full
// valuations and every label, and leaves ends/lists/labels consistent.
#pragma once

#include <cstdint>
#include <vector>

#include "move_search.hpp"

namespace gr1x::enumeration {

using detail::Word;

// BundleMoves::lists entries.
constexpr std::uint32_t kNoList = ~std::uint32_t{0};         // successors in `batch`, not shared
constexpr std::uint32_t kFreshList = std::uint32_t{1} << 31;  // flag: in `batch`, remember under this id

struct BundleMoves {
  // Successor valuations, W words each, choice after choice.
  std::vector<Word> batch;
  // Per choice (in x' order): the end of its successors in `batch`, in valuations.
  std::vector<std::uint32_t> ends;
  // Per choice, or empty when no list is shared: kNoList (its successors
  // are in `batch`), a shared list's id with kFreshList set (in `batch`, and
  // to be remembered under that id), or an id alone (the successors of an
  // earlier choice; none in `batch`). Ids are handed out in order, from 0.
  std::vector<std::uint32_t> lists;
  // Per edge goal g (EnumerationContext::edge_goals), ⌈n/64⌉ words from
  // g·⌈n/64⌉, n = successors in `batch`: bit i says whether g holds on the
  // edge to successor i.
  std::vector<Word> edge_labels;

  std::size_t num_successors(std::size_t words) const { return batch.size() / words; }
};

}  // namespace gr1x::enumeration
