// The producer: a bundle's moves from its key alone. For each environment
// move x' (a choice) it finds the system's answers, the successor
// valuations (x', y'), and fills a BundleMoves (enumerate_moves.hpp) for the
// consumer. It reads nothing of the graph being built.
//
// Thread: a Producer is used by one thread at a time, and owns everything
// that thread touches besides the read-only EnumerationContext: the calling
// thread in the pipeline's serial phases and before and after it (initial
// states and goals borrow its PartialEvaluator), the producer thread while
// the two-thread pipeline runs (enumerate_pipeline.cpp).
#pragma once

#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "enumerate_context.hpp"
#include "enumerate_memos.hpp"
#include "enumerate_moves.hpp"
#include "enumerate_partial_eval.hpp"
#include "enumerate_reduce.hpp"
#include "enumerate_shared_lists.hpp"

namespace gr1x::enumeration {

class Producer {
 public:
  // `reuse`: see PartialEvaluator.
  explicit Producer(const EnumerationContext& ctx, const PieceCache* reuse = nullptr);
  Producer(const Producer&) = delete;
  Producer& operator=(const Producer&) = delete;

  // The moves of the bundle with key `key` (W words), into `out`. Bundles
  // must come in the order they were found: shared list ids and memos
  // follow that order, which makes the graph the same for every thread count.
  void produce(const Word* key, BundleMoves& out);

  // For the phases outside the pipeline (initial states, goals), on the
  // thread that holds the producer.
  PartialEvaluator& evaluator() { return eval_; }
  // Branching points of the move searches so far (BuildStats::search_nodes).
  std::uint64_t search_nodes() const { return memos_.search_nodes(); }
  // What BuildOptions::reduce_choices removed so far.
  const ReductionCounts& reductions() const { return reducer_.counts(); }
  std::uint64_t identical_moves_skipped() const { return memos_.identical_moves_skipped(); }

 private:
  void search(const Word* key);
  void successors(BundleMoves& out);
  void label_edges(BundleMoves& out) const;
  void finish(BundleMoves& out);
  std::size_t drop_repeated_successors(BundleMoves& out);

  const EnumerationContext& ctx_;
  const std::size_t W_;
  PartialEvaluator eval_;
  TransitionMemos memos_;  // holds references into eval_: declared after it
  SharedLists lists_;
  ChoiceReducer reducer_;  // holds a reference to eval_

  // The bundle being expanded (search() fills these for successors()).
  BundleResiduals residuals_[2];  // this bundle's, and the bundle before's
  unsigned residuals_in_use_ = 0;
  std::vector<const detail::Program*> edge_programs_;  // per edge goal, on this bundle's current values
  std::vector<Word> moves_;  // x' solutions
  BundlePatterns bundle_;    // the memos' (when its pair's are known), or the three below
  std::vector<Word> core_;   // core solutions masked to the core's slots
  std::vector<std::size_t> patterns_;
  std::vector<std::uint32_t> pattern_of_;
  const MoveCompletions::Range* ranges_ = nullptr;  // per pattern: its completions (in the memos)
  // successors() of a replayed bundle (None otherwise, and after produce()):
  // its group's run replayed with every list known (what drop_choices()
  // keeps may then be remembered), or the kept lists themselves taken
  // (kept_dropped_: what drop_choices() dropped then).
  enum class Kept : std::uint8_t { None, AllKnown, Taken };
  Kept kept_ = Kept::None;
  std::size_t kept_dropped_ = 0;
  void drop_replayed_choices(const Word* key, BundleMoves& out);
  std::vector<Word> start_;
  std::vector<Word> x_in_;  // successors(): the move's x' masked to the inputs
  std::unordered_set<std::uint64_t> seen_;  // drop_repeated_successors()'s scratch
};

}  // namespace gr1x::enumeration
