// The move searches of one step and the memos over them: the environment's
// moves x' (ρe), and the system's answers y' (ρs) in two phases, the core
// (pieces that do not read x', typically the region constraints) solved once
// per bundle and the x'-reading pieces propagated per move on top of each
// core solution. Bundles whose residuals agree (the grid's regions with the
// same pending letters) share one search; the memos are caches, dropped when
// they grow past a bound or stop paying, and the graph is the same either way.
//
// Owned by the Producer: one thread at a time.
#pragma once

#if defined(__BMI2__)
#include <immintrin.h>
#endif

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "enumerate_context.hpp"
#include "enumerate_key_index.hpp"
#include "enumerate_moves.hpp"
#include "enumerate_partial_eval.hpp"
#include "enumerate_shared_lists.hpp"
#include "move_search.hpp"

namespace gr1x::enumeration {

// Mutation checks (tests only, set before a build): Off builds without
// replaying moves (the reference), Rotated replays a run's entries one move
// late (the last move takes the first's), which the tests must catch.
enum class MoveReplayMutation { None, Off, Rotated };
void set_move_replay_mutation(MoveReplayMutation mutation);
// Likewise for the move groups' key: PerCoreList keys a group by its
// context and core list (the reference), WithoutShape leaves the shape out
// (a move's list is then named by another shape's), which the tests must catch.
enum class MoveGroupMutation { None, PerCoreList, WithoutShape };
void set_move_group_mutation(MoveGroupMutation mutation);

// Likewise for the patterns a (context, core list) pair's bundles share
// (known_patterns()): Off finds them per bundle (the reference), FirstPair
// hands every pair the first pair's, which the tests must catch.
enum class PairPatternsMutation { None, Off, FirstPair };
void set_pair_patterns_mutation(PairPatternsMutation mutation);

// Likewise for the list ids a bundle keeps from the bundle before
// (start_bundle()): Off looks every list up (the reference), SizeOnly
// takes lists of the same length for the same, which the tests must catch.
enum class LastListsMutation { None, Off, SizeOnly };
void set_last_lists_mutation(LastListsMutation mutation);

// Likewise for a move group's index by its moves' gathered key bits
// (MoveGroup::dense_at): Off looks every move up by hashing (the reference),
// DropBit gathers all but the key's top bit (two moves then share an
// entry), which the tests must catch. For a group made dense after its
// first bundle (make_dense()): NotLate keeps it hashing (a reference),
// LateMisplaced hands each entry the slot of the one before it, which the
// tests must catch.
enum class DenseMovesMutation { None, Off, DropBit, NotLate, LateMisplaced };
void set_dense_moves_mutation(DenseMovesMutation mutation);

// Likewise for the lists a replayed bundle keeps after drop_choices()
// (kept_lists()): Off drops every replayed bundle's repeats afresh (the
// reference), DropLast keeps the group's lists without their last, which
// the tests must catch.
enum class KeptListsMutation { None, Off, DropLast };
void set_kept_lists_mutation(KeptListsMutation mutation);

// What the system's second phase needs for a pair (core pieces, x'-reading pieces).
struct DepContext {
  std::vector<Word> core_mask;  // output slots the core decides
  std::vector<Word> dep_mask;   // output slots phase 2 decides
  std::vector<Word> fixed;      // inputs and core slots: fixed in phase 2
  std::vector<Word> reads;      // fixed slots the x'-reading pieces mention
};

// Phase 2's completions of one start (x' and a core solution): words
// [begin, end) of TransitionMemos::completion_words(), restricted to the
// context's dep_mask, and the id of their values masked to what a state
// keeps (0 when no lists are shared; see SharedLists).
struct Completions {
  std::size_t begin = 0, end = 0;
  std::uint32_t value = 0;
};

// A move's phase 2, for every pattern of its bundle at once (see
// TransitionMemos::move_completions): per pattern, its completions as
// words [begin, end) of completion_words() and their value id; and the id
// of the move's shared list, once it has one.
struct MoveCompletions {
  struct Range {
    std::uint32_t begin, end, value;
  };
  const Range* patterns = nullptr;
  std::uint32_t* list = nullptr;  // kNoList until set (by the caller); null when the move is not memoised
};

// A bundle's core solutions, masked to the core's slots (W words each), and
// the patterns by which phase 2 tells them apart (see Producer::search).
struct BundlePatterns {
  std::span<const Word> core;
  std::span<const std::size_t> patterns;      // per distinct pattern: a core solution that has it
  std::span<const std::uint32_t> pattern_of;  // core solution → its pattern
};

class TransitionMemos {
 public:
  // Adds the static conjuncts' pieces (those that read no current value) to the searches.
  TransitionMemos(const EnumerationContext& ctx, PartialEvaluator& eval);
  TransitionMemos(const TransitionMemos&) = delete;
  TransitionMemos& operator=(const TransitionMemos&) = delete;

  // Starts a bundle whose dynamic residuals are `r` (which must stay put
  // until the next call): drops memos that grew too large or do not pay,
  // then names the three lists. The bundle before's residuals, when they
  // were another object, must also stay put until then: lists equal to
  // theirs keep their ids (Producer alternates two objects).
  void start_bundle(const BundleResiduals& r);
  // The bundle's environment moves, W words each (valid until the next call).
  std::span<const Word> env_moves();
  // The solutions of the system's core, over the output slots it decides
  // (valid until the next call).
  std::span<const Word> core_solutions();
  // The bundle's phase-2 context (call once per bundle, after the above).
  const DepContext& dep_context();
  // Phase 2 from `start` (x' and a core solution, masked to the core's
  // slots), memoised on (context, the fixed slots phase 2 reads). With
  // `lists`, the completions' masked values are named there.
  Completions completions(const Word* start, SharedLists* lists);
  const Word* completion_words() const { return dep_ext_.data(); }
  // Phase 2 of environment move `xv` for each of the bundle's `num_patterns`
  // patterns (pattern p's core solution at `core` + W·pattern_core[p]),
  // memoised on (context, the bundle's shape, what the context reads of
  // each pattern's core solution, the inputs the context reads and, with
  // `lists`, those a state keeps): every pattern's completions are a
  // function of the context and the fixed slots it reads, and a move's
  // list of successors of those, of the shape and of x' as a state keeps
  // it. One lookup per move instead of one per pattern, and one per list.
  // Call begin_moves() first in each bundle, with the number of its moves,
  // its patterns as for move_completions() and its shape (0 without lists).
  // With `lists`, a group's key names the bundle's shape, from its core
  // solutions and the pattern of each (`pattern_of`, `num_core` of them),
  // once per (context, core list): bundle_shape() gives it, or kNoShape
  // when begin_moves() did not need it.
  // The bundle's masked core solutions and patterns, a function of its
  // (context, core list) like its shape: when an earlier bundle of the pair
  // left them (remember_patterns()), into `out` (valid until the next
  // bundle), and true; then core_solutions() need not be called. Call after
  // dep_context(), for a bundle with environment moves.
  bool known_patterns(BundlePatterns& out) { return move_memo_on_ && shared_memos_ && find_patterns(out); }
  // After known_patterns() said false: what the bundle found, for the pair's next bundles.
  void remember_patterns(const BundlePatterns& found) {
    if (pair_ != kNoPair) store_patterns(found);
  }
  void begin_moves(std::size_t num_moves, const Word* core, const std::size_t* pattern_core, std::size_t num_patterns,
                   const std::uint32_t* pattern_of, std::size_t num_core, SharedLists* lists);
  std::uint32_t bundle_shape() const { return shape_; }
  // Flattened: the dense path made GCC call the table's lookup out of line
  // for the groups that hash (the evasion family: +2 % instructions).
  [[gnu::flatten]] MoveCompletions move_completions(const Word* xv, const Word* core,
                                                    const std::size_t* pattern_core, std::size_t num_patterns,
                                                    SharedLists* lists);
  // Whether the bundle's group is dense and the bundle does not record its
  // run (set by begin_moves()): then dense_move_completions() may stand for
  // move_completions().
  bool dense_hits() const { return dense_hits_; }
  // The same as move_completions(), with a hit found inline, in the
  // caller's loop over moves: the call, with the frame of the lookup, was a
  // third of a hit's instructions (example_outermost: 18.6 k moves, 92 % of
  // them hits in dense groups). A loop of its own: the check in every
  // move's path cost the grid's moves, which are not memoised, 0.3 %.
  MoveCompletions dense_move_completions(const Word* xv, const Word* core, const std::size_t* pattern_core,
                                         std::size_t num_patterns, SharedLists* lists) {
#if defined(__BMI2__)
    if (dep_ext_.size() < kMemoisedWords) {
      MoveGroup& g = move_groups_[group_];
      std::size_t bits = 0;
      for (const MoveGroup::KeyWord& k : g.key_words)
        bits |= static_cast<std::size_t>(_pext_u64(xv[k.word], k.mask)) << k.shift;
      if (const std::uint32_t entry = dense_entries_[g.dense_at + bits]; entry != kNoEntry) {
        ++move_lookups_;
        ++move_hits_;
        return {g.ranges.data() + g.entries[entry].first, &g.entries[entry].list};
      }
    }
#endif
    return move_completions(xv, core, pattern_core, num_patterns, lists);
  }
  // Whether this bundle repeats its group's run (see replay_): then its
  // moves, in order, are replayed_move()'s instead of move_completions()'s.
  bool replaying() const { return replay_ != nullptr; }
  MoveCompletions replayed_move() {
    MoveGroup& g = move_groups_[group_];
    const std::uint32_t entry = *replay_++;
    return {g.ranges.data() + g.entries[entry].first, &g.entries[entry].list};
  }
  // The replayed moves from the next one on whose lists are known, up to
  // `max`: their list ids into `out`, and the moves skipped. A move's list
  // is all a replayed move with a known list needs: one load for it. Out
  // of line: inlined in Producer::successors, the loop kept its count on
  // the stack (19 instructions a move, 15 here; CleanRooms replays 8.4 k
  // moves with known lists).
  template <class Out>
  [[gnu::noinline]] std::size_t take_known_lists(std::size_t max, Out& out) {
    const MoveGroup::Entry* entries = move_groups_[group_].entries.data();
    std::size_t m = 0;
    for (; m < max; ++m) {
      const std::uint32_t list = entries[replay_[m]].list;
      if (list == kNoList) break;
      out.push_back(list);
    }
    replay_ += m;
    return m;
  }
  // A replayed bundle whose moves' lists are all known has the lists of its
  // group's run, in the run's order, so the choices drop_choices() keeps of
  // them, and how many it drops, are the same for every such bundle of the
  // group: when an earlier one left them (remember_kept_lists()), the kept
  // lists (valid until the next bundle) and their count, and the dropped
  // count in `dropped`; else nullptr. CleanRooms replays 9.4 k moves of
  // which drop_choices() drops 3.5 k, the same ones at each replay of a run.
  // Call while replaying(), before replayed_move() or take_known_lists().
  const std::uint32_t* kept_lists(std::size_t& count, std::size_t& dropped) const {
    const MoveGroup& g = move_groups_[group_];
    if (g.kept_begin == kNoKept) return nullptr;
    count = g.kept_count;
    dropped = g.kept_dropped;
    return kept_lists_.data() + g.kept_begin;
  }
  // For such a bundle without them: what drop_choices() kept and dropped,
  // for the group's next replays. Nothing once the move memo was dropped
  // (its lists may name values no longer shared).
  void remember_kept_lists(const std::uint32_t* lists, std::size_t count, std::size_t dropped);
  // When lists stop being shared: completions memoised so far name no value
  // and moves no list.
  void forget_completion_values();

  // reduce_choices: the environment moves not enumerated in this build
  // because they differ from one that is only in inputs that nothing reads
  // in their bundle (identical choices never made).
  std::uint64_t identical_moves_skipped() const { return moves_skipped_; }

  std::uint64_t search_nodes() const {
    return env_moves_.search_nodes() + sys_core_.search_nodes() + sys_dep_.search_nodes();
  }

 private:
  // Indexed by list id (ids are dense): no hash map, no allocation per entry.
  static constexpr std::size_t kNotKnown = ~std::size_t{0};
  struct SolutionMemo {
    std::vector<std::uint32_t> entry;  // per id of a list of dynamic residuals: its entry + 1, or 0
    std::vector<Word> values;          // the entries' solutions, W words each, entry after entry
    std::vector<std::size_t> begin{0};  // per entry, into values
    std::size_t bytes = 0;
  };

  FormulaId list_id(const std::vector<FormulaId>& list);
  void load(detail::MoveSearch& moves, FormulaId& loaded, FormulaId id, const std::vector<FormulaId>& list);
  std::span<const Word> solutions(detail::MoveSearch& moves, FormulaId& loaded, FormulaId id,
                                  const std::vector<FormulaId>& list, SolutionMemo& memo);
  const Word* core_mask();
  std::size_t memo_bytes() const;
  void clear_phase2_memos();
  void clear_memos();
  void clear_move_memo();
  void look_up_pair();
  // known_patterns() and remember_patterns() when the move memo is on: the
  // grid's bundles (whose move memo stops) paid a call for each.
  bool find_patterns(BundlePatterns& out);
  void store_patterns(const BundlePatterns& found);
  void trim();

  const EnumerationContext& ctx_;
  const std::size_t W_;
  PartialEvaluator& eval_;
  detail::MoveSearch env_moves_, sys_core_, sys_dep_;

  // The bundle being expanded, and the one before while its ids hold.
  const BundleResiduals* lists_ = nullptr;
  const BundleResiduals* last_lists_ = nullptr;
  FormulaId env_id_ = 0, core_id_ = 0, dep_id_ = 0;
  // reduce_choices: env_id_ names the environment's residuals and the
  // x'-reading ones of ρs, which decide the inputs it must decide.
  std::vector<FormulaId> env_key_list_;
  std::vector<Word> env_decision_, dep_decision_;
  // The id the environment's moves are memoised by: its residuals and, with
  // reduce_choices, the decision mask, which is all its solutions depend
  // on. Bundles whose x'-reading residuals differ but mention the same
  // inputs share one search (example_outermost: 1,338 searches for 1,873
  // env_id_s; the evasion family 52 for 972).
  FormulaId moves_id_ = 0;
  // The decision mask, undecided inputs and moves_id_ per env_id_ (shared
  // memos only): W words, the count and the id, from env_decisions_index_[id]
  // (kNotKnown: not yet). Finding them visited every piece of the bundle's residuals.
  std::vector<std::size_t> env_decisions_index_;
  std::vector<Word> env_decisions_;
  std::uint64_t moves_skipped_ = 0;
  std::uint32_t context_ = 0;

  // A dense id per distinct list of residuals: what the memos are keyed by.
  SpanIndex<FormulaId> list_ids_;
  std::size_t list_bytes_ = 0;
  bool shared_memos_ = true;  // see trim()
  std::size_t bundles_produced_ = 0, memo_lookups_ = 0, memo_hits_ = 0;
  std::vector<Word> unshared_solutions_;
  // The id of the list each search holds the dynamic pieces of (see load()).
  FormulaId loaded_env_ = FormulaId(-1), loaded_core_ = FormulaId(-1), loaded_dep_ = FormulaId(-1);
  SolutionMemo env_memo_, core_memo_;
  std::vector<std::size_t> core_masks_index_;  // core list id → offset in core_masks_, or kNotKnown
  std::vector<Word> core_masks_;
  KeyIndex contexts_index_;  // [dep list id, core mask] → context
  std::vector<Word> context_key_, context_keys_;
  std::vector<DepContext> contexts_;
  // The completion memo, a table per context (parallel to contexts_): [fixed
  // slots read] → completion memo entry. A bundle looks in its context's
  // table alone, a few hundred keys that stay in cache; one table for all
  // contexts (59 k keys on the `--free` grid) missed in cache on most lookups.
  //
  // When the context reads few inputs (at most kDenseInputBits), a start's
  // entry is also found without hashing: the start's core part (what the
  // context reads of a pattern's core solution) names a row, looked up once
  // per bundle and pattern, and its read inputs, gathered into an integer,
  // index the row. A move then costs a load per pattern.
  struct ContextMemo {
    explicit ContextMemo(std::size_t words) : index(words, 64), rows(words, 64) {}
    void reset() {
      index.clear();
      keys.clear();
      entries.clear();
      rows.clear();
      row_keys.clear();
      dense.clear();
    }
    KeyIndex index;
    std::vector<Word> keys;
    std::vector<std::uint32_t> entries;  // per key: its completion memo entry
    bool dense_rows = false;
    unsigned input_bits = 0;             // inputs the context reads
    std::vector<std::pair<std::size_t, Word>> input_words;  // those inputs: (word, mask) for each word with any
    KeyIndex rows;                       // [core part of a start] → row
    std::vector<Word> row_keys;
    // Row r, inputs i: at r·2^input_bits + i, the entry's range and value
    // themselves (known = 0: not looked up yet), one load per pattern.
    struct DenseSlot {
      std::uint32_t begin, end, value, known;
    };
    std::vector<DenseSlot> dense;
  };
  static constexpr unsigned kDenseInputBits = 12;
  std::uint32_t completion_entry(const Word* start, SharedLists* lists);
  // Ranges are kept in 32 bits: past that, moves are not memoised.
  static constexpr std::size_t kMemoisedWords = std::size_t{1} << 31;
  [[gnu::noinline]] void fill_ranges(MoveCompletions::Range* out, const Word* xv, const Word* core,
                                     const std::size_t* pattern_core, std::size_t num_patterns, SharedLists* lists);
  std::vector<ContextMemo> context_memos_;
  std::vector<std::uint32_t> pattern_rows_;  // the bundle's row per pattern (dense contexts)
  bool pattern_rows_known_ = false;          // pattern_rows_ is this bundle's
  std::size_t dep_memo_words_ = 0;  // the keys' words, over every context
  std::vector<Word> dep_key_, masked_values_;
  // A LargeArray: it grows by realloc and then mremap, where a vector's
  // doublings copied it 15 times (0.25 M of example_outermost's memcpy).
  LargeArray<Word> dep_ext_;
  std::vector<std::pair<std::size_t, std::size_t>> dep_ranges_;  // per completion memo entry
  std::vector<std::uint32_t> dep_values_;                        // per completion memo entry
  // move_completions()'s memo, in two levels: a group per (context, shape,
  // patterns as the context reads them), found once per bundle, and in it
  // the moves by x' masked. Bundles of different core lists whose patterns
  // read alike share a group, and its run (CleanRooms: 58 groups, not the
  // 154 of (context, core list); networks 382, not 3,840). A
  // bundle's moves then look in a table of their own group (for the
  // evasion family a few thousand moves, not a few hundred thousand): in
  // cache. Dropped with the phase-2 memos, and for good when it hits too rarely.
  // A group's table is made when a second bundle meets the group, or at
  // once for a bundle of kEagerGroupMoves moves or more: most of
  // water_reservoir's 728 bundles are their group's only one, with 2 moves,
  // and making a table for each (its slots, keys and entries, then freeing
  // them) cost more than their moves; CleanRooms' bundles, of 16 moves,
  // hit in the table their group's first bundle filled. (Tried: a table
  // for every group's first bundle, emptied for each; CleanRooms' second
  // bundles then missed, +7 % instructions.)
  struct MoveGroup {
    // No table until a move is hashed: a dense group never hashes one.
    explicit MoveGroup(std::size_t words) : index(words, 0) {}
    KeyIndex index;  // [x' masked] → entry
    std::vector<Word> keys;
    // Per entry: its ranges' offset and its list (one vector: a group's
    // table is made per group, and each vector was an allocation).
    struct Entry {
      std::uint32_t first, list;
    };
    std::vector<Entry> entries;
    std::vector<MoveCompletions::Range> ranges;
    // Its run (see replay_): the moves_id_ whose moves it names, and its
    // entries at run_entries_[run_begin, run_end) once recorded.
    FormulaId run_env = kNoRun;
    std::uint32_t run_begin = 0, run_end = kUnfinishedRun;
    // When its moves' keys have few bits (BMI2 only): per key word with
    // any, (word, mask, shift), and at dense_entries_[dense_at + the key
    // gathered into an integer] its entry (kNoEntry: none yet). A move then
    // costs a pext and a load, not a hash and a probe (example_outermost:
    // 18.6 k lookups, 92 % hits).
    struct KeyWord {
      std::size_t word;
      Word mask;
      unsigned shift;
    };
    std::vector<KeyWord> key_words;  // kept while the group hashes, when it may turn dense
    unsigned key_bits = 0;
    std::size_t dense_at = kNotDense;
    std::size_t moves_met = 0;  // by its bundles while it hashes
    std::size_t key_mask_at = 0;  // W words of move_key_masks_: what a move's key keeps of x'
    // What drop_choices() kept of its run's lists, at kept_lists_[kept_begin,
    // + kept_count), and dropped (kNoKept: not known yet; see kept_lists()).
    std::uint32_t kept_begin = kNoKept, kept_count = 0, kept_dropped = 0;
  };
  static constexpr std::uint32_t kNoKept = ~std::uint32_t{0};
  std::vector<std::uint32_t> kept_lists_;  // the groups' kept lists, one after another
  static constexpr std::size_t kNotDense = ~std::size_t{0};
  static constexpr std::uint32_t kNoEntry = ~std::uint32_t{0};
  // The dense groups' slots, one group's after another: a vector per group
  // of a kilobyte or more made malloc consolidate its free lists at each.
  std::vector<std::uint32_t> dense_entries_;
  static constexpr std::size_t kFirstDenseSlots = std::size_t{1} << 14;
  std::vector<Word> move_key_masks_;  // likewise, for an allocation per group
  // Dense when the key has at most this many bits and the group's first
  // bundle, or its bundles so far, have at least 2^bits / kDenseSlotsPerMove
  // moves: filling the slots must not cost more than the hashing it saves.
  static constexpr unsigned kDenseMoveBits = 12;
  static constexpr std::size_t kDenseSlotsPerMove = 16;
  void set_move_keys(MoveGroup& g, std::size_t num_moves, SharedLists* lists);
  void make_dense(MoveGroup& g);
  static constexpr FormulaId kNoRun = FormulaId(-1);
  static constexpr std::uint32_t kUnfinishedRun = ~std::uint32_t{0};
  // [context, shape, each pattern's core solution masked to what the
  // context reads] → group; and [context | core list id << 32] → its group
  // at pair_groups_[id], one lookup per bundle.
  SpanIndex<Word> move_groups_index_;
  KeyIndex move_pairs_index_;
  std::vector<std::uint32_t> pair_groups_, pair_shapes_;
  // Per pair: its BundlePatterns, as offsets into the three arrays below
  // (core = kNoPatterns, or a pair past the end: not known; pattern_of's
  // offset is core's / W). Finding them copied and masked the core
  // solutions and compared each with every pattern, per bundle.
  static constexpr std::size_t kNoPatterns = ~std::size_t{0};
  struct PairPatterns {
    std::size_t core = kNoPatterns, num_core = 0, patterns = 0, num_patterns = 0;
  };
  static constexpr std::size_t kFirstPairs = 256;
  std::vector<PairPatterns> pair_patterns_;
  std::vector<Word> pair_core_;
  std::vector<std::size_t> pair_pattern_cores_;
  std::vector<std::uint32_t> pair_pattern_of_;
  // The bundle's pair, when known_patterns() looked it up (kNoPair: not yet).
  static constexpr std::uint32_t kNoPair = ~std::uint32_t{0};
  std::uint32_t pair_ = kNoPair;
  bool pair_fresh_ = false;
  std::uint32_t shape_ = kNoShape;  // the bundle's, when its pair's group named it
  std::vector<Word> move_pair_keys_, move_group_key_, move_key_, move_start_;
  static constexpr std::uint32_t kNoTable = ~std::uint32_t{0};
  static constexpr std::size_t kEagerGroupMoves = 8;
  std::vector<std::uint32_t> move_group_table_;  // per group: its index in move_groups_, or kNoTable
  std::vector<MoveGroup> move_groups_;
  std::uint32_t group_ = kNoTable;  // the bundle's group's table, or kNoTable: not memoised
  bool dense_hits_ = false;         // see dense_hits()
  // A group's bundles with the same environment moves (the same moves_id_)
  // look up the same keys in the same order. The first bundle of a group's
  // table records its moves' entries as the group's run; a later bundle
  // with the same moves reads them in order (replay_), with no key made or
  // hashed per move: CleanRooms' bundles mostly repeat their group's first.
  // One run per group, checked by a compare: a table of runs, looked up
  // per bundle, cost networks' 13 k bundles more than their replays saved.
  std::vector<std::uint32_t> run_entries_;  // the groups' runs, one after another
  bool recording_ = false;                  // the bundle records its group's run
  std::size_t moves_left_ = 0;              // of the bundle, before its run is recorded
  const std::uint32_t* replay_ = nullptr;
  std::vector<std::uint32_t> rotated_run_;  // MoveReplayMutation::Rotated's
  std::size_t move_bytes_ = 0;
  std::vector<MoveCompletions::Range> unmemoised_ranges_;
  bool move_memo_on_ = true;
  std::size_t move_lookups_ = 0, move_hits_ = 0;
};

}  // namespace gr1x::enumeration
