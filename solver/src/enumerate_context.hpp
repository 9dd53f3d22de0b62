// What every part of the enumerator reads and none writes: the spec, its
// transition conjuncts, the edge goals and the variable masks (which
// variables key a bundle, which a state keeps).
//
// Built once on the calling thread, before any bundle is expanded, and only
// read afterwards, through a const reference, by both threads of the
// pipeline (the Producer and the GraphBuilder).
//
// The enumerator's parts, in the order build_game() (enumerate.cpp) uses them:
//   enumerate_context      this file: the spec's shape, read-only
//   enumerate_key_index    KeyIndex: the hash tables of states, bundles and memo keys
//   enumerate_partial_eval residuals of formulas on a bundle's current values
//   enumerate_memos        the move searches and the memos over them
//   enumerate_shared_lists names of repeated successor lists
//   enumerate_producer     a bundle's moves from its key alone    (producer thread)
//   enumerate_moves        BundleMoves: what the producer hands the consumer
//   enumerate_builder      numbers states and bundles, appends CSR levels (consumer)
//   enumerate_pipeline     one producer and one consumer, on one or two threads
//   enumerate_finish       after the last bundle (calling thread):
//     enumerate_goals        goal sets, and edge goals from the producer's labels
//     enumerate_indexes      bundle → states and the predecessor index, by counting sort
#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "gr1x/game.hpp"
#include "move_search.hpp"

namespace gr1x::enumeration {

using detail::Word;

inline bool has_var(const std::vector<Word>& mask, VarId v) { return (mask[v / 64] >> (v % 64)) & 1u; }
inline void add_var(std::vector<Word>& mask, VarId v) { mask[v / 64] |= Word{1} << (v % 64); }

// One conjunct of ρe or ρs, with what is needed to skip or reuse its residual.
struct Conjunct {
  FormulaId formula;
  std::vector<VarId> current;  // current-state support
  // When the conjunct is `¬l ∨ …` for a current literal l, it is true (and
  // skipped) in every bundle where l is false.
  bool has_trigger = false;
  VarId trigger_var = 0;
  bool trigger_value = false;  // the value of trigger_var that activates the conjunct
  // Otherwise, when the conjunct is `¬(l_1 ∧ … ∧ l_n) ∨ …` for current
  // literals l_i (a binary-encoded region: at(r) → …), it is true in every
  // bundle whose key does not satisfy the cube: (variable, value) pairs.
  std::vector<std::pair<VarId, bool>> trigger_cube;
  // Whether the conjunct mentions some x' at all. For ρs this, not whether a
  // bundle's residual still does, decides the phase (see Producer): then
  // the phase-1 pieces, and the memos keyed by them, do not vary with the
  // current values the x'-reading conjuncts read (the grid's pending bits).
  bool reads_next_input = false;
};

// The conjuncts of ρe or ρs that read the current state, by what activates
// them. Conjuncts triggered by a current variable being 1 are found from a
// bundle key's set bits: one-hot regions make 199 of 200 region conjuncts idle.
struct DynamicIndex {
  std::vector<std::size_t> always;               // checked in every bundle
  std::vector<Word> one_mask;                    // trigger variables of the others
  std::vector<std::vector<std::size_t>> on_one;  // variable → conjuncts it triggers at 1
  // Conjuncts with a trigger cube, grouped by the cube's variables: a
  // bundle finds its active ones by one lookup per group (its key masked to
  // them), not one residual per conjunct: LTLMoP's bit-encoded topology has
  // one conjunct per region, all over the same bits.
  struct CubeGroup {
    std::vector<Word> mask;                                             // the cube's variables
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> on_value;  // hash of the masked key → conjuncts
  };
  std::vector<CubeGroup> cube_groups;
};

// A liveness formula that mixes current and next values: it labels edges,
// and the producer evaluates it on every successor.
struct EdgeGoal {
  FormulaId formula;
  bool env;
  std::size_t index;  // position in its liveness part
};

struct EnumerationContext {
  // Checks what the move searches rely on (gr1x::Error, Input, otherwise)
  // and derives everything below from `spec`.
  EnumerationContext(const Spec& spec, const BuildOptions& options);
  EnumerationContext(const EnumerationContext&) = delete;
  EnumerationContext& operator=(const EnumerationContext&) = delete;

  const Spec& spec;
  const FormulaStore& store;  // spec.formulas
  const std::size_t num_vars;
  const std::size_t words;    // W: words of a packed valuation (at least 1)
  const std::size_t budget;   // bytes (BuildOptions::max_memory or the default)

  std::vector<VarId> input_slots, output_slots;
  std::vector<Word> input_mask;
  // Current-state variables that key a bundle: those ρe, ρs and the edge goals read.
  std::vector<Word> key_mask;
  // The variables a state keeps: all of them, or (merging unread variables)
  // the bundle key and every variable a goal reads. Two valuations that agree
  // there have the same bundle, hence the same successors, and the same goal
  // values, on states and (the key holds an edge goal's current variables)
  // on edges: they are bisimilar.
  std::vector<Word> state_mask;
  bool masking = false;  // some variable is dropped from the states
  bool dedupe = false;   // some output is dropped: answers to one choice can merge

  std::vector<Conjunct> env_conjuncts, sys_conjuncts;
  std::vector<std::size_t> env_dynamic, sys_dynamic;  // conjuncts that read the current state
  DynamicIndex env_index, sys_index;
  std::vector<EdgeGoal> edge_goals;

  // BuildOptions::reduce_choices (enumerate_reduce.hpp).
  bool reduce = false;
  // Label-only inputs: inputs that no conjunct of ρe or ρs mentions, as
  // current or next value, and that key no bundle. Only goals read them.
  // Empty unless `reduce`.
  std::vector<VarId> label_only;
  std::vector<Word> label_only_mask;
  // The inputs the environment's move search decides: all of them, or
  // without the label-only ones (those are 0 in its solutions).
  std::vector<VarId> env_decision_slots;
  // The inputs θe's search decides: without the label-only inputs that
  // neither θe nor θs mentions (any value gives a state of the same bundle).
  std::vector<VarId> init_input_slots;
  // BuildOptions::reduce_outputs: label-only outputs, the system's dual:
  // outputs that some goal reads, that no conjunct of ρe or ρs mentions, that key no bundle, and
  // that no goal reading a label-only input reads (so the environment's
  // search and the system's never share a label). The system's answer
  // search leaves them 0; ChoiceReducer::expand_label_only_outputs chooses
  // them. Empty unless `reduce_outputs`.
  bool reduce_outputs = false;
  std::vector<VarId> label_only_outputs;
  std::vector<Word> label_only_output_mask;
  // The outputs θs's search decides: without the label-only outputs θs does
  // not mention (any value gives a state of the same bundle).
  std::vector<VarId> init_output_slots;
  // Every liveness formula, assumptions first, in the order of
  // ChoiceReducer's label vectors.
  struct Liveness {
    FormulaId formula;
    bool env;
    bool edge;                 // mixes current and next values
    std::size_t edge_index;    // position in edge_goals when `edge`
  };
  std::vector<Liveness> liveness;
  // support(store, liveness[i].formula), computed once (ChoiceReducer and
  // the goals read them).
  std::vector<Support> liveness_support;

  // Whether the bundle key satisfies conjunct c's trigger (single literal or cube).
  bool triggered(const Conjunct& c, const Word* key) const {
    if (c.has_trigger) return (((key[c.trigger_var / 64] >> (c.trigger_var % 64)) & 1u) != 0) == c.trigger_value;
    for (const auto& [v, value] : c.trigger_cube)
      if ((((key[v / 64] >> (v % 64)) & 1u) != 0) != value) return false;
    return true;
  }
  void mask_state(Word* valuation) const {
    for (std::size_t w = 0; w < words; ++w) valuation[w] &= state_mask[w];
  }
  // The position of liveness formula `index` of its part in edge_goals.
  std::size_t edge_goal_index(bool env, std::size_t index) const;
  // Current-state variables that key a bundle (BuildStats::bundle_support).
  std::size_t bundle_support() const;

 private:
  // support(store, f), memoised while the constructor runs (its steps ask
  // for the same formulas' supports up to four times: 12 M instructions of
  // the 1,000-region mailbot); emptied before it returns.
  const Support& support_of(FormulaId f) const;
  mutable std::unordered_map<FormulaId, Support> support_memo_;
  void validate() const;
  void classify_goals();
  void register_edge_goals();
  void split_conjuncts(const std::vector<FormulaId>& part, std::vector<Conjunct>& out) const;
  void prepare_transitions();
  void index_dynamic(const std::vector<Conjunct>& list, const std::vector<std::size_t>& dynamic,
                     DynamicIndex& out) const;
  void choose_state_variables(bool merge);
  void choose_label_only_inputs(bool reduce);
  void choose_label_only_outputs(bool reduce);
};

}  // namespace gr1x::enumeration
