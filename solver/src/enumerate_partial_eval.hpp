// Partial evaluation: the residual of a formula once a bundle's current
// values are known, over "slots" (slot v is the next value of variable v),
// in a hash-consed store of its own; and the compilers that turn residuals
// into move-search pieces and into evaluable programs.
//
// Owned by the Producer, so used by one thread at a time: the calling thread
// before and after the pipeline (initial states, goals), the producer thread
// while it runs.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "enumerate_context.hpp"
#include "enumerate_piece_cache.hpp"
#include "move_search.hpp"

namespace gr1x::enumeration {

// The bits of v under mask, packed in mask's order, without pext (the
// partial evaluator's tables and selectors index by them; builds without
// BMI2). A mask of one run of bits (adjacent variables: a level's or a
// region's bits) is a shift, not a step per bit.
inline std::size_t gather_portable(Word v, Word mask) {
  if (mask == 0) return 0;
  const unsigned low = static_cast<unsigned>(std::countr_zero(mask));
  if (const Word run = mask >> low; (run & (run + 1)) == 0) return static_cast<std::size_t>((v >> low) & run);
  std::size_t bits = 0;
  unsigned i = 0;
  for (Word m = mask; m; m &= m - 1, ++i) bits |= static_cast<std::size_t>((v >> std::countr_zero(m)) & 1u) << i;
  return bits;
}

// A bundle's residuals of the dynamic conjuncts, in conjunct order (they key
// the memos): all of ρe's, and ρs's split by whether the conjunct reads x'.
struct BundleResiduals {
  std::vector<FormulaId> env, core, dep;
};

class PartialEvaluator {
 public:
  // With `reuse`, the previous build's pieces are offered to the compiler
  // (enumerate_piece_cache.hpp).
  explicit PartialEvaluator(const EnumerationContext& ctx, const PieceCache* reuse = nullptr);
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
  // This build's residuals and pieces, moved out for the next build (the
  // evaluator is spent afterwards).
  void take_pieces(PieceCache& out);
  const FormulaStore& residuals() const { return residuals_; }
  // residual(): how often a node's residual came from its support memo.
  std::uint64_t support_memo_hits() const { return support_memo_hits_; }
  // Mutation check (tests only): a support memo hit answers with the entry
  // of the node's support values with the first one flipped, when known.
  void set_support_memo_mutation(bool on) { support_memo_mutation_ = on; }
  // Tables filled whole (fill_constant_table()); mutation check (tests
  // only): filled with the first two support variables swapped.
  std::uint64_t tables_filled() const { return tables_filled_; }
  void set_fill_mutation(bool on) { fill_mutation_ = on; }
  // residual(): how often a split node (below) answered without its walk;
  // tests only: without splits (the walk alone, to compare ids with), and
  // a mutation check, a split answering with its other selector value's
  // residual when known.
  std::uint64_t split_hits() const { return split_hits_; }
  void set_splits(bool on) { splits_on_ = on; }
  void set_split_mutation(bool on) { split_mutation_ = on; }
  // Selectors' cubes and clauses of literals made in one pass
  // (cube_selector()); tests only: without it (the walk alone), and a
  // mutation check, the last literal left out.
  std::uint64_t cube_selectors() const { return cube_selectors_; }
  void set_cube_selectors(bool on) { cube_selectors_on_ = on; }
  void set_cube_selector_mutation(bool on) { cube_selector_mutation_ = on; }
  std::size_t pieces_reused() const { return reuse_ ? reuse_->hits() : 0; }
  // conjunct_residual(): tests only, a wide conjunct's memo kept however
  // often it misses.
  void set_memo_give_up(bool on) { memo_give_up_ = on; }
  // residual(): how often an And/Or was walked by its plan (below); tests
  // only: without plans, and a mutation check, a plan leaving out its last
  // kid's residual.
  std::uint64_t plan_hits() const { return plan_hits_; }
  void set_plans(bool on) { plans_on_ = on; }
  void set_plan_mutation(bool on) { plan_mutation_ = on; }
  // Kids of a plan walked because their cache missed (the plan goes on
  // with the others); mutation check (tests only): such a kid taken as
  // the And's (Or's) unit.
  std::uint64_t plan_kid_walks() const { return plan_kid_walks_; }
  void set_plan_walk_mutation(bool on) { plan_walk_mutation_ = on; }
  // Table kids of a plan turned into table-and-split kids once their split
  // was found (after the plan was made: a split waits for its constant
  // kid's table, settled at that kid's second visit); tests only: without
  // it, and a mutation check, the kid made the constant false instead.
  std::uint64_t plan_upgrades() const { return plan_upgrades_done_; }
  void set_plan_upgrades(bool on) { plan_upgrades_ = on; }
  void set_plan_upgrade_mutation(bool on) { plan_upgrade_mutation_ = on; }
  // collect(): how often a run (below) answered from its memo; tests only:
  // without runs (each conjunct looked up alone), and a mutation check, a
  // hit answering with the entry of the run's values with the first one
  // flipped, when known.
  std::uint64_t run_hits() const { return run_hits_; }
  void set_runs(bool on) { runs_on_ = on; }
  void set_run_mutation(bool on) { run_mutation_ = on; }

 private:
  struct KeepMemo;  // residual_keeping()'s memos, below
  FormulaId residual_rec(FormulaId f, const Word* current);
  FormulaId keeping_rec(FormulaId f, const Word* current, const Word* next, const Word* keep, KeepMemo* memo);
  FormulaId conjunct_residual(std::size_t index, const Conjunct& c, const Word* key);
  void collect(const std::vector<Conjunct>& list, const DynamicIndex& index, bool env, const Word* key,
               BundleResiduals& out);
  // An active conjunct's residual: its own table when it has one, else conjunct_residual().
  FormulaId active_residual(std::size_t memo_index, const Conjunct& c, const Word* key);

  const EnumerationContext& ctx_;
  FormulaStore residuals_;
  detail::PieceCompiler compiler_;  // over residuals_
  std::unique_ptr<PieceReuse> reuse_;  // the compiler's source, or null
  // residual(): per formula node, the epoch it was last computed in and its value.
  std::vector<std::uint32_t> memo_stamp_;
  std::vector<FormulaId> memo_value_;
  // residual(): per node that reads no current value (only next values and
  // constants), its residual, the same in every call (the neighbour cubes
  // of a region's transition rule, shared by its neighbours' rules);
  // kNotCached before the first. reads_current_: 0 unknown, 1 no, 2 yes.
  std::vector<FormulaId> next_only_residual_;
  std::vector<std::uint8_t> reads_current_;
  bool reads_current(FormulaId f);
  // residual(): per And/Or/Xor/Not node whose current support has at most
  // kSupportMemoVars variables, its residual for each value of them, in
  // `support_memo_` at `table` + the values as bits (kNotCached until
  // computed): a node's residual depends on nothing else, and the store
  // being hash-consed, the walk would return that same id again. Below the
  // conjuncts, whose supports are wide (example_outermost's 12 bits, a
  // reservoir level's adder), the sub-formulas read few variables each and
  // repeat across bundles. Tables are made on a node's second visit, within
  // kSupportMemoEntries in all.
  static constexpr std::size_t kSupportMemoVars = 8;
  static constexpr std::size_t kSupportMemoEntries = std::size_t{1} << 20;
  static constexpr std::uint32_t kNoTable = ~std::uint32_t{0}, kSeenOnce = kNoTable - 1, kNeverTable = kNoTable - 2;
  // The variables are in increasing order, so when they share one word of
  // the valuation (`mask` in word `word`) their bits, as an entry's index,
  // are that word's bits under `mask`, gathered by one pext.
  static constexpr std::uint32_t kManyWords = ~std::uint32_t{0};
  struct NodeSupport {
    std::uint32_t first = 0;   // into support_vars_
    std::uint8_t size = 0;
    bool known = false;
    bool wide = false;         // more than kSupportMemoVars variables
    std::uint32_t table = kNoTable;  // kNoTable, kSeenOnce until looked at twice, kNeverTable when it has none
    std::uint32_t word = kManyWords;
    std::uint32_t split = kSplitUnseen;  // kSplitUnseen, kSplitSeenOnce, kNotSplit, or index + kFirstSplit into splits_
    std::uint32_t plan = 0;  // walks below kFirstPlan, kNoPlan, or index + kFirstPlan into plans_
    Word mask = 0;
  };
  const NodeSupport& node_support(FormulaId f);
  const NodeSupport& one_word_support(FormulaId f);
  // residual(): a split node is an And/Or/Xor that reads next values, its
  // kids each only next values (their residuals cached in
  // next_only_residual_) or only current ones (constant residuals), or a
  // Not of a split node. Its walk,
  // the residual it returns and the nodes it adds to the store, depends on
  // the current values through one bit, the selector: the And (Or, Xor) of
  // its constant kids (an Xor's constant kids all first, or just one, so
  // that its chain of exclusive_or() depends on their parity alone). So
  // once the walk has run for a selector value, with every next-only kid
  // cached (`ready`: later walks add nothing), its residual answers every
  // bundle with that value: the guarded moves `next(m) | !(a & b & …)` of
  // CleanRooms' modes over 10–13 current variables, too wide for a table,
  // and water_reservoir's `!(level'_i ^ sum_i)`, whose tables see each
  // level once. The selector is kept as a bit per value of the constant
  // kids' support (at most kSplitVars variables, in increasing order, so
  // that in one word its index is a pext like a table's).
  static constexpr std::size_t kSplitVars = 14;
  static constexpr std::size_t kSplitWords = std::size_t{1} << 20;  // all selectors: 8 MiB at most
  static constexpr std::uint32_t kSplitUnseen = 0, kSplitSeenOnce = 1, kFirstSplit = 2, kNotSplit = ~std::uint32_t{0};
  struct ResidualSplit {
    std::uint32_t word = kManyWords;  // the variables' word, when they share one
    Word mask = 0;
    std::uint32_t vars = 0;  // into split_vars_
    std::uint32_t size = 0;
    std::uint32_t bits = 0;  // into split_bits_: the selector, 2^size bits
    bool ready = false;
    FormulaId value[2] = {kNotCached, kNotCached};  // by selector
  };
  std::uint32_t find_split(FormulaId f);
  bool split_ready(FormulaId f);
  unsigned split_selector(const ResidualSplit& s, const Word* current) const;
  // s's residual for `selector`, or kNotCached (the mutation: the other one's).
  FormulaId split_value(const ResidualSplit& s, unsigned selector) const;
  // The constant node f's value on every valuation of vars (increasing), a
  // bit per valuation, as an offset of `words` words into split_arena_.
  std::size_t selector_rec(FormulaId f, const std::vector<VarId>& vars, std::size_t words);
  std::size_t cube_selector(FormulaId f, bool negated, const std::vector<VarId>& vars, std::size_t words);
  std::vector<ResidualSplit> splits_;
  std::vector<VarId> split_vars_;
  std::vector<FormulaId> split_constants_;  // find_split()'s scratch: it is asked again until a kid's table is settled
  std::vector<Word> split_bits_, split_arena_;
  std::vector<std::uint32_t> split_stamp_;  // selector_rec()'s memo, by split_epoch_
  std::vector<std::size_t> split_offset_;
  std::uint32_t split_epoch_ = 0;
  std::uint64_t cube_selectors_ = 0;
  bool cube_selectors_on_ = true, cube_selector_mutation_ = false;
  std::uint64_t split_hits_ = 0;
  bool splits_on_ = true, split_mutation_ = false;
  // The index into support_memo_ of f's entry for `current`, or kNoSlot:
  // inline for a table in one word (most calls), else support_slot_rest().
  std::size_t support_slot(FormulaId f, const Word* current);
  std::size_t support_slot_rest(FormulaId f, const Word* current);
  // conjunct_residual(): per conjunct (memo index), its formula's table
  // once it has one and its support lies in one word, so that a bundle's
  // lookup is a gather and a load (support_slot() first reads the node's
  // NodeSupport, scattered over the store, and steps its states);
  // kNoTable until then.
  // A conjunct that is a split node with its selector in one word (the
  // wide guarded moves of CleanRooms' modes, no table) keeps kSplitTag +
  // its index into splits_ instead, and the selector's word and mask, for
  // the same inline lookup.
  static constexpr std::uint32_t kSplitTag = std::uint32_t{1} << 31;  // above every table (kSupportMemoEntries)
  struct ConjunctTable {
    std::uint32_t table = kNoTable;
    std::uint32_t word = 0;
    Word mask = 0;
  };
  std::vector<ConjunctTable> conjunct_tables_;
  // residual(): an And/Or without a table entry for the bundle (wider than
  // a table: example_outermost's guarded moves `!g | A_x | A_y` over 12
  // variables, A_x and A_y over 5 each; or missing it: water_reservoir's
  // level equalities, over a level seen once per conjunct), whose kids each
  // answer from a cache, is walked by its plan: per kid, where its residual
  // is kept (next-only, a current variable, a one-word table, a split),
  // read in a loop, no call and no lookup of the kid's own state per kid.
  // A kid whose cache misses is walked alone, in its place.
  // ids and store growth are the walk's: the same kids in the same order
  // reach the same conj()/disj() call.
  struct KidPlan {
    enum Kind : std::uint8_t { kNone, kFixed, kCurrentVar, kTable, kSplit, kTableSplit };
    Kind kind = kNone;
    std::uint32_t word = 0;
    std::uint32_t table = 0;
    FormulaId value = kNotCached;  // kFixed: the residual; kSplit, kTableSplit: index into splits_
    Word mask = 0;
  };
  struct Plan {
    std::uint32_t first = 0, size = 0;  // into plan_kids_
  };
  // Made at the third walk: by then the kids were visited twice, which
  // settles their tables and splits, so few attempts wait.
  static constexpr std::uint32_t kPlanWalks = 3, kFirstPlan = 5, kNoPlan = ~std::uint32_t{0}, kPlanWait = kNoPlan - 1;
  std::uint32_t make_plan(FormulaId f);
  bool planned_residual(FormulaId f, const Word* current, FormulaId& r);
  std::vector<Plan> plans_;
  std::vector<KidPlan> plan_kids_;
  std::uint64_t plan_hits_ = 0, plan_kid_walks_ = 0, plan_upgrades_done_ = 0;
  bool plans_on_ = true, plan_mutation_ = false, plan_walk_mutation_ = false, plan_upgrades_ = true,
       plan_upgrade_mutation_ = false;
  // Plan kids made as table kids while their node's split was unsettled:
  // (node, index into plan_kids_), until residual_rec() settles it.
  std::vector<std::pair<FormulaId, std::uint32_t>> pending_plan_kids_;
  void settle_plan_kids(FormulaId f);
  static constexpr std::size_t kNoSlot = ~std::size_t{0};
  // reads_next_: per node, 0 unknown, 1 reads no x' or y', 2 reads one.
  std::vector<std::uint8_t> reads_next_;
  bool reads_next(FormulaId f);
  // A table of a node that reads no next value, every entry computed at
  // once: the node's value on all 2^size values of its support, a bit each.
  using TableBits = std::array<Word, (std::size_t{1} << kSupportMemoVars) / 64>;
  void fill_constant_table(FormulaId f);
  TableBits fill_rec(FormulaId f, const VarId* vars, std::size_t size);
  std::vector<std::uint32_t> fill_stamp_;  // fill_rec()'s memo, by fill_epoch_
  std::vector<TableBits> fill_value_;
  std::uint32_t fill_epoch_ = 0;
  std::uint64_t tables_filled_ = 0;
  bool fill_mutation_ = false;
  // residual(): per residual node, residuals_.negate() of it, kNotCached
  // until asked. negate() is a function of its argument in a hash-consed
  // store, but a store lookup each time: water_reservoir's equalities
  // negate the same next-level nodes in every bundle.
  std::vector<FormulaId> negation_;
  FormulaId negation(FormulaId r);
  std::vector<NodeSupport> supports_;
  std::vector<VarId> support_vars_, support_scratch_;
  std::vector<FormulaId> support_memo_;
  std::uint64_t support_memo_hits_ = 0;
  bool support_memo_mutation_ = false;
  std::uint32_t epoch_ = 0;
  // residual_keeping()'s memos, per keep mask (ChoiceReducer has two):
  //  - kept_only: per formula node, its residual when it read no value (only
  //    kept variables and constants), kNotCached otherwise: such a node's
  //    residual is the same in every call;
  //  - reads: per node, which of the kept variables (kReadsKept) and the
  //    others (kReadsValue) its support has, kUnknown until asked. A node
  //    with only kReadsValue has a constant residual: its value, found by a
  //    literal test (value_only()) where it is a literal or a cube or clause
  //    of literals, with no residual built;
  //  - split: per And/Or node that reads both, index + 1 into splits (0: not
  //    looked at yet; kNoSplit: not of that shape). A split node's kids that
  //    read values are all literal tests and the others read no value (a
  //    goal `office_i | !l_i`, a patrol goal `p | l_1 | … | l_k`): once its
  //    residual with every value kid at its unit is known (`rest`), a call
  //    tests the value kids and returns the absorbing constant or `rest`,
  //    the residual the full walk gives (same kids, same order, same store).
  static constexpr FormulaId kNotCached = FormulaId(-1);
  static constexpr std::uint8_t kUnknown = 0, kReadsValue = 1, kReadsKept = 2, kConstantNode = 4;
  static constexpr std::uint32_t kNoSplit = ~std::uint32_t{0};
  struct Split {
    std::vector<std::uint32_t> value_kids;  // literal tests, in kid order
    FormulaId rest = kNotCached;
  };
  struct KeepMemo {
    const Word* mask;
    std::vector<FormulaId> kept_only;
    std::vector<std::uint8_t> reads;
    std::vector<std::uint32_t> split;
    std::vector<Split> splits;
  };
  // A literal, or an And/Or of literals (negated when `negate`), as masks on
  // the words it reads: each entry is (word, current true, current false,
  // next true, next false).
  struct LiteralTest {
    bool is_or = false, negate = false;
    std::vector<std::array<Word, 5>> words;
  };
  std::uint8_t reads(KeepMemo& m, FormulaId f);
  std::uint32_t split(KeepMemo& m, FormulaId f);
  // Index + 1 into literal_tests_ of f's test, 0 if f has no such shape.
  std::uint32_t literal_test(FormulaId f);
  bool test_value(std::uint32_t test, const Word* current, const Word* next) const;
  std::vector<KeepMemo> keep_memos_;
  std::vector<std::uint32_t> literal_test_of_;  // per node: 0 unknown, kNoSplit none, else index + 1
  std::vector<LiteralTest> literal_tests_;
  std::vector<char> memo_read_;
  bool read_value_ = false;
  std::vector<FormulaId> kids_stack_;
  std::vector<FormulaId> residual_kids_;  // residual_rec()'s kids, node above node
  // conjunct_residual(): keyed by (conjunct, its current support's values),
  // open addressing on a hash of both (a map with a vector per key was an
  // allocation per new key: CleanRooms' region rules).
  struct MemoEntry {
    std::size_t index;
    std::uint64_t bits;
    FormulaId residual = kNotCached;  // kNotCached: an empty slot
  };
  std::vector<MemoEntry> residual_memo_;  // a power of two of slots, or none
  // Per conjunct (memo index): its misses before its first hit, kMemoKept
  // after it. The give-up can be turned off (tests only: the memo's ids
  // are the walk's either way).
  static constexpr std::uint16_t kMemoTrials = 32, kMemoKept = 0xffff;
  std::vector<std::uint16_t> memo_misses_;
  bool memo_give_up_ = true;
  std::size_t residual_memo_count_ = 0;
  MemoEntry& memo_slot(std::uint64_t hash, std::size_t index, std::uint64_t bits);
  std::vector<std::int8_t> reads_input_;  // residual id → 1 if it mentions an x' slot, -1 unknown
  std::unordered_map<FormulaId, detail::Program> programs_;
  // collect()'s scratch: a bit per conjunct (all clear between calls), and
  // the words that have one.
  std::vector<Word> active_;
  std::vector<std::size_t> active_words_;
  std::vector<Word> active_taken_;  // active_words_' bits, once cleared in active_
  struct AlwaysBits {  // DynamicIndex::always as a bitmap, and its nonzero words
    std::vector<Word> bits;
    std::vector<std::size_t> words;
  };
  AlwaysBits env_always_, sys_always_;
  // collect(): a run is a stretch of consecutive dynamic conjuncts of one
  // list whose current supports together have at most kRunVars variables,
  // all in one word. Which of them a bundle activates and triggers, and
  // their residuals, depend on those values alone, so the run's part of
  // the bundle's lists is memoised per value (`entries` + the values
  // gathered as bits): one lookup where each conjunct cost a trigger test
  // and a table lookup (example_outermost's guarded moves: 48 conjuncts
  // per list in runs over five variables, about 15 active per bundle).
  // A run stands at its first conjunct, its head, and the list's index
  // is read without the runs' conjuncts but the heads.
  static constexpr std::size_t kRunVars = 8;
  static constexpr std::size_t kRunEntries = std::size_t{1} << 20;  // all runs: 8 MiB at most
  static constexpr std::uint32_t kNoRun = ~std::uint32_t{0};
  struct ConjunctRun {
    std::uint32_t word = 0;
    Word mask = 0;
    std::uint32_t first = 0, end = 0;  // its conjuncts, the static ones among them skipped
    std::uint32_t entries = 0;          // into run_entries_, 2^popcount(mask)
    // Every conjunct is triggered by a variable at 1: the run is active
    // when one of them is (a grid's region rules), else always.
    bool by_trigger = false;
  };
  struct RunEntry {
    std::uint32_t first = kNoRun, size = 0;  // into run_residuals_; kNoRun until computed
  };
  struct RunResidual {
    FormulaId residual;
    std::uint8_t list;  // 0 env, 1 core, 2 dep
  };
  struct ListRuns {
    std::vector<ConjunctRun> runs;
    std::vector<std::uint32_t> run_at;  // per conjunct: its run, or kNoRun
    AlwaysBits always;                  // the index's but the runs' conjuncts, and the heads
    DynamicIndex rest;                  // the index but the runs' conjuncts (always unused)
  };
  void make_runs(const std::vector<Conjunct>& list, const DynamicIndex& index, const AlwaysBits& always,
                 ListRuns& out);
  void collect_run(const ConjunctRun& run, const std::vector<Conjunct>& list, bool env, const Word* key,
                   BundleResiduals& out);
  ListRuns env_runs_, sys_runs_;
  std::vector<RunEntry> run_entries_;
  std::vector<RunResidual> run_residuals_;
  std::uint64_t run_hits_ = 0;
  bool runs_on_ = true, run_mutation_ = false;
  std::vector<Word> cube_key_;
};

}  // namespace gr1x::enumeration
