// GraphBuilder: the consumer that numbers states and bundles and appends
// the CSR levels (see enumerate_builder.hpp). Runs on the calling thread.
#include "enumerate_builder.hpp"

#include <algorithm>
#include <utility>

namespace gr1x::enumeration {

namespace {
// Under LargeBuffer::kPagedFrom each: in malloc, grown from there by mremap.
constexpr std::size_t kFirstEdges = 16384, kFirstChoices = 4096;
}  // namespace

GraphBuilder::GraphBuilder(const EnumerationContext& ctx, detail::ThrottledProgress progress)
    : ctx_(ctx), W_(ctx.words), progress_(std::move(progress)), states_(ctx.words), bundles_(ctx.words) {
  g_.num_vars = ctx.num_vars;
  g_.num_inputs = ctx.spec.num_inputs();
  g_.words_per_state = W_;
  g_.state_variables = ctx.state_mask;
  g_.merges_unread_variables = ctx.masking;
  g_.bundle_variables = ctx.key_mask;
  g_.reduces_choices = ctx.reduce;
  if (ctx.reduce) {
    g_.label_only_inputs = ctx.label_only_mask;
    g_.initial_free_inputs = ctx.label_only_mask;
    for (VarId v : ctx.init_input_slots) g_.initial_free_inputs[v / 64] &= ~(Word{1} << (v % 64));
  }
  g_.reduces_outputs = ctx.reduce_outputs;
  if (ctx.reduce_outputs) {
    g_.label_only_outputs = ctx.label_only_output_mask;
    g_.initial_free_outputs = ctx.label_only_output_mask;
    for (VarId v : ctx.init_output_slots) g_.initial_free_outputs[v / 64] &= ~(Word{1} << (v % 64));
  }
  // The edge and choice arrays' first room: growing them from 16 entries
  // copied them at every doubling (CleanRooms: 43 k edges, 5.8 k choices,
  // 43 reallocations, 0.2 M instructions). finish() gives up what is unused.
  g_.successors.reserve(kFirstEdges);
  g_.choice_edges.reserve(kFirstChoices + 1);
  g_.choice_bundle.reserve(kFirstChoices);
  choice_lists_.reserve(kFirstChoices);
  g_.bundle_choices.push_back(0);
  g_.choice_edges.push_back(0);
  g_.pred_begin.push_back(0);
  g_.init_groups.push_back(0);
  key_.assign(W_, 0);
  state_.assign(W_, 0);
  for (std::size_t w = 0; w < W_; ++w) bundle_per_state_ = bundle_per_state_ && !(ctx.state_mask[w] & ~ctx.key_mask[w]);
  edge_labels_.resize(ctx.edge_goals.size());
}

void GraphBuilder::begin_initial_group(const Word* x) {
  g_.init_inputs.insert(g_.init_inputs.end(), x, x + W_);
  in_group_.clear();
}

void GraphBuilder::add_initial_state(const Word* xy) {
  states_.reserve(1, g_.valuations);
  std::copy(xy, xy + W_, state_.begin());
  ctx_.mask_state(state_.data());
  for (std::size_t w = 0; w < W_; ++w) key_[w] = state_[w] & ctx_.key_mask[w];
  const StateId s = intern(state_.data(), hash_key(state_.data(), W_));
  // Merged outputs can make two answers one state: list it once.
  if (!ctx_.dedupe || in_group_.insert(s).second) g_.init_states.push_back(s);
}

void GraphBuilder::end_initial_group() { g_.init_groups.push_back(static_cast<std::uint32_t>(g_.init_states.size())); }

// Looks a valuation up, adding it as a new state (and its bundle, when new)
// when it is not known yet. h: the valuation's hash.
inline StateId GraphBuilder::intern(const Word* val, std::uint64_t h) {
  auto [id, fresh] = states_.find_or_add_hashed(val, h, g_.valuations);
  if (fresh) on_new_state(id);
  return id;
}

void GraphBuilder::on_new_state(StateId id) {
  if (id >= UINT32_MAX - 1) throw_resource_error("the game has more than 2^32 states: " + counts());
  const Word* val = g_.valuations.data() + std::size_t(id) * W_;
  for (std::size_t w = 0; w < W_; ++w) key_[w] = val[w] & ctx_.key_mask[w];
  if (bundle_per_state_) {
    // The key is the whole valuation, so a new state's is new too: no
    // lookup (example_outermost, water_reservoir, CleanRooms, networks: as
    // many bundles as states, and the bundle table cost a third of what
    // the states' did).
    for (std::size_t w = 0; w < W_; ++w)
      if (val[w] != key_[w]) throw Error(ErrorKind::Internal, "enumerator: a state variable outside the bundle key");
    g_.state_bundle.push_back(id);  // bundle id = state id: both numbered in the order met
    bundle_keys_.insert(bundle_keys_.end(), key_.begin(), key_.end());
    if (new_bundles_) new_bundles_->insert(new_bundles_->end(), key_.begin(), key_.end());
  } else {
    bundles_.reserve(1, bundle_keys_);
    const auto [b, fresh] = bundles_.find_or_add(key_.data(), bundle_keys_);
    g_.state_bundle.push_back(b);
    if (fresh && new_bundles_) new_bundles_->insert(new_bundles_->end(), key_.begin(), key_.end());
  }
  g_.pred_begin.push_back(0);
  if ((id & 4095) == 0) check_budget();
}

void GraphBuilder::add_bundle(BundleId b, const BundleMoves& moves) {
  const std::size_t n = moves.batch.size() / W_;
  const std::size_t base = g_.successors.size(), choices_before = g_.choice_bundle.size();
  auto too_many_edges = [&] {
    g_.successors.resize(base);  // the counts without this bundle's choices and edges
    g_.choice_edges.resize(choices_before + 1);
    g_.choice_bundle.resize(choices_before);
    throw_resource_error("the game has more than 2^32 edges: " + counts());
  };
  if (base + n >= UINT32_MAX) too_many_edges();
  states_.reserve(n, g_.valuations);
  // The successors hashed here, not by the producer, which hashed every
  // successor and its bundle key before drop_choices() dropped 57 % of
  // networks' choices: now only the kept choices' successors are, and a
  // bundle key only for a new state.
  if (hashes_.size() < n) hashes_.resize(n);  // only grows: resize() zeroes what it adds
  std::uint64_t* hashes = hashes_.data();
  if (W_ == 1) {  // the word loop unrolled away
    for (std::size_t i = 0; i < n; ++i) hashes[i] = hash_key(moves.batch.data() + i, 1);
  } else {
    for (std::size_t i = 0; i < n; ++i) hashes[i] = hash_key(moves.batch.data() + i * W_, W_);
  }
  // Two stages ahead: the slot, then the key it names; not while the
  // table is small enough to stay in cache, where the prefetches were a
  // tenth of the lookups' instructions (networks, 13 k states).
  constexpr std::size_t kSlotAhead = 16, kKeyAhead = 8, kCachedTableBytes = std::size_t{256} << 10;
  const bool prefetch = states_.bytes() > kCachedTableBytes;
  if (prefetch)
    for (std::size_t i = 0; i < std::min(n, kSlotAhead); ++i) states_.prefetch_slot(hashes[i]);
  // Into interned_, through a pointer (a push_back per edge checked the
  // graph's capacity each time), from which the choices take their ranges.
  if (interned_.size() < n) interned_.resize(n);
  StateId* const ids = interned_.data();
  if (prefetch) {
    for (std::size_t i = 0; i < n; ++i) {
      if (i + kSlotAhead < n) states_.prefetch_slot(hashes[i + kSlotAhead]);
      if (i + kKeyAhead < n) states_.prefetch_key(hashes[i + kKeyAhead], g_.valuations.data());
      ids[i] = intern(moves.batch.data() + i * W_, hashes[i]);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) ids[i] = intern(moves.batch.data() + i * W_, hashes[i]);
  }
  const std::size_t num_moves = moves.ends.size();
  if (moves.lists.empty()) {
    if (every_choice_listed_ && num_moves) drop_choice_lists();
    g_.successors.insert(g_.successors.end(), ids, ids + n);
    for (std::uint32_t end : moves.ends) {
      g_.choice_edges.push_back(static_cast<EdgeId>(base + end));
      g_.choice_bundle.push_back(b);
    }
  } else {
    // One pass: the lists (new ones kept, uses counted) and the edges,
    // each choice's copied at once. The choices sized once and written
    // through pointers, the edges' room checked per choice: a push_back or
    // an insert per choice checked the capacity each time, and a second
    // pass over the choices for the edges cost 20 instructions a choice
    // (the dense example_outermost has 18.9 k choices in 2,928 bundles,
    // and takes an earlier list at 18.7 k of them).
    g_.choice_edges.resize_for_overwrite(choices_before + 1 + num_moves);  // every new entry is written below
    g_.choice_bundle.resize_for_overwrite(choices_before + num_moves);
    EdgeId* const choice_ends = g_.choice_edges.data() + choices_before + 1;
    BundleId* const choice_bundles = g_.choice_bundle.data() + choices_before;
    const std::uint32_t* const lists = moves.lists.data();
    const std::uint32_t* const ends = moves.ends.data();
    std::uint32_t* choice_lists = nullptr;
    if (every_choice_listed_) {
      choice_lists_.resize_for_overwrite(choices_before + num_moves);  // written below, or dropped
      choice_lists = choice_lists_.data() + choices_before;
    }
    // The lists and the edges through locals, reloaded only when a fresh
    // list or the edges' growth moves them: a store through any of them
    // could change the others for all the compiler knows, and reloading
    // them from the members, with the capacity and overflow checks apart,
    // was most of the 55 instructions a choice of example_outermost took.
    const std::uint32_t* list_begin = list_begin_.data();
    const StateId* list_states = list_states_.data();
    std::uint32_t* list_uses = list_uses_.data();
    StateId* edges = g_.successors.data();
    // Past `room` an edge needs the array grown, or is the 2^32nd.
    std::size_t room = std::min<std::size_t>(g_.successors.capacity(), UINT32_MAX - 1);
    std::size_t at = 0, added = base;
    for (std::size_t m = 0; m < num_moves; ++m) {
      const std::uint32_t list = lists[m];
      if (choice_lists) {
        if (list != kNoList) {
          choice_lists[m] = list & ~kFreshList;
        } else {
          drop_choice_lists();
          choice_lists = nullptr;
        }
      }
      const StateId* from = nullptr;
      std::size_t count = 0;
      if (list == kNoList || (list & kFreshList)) {
        const std::size_t end = ends[m];
        if (list & kFreshList) {
          if ((list & ~kFreshList) + 1 != list_begin_.size())
            throw Error(ErrorKind::Internal, "enumerator: shared successor lists out of order");
          list_states_.insert(list_states_.end(), interned_.begin() + std::ptrdiff_t(at),
                              interned_.begin() + std::ptrdiff_t(end));
          list_begin_.push_back(static_cast<std::uint32_t>(list_states_.size()));
          list_uses_.push_back(0);
          list_begin = list_begin_.data();
          list_states = list_states_.data();
          list_uses = list_uses_.data();
        }
        from = ids + at;
        count = end - at;
        at = end;
      } else {
        // A list seen earlier, maybe earlier in this bundle.
        from = list_states + list_begin[list];
        count = list_begin[list + 1] - list_begin[list];
        ++list_uses[list];
      }
      if (added + count > room) {
        if (added + count >= UINT32_MAX) too_many_edges();
        // Grown by doubling, as resize() would; the edges written so far
        // are the ones it keeps.
        g_.successors.resize_for_overwrite(added);
        g_.successors.reserve(std::max(added + count, 2 * g_.successors.capacity()));
        edges = g_.successors.data();
        room = std::min<std::size_t>(g_.successors.capacity(), UINT32_MAX - 1);
      }
      std::copy(from, from + count, edges + added);
      added += count;
      choice_ends[m] = static_cast<EdgeId>(added);
      choice_bundles[m] = b;
    }
    g_.successors.resize_for_overwrite(added);  // its new entries are written above
  }
  // Each new edge's target counted at pred_begin[t + 1], for
  // build_indexes(): here the edges are in cache, and in the pipeline this
  // thread waits on the producer, where a pass after the last bundle would
  // be on the critical path. The batch's edges, that is: an earlier list's
  // are counted once per list, times its uses, by finish() (the dense
  // example_outermost_fixed_point_unrealizability takes 800.5 k of its
  // 804.2 k edges from earlier lists, the grid 200 8 5.86 M of 6.10 M).
  {
    std::uint32_t* in_degree = g_.pred_begin.data() + 1;
#pragma GCC unroll 4
    for (std::size_t i = 0; i < n; ++i) ++in_degree[ids[i]];
  }
  // The bundle's label bits, a word at a time, shifted to the edges' place.
  const std::size_t label_words = (n + 63) / 64, shift = base % 64;
  const std::size_t first_word = base / 64, words = (base + n + 63) / 64;
  for (std::size_t gi = 0; gi < edge_labels_.size(); ++gi) {
    auto& bits = edge_labels_[gi];
    bits.resize(words, 0);
    const Word* src = moves.edge_labels.data() + gi * label_words;
    Word* dst = bits.data() + first_word;
    for (std::size_t k = 0; k < label_words; ++k) {
      Word v = src[k];
      if (k + 1 == label_words && n % 64) v &= (Word{1} << (n % 64)) - 1;
      dst[k] |= v << shift;
      // Bits past the word go to the next one, which exists when any is set.
      if (shift && (v >> (64 - shift))) dst[k + 1] |= v >> (64 - shift);
    }
  }
  g_.bundle_choices.push_back(static_cast<ChoiceId>(g_.choice_bundle.size()));
  // Every 2^16 edges or choices: a game of many dead choices (no system
  // answer, no edge) grows by its choices alone.
  if ((base >> 16) != (g_.successors.size() >> 16) || (choices_before >> 16) != (g_.choice_bundle.size() >> 16))
    check_budget();
}

// The budget bounds the process's peak, not only the finished graph's
// arrays (issue 13, finding 8: a 453 M-edge game peaked at twice what its
// arrays took). Four parts:
//  - the graph's arrays as they are resident: a LargeArray's written part
//    (it grows by mremap, moving its pages instead of holding two copies,
//    and its untouched capacity is not resident), a vector's capacity; with
//    the predecessor index and the goal bits that finish() adds;
//  - the producer's tables, which this thread cannot see: an eighth of the
//    budget (the memos and the shared lists are each kept to a sixteenth);
//  - what solving adds (fixpoint.hpp's Workspace, the parallel engine's
//    marks and frontiers): per state a mark byte, two 4-byte frontier
//    entries and a bit for each set (Y, X \ Y, Z, W, a warm-start bound per
//    system goal); per bundle a counter and two bits; per choice a counter
//    and a bit; per edge, when an assumption labels edges, the predecessor
//    edge index and its counting sort's two scratch arrays;
//  - while enumerating, the next rehash of the state table: it fills a new
//    table twice the size before it frees the old one, and the next check
//    may come after it.
std::size_t GraphBuilder::estimated_bytes(bool with_growth) const {
  const std::size_t states = g_.valuations.size() / W_;
  const std::size_t bundles = bundles_found(), choices = g_.choice_bundle.size(), edges = g_.successors.size();
  std::size_t labels = 0;
  for (const auto& l : edge_labels_) labels += l.capacity() * sizeof(Word);
  const std::size_t goals = ctx_.spec.env_liveness.size() + ctx_.spec.sys_liveness.size();
  const std::size_t graph =
      g_.valuations.size() * sizeof(Word) + states_.bytes() + bundles_.bytes() +
      bundle_keys_.capacity() * sizeof(Word) +
      states * (4 /*state_bundle*/ + 4 /*pred_begin*/ + 4 /*bundle_state_ids*/) + states * goals / 8 +
      edges * (4 + 4 /*pred_choices*/) + (choices + 1) * 4 /*choice_edges*/ + choices * 4 /*choice_bundle*/ +
      g_.bundle_choices.capacity() * 8 + labels +
      (list_states_.capacity() + list_begin_.capacity() + list_uses_.capacity() + interned_.capacity() +
       choice_lists_.capacity()) *
          4;
  const std::size_t producer = ctx_.budget / 8;
  const bool env_edge_goal =
      std::any_of(ctx_.edge_goals.begin(), ctx_.edge_goals.end(), [](const EdgeGoal& e) { return e.env; });
  const std::size_t solve = states * (1 + 8) + states * (ctx_.spec.sys_liveness.size() + 4) / 8 +
                            bundles * (4 + 1) + choices * (4 + 1) + (env_edge_goal ? edges * 12 : 0);
  const std::size_t growth = with_growth ? 2 * states_.bytes() : 0;
  return graph + producer + solve + growth;
}

std::string GraphBuilder::counts() const {
  return std::to_string(g_.valuations.size() / W_) + " states, " + std::to_string(g_.choice_bundle.size()) +
         " environment choices and " + std::to_string(g_.successors.size()) + " edges enumerated so far (" +
         format_bytes(estimated_bytes(false)) + " with the producer's share and what solving adds)";
}

void GraphBuilder::check_budget(bool finished) {
  // The edges' room faulted in at once while its pages are 4 KiB, under
  // 2 MiB: written one page at a time, they were 500 of example_outermost's
  // 1,260 faults. Here, every 2^16 edges, not where add_bundle() grows
  // them: a call there cost its loop over choices registers (evasion:
  // 0.2 % more instructions). Not past 2 MiB: huge pages fault 2 MiB at a
  // time, and the unused half of a doubling would be made resident.
  if (!finished && g_.successors.capacity() * sizeof(StateId) < detail::LargeBuffer::kHugePage)
    g_.successors.populate_capacity();
  if (estimated_bytes(!finished) > ctx_.budget)
    throw_resource_error("the game graph would pass the memory budget of " + format_bytes(ctx_.budget) +
                         " (--max-memory): " + counts());
  if (progress_.enabled()) progress_("bundles expanded", g_.num_bundles(), bundles_found());
}

BuiltGraph GraphBuilder::finish() && {
  std::uint32_t* in_degree = g_.pred_begin.data() + 1;
  for (std::size_t l = 0; l < list_uses_.size(); ++l)
    if (const std::uint32_t uses = list_uses_[l])
      for (std::uint32_t i = list_begin_[l]; i < list_begin_[l + 1]; ++i) in_degree[list_states_[i]] += uses;
  // The room reserved and grown past what the game needs (see the
  // constructor): GameGraph::memory_bytes() counts capacities, and the
  // solver's budget with it.
  g_.successors.shrink_to_fit();
  g_.choice_edges.shrink_to_fit();
  g_.choice_bundle.shrink_to_fit();
  BuiltGraph built{std::move(g_), std::move(bundle_keys_), std::move(edge_labels_), states_.release(), {}, {}, {}, {}};
  if (every_choice_listed_) {
    built.choice_lists = std::move(choice_lists_);
    built.list_begin = std::move(list_begin_);
    built.list_states = std::move(list_states_);
    built.list_reuses = std::move(list_uses_);
  }
  return built;
}

void GraphBuilder::drop_choice_lists() {
  every_choice_listed_ = false;
  choice_lists_ = {};
}

}  // namespace gr1x::enumeration
