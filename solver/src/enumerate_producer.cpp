// Producer: a bundle's moves from its key alone (see enumerate_producer.hpp).
// Runs on whichever thread holds the Producer: never on two at once.
#include "enumerate_producer.hpp"

#include <algorithm>
#include <string>

namespace gr1x::enumeration {

Producer::Producer(const EnumerationContext& ctx, const PieceCache* reuse)
    : ctx_(ctx), W_(ctx.words), eval_(ctx, reuse), memos_(ctx, eval_), lists_(ctx), reducer_(ctx, eval_) {
  start_.assign(W_, 0);
  x_in_.assign(W_, 0);
}

void Producer::produce(const Word* key, BundleMoves& out) {
  search(key);
  successors(out);
  // Outputs first: their survivors do not depend on the label-only inputs
  // (no goal reads both), so expanding the inputs afterwards sees them fixed.
  // Each called only with label-only variables to expand: a call that
  // returns at once was 20 instructions a bundle (networks: 13 k bundles).
  if (ctx_.reduce_outputs && !ctx_.label_only_outputs.empty()) reducer_.expand_label_only_outputs(key, out);
  if (ctx_.reduce && !ctx_.label_only.empty()) reducer_.expand_label_only(key, out);
  // The tables of the shared lists are judged once the bundle is done.
  if (lists_.should_stop()) {
    lists_.stop();
    memos_.forget_completion_values();
  }
  if (edge_programs_.empty()) out.edge_labels.clear();  // what label_edges() leaves then
  else label_edges(out);
  finish(out);
  if (!ctx_.reduce) return;
  if (kept_ == Kept::None) reducer_.drop_choices(key, out);
  else drop_replayed_choices(key, out);
}

// drop_choices() for a replayed bundle whose lists were all known: what it
// keeps is remembered for the group's next replays, which take it instead.
// Out of line: the other bundles pay one test of kept_.
[[gnu::noinline]] void Producer::drop_replayed_choices(const Word* key, BundleMoves& out) {
  if (kept_ == Kept::Taken) {
    reducer_.count_identical(kept_dropped_);
  } else {
    const std::size_t before = out.ends.size();
    reducer_.drop_choices(key, out);
    memos_.remember_kept_lists(out.lists.data(), out.lists.size(), before - out.ends.size());
  }
  kept_ = Kept::None;
}

// The bundle's searches: the environment's moves, the system's core
// solutions, and the patterns by which phase 2 tells those apart.
void Producer::search(const Word* key) {
  // The bundle before's lists stay in the other object for the memos to compare.
  residuals_in_use_ ^= 1;
  BundleResiduals& residuals = residuals_[residuals_in_use_];
  eval_.collect(key, residuals);
  memos_.start_bundle(residuals);
  // Edge goals read the bundle's current values: compile their residuals once per bundle.
  edge_programs_.clear();
  for (const EdgeGoal& eg : ctx_.edge_goals) edge_programs_.push_back(&eval_.program(eval_.residual(eg.formula, key)));

  // Copies: the memos may be dropped by a later bundle, and a search may
  // reallocate the memo's values.
  const std::span<const Word> moves = memos_.env_moves();
  moves_.assign(moves.begin(), moves.end());
  const DepContext& c = memos_.dep_context();
  if (moves_.empty()) {
    bundle_ = {};
    return;
  }
  // A pair's bundles share their masked core solutions and patterns
  // (TransitionMemos::known_patterns): found once per pair.
  if (memos_.known_patterns(bundle_)) return;
  const std::span<const Word> core = memos_.core_solutions();
  core_.assign(core.begin(), core.end());
  const std::size_t num_core = core_.size() / W_;
  for (std::size_t k = 0; k < num_core; ++k)
    for (std::size_t w = 0; w < W_; ++w) core_[k * W_ + w] &= c.core_mask[w];

  // Core solutions that phase 2 cannot tell apart (they agree on the slots
  // it reads) share their completions: look those up once per pattern.
  pattern_of_.assign(num_core, 0);
  patterns_.clear();
  for (std::size_t k = 0; k < num_core; ++k) {
    std::size_t p = 0;
    for (; p < patterns_.size(); ++p) {
      const Word* a = core_.data() + patterns_[p] * W_;
      const Word* bk = core_.data() + k * W_;
      std::size_t w = 0;
      while (w < W_ && (a[w] & c.reads[w]) == (bk[w] & c.reads[w])) ++w;
      if (w == W_) break;
    }
    if (p == patterns_.size()) patterns_.push_back(k);
    pattern_of_[k] = static_cast<std::uint32_t>(p);
  }
  bundle_ = {core_, patterns_, pattern_of_};
  memos_.remember_patterns(bundle_);
}

// Per environment move, its successors: a shared list's id when one is
// known, else every (x', core solution, completion) combined.
void Producer::successors(BundleMoves& out) {
  const Word* input = ctx_.input_mask.data();
  std::vector<Word>& batch = out.batch;
  batch.clear();
  out.ends.clear();
  out.lists.clear();
  const std::size_t num_core = bundle_.core.size() / W_;
  SharedLists* lists = lists_.active() ? &lists_ : nullptr;
  const std::size_t num_moves = moves_.size() / W_;
  memos_.begin_moves(num_moves, bundle_.core.data(), bundle_.patterns.data(), bundle_.patterns.size(),
                     bundle_.pattern_of.data(), num_core, lists);
  // Named when a list must be looked up: most replayed bundles' lists are all known.
  std::uint32_t shape = memos_.bundle_shape();
  // batch.size() / W_, kept as it changes: a division per move was a tenth of a replayed move.
  std::uint32_t end = 0;
  // One loop per way of finding a move's completions, each compiled on its
  // own: a choice per move between the two cost the other specs' loops more
  // than it took (registers reloaded around the call).
  auto expand = [&](std::size_t first, auto completions_of) __attribute__((always_inline)) {
    for (std::size_t m = first; m < num_moves; ++m) {
      const Word* xv = moves_.data() + m * W_;
      const MoveCompletions done = completions_of(xv);
      ranges_ = done.patterns;
      if (lists) {
        if (done.list && *done.list != kNoList) {
          lists->count_known_list();
          out.lists.push_back(*done.list);
          out.ends.push_back(end);
          continue;
        }
        if (shape == kNoShape) shape = lists->shape_id(bundle_.core.data(), bundle_.pattern_of.data(), num_core);
        static_assert(sizeof(MoveCompletions::Range) == 3 * sizeof(std::uint32_t));
        // The values at stride 3 from the first range's; a bundle without
        // patterns has no ranges (null), and reads none.
        const std::uint32_t* values = ranges_ ? &ranges_[0].value : nullptr;
        const auto [list, fresh] = lists->list_for(shape, xv, values, 3, bundle_.patterns.size());
        if (done.list) *done.list = list;  // kNoList when no more ids were left: asked again next time
        if (!fresh) {
          out.lists.push_back(list);
          out.ends.push_back(end);
          continue;
        }
        out.lists.push_back(list | kFreshList);
      }
      std::size_t words = 0;
      for (std::size_t k = 0; k < num_core; ++k) {
        const MoveCompletions::Range& r = ranges_[bundle_.pattern_of[k]];
        words += r.end - r.begin;
      }
      const std::size_t at = batch.size();
      if ((at + words) * sizeof(Word) > ctx_.budget / 4)
        throw_resource_error("one state has more than " + std::to_string((at + words) / W_) +
                             " successors, past the memory budget of " + format_bytes(ctx_.budget) +
                             " (--max-memory)");
      batch.resize(at + words);
      Word* dst = batch.data() + at;
      const Word* ext = memos_.completion_words();
      for (std::size_t w = 0; w < W_; ++w) x_in_[w] = xv[w] & input[w];
      const Word* x_in = x_in_.data();
      for (std::size_t k = 0; k < num_core; ++k) {
        const Word* core = bundle_.core.data() + k * W_;
        const MoveCompletions::Range& r = ranges_[bundle_.pattern_of[k]];
        for (std::size_t e = r.begin; e < r.end; e += W_, dst += W_)
          for (std::size_t w = 0; w < W_; ++w) dst[w] = x_in[w] | core[w] | ext[e + w];
      }
      end = static_cast<std::uint32_t>(batch.size() / W_);
      out.ends.push_back(end);
    }
  };
  if (memos_.replaying()) {
    if (lists && ctx_.reduce) {
      // The lists drop_choices() kept at an earlier replay of the run: all
      // the bundle's choices, with no list looked at.
      std::size_t count = 0;
      if (const std::uint32_t* kept = memos_.kept_lists(count, kept_dropped_)) {
        lists->count_known_list(num_moves);
        out.lists.assign(kept, kept + count);
        out.ends.assign(count, 0);
        kept_ = Kept::Taken;
        return;
      }
    }
    // Most replayed bundles' lists are all known: before any successor, so each ends at 0.
    const std::size_t known = lists ? memos_.take_known_lists(num_moves, out.lists) : 0;
    if (known) {
      lists->count_known_list(known);
      out.ends.assign(known, 0);
    }
    if (lists && known == num_moves && ctx_.reduce) kept_ = Kept::AllKnown;
    expand(known, [&](const Word*) { return memos_.replayed_move(); });
  } else if (memos_.dense_hits()) {
    expand(0, [&](const Word* xv) {
      return memos_.dense_move_completions(xv, bundle_.core.data(), bundle_.patterns.data(), bundle_.patterns.size(),
                                           lists);
    });
  } else {
    expand(0, [&](const Word* xv) {
      return memos_.move_completions(xv, bundle_.core.data(), bundle_.patterns.data(), bundle_.patterns.size(), lists);
    });
  }
}

// Edge labels from the full valuations; merged states keep every variable
// an edge goal reads, so merging never joins two labels.
void Producer::label_edges(BundleMoves& out) const {
  const std::size_t n = out.batch.size() / W_;
  const std::size_t label_words = (n + 63) / 64;
  out.edge_labels.assign(edge_programs_.size() * label_words, 0);
  // 64 successors at a time, a bit lane each.
  for (std::size_t gi = 0; gi < edge_programs_.size(); ++gi)
    for (std::size_t i = 0; i < n; i += 64)
      out.edge_labels[gi * label_words + i / 64] =
          edge_programs_[gi]->evaluate_lanes(out.batch.data() + i * W_, std::min<std::size_t>(64, n - i), W_);
}

// Masks the successors to what a state keeps and drops the repeats that
// makes. The consumer hashes the successors it keeps, for its tables.
void Producer::finish(BundleMoves& out) {
  std::vector<Word>& batch = out.batch;
  const std::size_t n = batch.size() / W_;
  if (ctx_.masking) {
    for (std::size_t i = 0; i < n; ++i) ctx_.mask_state(batch.data() + i * W_);
    if (ctx_.dedupe) drop_repeated_successors(out);
  }
}

// Merged answers to one choice can be the same state: keeps the first of
// each (their edge labels agree), compacting valuations, ends and labels.
// Returns the new number of successors.
std::size_t Producer::drop_repeated_successors(BundleMoves& out) {
  std::vector<Word>& batch = out.batch;
  const std::size_t n = batch.size() / W_, label_words = (n + 63) / 64;
  const std::size_t goals = ctx_.edge_goals.size();
  std::vector<Word> labels(out.edge_labels.size(), 0);
  std::size_t kept = 0, begin = 0;
  for (std::uint32_t& end : out.ends) {
    const std::size_t first_kept = kept;
    seen_.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const Word* v = batch.data() + i * W_;
      if (!seen_.insert(hash_key(v, W_)).second) {
        bool repeated = false;
        for (std::size_t j = first_kept; j < kept && !repeated; ++j)
          repeated = std::equal(v, v + W_, batch.data() + j * W_);
        if (repeated) continue;
      }
      if (kept != i) std::copy(v, v + W_, batch.data() + kept * W_);
      for (std::size_t gi = 0; gi < goals; ++gi)
        if ((out.edge_labels[gi * label_words + i / 64] >> (i % 64)) & 1u)
          labels[gi * label_words + kept / 64] |= Word{1} << (kept % 64);
      ++kept;
    }
    begin = end;
    end = static_cast<std::uint32_t>(kept);
  }
  batch.resize(kept * W_);
  // The consumer reads the labels at ⌈kept/64⌉ words per goal.
  const std::size_t kept_words = (kept + 63) / 64;
  out.edge_labels.assign(goals * kept_words, 0);
  for (std::size_t gi = 0; gi < goals; ++gi)
    std::copy(labels.begin() + std::ptrdiff_t(gi * label_words),
              labels.begin() + std::ptrdiff_t(gi * label_words + kept_words),
              out.edge_labels.begin() + std::ptrdiff_t(gi * kept_words));
  return kept;
}

}  // namespace gr1x::enumeration
