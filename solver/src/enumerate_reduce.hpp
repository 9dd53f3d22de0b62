// ChoiceReducer: fewer environment choices, and fewer system answers, with
// the same winning region (BuildOptions::reduce_choices and reduce_outputs,
// docs/design.md §3). Owned by the Producer,
// so used by one thread at a time; it reads the bundle's BundleMoves and
// rewrites them before they go to the consumer.
//
// Labels. For an edge e = (s, c, t) (state s, choice c, successor t), its
// label vector is the value of every liveness formula on e: assumptions
// Je_1..Je_m and guarantees Js_1..Js_n, state goals read on t, edge goals on
// (s, t). For the *environment*, label vector a is at least as good as b
// (a ⊑ b) when every guarantee true in a is true in b and every assumption
// true in b is true in a: fewer guarantees, more assumptions.
//
// Dominance. Choice c dominates choice c' of the same bundle when for every
// successor t of c there is a successor t' of c' with the same bundle key as
// t and label(c, t) ⊑ label(c', t'). (With no successor, c dominates every
// c': the system loses at c.) Then the game without c' has the same W on
// every state it reaches, and the same verdicts:
//   * W only grows when c' goes: the environment has fewer moves.
//   * W does not grow. Let σ win from s in the game without c' (a GR(1)
//     strategy with memory). In the full game the system plays a *shadow*
//     play of the reduced game: when the environment plays c', the shadow
//     plays c, σ answers with t, and the system answers c' with the t' above
//     (legal: t' is a successor of c'). t and t' have the same key, so the
//     same bundle, hence the same choices: the real play can go on from t'
//     exactly as the shadow goes on from t, and by induction every real step
//     has a shadow step from the same bundle. (Choices other than c' are in
//     both games and are answered as σ answers them, with the same state.)
//     On every step the real labels are ⊒ the shadow's for the system: the
//     guarantees hold at least where they hold in the shadow, the
//     assumptions at most where they hold there. The shadow play is won by
//     σ: it never deadlocks the system and either some assumption holds
//     finitely often in it (then also in the real play) or every guarantee
//     holds infinitely often (then also in the real play). So σ's lift wins.
//   Dominance is transitive, so keeping the choices that no kept choice
//   dominates (an antichain, one of each equal pair) removes only dominated
//   choices, each dominated by a kept one, and the argument applies choice
//   by choice.
// Identical choices (the same successor states, in order, with the same
// labels) dominate each other: one of them is kept.
//
// Label-only inputs (EnumerationContext::label_only): no conjunct of ρe or ρs
// mentions them, so the environment may set them freely in every move, and
// the successors of x' do not depend on them except through the
// valuations' label-only bits. For each move of the other inputs the
// reducer searches the assignments of the label-only inputs instead of
// enumerating their 2^k values: a DFS with three-valued evaluation of every
// label of every successor (over the label-only inputs alone: all else is
// substituted). An unassigned input that, in every label still undecided
// that reads it, occurs only positively or only negatively and so can only
// hurt the system by one value (0 for a guarantee it occurs in positively,
// 1 for an assumption, and conversely) is fixed to that value: every
// assignment with the other value has, successor by successor, labels no
// better for the environment, so it is dominated (same successor keys: the
// successors differ only in label-only bits, which key no bundle). Any other
// input is branched on. At a leaf every label is decided, and the leaves go
// into an antichain under ⊑ applied successor by successor. Each surviving
// assignment becomes one choice. The mailbot's letters: two survive per move
// (all letters, no letter), after k + 1 leaves.
//
// Label-only outputs (BuildOptions::reduce_outputs, the system's dual;
// EnumerationContext::label_only_outputs): outputs that no conjunct of ρe
// or ρs mentions, that key no bundle, and that no goal reading a label-only
// input reads. The system's answer search leaves them 0, so each choice c
// has successors t_1..t_n that differ in other variables; the system may
// answer with t_i | b for every assignment b of the label-only outputs (no
// conjunct constrains them), and these differ only in label-only bits. For
// the *system*, label vector a is at least as good as b (a ⊒ b) when every
// guarantee true in b is true in a and every assumption true in a is true
// in b: the mirror of ⊑. Per t_i, the reducer keeps only the assignments b
// whose labels on the edge (s, c, t_i | b) no other assignment beats under
// ⊒: the same search as the inputs', with every label's side flipped (see
// survivors()): an unassigned output that in every undecided label reading
// it can only *help* the system by one value (1 for a guarantee it occurs
// in positively, 0 for an assumption, and conversely) is fixed to that
// value; others are branched on; leaves go into an antichain under ⊒.
// Why W is unchanged (removing successor u = t | b' of c, kept v = t | b
// with label(c, v) ⊒ label(c, u)):
//   * W does not grow: the system has fewer answers, the environment the
//     same moves.
//   * W does not shrink. Let σ win from s in the full game. In the reduced
//     game the system plays σ in a *shadow* play of the full game: when σ
//     answers some choice with a removed u, the real play moves to the kept
//     v of the same t (one exists: each removed leaf is beaten by a kept one,
//     ⊒ is transitive, and the kept ones form an antichain), while the
//     shadow moves to u. u and v differ only in label-only outputs, which no
//     bundle key holds, so they are in the same bundle: the same choices,
//     the same successors of each choice (a successor's valuation is
//     (x', y'), whatever the state that moved), and the same labels on the
//     next edges (edge goals read current values through the key only;
//     state goals are read on the state entered). The environment's next
//     move in the real play is a move of the shadow's, so the two plays
//     stay in the same bundle at every step and their edge labels differ
//     only where a label-only output was swapped, always ⊒ for the system.
//     The shadow is won by σ: it never deadlocks the system (nor then does
//     the real play, whose choices are the shadow's) and either some
//     assumption holds finitely often in it (then also in the real play:
//     assumptions hold at most where they hold in the shadow) or every
//     guarantee holds infinitely often (then also in the real play). So the
//     real play is won, and s is in the reduced game's W. (An initial state
//     is one position: the goals do not care about it; θs's label-only
//     outputs that θs does not mention are fixed to 0 for the same reason,
//     the states differing only there being in one bundle.)
// A goal that reads a label-only input and an output keeps that output
// enumerated: the environment's search holds its labels open over the
// inputs with every output substituted, and the system's choice of that
// output depends on the input. The outputs are expanded before the inputs
// (ChoiceReducer::expand_label_only_outputs first): their survivors do not
// depend on the label-only inputs, so the inputs' argument above applies to
// the output-reduced game unchanged. States: with merged states the
// label-only outputs stay in the state (goals read them), so successors
// that differ only there are different states; the reduction makes fewer of
// them reachable (the mailbot's bells: one per region instead of 2^n).
//
// A search that reaches more leaves than the plain enumeration may hold
// under the memory budget stops with the plain enumeration's error.
#pragma once

#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "enumerate_context.hpp"
#include "enumerate_key_index.hpp"
#include "enumerate_moves.hpp"
#include "enumerate_partial_eval.hpp"

namespace gr1x::enumeration {

// Mutation checks (tests only, set before a build): ViaCompact drops a
// bundle's repeated shared lists through compact() (the reference),
// KeepRepeated keeps them, which the tests must catch.
enum class ListDropMutation { None, ViaCompact, KeepRepeated };
void set_list_drop_mutation(ListDropMutation mutation);

struct ReductionCounts {
  std::uint64_t leaves = 0, inputs_fixed = 0, assignments_dropped = 0, identical = 0, dominated = 0;
  std::uint64_t output_leaves = 0, outputs_fixed = 0, output_assignments_dropped = 0;
};

class ChoiceReducer {
 public:
  ChoiceReducer(const EnumerationContext& ctx, PartialEvaluator& eval);
  ChoiceReducer(const ChoiceReducer&) = delete;
  ChoiceReducer& operator=(const ChoiceReducer&) = delete;

  // Right after the successors: each move's successors (full valuations,
  // label-only inputs 0) become one choice per surviving assignment of the
  // label-only inputs. Needs out.lists empty (no shared lists).
  void expand_label_only(const Word* key, BundleMoves& out);
  // Before expand_label_only(), with BuildOptions::reduce_outputs: each
  // successor (label-only outputs 0) becomes one successor per surviving
  // assignment of the label-only outputs. Needs out.lists empty.
  void expand_label_only_outputs(const Word* key, BundleMoves& out);
  // After finish() (valuations masked and hashed): drops identical choices,
  // and dominated ones when the bundle's successors are in `batch`.
  void drop_choices(const Word* key, BundleMoves& out);
  // Identical choices the producer dropped as drop_choices() did before
  // (TransitionMemos::kept_lists()), counted as dropped here.
  void count_identical(std::size_t n) { counts_.identical += n; }

  const ReductionCounts& counts() const { return counts_; }

 private:
  struct LabelVar {
    VarId var;
    std::uint8_t polarity;  // 1 positive, 2 negative, 3 both
  };
  const std::vector<LabelVar>& polarity(FormulaId residual);
  void polarity_rec(FormulaId r, bool negated, std::vector<std::uint8_t>& seen_pos,
                    std::vector<std::uint8_t>& seen_neg, std::vector<LabelVar>& out);
  // The surviving assignments (W words each, label-only bits) for the
  // distinct labels (residual, is-assumption), flattened.
  // Whose variables a search assigns: the label-only inputs (the
  // environment's) or the label-only outputs (the system's).
  enum Side : std::uint8_t { kInputs = 0, kOutputs = 1 };
  const std::vector<Word>& survivors(const std::vector<FormulaId>& labels, Side side);
  void search(std::vector<Word>& assigned, std::vector<Word>& value, std::vector<std::uint8_t>& state,
              std::vector<VarId>& changed, std::size_t depth);
  // search()'s copies per branch depth, reused from search to search
  // instead of allocated per branch (a deque: growing it keeps the frames
  // that the searches further up hold in place).
  struct SearchFrame {
    std::vector<Word> assigned, value;
    std::vector<std::uint8_t> state;
    std::vector<VarId> changed;
  };
  std::deque<SearchFrame> frames_;
  void add_leaf(const std::vector<std::uint8_t>& state, const std::vector<Word>& value);
  // Whether leaf label vector a is ⊑ b for the environment (the search's
  // labels, as add_leaf()'s bit planes).
  bool env_at_least(const Word* a, const Word* b) const;
  // Same for two successors' vectors of every liveness formula.
  bool env_at_least_goals(const std::uint8_t* a, const std::uint8_t* b) const;
  void label_successor(const Word* key, const BundleMoves& out, std::size_t i, std::size_t label_words,
                       std::uint8_t* dst);
  // The row of state_label_rows_ holding the state goals' values on
  // successor t (G_ bytes, edge goals 0), memoised on t's values of the
  // variables they read: a game's successors take few distinct such values
  // (the mailbot: a region and "all letters" or "no letter"), and each is
  // evaluated once per enumeration. Rows are added, and the memo is cleared
  // only between bundles (drop_choices), so rows stay valid within one.
  std::uint32_t state_label_row(const Word* t);
  bool dominates(std::size_t c, std::size_t d, const Word* key, const BundleMoves& out,
                 const std::uint64_t* key_hashes, const std::uint8_t* labels,
                 const std::vector<std::uint32_t>& row);
  void drop_repeated_lists(BundleMoves& out);
  void compact(BundleMoves& out, const std::vector<char>& keep);

  const EnumerationContext& ctx_;
  const std::size_t W_, G_;  // words; liveness formulas
  PartialEvaluator& eval_;
  std::vector<const detail::Program*> state_programs_;  // per liveness formula, state goals only
  // A state goal that is a disjunction of cubes, read off on words instead
  // of by its program (state_label_row(): every goal on every new row).
  struct Cubes {
    bool dnf = false;
    std::vector<Word> masks;  // per cube: W words positive, W words negative
  };
  std::vector<Cubes> state_cubes_;
  Cubes cubes_of(const FormulaStore& store, FormulaId residual) const;
  std::uint8_t holds(const Cubes& c, const Word* t) const;
  std::unordered_map<FormulaId, std::vector<LabelVar>> polarity_;
  struct WordsHash {
    std::size_t operator()(const std::vector<FormulaId>& v) const noexcept;
  };
  std::unordered_map<std::vector<FormulaId>, std::vector<Word>, WordsHash> survivor_memo_;
  std::size_t memo_bytes_ = 0;
  ReductionCounts counts_;

  // The search in progress.
  std::vector<const detail::Program*> label_programs_;
  std::vector<char> label_env_;  // per label: an assumption
  // Per label: the variable it is a literal of (kNoLiteral: not a literal).
  static constexpr VarId kNoLiteral = ~VarId{0};
  struct LabelLiteral {
    VarId var = kNoLiteral;
    bool negated = false;
  };
  std::vector<LabelLiteral> label_literals_;
  // Per label: whether it is a flat clause, an And or an Or of literals
  // (the mailbot's "some letter is held", k literals), evaluated on words:
  // kNotClause, or the op; its literals' masks at clause_masks_ + 2 W i
  // (positive, then negative).
  enum ClauseKind : std::uint8_t { kNotClause = 0, kOrClause = 1, kAndClause = 2 };
  std::vector<std::uint8_t> label_clause_;
  std::vector<Word> clause_masks_;
  // Per label: the inputs whose value 0 hurts the system in it, then those
  // whose value 1 does (2 W words each); search()'s union of them.
  std::vector<Word> hurt_masks_, hurt_scratch_;
  std::uint8_t evaluate_label(std::size_t i, const Word* assigned, const Word* value) const;
  std::vector<const std::vector<LabelVar>*> label_vars_;  // per label: the inputs it reads
  std::vector<std::vector<std::uint32_t>> labels_of_var_;  // input → the labels that read it
  std::vector<std::uint32_t> label_stamp_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> reads_;
  std::vector<VarId> touched_;
  // Antichain: per leaf its labels' values as two bit planes of ⌈n / 64⌉
  // words (value ≥ 1, value 2); the labels that are guarantees, assumptions.
  std::vector<Word> leaf_labels_, leaf_scratch_, label_guarantees_, label_assumptions_;
  std::vector<Word> leaf_values_;          // antichain: W words per leaf
  std::uint64_t search_leaves_ = 0;

  // A successor's non-constant labels, (residual, is-assumption) pairs,
  // memoised on what they depend on: its values of the variables goals read
  // (label-only ones aside) and, with edge goals, the bundle key.
  // Returns an id into label_sets_ (sorted, without repeats).
  std::uint32_t successor_labels(const Word* key, const Word* t, Side side);
  void trim_label_memos();
  std::vector<Word> goal_read_mask_[2];
  bool labels_read_key_ = false;
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::vector<Word>, std::uint32_t>>> label_memo_[2];
  std::vector<std::vector<std::pair<FormulaId, FormulaId>>> label_sets_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> label_set_index_;
  // A move's labels for survivors(), by its successors' label-set ids.
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::vector<std::uint32_t>, std::vector<FormulaId>>>>
      move_labels_;
  std::size_t label_memo_entries_[2] = {0, 0};
  // The search in progress: its variables, its mask, where it counts.
  const std::vector<VarId>* search_vars_ = nullptr;
  const Word* search_mask_ = nullptr;
  std::uint64_t *count_leaves_ = nullptr, *count_fixed_ = nullptr, *count_dropped_ = nullptr;
  std::vector<Word> label_key_;
  std::vector<std::pair<FormulaId, FormulaId>> labels_scratch_;

  // Per choice made by expand_label_only(), the move it came from: the
  // survivors of one search are an antichain already.
  std::vector<std::uint32_t> origin_;

  // state_label_row()'s memo: per entry, W key words and G_ label bytes;
  // cleared between bundles past kMaxStateLabelRows entries.
  std::vector<Word> state_read_mask_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> state_label_index_;
  std::vector<Word> state_label_keys_;
  std::vector<std::uint8_t> state_label_rows_;
  std::vector<Word> state_key_scratch_;

  std::vector<Word> batch_scratch_;
  std::vector<std::uint32_t> ends_scratch_;
  // drop_choices()' shared-list ids seen in the bundle: list_stamp_[id] == list_epoch_.
  std::vector<std::uint32_t> list_stamp_;
  std::uint32_t list_epoch_ = 0;
  // drop_choices()' (signature, choice) pairs, then (successor keys' hash,
  // choice) pairs; (successor keys' summary, choice) pairs; and one
  // choice's successor key hashes.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> choice_order_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> key_summaries_;
  std::vector<std::uint64_t> key_hashes_;
  std::vector<std::uint64_t> successor_keys_;  // drop_choices()' hash of each successor's bundle key
  std::vector<char> keep_scratch_;               // drop_choices()' choices kept
  std::vector<std::uint32_t> kept_successors_;  // compact()'s scratch
  std::vector<Word> kept_labels_;
};

}  // namespace gr1x::enumeration
