// The consumer: builds the GameGraph from the producer's BundleMoves. It
// numbers states (by their masked valuations) and bundles (by their keys) in
// the order it meets them, appends each bundle's choices and edges to the
// CSR levels, keeps its copy of the shared successor lists, and watches the
// memory budget.
//
// Thread: a GraphBuilder is used by the calling thread alone, the consumer
// of the two-thread pipeline (enumerate_pipeline.cpp). Besides the
// read-only EnumerationContext it shares nothing: new bundle keys leave it
// through the sink the pipeline sets (forward_new_bundles), and moves arrive
// as BundleMoves.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "enumerate_context.hpp"
#include "enumerate_key_index.hpp"
#include "enumerate_moves.hpp"
#include "progress.hpp"

namespace gr1x::enumeration {

// The graph once the last bundle is in, without goals and indexes yet
// (enumerate_goals.cpp and enumerate_indexes.cpp add those), and what those
// steps need of the build.
struct BuiltGraph {
  GameGraph graph;
  std::vector<Word> bundle_keys;               // W words per bundle, in bundle order
  std::vector<std::vector<Word>> edge_labels;  // per edge goal, a bit per edge
  LargeArray<Word> state_table;                // the state table's memory, free for reuse
  // When every choice took a shared successor list: per choice its list's
  // id, and the lists (list l's states from list_states[list_begin[l]]), for
  // build_indexes(); else all empty.
  LargeArray<std::uint32_t> choice_lists;
  std::vector<std::uint32_t> list_begin;
  std::vector<StateId> list_states;
  // Per list, the choices that took it after the one that made it; may be
  // empty (build_indexes() then counts them from choice_lists).
  std::vector<std::uint32_t> list_reuses;
};

class GraphBuilder {
 public:
  GraphBuilder(const EnumerationContext& ctx, detail::ThrottledProgress progress);
  GraphBuilder(const GraphBuilder&) = delete;
  GraphBuilder& operator=(const GraphBuilder&) = delete;

  // Initial states, group after group (see GameGraph::init_groups): the
  // group of input x (W words), then each valuation (x, y) of the group.
  void begin_initial_group(const Word* x);
  void add_initial_state(const Word* xy);
  void end_initial_group();

  // Adds the choices and edges of bundle `b`, which must be the next bundle
  // (num_bundles() so far); its successors may be new states and bundles.
  void add_bundle(BundleId b, const BundleMoves& moves);

  // Bundles found so far (expanded or not), and the key of one of them.
  std::size_t bundles_found() const { return bundle_keys_.size() / W_; }
  const Word* bundle_key(BundleId b) const { return bundle_keys_.data() + std::size_t(b) * W_; }
  std::size_t edges_added() const { return g_.successors.size(); }
  // While `sink` is set, the key of every new bundle is appended to it too.
  void forward_new_bundles(std::vector<Word>* sink) { new_bundles_ = sink; }

  // Throws gr1x::Error (Resource) when the graph and solving it would pass
  // the budget (see estimated_bytes), counting, until the last bundle is in
  // (`finished`), room for the next reallocation; reports progress.
  void check_budget(bool finished = false);

  BuiltGraph finish() &&;

 private:
  StateId intern(const Word* val, std::uint64_t h);
  void on_new_state(StateId id);
  void drop_choice_lists();  // a choice without a shared list: BuiltGraph gets none
  std::size_t estimated_bytes(bool with_growth) const;
  std::string counts() const;

  const EnumerationContext& ctx_;
  const std::size_t W_;
  detail::ThrottledProgress progress_;
  GameGraph g_;
  KeyIndex states_, bundles_;  // over g_.valuations and bundle_keys_
  // Every state variable in the bundle key: a bundle per state, and
  // bundles_ not used.
  bool bundle_per_state_ = true;
  std::vector<Word> bundle_keys_;
  std::vector<Word>* new_bundles_ = nullptr;
  std::vector<Word> key_, state_;  // scratch
  std::unordered_set<StateId> in_group_;  // the initial group's states, when answers can merge
  // The consumer's copy of the shared lists: list id → its states.
  std::vector<std::uint32_t> list_begin_{0};
  std::vector<StateId> list_states_;
  std::vector<std::uint32_t> list_uses_;  // per list, the choices that took it again (their edges' in-degrees: finish())
  LargeArray<std::uint32_t> choice_lists_;  // per choice its list, while every choice has one (BuiltGraph)
  bool every_choice_listed_ = true;
  std::vector<StateId> interned_;  // a bundle's batch, as states
  std::vector<std::uint64_t> hashes_;  // a bundle's batch, hashed
  std::vector<std::vector<Word>> edge_labels_;
};

}  // namespace gr1x::enumeration
