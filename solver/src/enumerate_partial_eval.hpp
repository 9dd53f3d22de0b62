// Partial evaluation: the residual of a formula once a bundle's current
// values are known, over "slots" (slot v is the next value of variable v),
// in a hash-consed store of its own; and the compilers that turn residuals
// into move-search pieces and into evaluable programs.
//
// Owned by the Producer, so used by one thread at a time: the calling thread
// before and after the pipeline (initial states, goals), the producer thread
// while it runs.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "enumerate_context.hpp"
#include "move_search.hpp"

namespace gr1x::enumeration {

// A bundle's residuals of the dynamic conjuncts, in conjunct order (they key
// the memos): all of ρe's, and ρs's split by whether the conjunct reads x'.
struct BundleResiduals {
  std::vector<FormulaId> env, core, dep;
};

class PartialEvaluator {
 public:
  explicit PartialEvaluator(const EnumerationContext& ctx);
  // The compiler and the move searches hold references into this object.
  PartialEvaluator(const PartialEvaluator&) = delete;
  PartialEvaluator& operator=(const PartialEvaluator&) = delete;

  // Residual of f: unprimed variables read from `current` (or, when
  // current == nullptr, taken as slots themselves, for θ and goal formulas),
  // primed ones become slots.
  FormulaId residual(FormulaId f, const Word* current);
  // Residual of f with every variable in `keep` left as a slot and every
  // other one replaced by its value: unprimed ones from `current`, primed
  // ones from `next` (ChoiceReducer: a goal on one successor, over the
  // label-only inputs alone).
  FormulaId residual_keeping(FormulaId f, const Word* current, const Word* next, const Word* keep);
  // The residuals of the dynamic conjuncts active in the bundle with key `key`.
  void collect(const Word* key, BundleResiduals& out);
  // Whether residual r reads an x' slot.
  bool reads_input(FormulaId r);
  // The residual compiled for evaluation on full valuations, memoised.
  const detail::Program& program(FormulaId r);

  detail::PieceCompiler& compiler() { return compiler_; }
  const FormulaStore& residuals() const { return residuals_; }

 private:
  FormulaId residual_rec(FormulaId f, const Word* current);
  FormulaId keeping_rec(FormulaId f, const Word* current, const Word* next, const Word* keep,
                        std::vector<FormulaId>* cache);
  FormulaId conjunct_residual(std::size_t index, const Conjunct& c, const Word* key);
  void collect(const std::vector<Conjunct>& list, const DynamicIndex& index, bool env, const Word* key,
               BundleResiduals& out);

  const EnumerationContext& ctx_;
  FormulaStore residuals_;
  detail::PieceCompiler compiler_;  // over residuals_
  // residual(): per formula node, the epoch it was last computed in and its value.
  std::vector<std::uint32_t> memo_stamp_;
  std::vector<FormulaId> memo_value_;
  std::uint32_t epoch_ = 0;
  // residual_keeping(): per keep mask (ChoiceReducer has two), per formula
  // node, its residual when it read no value (only kept variables and
  // constants), kNotCached otherwise: such a node's residual is the same in
  // every call. memo_read_: within an epoch, whether the node read a value.
  static constexpr FormulaId kNotCached = FormulaId(-1);
  std::vector<std::pair<const Word*, std::vector<FormulaId>>> kept_only_;
  std::vector<char> memo_read_;
  bool read_value_ = false;
  std::vector<FormulaId> kids_stack_;
  std::vector<FormulaId> residual_kids_;  // residual_rec()'s kids, node above node
  // conjunct_residual(): keyed by (conjunct, its current support's values).
  struct MemoEntry {
    std::size_t index;
    std::uint64_t bits;
    FormulaId residual;
  };
  std::unordered_map<std::uint64_t, std::vector<MemoEntry>> residual_memo_;
  std::vector<std::int8_t> reads_input_;  // residual id → 1 if it mentions an x' slot, -1 unknown
  std::unordered_map<FormulaId, detail::Program> programs_;
  std::vector<std::size_t> active_;  // collect()'s scratch
  std::vector<Word> cube_key_;
};

}  // namespace gr1x::enumeration
