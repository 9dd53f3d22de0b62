// TransitionMemos: the move searches of a bundle and their memos (see
// enumerate_memos.hpp). Runs on whichever thread holds the Producer.
#include "enumerate_memos.hpp"

#include <algorithm>
#include <atomic>
#if defined(__BMI2__)
#include <immintrin.h>
#endif
#include <bit>
#include <string>
#include <tuple>

#include "enumerate_shared_lists.hpp"

namespace gr1x::enumeration {

namespace {
constexpr FormulaId kUnshared = FormulaId(-2);  // the id of every list when memos are per bundle

// The memos are caches: past about this many bytes they are all dropped
// and refilled (a 20-bit counter has a million bundles that share nothing).
// They go together because they are keyed by list ids, which restart.
constexpr std::size_t kMemoBytes = std::size_t{64} << 20;

// Memos shared across bundles pay when bundles read alike (the grid: 256
// distinct searches for 50,176 bundles) and only cost when they do not (a
// counter: every bundle its own). So after kProbeBundles bundles, a build
// whose bundles found their system core memoised less than 1 time in 8
// keeps its memos per bundle from then on. Either way the graph is the same.
constexpr std::size_t kProbeBundles = 2048;
// The move memo is judged after this many lookups.
constexpr std::size_t kProbeMoves = std::size_t{1} << 12;

std::atomic<MoveReplayMutation> g_replay_mutation{MoveReplayMutation::None};
std::atomic<MoveGroupMutation> g_group_mutation{MoveGroupMutation::None};
std::atomic<PairPatternsMutation> g_patterns_mutation{PairPatternsMutation::None};
std::atomic<LastListsMutation> g_last_lists_mutation{LastListsMutation::None};
std::atomic<DenseMovesMutation> g_dense_moves_mutation{DenseMovesMutation::None};
std::atomic<KeptListsMutation> g_kept_lists_mutation{KeptListsMutation::None};
}  // namespace

void set_move_replay_mutation(MoveReplayMutation mutation) { g_replay_mutation.store(mutation); }
void set_move_group_mutation(MoveGroupMutation mutation) { g_group_mutation.store(mutation); }
void set_pair_patterns_mutation(PairPatternsMutation mutation) { g_patterns_mutation.store(mutation); }
void set_last_lists_mutation(LastListsMutation mutation) { g_last_lists_mutation.store(mutation); }
void set_dense_moves_mutation(DenseMovesMutation mutation) { g_dense_moves_mutation.store(mutation); }
void set_kept_lists_mutation(KeptListsMutation mutation) { g_kept_lists_mutation.store(mutation); }

TransitionMemos::TransitionMemos(const EnumerationContext& ctx, PartialEvaluator& eval)
    : ctx_(ctx),
      W_(ctx.words),
      eval_(eval),
      env_moves_(eval.compiler(), ctx.num_vars),
      sys_core_(eval.compiler(), ctx.num_vars),
      sys_dep_(eval.compiler(), ctx.num_vars),
      contexts_index_(ctx.words + 1),
      move_pairs_index_(1) {
  dep_key_.assign(W_, 0);
  move_key_.assign(W_, 0);
  move_start_.assign(W_, 0);
  context_key_.assign(W_ + 1, 0);
  detail::PieceCompiler& compiler = eval.compiler();
  // A static conjunct reads no current value: any key gives its residual.
  for (const Conjunct& c : ctx.env_conjuncts)
    if (c.current.empty()) env_moves_.add_static(compiler.pieces(eval.residual(c.formula, ctx.key_mask.data())));
  for (const Conjunct& c : ctx.sys_conjuncts)
    if (c.current.empty()) {
      const FormulaId r = eval.residual(c.formula, ctx.key_mask.data());
      (eval.reads_input(r) ? sys_dep_ : sys_core_).add_static(compiler.pieces(r));
    }
  env_moves_.set_decision_slots(ctx.env_decision_slots);
}

namespace {
// A loop, not vector's operator==: its memcmp call cost more than the
// compare of lists of a few residuals.
bool same_list(const std::vector<FormulaId>& a, const std::vector<FormulaId>& b, LastListsMutation mutation) {
  if (a.size() != b.size()) return false;
  if (mutation == LastListsMutation::SizeOnly) return true;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}
}  // namespace

void TransitionMemos::start_bundle(const BundleResiduals& r) {
  trim();
  // A list the bundle before had too keeps its id (clear_memos() forgets
  // that bundle): consecutive bundles often share lists, and a compare of
  // a few residuals costs less than a lookup (example_outermost's core list
  // is always empty, 70 % of its x'-reading lists repeat; CleanRooms'
  // environment list is always empty).
  const LastListsMutation mutation = g_last_lists_mutation.load(std::memory_order_relaxed);
  const BundleResiduals* before = last_lists_ != &r && mutation != LastListsMutation::Off ? last_lists_ : nullptr;
  const bool same_env = before && same_list(r.env, before->env, mutation);
  const bool same_dep = before && same_list(r.dep, before->dep, mutation);
  lists_ = &r;
  pair_ = kNoPair;
  if (same_env && (same_dep || !ctx_.reduce)) {
    // env_id_ stays.
  } else if (ctx_.reduce) {
    // The environment's search, keyed by what decides which inputs matter.
    env_key_list_.assign(r.env.begin(), r.env.end());
    env_key_list_.push_back(FormulaId(-3));  // separates the two lists
    env_key_list_.insert(env_key_list_.end(), r.dep.begin(), r.dep.end());
    env_id_ = list_id(env_key_list_);
  } else {
    env_id_ = list_id(r.env);
  }
  if (!before || !same_list(r.core, before->core, mutation)) core_id_ = list_id(r.core);
  if (!same_dep) dep_id_ = list_id(r.dep);
  // Only ids of shared memos name a list across bundles.
  last_lists_ = shared_memos_ ? &r : nullptr;
}

FormulaId TransitionMemos::list_id(const std::vector<FormulaId>& list) {
  if (!shared_memos_) return kUnshared;
  const auto [id, fresh] = list_ids_.find_or_add(list.data(), list.size());
  // What a hash map's node, vector and buffer took, roughly: the memos are
  // judged by it (trim()), so the bound stays where it was.
  if (fresh) list_bytes_ += 64 + list.size() * sizeof(FormulaId);
  return id;
}

// Loads the search `moves` with the dynamic pieces of `list` unless it
// holds them already (`loaded` is the id of the list it holds).
void TransitionMemos::load(detail::MoveSearch& moves, FormulaId& loaded, FormulaId id,
                           const std::vector<FormulaId>& list) {
  if (loaded == id) return;
  moves.reset_dynamic();
  for (FormulaId r : list) moves.add_dynamic(eval_.compiler().pieces(r));
  loaded = id;
}

// The solutions of a search whose dynamic pieces are `list` (with id `id`),
// memoised by id.
std::span<const Word> TransitionMemos::solutions(detail::MoveSearch& moves, FormulaId& loaded, FormulaId id,
                                                 const std::vector<FormulaId>& list, SolutionMemo& memo) {
  // The system's core decides (see trim()): ρe is often the same everywhere.
  const bool counted = &memo == &core_memo_;
  memo_lookups_ += counted;
  if (shared_memos_) {
    if (memo.entry.size() <= id) memo.entry.resize(list_ids_.size(), 0);
    if (const std::uint32_t e = memo.entry[id]) {
      memo_hits_ += counted;
      return {memo.values.data() + memo.begin[e - 1], memo.begin[e] - memo.begin[e - 1]};
    }
  }
  load(moves, loaded, id, list);
  // Shared: appended to the memo's values in place.
  std::vector<Word>& out = shared_memos_ ? memo.values : unshared_solutions_;
  if (!shared_memos_) out.clear();
  const std::size_t at = out.size();
  moves.enumerate(nullptr, nullptr, [&](const Word* v) {
    out.insert(out.end(), v, v + W_);
    const std::size_t size = out.size() - at;
    if ((size & 0xFFFF) == 0 && size * sizeof(Word) > ctx_.budget / 4)
      throw_resource_error("one state has more than " + std::to_string(size / W_) +
                           " moves, past the memory budget of " + format_bytes(ctx_.budget) + " (--max-memory)");
    return true;
  });
  if (!shared_memos_) return out;
  memo.bytes += (out.size() - at) * sizeof(Word);
  memo.begin.push_back(out.size());
  memo.entry[id] = static_cast<std::uint32_t>(memo.begin.size() - 1);
  return {out.data() + at, out.size() - at};
}

// With reduce_choices, the inputs that no residual of ρe or of ρs's
// x'-reading part mentions in this bundle, that no state keeps (no goal
// reads them, no bundle is keyed by them) and that are not label-only are
// left undecided (0): every value gives the same successor states with the
// same labels, so the choices would be identical (enumerate_reduce.hpp).
// The grid's letter i while letter i is pending: `--free` has 2^8 moves
// per bundle, of which 2^(8 - pending) differ.
std::span<const Word> TransitionMemos::env_moves() {
  if (!ctx_.reduce) {
    moves_id_ = env_id_;
    return solutions(env_moves_, loaded_env_, moves_id_, lists_->env, env_memo_);
  }
  if (shared_memos_) {
    if (env_decisions_index_.size() <= env_id_) env_decisions_index_.resize(list_ids_.size(), kNotKnown);
    if (const std::size_t found = env_decisions_index_[env_id_]; found != kNotKnown) {
      const Word* known = env_decisions_.data() + found;
      env_moves_.set_decision_mask(known);
      const std::size_t undecided = known[W_];
      moves_id_ = static_cast<FormulaId>(known[W_ + 1]);
      const std::span<const Word> moves = solutions(env_moves_, loaded_env_, moves_id_, lists_->env, env_memo_);
      if (undecided) moves_skipped_ += (moves.size() / W_) * ((undecided < 63 ? std::uint64_t{1} << undecided : ~std::uint64_t{0} >> 1) - 1);
      return moves;
    }
  }
  env_decision_.assign(W_, 0);
  env_moves_.static_slots(env_decision_.data());
  dep_decision_.assign(W_, 0);
  sys_dep_.static_slots(dep_decision_.data());
  for (std::size_t w = 0; w < W_; ++w) env_decision_[w] |= dep_decision_[w];
  detail::PieceCompiler& compiler = eval_.compiler();
  for (FormulaId r : lists_->env) compiler.mention(compiler.pieces(r), env_decision_.data());
  for (FormulaId r : lists_->dep) compiler.mention(compiler.pieces(r), env_decision_.data());
  std::size_t undecided = 0;
  for (std::size_t w = 0; w < W_; ++w) {
    env_decision_[w] = (env_decision_[w] | ctx_.state_mask[w]) & ctx_.input_mask[w] & ~ctx_.label_only_mask[w];
    undecided += static_cast<std::size_t>(
        std::popcount(ctx_.input_mask[w] & ~ctx_.label_only_mask[w] & ~env_decision_[w]));
  }
  env_moves_.set_decision_mask(env_decision_.data());
  moves_id_ = kUnshared;
  if (shared_memos_) {
    // The search's id: its residuals and the decision mask, in 32-bit halves.
    env_key_list_.assign(lists_->env.begin(), lists_->env.end());
    env_key_list_.push_back(FormulaId(-4));  // separates the mask
    for (std::size_t w = 0; w < W_; ++w) {
      env_key_list_.push_back(static_cast<FormulaId>(env_decision_[w]));
      env_key_list_.push_back(static_cast<FormulaId>(env_decision_[w] >> 32));
    }
    moves_id_ = list_id(env_key_list_);
    env_decisions_index_[env_id_] = env_decisions_.size();
    env_decisions_.insert(env_decisions_.end(), env_decision_.begin(), env_decision_.end());
    env_decisions_.push_back(undecided);
    env_decisions_.push_back(moves_id_);
  }
  const std::span<const Word> moves = solutions(env_moves_, loaded_env_, moves_id_, lists_->env, env_memo_);
  if (undecided) moves_skipped_ += (moves.size() / W_) * ((undecided < 63 ? std::uint64_t{1} << undecided : ~std::uint64_t{0} >> 1) - 1);
  return moves;
}

std::span<const Word> TransitionMemos::core_solutions() {
  sys_core_.set_decision_mask(core_mask());
  return solutions(sys_core_, loaded_core_, core_id_, lists_->core, core_memo_);
}

// The output slots the core decides: those its pieces mention.
const Word* TransitionMemos::core_mask() {
  std::size_t* known = nullptr;
  if (shared_memos_) {
    if (core_masks_index_.size() <= core_id_) core_masks_index_.resize(list_ids_.size(), kNotKnown);
    known = &core_masks_index_[core_id_];
    if (*known != kNotKnown) return core_masks_.data() + *known;
  } else {
    core_masks_.clear();
  }
  const std::size_t at = core_masks_.size();
  core_masks_.resize(at + W_);
  Word* m = core_masks_.data() + at;
  sys_core_.static_slots(m);
  for (FormulaId r : lists_->core) eval_.compiler().mention(eval_.compiler().pieces(r), m);
  for (std::size_t w = 0; w < W_; ++w) m[w] &= ~ctx_.input_mask[w];
  if (known) *known = at;
  return m;
}

// Contexts are keyed by the x'-reading pieces and the core's slots, not by
// the core's pieces: regions with different adjacency share them.
const DepContext& TransitionMemos::dep_context() {
  const Word* mask = core_mask();
  context_key_[0] = dep_id_;
  std::copy(mask, mask + W_, context_key_.begin() + 1);
  const auto [id, fresh] = contexts_index_.find_or_add(context_key_.data(), context_keys_);
  context_ = id;
  if (!fresh) return contexts_[id];
  load(sys_dep_, loaded_dep_, dep_id_, lists_->dep);
  // Cleared contexts keep their buffers: no allocation per bundle.
  if (id == contexts_.size()) contexts_.emplace_back();
  if (id == context_memos_.size()) context_memos_.emplace_back(W_);
  else context_memos_[id].reset();
  DepContext& c = contexts_[id];
  c.core_mask.assign(mask, mask + W_);
  c.dep_mask.assign(W_, 0);
  c.fixed.assign(W_, 0);
  c.reads.assign(W_, 0);
  sys_dep_.constrained_slots(c.reads.data());
  for (std::size_t w = 0; w < W_; ++w) {
    // Label-only outputs stay 0: ChoiceReducer chooses them (reduce_outputs).
    c.dep_mask[w] = ~ctx_.input_mask[w] & ~c.core_mask[w] & ~ctx_.label_only_output_mask[w];
    c.fixed[w] = ctx_.input_mask[w] | c.core_mask[w];
    c.reads[w] &= c.fixed[w];
  }

  if (ctx_.num_vars % 64) c.dep_mask[W_ - 1] &= (Word{1} << (ctx_.num_vars % 64)) - 1;
  ContextMemo& m = context_memos_[id];
  m.input_words.clear();
  m.input_bits = 0;
  for (std::size_t w = 0; w < W_; ++w)
    if (const Word r = c.reads[w] & ctx_.input_mask[w]) {
      m.input_words.emplace_back(w, r);
      m.input_bits += static_cast<unsigned>(std::popcount(r));
    }
  m.dense_rows = m.input_bits <= kDenseInputBits;
  return c;
}

Completions TransitionMemos::completions(const Word* start, SharedLists* lists) {
  const std::uint32_t entry = completion_entry(start, lists);
  return {dep_ranges_[entry].first, dep_ranges_[entry].second, dep_values_[entry]};
}

// The completion memo entry of `start`, made when new.
std::uint32_t TransitionMemos::completion_entry(const Word* start, SharedLists* lists) {
  const DepContext& c = contexts_[context_];
  ContextMemo& m = context_memos_[context_];
  for (std::size_t w = 0; w < W_; ++w) dep_key_[w] = start[w] & c.reads[w];
  const auto [local, fresh] = m.index.find_or_add(dep_key_.data(), m.keys);
  if (!fresh) return m.entries[local];
  const auto entry = static_cast<std::uint32_t>(dep_ranges_.size());
  m.entries.push_back(entry);
  dep_memo_words_ += W_;
  load(sys_dep_, loaded_dep_, dep_id_, lists_->dep);
  sys_dep_.set_decision_mask(c.dep_mask.data());
  const std::size_t begin = dep_ext_.size();
  if (W_ == 1) {
    // The mask by value: the general loop reloaded it and the width from
    // the captured context per answer (example_outermost: 19 k answers at
    // 37 instructions each).
    const Word mask = c.dep_mask[0];
    sys_dep_.enumerate(c.fixed.data(), start, [this, mask](const Word* xy) {
      dep_ext_.push_back(xy[0] & mask);
      return true;
    });
  } else {
    sys_dep_.enumerate(c.fixed.data(), start, [&](const Word* xy) {
      for (std::size_t w = 0; w < W_; ++w) dep_ext_.push_back(xy[w] & c.dep_mask[w]);
      return true;
    });
  }
  dep_ranges_.push_back({begin, dep_ext_.size()});
  std::uint32_t value = 0;
  if (lists) {
    masked_values_.assign(dep_ext_.begin() + std::ptrdiff_t(begin), dep_ext_.end());
    for (std::size_t i = 0; i < masked_values_.size(); ++i) masked_values_[i] &= ctx_.state_mask[i % W_];
    value = lists->intern_value(masked_values_.data(), masked_values_.size());
  }
  dep_values_.push_back(value);
  return entry;
}

// The ranges of move `xv`'s completions per pattern, into `out`: what
// move_completions() memoises. Out of line, with its own frame: a memoised
// move that hits (most of them) builds none of it.
void TransitionMemos::fill_ranges(MoveCompletions::Range* out, const Word* xv, const Word* core,
                                  const std::size_t* pattern_core, std::size_t num_patterns, SharedLists* lists) {
  const DepContext& c = contexts_[context_];
  std::vector<Word>& start = move_start_;
  ContextMemo& m = context_memos_[context_];
  if (m.dense_rows) {
    if (!pattern_rows_known_) {
      // The rows of the bundle's patterns: what the context reads of their core solutions.
      pattern_rows_.resize(num_patterns);
      for (std::size_t p = 0; p < num_patterns; ++p) {
        const Word* pc = core + pattern_core[p] * W_;
        for (std::size_t w = 0; w < W_; ++w) dep_key_[w] = pc[w] & c.reads[w] & ~ctx_.input_mask[w];
        const auto [row, fresh] = m.rows.find_or_add(dep_key_.data(), m.row_keys);
        if (fresh) {
          m.dense.resize((std::size_t{row} + 1) << m.input_bits, ContextMemo::DenseSlot{0, 0, 0, 0});
          dep_memo_words_ += W_ + (std::size_t{1} << m.input_bits) * 2;
        }
        pattern_rows_[p] = row;
      }
      pattern_rows_known_ = true;
    }
    std::size_t inputs = 0;
    unsigned shift = 0;
    for (const auto& [w, r] : m.input_words) {
#if defined(__BMI2__)
      inputs |= static_cast<std::size_t>(_pext_u64(xv[w], r)) << shift;
      shift += static_cast<unsigned>(std::popcount(r));
#else
      for (Word b = r; b; b &= b - 1, ++shift)
        inputs |= static_cast<std::size_t>((xv[w] >> std::countr_zero(b)) & 1u) << shift;
#endif
    }
    for (std::size_t p = 0; p < num_patterns; ++p) {
      ContextMemo::DenseSlot& slot = m.dense[(std::size_t{pattern_rows_[p]} << m.input_bits) | inputs];
      if (!slot.known) {
        const Word* pc = core + pattern_core[p] * W_;
        for (std::size_t w = 0; w < W_; ++w) start[w] = (xv[w] & ctx_.input_mask[w]) | pc[w];
        const std::uint32_t entry = completion_entry(start.data(), lists);
        if (dep_ranges_[entry].second > UINT32_MAX)
          throw_resource_error("the system's answers to one state's moves take more than 2^32 words, past the memory budget of " +
                               format_bytes(ctx_.budget) + " (--max-memory)");
        slot = {static_cast<std::uint32_t>(dep_ranges_[entry].first), static_cast<std::uint32_t>(dep_ranges_[entry].second),
                dep_values_[entry], 1};
      }
      out[p] = {slot.begin, slot.end, slot.value};
    }
    return;
  }
  for (std::size_t p = 0; p < num_patterns; ++p) {
    const Word* pc = core + pattern_core[p] * W_;
    for (std::size_t w = 0; w < W_; ++w) start[w] = (xv[w] & ctx_.input_mask[w]) | pc[w];
    const Completions done = completions(start.data(), lists);
    if (done.end > UINT32_MAX)
      throw_resource_error("the system's answers to one state's moves take more than 2^32 words, past the memory budget of " +
                           format_bytes(ctx_.budget) + " (--max-memory)");
    out[p] = {static_cast<std::uint32_t>(done.begin), static_cast<std::uint32_t>(done.end), done.value};
  }
}

MoveCompletions TransitionMemos::move_completions(const Word* xv, const Word* core, const std::size_t* pattern_core,
                                                 std::size_t num_patterns, SharedLists* lists) {
  // Not memoised past kMemoisedWords, and when the memo does not pay.
  const bool memoise = move_memo_on_ && shared_memos_ && group_ != kNoTable && dep_ext_.size() < kMemoisedWords;
  if (!memoise) {
    recording_ = false;  // a run names every move's entry
    unmemoised_ranges_.resize(num_patterns);
    fill_ranges(unmemoised_ranges_.data(), xv, core, pattern_core, num_patterns, lists);
    return {unmemoised_ranges_.data(), nullptr};
  }
  MoveGroup& g = move_groups_[group_];
  std::uint32_t entry;
  bool fresh;
#if defined(__BMI2__)
  if (g.dense_at != kNotDense) {
    std::size_t bits = 0;
    for (const MoveGroup::KeyWord& k : g.key_words)
      bits |= static_cast<std::size_t>(_pext_u64(xv[k.word], k.mask)) << k.shift;
    std::uint32_t& slot = dense_entries_[g.dense_at + bits];
    fresh = slot == kNoEntry;
    if (fresh) slot = static_cast<std::uint32_t>(g.entries.size());
    entry = slot;
  } else
#endif
  {
    const Word* key_mask = move_key_masks_.data() + g.key_mask_at;
    for (std::size_t w = 0; w < W_; ++w) move_key_[w] = xv[w] & key_mask[w];
    std::tie(entry, fresh) = g.index.find_or_add(move_key_.data(), g.keys);
  }
  ++move_lookups_;
  if (recording_) {
    run_entries_.push_back(entry);
    if (--moves_left_ == 0) {
      g.run_end = static_cast<std::uint32_t>(run_entries_.size());
      recording_ = false;
    }
  }
  if (!fresh) {
    ++move_hits_;
    return {g.ranges.data() + g.entries[entry].first, &g.entries[entry].list};
  }
  const std::size_t first = g.ranges.size();
  g.entries.push_back({static_cast<std::uint32_t>(first), kNoList});
  g.ranges.resize(first + num_patterns);
  fill_ranges(g.ranges.data() + first, xv, core, pattern_core, num_patterns, lists);
  // Keys and entries, and the table's slots at its worst load.
  move_bytes_ += (2 * W_ + 2) * sizeof(Word) + num_patterns * sizeof(MoveCompletions::Range);
  return {g.ranges.data() + first, &g.entries[entry].list};
}

void TransitionMemos::remember_kept_lists(const std::uint32_t* lists, std::size_t count, std::size_t dropped) {
  // clear_move_memo() (the lists stopped, or trim()) forgets the group.
  if (group_ == kNoTable) return;
  const KeptListsMutation mutation = g_kept_lists_mutation.load(std::memory_order_relaxed);
  if (mutation == KeptListsMutation::Off) return;
  if (mutation == KeptListsMutation::DropLast && count > 0) {
    --count;
    ++dropped;
  }
  MoveGroup& g = move_groups_[group_];
  if (g.kept_begin != kNoKept || kept_lists_.size() + count >= kNoKept) return;
  g.kept_begin = static_cast<std::uint32_t>(kept_lists_.size());
  g.kept_count = static_cast<std::uint32_t>(count);
  g.kept_dropped = static_cast<std::uint32_t>(dropped);
  kept_lists_.insert(kept_lists_.end(), lists, lists + count);
  move_bytes_ += count * sizeof(std::uint32_t);
}

void TransitionMemos::forget_completion_values() {
  dep_values_.assign(dep_values_.size(), 0);
  for (ContextMemo& m : context_memos_) m.dense.assign(m.dense.size(), ContextMemo::DenseSlot{0, 0, 0, 0});
  clear_move_memo();
}

// The bundle's (context, core list) pair, numbered when new.
[[gnu::always_inline]] inline void TransitionMemos::look_up_pair() {
  if (pair_ != kNoPair) return;
  const Word pair = Word{context_} | Word{core_id_} << 32;
  const auto [id, fresh] = move_pairs_index_.find_or_add(&pair, move_pair_keys_);
  pair_ = id;
  pair_fresh_ = fresh;
}

bool TransitionMemos::find_patterns(BundlePatterns& out) {
  look_up_pair();
  const PairPatternsMutation mutation = g_patterns_mutation.load(std::memory_order_relaxed);
  if (mutation == PairPatternsMutation::Off) return false;
  const std::size_t pair = mutation == PairPatternsMutation::FirstPair && !pair_patterns_.empty() ? 0 : pair_;
  if (pair >= pair_patterns_.size() || pair_patterns_[pair].core == kNoPatterns) return false;
  const PairPatterns& known = pair_patterns_[pair];
  // The core memo's hit that core_solutions() would have counted (trim() judges by it).
  ++memo_lookups_;
  ++memo_hits_;
  out.core = {pair_core_.data() + known.core, known.num_core * W_};
  out.patterns = {pair_pattern_cores_.data() + known.patterns, known.num_patterns};
  out.pattern_of = {pair_pattern_of_.data() + known.core / W_, known.num_core};
  return true;
}

void TransitionMemos::store_patterns(const BundlePatterns& found) {
  const std::size_t num_core = found.core.size() / W_;
  if (pair_patterns_.capacity() == 0) {
    // Growing four arrays pair by pair was most of what the small specs paid here.
    pair_patterns_.reserve(kFirstPairs);
    pair_core_.reserve(kFirstPairs * 2 * W_);
    pair_pattern_cores_.reserve(kFirstPairs);
    pair_pattern_of_.reserve(kFirstPairs * 2);
  }
  if (pair_ >= pair_patterns_.size()) pair_patterns_.resize(std::size_t{pair_} + 1);
  pair_patterns_[pair_] = {pair_core_.size(), num_core, pair_pattern_cores_.size(), found.patterns.size()};
  pair_core_.insert(pair_core_.end(), found.core.begin(), found.core.end());
  pair_pattern_of_.insert(pair_pattern_of_.end(), found.pattern_of.begin(), found.pattern_of.end());
  pair_pattern_cores_.insert(pair_pattern_cores_.end(), found.patterns.begin(), found.patterns.end());
  move_bytes_ += (found.core.size() + found.patterns.size()) * sizeof(Word) + num_core * sizeof(std::uint32_t);
}

void TransitionMemos::begin_moves(std::size_t num_moves, const Word* core, const std::size_t* pattern_core,
                                  std::size_t num_patterns, const std::uint32_t* pattern_of, std::size_t num_core,
                                  SharedLists* lists) {
  pattern_rows_known_ = false;
  shape_ = kNoShape;
  group_ = kNoTable;
  dense_hits_ = false;
  recording_ = false;
  replay_ = nullptr;
  // A bundle without moves has no core solutions (Producer::search), so no
  // patterns: nothing to look up, and its pair must not name the group of
  // no patterns for the pair's bundles with moves.
  if (!move_memo_on_ || !shared_memos_ || num_moves == 0) return;
  // The group's key is a function of the context and the core list (the
  // core solutions, hence the patterns and the shape): made once per pair.
  look_up_pair();
  const std::uint32_t pair_id = pair_;
  if (pair_fresh_) {
    const std::uint32_t shape = lists ? lists->shape_id(core, pattern_of, num_core) : 0;
    pair_shapes_.push_back(shape);
    shape_ = shape;
    const DepContext& c = contexts_[context_];
    const MoveGroupMutation mutation = g_group_mutation.load(std::memory_order_relaxed);
    std::vector<Word>& key = move_group_key_;
    key.resize(2 + (mutation == MoveGroupMutation::PerCoreList ? 0 : num_patterns * W_));
    key[0] = context_;
    key[1] = mutation == MoveGroupMutation::PerCoreList    ? core_id_
             : mutation == MoveGroupMutation::WithoutShape ? 0
                                                           : shape;
    Word* at = key.data() + 2;
    for (std::size_t p = 0; p < num_patterns && mutation != MoveGroupMutation::PerCoreList; ++p)
      for (std::size_t w = 0; w < W_; ++w) *at++ = core[pattern_core[p] * W_ + w] & c.reads[w];
    const auto [group, fresh] = move_groups_index_.find_or_add(key.data(), key.size());
    pair_groups_.push_back(group);
    move_bytes_ += 4 * sizeof(Word);
    if (fresh) {
      move_group_table_.push_back(kNoTable);
      move_bytes_ += (key.size() + 3) * sizeof(Word);
      if (num_moves < kEagerGroupMoves) return;
    }
  }
  if (!pair_fresh_) shape_ = pair_shapes_[pair_id];
  const std::uint32_t group = pair_groups_[pair_id];
  std::uint32_t& table = move_group_table_[group];
  if (table == kNoTable) {
    table = static_cast<std::uint32_t>(move_groups_.size());
    MoveGroup& g = move_groups_.emplace_back(W_);
    set_move_keys(g, num_moves, lists);
    // Room for this bundle's moves: most groups hold one bundle's, and
    // growing four vectors move by move was an allocation per move. A dense
    // group keeps no keys (nor a table: water_reservoir's and CleanRooms'
    // groups are dense, and the two allocations and frees were 0.3 % of them).
    if (g.dense_at == kNotDense) g.keys.reserve(num_moves * W_);
    g.entries.reserve(num_moves);
    g.ranges.reserve(num_moves * num_patterns);
    move_bytes_ += 64 * sizeof(Word) + sizeof(MoveGroup);
  }
  group_ = table;
  MoveGroup& g = move_groups_[table];
  const MoveReplayMutation mutation = g_replay_mutation.load(std::memory_order_relaxed);
  const bool replays = mutation != MoveReplayMutation::Off && g.run_env == moves_id_ && g.run_end != kUnfinishedRun;
#if defined(__BMI2__)
  // A group whose first bundle had too few moves for its key's slots turns
  // dense once the bundles that look their moves up (a replay looks up
  // none) have met as many moves as a first bundle would have needed
  // (example_outermost: 11.5 k moves of 2,012 bundles in a group with a
  // 6-bit key whose first bundle had fewer than 4).
  if (!replays && g.dense_at == kNotDense && !g.key_words.empty()) {
    g.moves_met += num_moves;
    if ((std::size_t{1} << g.key_bits) <= g.moves_met * kDenseSlotsPerMove &&
        g_dense_moves_mutation.load(std::memory_order_relaxed) != DenseMovesMutation::NotLate)
      make_dense(g);
  }
#endif
  dense_hits_ = g.dense_at != kNotDense;
  if (mutation == MoveReplayMutation::Off) return;
  if (replays) {
    // Counted as the lookups they stand for: trim() judges the memo by them.
    move_lookups_ += num_moves;
    move_hits_ += num_moves;
    replay_ = run_entries_.data() + g.run_begin;
    if (mutation == MoveReplayMutation::Rotated) {
      rotated_run_.assign(replay_ + 1, replay_ + num_moves);
      rotated_run_.push_back(*replay_);
      replay_ = rotated_run_.data();
    }
    return;
  }
  // Recorded afresh when the bundle before did not finish it (an error, or moves not memoised).
  if ((g.run_env != kNoRun && g.run_env != moves_id_) || run_entries_.size() + num_moves >= kUnfinishedRun)
    return;
  g.run_env = moves_id_;
  g.run_begin = static_cast<std::uint32_t>(run_entries_.size());
  recording_ = true;
  dense_hits_ = false;
  moves_left_ = num_moves;
  move_bytes_ += num_moves * sizeof(std::uint32_t);
}

// A move's key: the inputs its group's context reads and, with lists, those
// a state keeps. The group's context and whether lists are shared stay for
// the table's life (a change of either drops the move memo).
void TransitionMemos::set_move_keys(MoveGroup& g, std::size_t num_moves, SharedLists* lists) {
  const DepContext& c = contexts_[context_];
  g.key_mask_at = move_key_masks_.size();
  for (std::size_t w = 0; w < W_; ++w)
    move_key_masks_.push_back(ctx_.input_mask[w] & (c.reads[w] | (lists ? ctx_.state_mask[w] : 0)));
#if defined(__BMI2__)
  const DenseMovesMutation mutation = g_dense_moves_mutation.load(std::memory_order_relaxed);
  if (mutation == DenseMovesMutation::Off) return;
  unsigned bits = 0;
  for (std::size_t w = 0; w < W_; ++w) {
    const Word mask = move_key_masks_[g.key_mask_at + w];
    if (mask == 0) continue;
    g.key_words.push_back({w, mask, bits});
    bits += static_cast<unsigned>(std::popcount(mask));
    if (bits > kDenseMoveBits) break;
  }
  if (bits > kDenseMoveBits) {
    g.key_words.clear();
    return;
  }
  if (mutation == DenseMovesMutation::DropBit && bits > 0) {
    MoveGroup::KeyWord& top = g.key_words.back();
    top.mask &= ~(Word{1} << (std::bit_width(top.mask) - 1));
  }
  g.key_bits = bits;
  // Else it hashes until its bundles have met enough moves (begin_moves()).
  if ((std::size_t{1} << bits) <= num_moves * kDenseSlotsPerMove) make_dense(g);
#else
  (void)num_moves;
#endif
}

#if defined(__BMI2__)
// The group's slots, with the entries its table holds so far: a move's key
// gathered names the same entry the table gave it.
void TransitionMemos::make_dense(MoveGroup& g) {
  // Reserved at once: each large allocation made malloc consolidate its
  // free lists, and the doublings from a few slots cost water_reservoir 0.1 M.
  if (dense_entries_.capacity() == 0) dense_entries_.reserve(kFirstDenseSlots);
  g.dense_at = dense_entries_.size();
  dense_entries_.resize(g.dense_at + (std::size_t{1} << g.key_bits), kNoEntry);
  move_bytes_ += (std::size_t{1} << g.key_bits) * sizeof(std::uint32_t);
  const std::size_t n = g.entries.size();
  const bool misplace = g_dense_moves_mutation.load(std::memory_order_relaxed) == DenseMovesMutation::LateMisplaced;
  for (std::size_t e = 0; e < n; ++e) {
    const Word* key = g.keys.data() + e * W_;
    std::size_t bits = 0;
    for (const MoveGroup::KeyWord& k : g.key_words)
      bits |= static_cast<std::size_t>(_pext_u64(key[k.word], k.mask)) << k.shift;
    dense_entries_[g.dense_at + bits] = static_cast<std::uint32_t>(misplace ? (e + 1) % n : e);
  }
}
#endif

void TransitionMemos::clear_move_memo() {
  move_pairs_index_.clear();
  move_pair_keys_.clear();
  pair_groups_.clear();
  pair_shapes_.clear();
  pair_patterns_.clear();
  pair_core_.clear();
  pair_pattern_cores_.clear();
  pair_pattern_of_.clear();
  pair_ = kNoPair;
  move_groups_index_.clear();
  move_group_table_.clear();
  move_groups_.clear();
  dense_entries_.clear();
  move_key_masks_.clear();
  run_entries_.clear();
  kept_lists_.clear();
  recording_ = false;
  replay_ = nullptr;
  group_ = kNoTable;
  move_bytes_ = 0;
}

std::size_t TransitionMemos::memo_bytes() const {
  return env_memo_.bytes + core_memo_.bytes + list_bytes_ + env_decisions_.size() * 2 * sizeof(Word) +
         (dep_ext_.size() + 2 * dep_memo_words_ + context_keys_.size() + core_masks_.size()) * sizeof(Word) +
         context_keys_.size() * 4 * sizeof(Word) + move_bytes_;
}

// What per-bundle memos drop at every bundle.
void TransitionMemos::clear_phase2_memos() {
  contexts_index_.clear();
  context_keys_.clear();
  dep_memo_words_ = 0;
  dep_ext_.clear();
  dep_ranges_.clear();
  dep_values_.clear();
  clear_move_memo();
  loaded_env_ = loaded_core_ = loaded_dep_ = FormulaId(-1);
}

void TransitionMemos::clear_memos() {
  last_lists_ = nullptr;
  list_ids_.clear();
  list_bytes_ = 0;
  env_memo_ = {};
  core_memo_ = {};
  env_decisions_index_.clear();
  env_decisions_.clear();
  core_masks_index_.clear();
  core_masks_.clear();
  clear_phase2_memos();
  context_memos_.clear();  // their tables' memory too (per-bundle memos reuse them)
}

void TransitionMemos::trim() {
  // The move memo costs a lookup per move on top of the patterns' own: kept
  // while at least 1 in 4 of its lookups hit.
  if (move_memo_on_ && move_lookups_ >= kProbeMoves && move_hits_ * 4 < move_lookups_) {
    move_memo_on_ = false;
    clear_move_memo();
  }
  if (shared_memos_ && ++bundles_produced_ == kProbeBundles && memo_hits_ * 8 < memo_lookups_) {
    shared_memos_ = false;
    clear_memos();
  }
  if (!shared_memos_) {
    clear_phase2_memos();
    return;
  }
  // The builder counts budget / 8 for the producer's tables (memos and
  // shared lists, each at most budget / 16): see GraphBuilder::estimated_bytes.
  if (memo_bytes() > std::min(kMemoBytes, ctx_.budget / 16)) clear_memos();
}

}  // namespace gr1x::enumeration
