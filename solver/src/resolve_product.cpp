// build_memory_product(): a memory member's game from the previous game's
// CSR arrays (resolve_product.hpp, docs/design.md §11).
#include "resolve_product.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_for_each.h>
#include <tbb/parallel_scan.h>
#include <tbb/task_arena.h>
#include <tbb/enumerable_thread_specific.h>

#if defined(__BMI2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "enumerate_context.hpp"
#include "enumerate_finish.hpp"
#include "enumerate_partial_eval.hpp"
#include "gr1x/error.hpp"

namespace gr1x::enumeration {

namespace {

bool has_bit(const std::vector<Word>& mask, VarId v) { return v / 64 < mask.size() && ((mask[v / 64] >> (v % 64)) & 1u); }

constexpr std::uint32_t kNone = 0xffffffffu;

}  // namespace

bool build_memory_product(const Spec& next, const BuildOptions& options, const GameGraph& previous,
                          std::size_t previous_vars, const std::vector<std::uint64_t>& previous_key,
                          const std::vector<MemoryUpdate>& updates, const std::vector<FormulaId>* memory_init,
                          StateColumns& previous_columns, ProductGame& out, SpecMasks& masks, std::string& why,
                          ProductMutation mutation) {
  const EnumerationContext ctx(next, options);
  masks = {ctx.key_mask, ctx.state_mask};
  const std::size_t W0 = previous.words_per_state, W1 = ctx.words;
  const std::size_t n0 = previous.num_states();
  const std::size_t mb = updates.size();
  if (mb == 0 || mb > 4) {
    why = "the product takes one to four memory members at a time";
    return false;
  }
  if (previous_vars != previous.num_vars || next.num_vars() != previous_vars + mb) {
    why = "the new variables are not exactly the memory members";
    return false;
  }
  for (std::size_t j = 0; j < mb; ++j)
    if (updates[j].var != previous_vars + j) {
      why = "the memory members are not the last outputs";
      return false;
    }

  // A state keeps what it kept, and the memory: then a product state's
  // valuation is its origin's plus the memory bits.
  for (VarId v = 0; v < ctx.num_vars; ++v) {
    const bool kept = has_bit(ctx.state_mask, v);
    if (v >= previous_vars ? !kept : kept != has_bit(previous.state_variables, v)) {
      why = v >= previous_vars ? "a memory member is not kept by the merged states"
                               : "the variables a state keeps changed (merged states)";
      return false;
    }
  }
  // What splits an old bundle: the new key variables.
  std::vector<VarId> split;
  for (VarId v = 0; v < ctx.num_vars; ++v)
    if (has_bit(ctx.key_mask, v) && (v >= previous_vars || !has_bit(previous_key, v))) split.push_back(v);
  const std::size_t nb0 = previous.num_bundles();
  if (split.size() > 16 || (std::uint64_t(nb0) << split.size()) > (std::uint64_t{1} << 28)) {
    why = "the memory splits the previous bundles by too many new key variables";
    return false;
  }
  // Each update, compiled once per product bundle below: what it reads.
  for (const MemoryUpdate& u : updates) {
    const Support s = support(ctx.store, u.update);
    for (VarId v : s.next)
      if (v >= previous_vars || !has_bit(previous.state_variables, v)) {
        why = v >= previous_vars ? "a memory member's update reads a memory member's next value"
                                 : "a memory member's update reads a next value the merged states do not keep";
        return false;
      }
    for (VarId v : s.current)
      if (!has_bit(ctx.key_mask, v)) {
        why = "a memory member's update reads a current value that keys no bundle";
        return false;
      }
  }
  // The memory budget, on the product's largest size (every state with
  // every memory value).
  const std::uint64_t max_states = std::uint64_t(n0) << mb, max_edges = std::uint64_t(previous.num_edges()) << mb;
  if (max_states >= kNone || max_edges >= kNone) {
    why = "the product could pass 2^32 states or edges";
    return false;
  }
  const std::uint64_t bytes = max_states * (8 * W1 + 4 * 5 + 1) + max_edges * 8 +
                              (std::uint64_t(previous.num_choices()) << mb) * 8;
  if (bytes > ctx.budget) {
    why = "the product could pass the memory budget";
    return false;
  }

  PartialEvaluator eval(ctx);
  auto set_memory = [&](Word* v, std::uint32_t m) {
    for (std::size_t j = 0; j < mb; ++j)
      if ((m >> j) & 1u) v[updates[j].var / 64] |= Word{1} << (updates[j].var % 64);
  };

  GameGraph& g = out.game;
  g = GameGraph{};
  g.num_vars = ctx.num_vars;
  g.num_inputs = next.num_inputs();
  g.words_per_state = W1;
  g.state_variables = ctx.state_mask;
  g.merges_unread_variables = ctx.masking;
  g.bundle_variables = ctx.key_mask;

  // A product state is q = (old state << mb) | memory until it is
  // numbered. Reached ones are marked in a bitset (an eighth of a byte per
  // pair: it stays in cache where a table of ids would not); the initial
  // ones lead to their bundles from g.init_states, the others from the
  // edge that reaches them (below).
  Bitset& reached = out.pairs;
  reached = Bitset(std::size_t(n0) << mb);
  out.memory_bits = mb;
  auto state_of = [&](StateId s, std::uint32_t m) {
    const std::uint32_t q = static_cast<std::uint32_t>((std::size_t(s) << mb) | m);
    reached.set(q);
    return q;
  };
  const std::uint32_t init_flip = mutation == ProductMutation::WrongInitialMemory ? 1u : 0u;
  g.init_groups.assign(1, 0);
  if (memory_init) {
    // previous's initial states, each with the memory values θs allows.
    std::vector<std::uint32_t> allowed;
    std::vector<Word> v(W1);
    for (std::uint32_t m = 0; m < (1u << mb); ++m) {
      std::fill(v.begin(), v.end(), Word{0});
      set_memory(v.data(), m);
      bool ok = true;
      for (FormulaId f : *memory_init) {
        const FormulaId r = eval.residual(f, v.data());
        if (eval.residuals().node(r).op == Op::False) ok = false;
        else if (eval.residuals().node(r).op != Op::True) {
          why = "an initial condition of a memory member reads more than the memory";
          return false;
        }
      }
      if (ok) allowed.push_back(m);
    }
    for (std::size_t grp = 0; grp < previous.num_init_groups(); ++grp) {
      const Valuation x = previous.init_input(static_cast<std::uint32_t>(grp));
      g.init_inputs.insert(g.init_inputs.end(), x.begin(), x.end());
      g.init_inputs.resize(g.init_inputs.size() + (W1 - W0), 0);
      for (std::uint32_t k = previous.init_groups[grp]; k < previous.init_groups[grp + 1]; ++k)
        for (std::uint32_t m : allowed) g.init_states.push_back(state_of(previous.init_states[k], m ^ init_flip));
      g.init_groups.push_back(static_cast<std::uint32_t>(g.init_states.size()));
    }
  } else {
    // next's initial states, found by their old part in previous.
    const auto groups = initial_valuations(ctx, eval);
    std::vector<Word> keys;
    const Word last_word_mask = previous_vars % 64 ? (Word{1} << (previous_vars % 64)) - 1 : ~Word{0};
    for (const auto& [x, list] : groups)
      for (const ValuationKey& v : list)
        for (std::size_t w = 0; w < W0; ++w) keys.push_back(w + 1 == W0 ? v[w] & last_word_mask : v[w]);
    const std::vector<StateId> found = find_states(previous, keys);
    if (std::find(found.begin(), found.end(), kNone) != found.end()) {
      why = "an initial state of the new spec is not a state of the previous game";
      return false;
    }
    auto memory_of = [&](const Word* v) {
      std::uint32_t m = 0;
      for (std::size_t j = 0; j < mb; ++j)
        m |= std::uint32_t((v[updates[j].var / 64] >> (updates[j].var % 64)) & 1u) << j;
      return m;
    };
    std::size_t k = 0;
    for (const auto& [x, list] : groups) {
      g.init_inputs.insert(g.init_inputs.end(), x.begin(), x.end());
      std::set<StateId> in_group;
      for (const ValuationKey& v : list) {
        const StateId p = state_of(found[k++], memory_of(v.data()) ^ init_flip);
        if (!ctx.dedupe || in_group.insert(p).second) g.init_states.push_back(p);
      }
      g.init_groups.push_back(static_cast<std::uint32_t>(g.init_states.size()));
    }
  }

  // A product bundle: a value of next's key, an old bundle split by the
  // split variables; its choices are the old bundle's.
  struct ProductBundle {
    BundleId old_bundle;
    std::uint32_t m_constant = 0;        // the memory bits whose update is constant here
    std::array<const Bitset*, 4> sets{};  // else: the old successors where update j holds
    // m' = m_start ^ (each read j's set bit at t) << j: m_constant with
    // each non-constant j's negation, so an edge tests only the sets.
    std::uint32_t m_start = 0;
    std::uint32_t num_read = 0;
    std::array<std::uint8_t, 4> read{};
  };
  // A residual of an update, over next values only, as the set of previous
  // states t where it holds: word-wise on previous's columns, once per
  // residual; then an edge costs one bit test.
  std::map<FormulaId, Bitset> update_sets;
  std::vector<Word> current(W1);
  const std::uint32_t memory_mask = (1u << mb) - 1;
  auto load = [&](std::uint32_t q) {
    const Word* from = previous.valuations.data() + std::size_t(q >> mb) * W0;
    for (std::size_t w = 0; w < W0; ++w) current[w] = from[w];
    for (std::size_t w = W0; w < W1; ++w) current[w] = 0;
    set_memory(current.data(), q & memory_mask);
  };
  // The dense key of pair q: its old bundle, then its values of the split
  // variables (a memory bit from q, an old variable from s's valuation).
  std::vector<std::uint32_t> split_memory_bit(split.size(), kNone);
  bool split_reads_old = false;
  for (std::size_t i = 0; i < split.size(); ++i) {
    if (split[i] >= previous_vars) split_memory_bit[i] = static_cast<std::uint32_t>(split[i] - previous_vars);
    else split_reads_old = true;
  }
  auto key_of = [&](std::uint32_t q) {
    const StateId s = q >> mb;
    std::size_t key = previous.state_bundle[s];
    for (std::size_t i = 0; i < split.size(); ++i) {
      const VarId v = split[i];
      const Word bit = split_memory_bit[i] != kNone ? (q >> split_memory_bit[i]) & 1u
                                                     : (previous.valuations[std::size_t(s) * W0 + v / 64] >> (v % 64)) & 1u;
      key = (key << 1) | bit;
    }
    return key;
  };
  // The mutation: m' of update j flipped on one edge, the first of the
  // first bundle made whose update j is not constant (mutated_key during
  // the sweep, mutated_bundle after the numbering).
  std::atomic<std::size_t> mutated_key{~std::size_t{0}};
  std::uint32_t mutated_bundle = kNone;
  std::size_t mutated_update = 0;
  auto next_memory = [&](const ProductBundle& pb, StateId t, bool first_edge, std::uint32_t b) {
    std::uint32_t m = pb.m_start;
    for (std::uint32_t k = 0; k < pb.num_read; ++k) m ^= std::uint32_t{pb.sets[pb.read[k]]->test(t)} << pb.read[k];
    if (first_edge && b == mutated_bundle) m ^= 1u << mutated_update;
    return m;
  };

  // Which pairs and which bundles are reached: a sweep over the bundles,
  // in parallel (tbb::parallel_for_each; a bundle's moves are its old
  // bundle's, so each is scanned once, fed when the first of its pairs is
  // met). A pair is marked in a bitset (an eighth of a byte per pair: it
  // stays in cache where a table of ids would not); a key is claimed in
  // bundle_of by a compare-and-swap, and the claimer makes the bundle (the
  // update's residual, under a lock: the evaluator is one) and feeds its
  // scan. Both sets are the same in any order, so the product is the same
  // on any number of threads: states are numbered by (old state, memory),
  // the bundles by key after the sweep (below). (The serial queue of
  // bundles it replaces numbered them as met: at 4.18 M states its 1,572
  // bundles have about 8,000 edges each, work enough per task.)
  constexpr std::uint32_t kClaimed = kNone - 1;
  std::vector<std::uint32_t> bundle_of(std::size_t(nb0) << split.size(), kNone);  // (old bundle, split bits) → bundle
  struct Made {
    std::size_t key;
    std::uint32_t pair;  // a pair of the key (its valuation gives the key's values)
    ProductBundle pb;
  };
  std::vector<Made> made;
  std::mutex make_mutex;
  // make(q, key, out): q's bundle when this call claims its key (a copy in
  // out, the caller's to feed); false when another claimed it first.
  auto made_already = [&](std::size_t key) {
    return std::atomic_ref<std::uint32_t>(bundle_of[key]).load(std::memory_order_relaxed) != kNone;
  };
  auto make = [&](std::uint32_t q, std::size_t key, Made& out_made) {
    std::uint32_t expected = kNone;
    if (!std::atomic_ref<std::uint32_t>(bundle_of[key])
             .compare_exchange_strong(expected, kClaimed, std::memory_order_relaxed))
      return false;
    const std::lock_guard<std::mutex> lock(make_mutex);
    load(q);
    ProductBundle pb;
    pb.old_bundle = previous.state_bundle[q >> mb];
    for (std::size_t j = 0; j < mb; ++j) {
      const FormulaId r = eval.residual(updates[j].update, current.data());
      const Op op = eval.residuals().node(r).op;
      if (op == Op::True || op == Op::False) {
        pb.m_constant |= std::uint32_t((op == Op::True) != updates[j].negated) << j;
        continue;
      }
      auto it = update_sets.find(r);
      // A set's columns may be computed by a parallel loop: isolated, so
      // that this thread, holding the lock, takes no other sweep task
      // (which could wait for the lock) while it waits for the loop.
      if (it == update_sets.end())
        tbb::this_task_arena::isolate([&] {
          it = update_sets.emplace(r, states_satisfying(eval.residuals(), r, previous, previous_columns)).first;
        });
      pb.sets[j] = &it->second;
      pb.m_start |= std::uint32_t{updates[j].negated} << j;
      pb.read[pb.num_read++] = static_cast<std::uint8_t>(j);
      if (mutation == ProductMutation::WrongUpdateOnOneEdge && mutated_key.load() == ~std::size_t{0})
        mutated_update = j, mutated_key.store(key, std::memory_order_release);
    }
    pb.m_start |= pb.m_constant;
    made.push_back({key, q, pb});
    out_made = made.back();
    return true;
  };
  // Every initial pair is in g.init_states, marked already: no queue of
  // them (8 MiB of fresh memory at 4.18 M states). Their bundles, made in
  // parallel, are the sweep's first items.
  std::vector<Made> first_items;
  {
    std::mutex first_mutex;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.init_states.size(), 4096), [&](const auto& r) {
      std::vector<Made> mine;
      Made m;
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        if (const std::size_t key = key_of(g.init_states[i]); !made_already(key) && make(g.init_states[i], key, m))
          mine.push_back(m);
      if (mine.empty()) return;
      const std::lock_guard<std::mutex> lock(first_mutex);
      first_items.insert(first_items.end(), mine.begin(), mine.end());
    });
  }
  // Each thread marks the pairs in a bitset of its own, first the initial
  // ones: an atomic or per pair (4.2 M at 4.18 M states), its cache lines
  // moving between the cores, made the sweep twice as slow as the serial
  // queue. A pair two threads meet is looked up twice (one claim wins);
  // the bitsets are joined after the sweep.
  tbb::enumerable_thread_specific<Bitset> marked(reached);
  tbb::parallel_for_each(first_items.begin(), first_items.end(), [&](const Made& item, tbb::feeder<Made>& feeder) {
    Bitset& mine = marked.local();
    const ProductBundle& pb = item.pb;
    const ChoiceId c_begin = previous.bundle_choices[pb.old_bundle], c_end = previous.bundle_choices[pb.old_bundle + 1];
    if (c_begin == c_end) return;
    const bool mutated = item.key == mutated_key.load(std::memory_order_acquire);
    const EdgeId e_begin = previous.choice_edges[c_begin], e_end = previous.choice_edges[c_end];
    Made m;
    for (EdgeId e = e_begin; e < e_end; ++e) {
      const StateId t = previous.successors[e];
      // The bundle of a pair met is a random read: fetched ahead.
      if (e + 8 < e_end) __builtin_prefetch(previous.state_bundle.data() + previous.successors[e + 8]);
      std::uint32_t nm = pb.m_start;
      for (std::uint32_t k = 0; k < pb.num_read; ++k) nm ^= std::uint32_t{pb.sets[pb.read[k]]->test(t)} << pb.read[k];
      if (mutated && e == e_begin) nm ^= 1u << mutated_update;
      const std::uint32_t q = static_cast<std::uint32_t>((std::size_t(t) << mb) | nm);
      Word& word = mine.word(q / 64);
      const Word bit = Word{1} << (q % 64);
      if (word & bit) continue;
      word |= bit;
      // Most pairs land in a bundle already made: tested here, inline.
      std::size_t key;
      if (split_reads_old) {
        key = key_of(q);
      } else {
        key = previous.state_bundle[t];
        for (std::uint32_t b : split_memory_bit) key = (key << 1) | ((q >> b) & 1u);
      }
      if (!made_already(key) && make(q, key, m)) feeder.add(m);
    }
  });
  first_items = {};
  for (const Bitset& one : marked)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, reached.num_words(), 4096), [&](const auto& r) {
      for (std::size_t w = r.begin(); w != r.end(); ++w) reached.word(w) |= one.word(w);
    });

  // The bundles numbered by key: the same numbering whatever order the
  // sweep took. Previous bundles split by a variable next's key no longer
  // holds (an edge goal gone) are one bundle here, with the choices of the
  // first of them by key: they have the same moves (the sweep scanned each,
  // meeting the same pairs).
  std::sort(made.begin(), made.end(), [](const Made& a, const Made& b) { return a.key < b.key; });
  std::vector<ProductBundle> bundles;
  std::vector<std::size_t> bundle_key;  // the key of each bundle (its least, when it merges several)
  bundles.reserve(made.size());
  bundle_key.reserve(made.size());
  {
    std::map<ValuationKey, std::uint32_t> bundle_by_key;
    for (const Made& m : made) {
      load(m.pair);
      ValuationKey masked(current);
      for (std::size_t w = 0; w < W1; ++w) masked[w] &= ctx.key_mask[w];
      const auto [at, fresh] = bundle_by_key.emplace(std::move(masked), static_cast<std::uint32_t>(bundles.size()));
      bundle_of[m.key] = at->second;
      if (!fresh) continue;
      if (m.key == mutated_key.load()) mutated_bundle = at->second;
      bundles.push_back(m.pb);
      bundle_key.push_back(m.key);
    }
    // The mutation: state → bundle (below) reads the numbering reversed.
    if (mutation == ProductMutation::BundleNumbersReversed)
      for (const Made& m : made) bundle_of[m.key] = static_cast<std::uint32_t>(bundles.size() - 1) - bundle_of[m.key];
  }
  // bundle → states read off previous's lists (below) when each bundle is
  // one key over one old bundle, told apart by memory bits only.
  const bool lists_from_previous = bundles.size() == made.size() && !split_reads_old &&
                                   mutation != ProductMutation::BundleNumbersReversed &&
                                   previous.bundle_states.size() == nb0 + 1 && previous.bundle_state_ids.size() == n0;
  made = {};
  // Numbering: by (old state, memory), so the product keeps the previous
  // game's BFS order; the id of q is its rank among the reached pairs.
  std::vector<std::uint32_t>& rank = out.rank;
  rank.assign(reached.num_words() + 1, 0);
  for (std::size_t w = 0; w < reached.num_words(); ++w)
    rank[w + 1] = rank[w] + static_cast<std::uint32_t>(std::popcount(reached.word(w)));
  const std::size_t n = rank[reached.num_words()];
  auto id_of = [&](std::uint32_t q) {
    const Word below = reached.word(q / 64) & ((Word{1} << (q % 64)) - 1);
    return static_cast<StateId>(rank[q / 64] + static_cast<std::uint32_t>(std::popcount(below)));
  };
  for (StateId& q : g.init_states) q = id_of(q);
  // The big arrays are each filled completely by a parallel loop below.
  g.state_bundle.resize_for_overwrite(n);
  g.valuations.resize_for_overwrite(n * W1);
  // The bundles' sizes, counted per thread, for bundle → states.
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> bundle_sizes(
      std::vector<std::uint32_t>(lists_from_previous ? bundles.size() : 0, 0));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, reached.num_words(), 1024), [&](const auto& r) {
    std::vector<std::uint32_t>& sizes = bundle_sizes.local();
    for (std::size_t w = r.begin(); w != r.end(); ++w) {
      std::size_t id = rank[w];
      for (Word bits = reached.word(w); bits; bits &= bits - 1, ++id) {
        const std::uint32_t q = static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(bits)));
        const StateId s = q >> mb;
        Word* val = g.valuations.data() + id * W1;
        const Word* from = previous.valuations.data() + std::size_t(s) * W0;
        for (std::size_t k = 0; k < W0; ++k) val[k] = from[k];
        for (std::size_t k = W0; k < W1; ++k) val[k] = 0;
        set_memory(val, q & memory_mask);
        std::size_t key = previous.state_bundle[s];
        for (VarId x : split) key = (key << 1) | ((val[x / 64] >> (x % 64)) & 1u);
        g.state_bundle[id] = bundle_of[key];
        if (lists_from_previous) ++sizes[bundle_of[key]];
      }
    }
  });

  // The levels: bundle b's choices are its old bundle's, in order; the
  // offsets first, then every bundle filled in parallel.
  const std::size_t nb = bundles.size();
  g.bundle_choices.assign(nb + 1, 0);
  std::vector<EdgeId> bundle_edges(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    const BundleId ob = bundles[b].old_bundle;
    const ChoiceId c0 = previous.bundle_choices[ob], c1 = previous.bundle_choices[ob + 1];
    g.bundle_choices[b + 1] = g.bundle_choices[b] + (c1 - c0);
    bundle_edges[b + 1] = bundle_edges[b] + (previous.choice_edges[c1] - previous.choice_edges[c0]);
  }
  const std::size_t num_choices = g.bundle_choices[nb];
  g.choice_edges.resize_for_overwrite(num_choices + 1);
  g.choice_edges[num_choices] = bundle_edges[nb];
  g.choice_bundle.resize_for_overwrite(num_choices);
  out.bundle_origin.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) out.bundle_origin[b] = bundles[b].old_bundle;
  g.successors.resize_for_overwrite(bundle_edges[nb]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      const ProductBundle& pb = bundles[b];
      const ChoiceId c0 = previous.bundle_choices[pb.old_bundle];
      const EdgeId e0 = previous.choice_edges[c0];
      for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c) {
        const ChoiceId oc = c0 + (c - g.bundle_choices[b]);
        g.choice_edges[c] = bundle_edges[b] + (previous.choice_edges[oc] - e0);
        g.choice_bundle[c] = static_cast<BundleId>(b);
      }
      const EdgeId e_end = previous.choice_edges[previous.bundle_choices[pb.old_bundle + 1]];
      EdgeId out_e = bundle_edges[b];
      for (EdgeId e = e0; e < e_end; ++e, ++out_e) {
        const StateId t = previous.successors[e];
        const std::uint32_t q = static_cast<std::uint32_t>((std::size_t(t) << mb) |
                                                           next_memory(pb, t, e == e0, static_cast<std::uint32_t>(b)));
        g.successors[out_e] = id_of(q);
      }
    }
  });
  bundle_of = {};
  // bundle → states, in state order as build_indexes()
  // (enumerate_indexes.cpp) makes them by a counting sort. When bundle b
  // is the pairs of one old bundle with given memory bits, its list is the
  // old bundle's (in state order) with those bits, where reached: written
  // in parallel over the bundles, where the counting sort runs on one
  // thread.
  if (lists_from_previous) {
    g.bundle_states.assign(nb + 1, 0);
    for (const std::vector<std::uint32_t>& sizes : bundle_sizes)
      for (std::size_t b = 0; b < nb; ++b) g.bundle_states[b + 1] += sizes[b];
    for (std::size_t b = 0; b < nb; ++b) g.bundle_states[b + 1] += g.bundle_states[b];
    g.bundle_state_ids.resize_for_overwrite(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), [&](const auto& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        // The memory bits the key fixes: split[i]'s is bit split.size() - 1 - i of the key.
        std::uint32_t fixed = 0, value = 0;
        for (std::size_t i = 0; i < split.size(); ++i) {
          fixed |= 1u << split_memory_bit[i];
          value |= std::uint32_t((bundle_key[b] >> (split.size() - 1 - i)) & 1u) << split_memory_bit[i];
        }
        if (mutation == ProductMutation::BundleListsAnyMemory) fixed = value = 0;
        const BundleId ob = bundles[b].old_bundle;
        StateId* out_id = g.bundle_state_ids.data() + g.bundle_states[b];
        StateId* const end = g.bundle_state_ids.data() + g.bundle_states[b + 1];
        for (std::uint32_t k = previous.bundle_states[ob]; k < previous.bundle_states[ob + 1]; ++k) {
          const std::uint32_t q = previous.bundle_state_ids[k] << mb;
          const Word pairs = (reached.word(q / 64) >> (q % 64)) & ((Word{1} << (std::size_t{1} << mb)) - 1);
          if (!pairs) continue;
          StateId id = id_of(q);
          // (The bound holds but under the mutation, whose lists take too many.)
          for (Word p = pairs; p; p &= p - 1, ++id)
            if ((static_cast<std::uint32_t>(std::countr_zero(p)) & fixed) == value && out_id != end) *out_id++ = id;
        }
      }
    });
  } else {
    index_bundle_states(g);
  }
  // state → predecessor choices, from previous's: the edges into (t, m')
  // are the edges c → t of previous, once for each product bundle over c's
  // bundle whose update sends them to m'. So t's lists are read off t's
  // old list, in product-state order: sequential reads and writes, where a
  // counting sort over the successors scatters into an array of the edges'
  // size. Each list is then sorted, so that it is in choice order as
  // build_indexes() (enumerate_indexes.cpp) makes it.
  //
  // What an old entry needs, in two small arrays: per old bundle (the
  // entry's choice's, in previous's choice_bundle), its product bundles
  // (a range of `over`); per product bundle, its choice base (product
  // choice = base + old choice, mod 2^32) and its update.
  // An entry of `over` in 8 bytes (the array is read at random, once per
  // product edge): code = the constant memory bits, then per update j, in
  // 7 bits from bit 4 + 7j, 1 + the index of its set in update_list (0:
  // constant). With more than 64 sets, over_sets holds the indices.
  struct Over {
    std::uint32_t base;
    std::uint32_t code;
  };
  std::vector<const Bitset*> update_list;  // the distinct residual sets
  std::vector<std::uint32_t> over_begin(nb0 + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) ++over_begin[bundles[b].old_bundle + 1];
  for (std::size_t ob = 0; ob < nb0; ++ob) over_begin[ob + 1] += over_begin[ob];
  std::vector<std::array<std::uint32_t, 4>> set_of(nb);
  {
    std::map<const Bitset*, std::uint32_t> set_index;
    for (std::size_t b = 0; b < nb; ++b)
      for (std::size_t j = 0; j < mb; ++j)
        if (const Bitset* set = bundles[b].sets[j]) {
          const auto [it, fresh] = set_index.emplace(set, static_cast<std::uint32_t>(update_list.size()));
          if (fresh) update_list.push_back(set);
          set_of[b][j] = it->second;
        }
  }
  const bool sets_fit = update_list.size() <= 64;  // their bits at t in one word
  std::vector<Over> over(nb);
  std::vector<std::uint32_t> over_bundle(nb);  // read for the mutation only
  std::vector<std::array<std::uint32_t, 4>> over_sets(sets_fit ? 0 : nb);
  {
    std::vector<std::uint32_t> cursor(over_begin.begin(), over_begin.end() - 1);
    for (std::size_t b = 0; b < nb; ++b) {
      const ProductBundle& pb = bundles[b];
      const std::uint32_t i = cursor[pb.old_bundle]++;
      Over& o = over[i];
      o.base = g.bundle_choices[b] - previous.bundle_choices[pb.old_bundle];
      o.code = pb.m_constant;
      for (std::size_t j = 0; j < mb; ++j)
        if (pb.sets[j]) o.code |= (sets_fit ? set_of[b][j] + 1 : 1u) << (4 + 7 * j);
      over_bundle[i] = static_cast<std::uint32_t>(b);
      if (!sets_fit) over_sets[i] = set_of[b];
    }
  }
  set_of = {};
  const bool wrong_predecessors = mutation == ProductMutation::WrongPredecessors;
  auto over_end = [&](std::uint32_t ob) {
    return wrong_predecessors ? std::min(over_begin[ob] + 1, over_begin[ob + 1]) : over_begin[ob + 1];
  };
  // The most product bundles over one previous bundle: t's entries are at
  // most this many per old entry.
  std::size_t max_over = 0;
  for (std::size_t ob = 0; ob < nb0; ++ob) max_over = std::max<std::size_t>(max_over, over_end(static_cast<std::uint32_t>(ob)) - over_begin[ob]);
  // The previous bundle of an old entry's choice, which previous's
  // choice_bundle holds, read at random once per old entry (3.2 MB at
  // 2.18 M previous states, out of cache): a bundle's choices are
  // consecutive, so a table of the bundle at every 2^shift-th choice, with
  // about one entry per bundle (50 KB there), and a search of the offsets
  // between a block's first bundle and the next block's (most often the
  // same bundle) give it from memory that stays in cache (the predecessor
  // passes 10–15 % faster, warm, one thread, 4.18 M states).
  unsigned block_shift = 0;
  while (block_shift < 20 && (previous.num_choices() >> (block_shift + 1)) >= nb0) ++block_shift;
  std::vector<std::uint32_t> bundle_at_block((previous.num_choices() >> block_shift) + 2, 0);
  for (std::size_t ob = 0, block = 0; block < bundle_at_block.size(); ++block) {
    while (ob + 1 < nb0 && previous.bundle_choices[ob + 1] <= (block << block_shift)) ++ob;
    bundle_at_block[block] = static_cast<std::uint32_t>(ob);
  }
  auto bundle_of_choice = [&](ChoiceId oc) {
    const std::size_t block = oc >> block_shift;
    std::uint32_t ob = bundle_at_block[block];
    const std::uint32_t last = bundle_at_block[block + 1];
    if (last - ob > 8) {
      const ChoiceId* offsets = previous.bundle_choices.data();
      return static_cast<std::uint32_t>(std::upper_bound(offsets + ob + 1, offsets + last + 1, oc) - offsets - 1);
    }
    while (oc >= previous.bundle_choices[ob + 1]) ++ob;
    return ob;
  };
  // The product ids of t's pairs: consecutive, from the rank of (t, 0).
  auto memory_bits = [&](StateId t) {
    const std::uint32_t q = static_cast<std::uint32_t>(std::size_t(t) << mb);
    const std::uint32_t pairs = 1u << mb;  // t's pairs: 2^mb bits, within one word (2^mb divides 64)
    return static_cast<std::uint32_t>((reached.word(q / 64) >> (q % 64)) & ((std::uint64_t{1} << pairs) - 1));
  };
  // The memory an edge into t gets from over entry i, given update_list's
  // bits at t (at_t, when the sets fit in a word).
  auto next_memory_at = [&](std::uint32_t i, std::uint64_t at_t, StateId t) {
    const std::uint32_t code = over[i].code;
    std::uint32_t m = code & 15u;
    for (std::size_t j = 0; j < mb; ++j)
      if (const std::uint32_t set = (code >> (4 + 7 * j)) & 127u) {
        const bool value = sets_fit ? (at_t >> (set - 1)) & 1u : update_list[over_sets[i][j]]->test(t);
        m |= std::uint32_t(value != updates[j].negated) << j;
      }
    return m;
  };
  // With few sets (one in the mailbot's), that memory for every over entry
  // and every value of at_t, made once: decoding the update per entry was
  // the hottest part of the loop (perf, 4.18 M states).
  const bool tabled = sets_fit && (std::uint64_t(nb) << update_list.size()) <= (std::uint64_t{1} << 22);
  const std::uint64_t rows = std::uint64_t{1} << (tabled ? update_list.size() : 0);
  std::vector<std::uint8_t> memory_table(tabled ? nb * rows : 0);
  for (std::size_t row = 0, at = 0; at < memory_table.size(); ++row)
    for (std::uint32_t i = 0; i < nb; ++i, ++at)
      memory_table[at] = static_cast<std::uint8_t>(next_memory_at(i, row, 0));
  // t's entries written in t's block, per pair in choice order. One scan:
  // where a block starts is the count of the entries before it (each old
  // entry, once per product bundle over its bundle), which parallel_scan's
  // pre-scan counts only for the ranges it splits off to another thread,
  // where two passes (count, then fill) read every old entry twice. The
  // product has one entry per edge (fewer under WrongPredecessors: the
  // array is cut to the count).
  g.pred_begin.resize_for_overwrite(n + 1);
  g.pred_choices.resize_for_overwrite(bundle_edges[nb]);
  // Small games in ranges of a few states, so that their tests see the
  // pre-scan run when another thread takes a range.
  const std::size_t pred_grain = std::clamp<std::size_t>(n0 / 64, 1, 4096);
  const std::uint32_t num_entries = tbb::parallel_scan(
      tbb::blocked_range<std::size_t>(0, n0, pred_grain), std::uint32_t{0},
      [&](const tbb::blocked_range<std::size_t>& r, std::uint32_t at, bool final_scan) {
        if (!final_scan) {
          for (std::size_t t = r.begin(); t != r.end(); ++t) {
            if (!memory_bits(static_cast<StateId>(t))) continue;
            for (std::uint32_t k = previous.pred_begin[t]; k < previous.pred_begin[t + 1]; ++k) {
              const std::uint32_t ob = bundle_of_choice(previous.pred_choices[k]);
              at += over_end(ob) - over_begin[ob];
            }
          }
          // The mutation's count stays within the array: the blocks after it start early.
          return mutation == ProductMutation::PrescanMiscount && at > 0 ? at - 1 : at;
        }
        // t's entries, each with its memory value m' (its pair), gathered
        // in one flat run (a list per m' cost a push_back's load and store
        // of that list's end per entry: the loop's hottest instructions,
        // perf, 4.18 M states); then per pair its entries, copied out and
        // sorted into choice order. (One sort of all (m', choice) keys moved
        // the entries of one m' past the other's: sorting per m' took its
        // shifts 69 → 23 M instructions over the products to 2.18 M states.)
        std::vector<ChoiceId> gathered;
        std::vector<std::uint8_t> gathered_memory;
        const bool gather_one_memory = mutation == ProductMutation::GatherOneMemory;
        for (std::size_t t = r.begin(); t != r.end(); ++t) {
          const std::uint32_t bits = memory_bits(static_cast<StateId>(t));
          if (!bits) continue;
          std::uint64_t at_t = 0;  // update_list's bits at t
          if (sets_fit)
            for (std::size_t i = 0; i < update_list.size(); ++i) at_t |= std::uint64_t{update_list[i]->test(t)} << i;
          const std::uint64_t row = mutation == ProductMutation::WrongMemoryTable ? ~at_t & (rows - 1) : at_t;
          const std::uint8_t* memory_row = tabled ? memory_table.data() + row * nb : nullptr;
          const std::size_t bound = std::size_t(previous.pred_begin[t + 1] - previous.pred_begin[t]) * max_over;
          if (gathered.size() < bound) gathered.resize(bound), gathered_memory.resize(bound);
          ChoiceId* const list = gathered.data();
          std::uint8_t* const list_memory = gathered_memory.data();
          std::size_t count = 0;
          for (std::uint32_t k = previous.pred_begin[t]; k < previous.pred_begin[t + 1]; ++k) {
            const ChoiceId oc = previous.pred_choices[k];
            const std::uint32_t ob = bundle_of_choice(oc);
            // The mutated edge (the first of its bundle): the edges pass flips it.
            const bool first_edge = mutated_bundle != kNone && oc == previous.bundle_choices[ob] &&
                                    previous.successors[previous.choice_edges[oc]] == t;
            for (std::uint32_t i = over_begin[ob], end = over_end(ob); i < end; ++i, ++count) {
              std::uint32_t m = tabled ? memory_row[i] : next_memory_at(i, at_t, static_cast<StateId>(t));
              if (first_edge && over_bundle[i] == mutated_bundle) m ^= 1u << mutated_update;
              if (gather_one_memory) m = 0;
              list[count] = over[i].base + oc;
              list_memory[count] = static_cast<std::uint8_t>(m);
            }
          }
          // An entry whose pair is not reached (none, but under
          // WrongMemoryTable) is dropped.
          StateId id = id_of(static_cast<std::uint32_t>(t << mb));
          for (std::uint32_t pairs = bits; pairs; pairs &= pairs - 1) {
            g.pred_begin[id++] = at;
            const std::uint8_t m = static_cast<std::uint8_t>(std::countr_zero(pairs));
            ChoiceId* const first = g.pred_choices.data() + at;
            std::size_t size = 0;
            for (std::size_t i = 0; i < count; ++i)
              if (list_memory[i] == m) first[size++] = list[i];
            at += static_cast<std::uint32_t>(size);
            if (size > 24) {
              std::sort(first, first + size);
            } else {  // a few: an insertion sort
              for (std::size_t i = 1; i < size; ++i) {
                const ChoiceId x = first[i];
                std::size_t j = i;
                for (; j > 0 && first[j - 1] > x; --j) first[j] = first[j - 1];
                first[j] = x;
              }
            }
          }
        }
        return at;
      },
      std::plus<std::uint32_t>());
  g.pred_begin[n] = num_entries;
  g.pred_choices.resize_for_overwrite(num_entries);
  return true;
}

namespace {

// Bit i of `bits` (i < 64 >> mb) copied to bits i·2^mb … i·2^mb + 2^mb − 1.
Word spread_to_pairs(Word bits, std::size_t mb) {
  if (mb == 1) {  // each bit of the low half to two (Morton order)
    Word x = bits & 0xffffffffu;
    x = (x | (x << 16)) & 0x0000ffff0000ffffull;
    x = (x | (x << 8)) & 0x00ff00ff00ff00ffull;
    x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0full;
    x = (x | (x << 2)) & 0x3333333333333333ull;
    x = (x | (x << 1)) & 0x5555555555555555ull;
    return x | (x << 1);
  }
  const Word copies = (Word{1} << (std::size_t{1} << mb)) - 1;
  Word out = 0;
  for (Word b = bits; b; b &= b - 1) out |= copies << (static_cast<std::size_t>(std::countr_zero(b)) << mb);
  return out;
}

// The bits of x at the set bits of mask, packed from bit 0. Most words of
// pairs are all reached, or their old states all out of the set.
Word extract_bits(Word x, Word mask) {
  if (mask == ~Word{0} || x == 0) return x;
#if defined(__BMI2__)
  return _pext_u64(x, mask);
#else
  Word out = 0;
  std::size_t k = 0;
  for (Word b = mask; b; b &= b - 1, ++k) out |= ((x >> std::countr_zero(b)) & 1u) << k;
  return out;
#endif
}

// The product's states as a bitset whose bits, over word w of the pairs,
// are the bits of pair_bits(w) (over the same 64 pairs) at the reached
// pairs, packed: the next popcount bits from the word's rank. A range of
// words of pairs writes the words of the result its bits fill alone by
// plain stores, each once, gathered in a register; the two at its ends,
// which a neighbouring range may share, by atomic or (an atomic or per
// word was most of a lift: perf, 4.18 M states).
template <class PairBits>
Bitset pack_reached(const ProductGame& product, const PairBits& pair_bits, bool plain_ends = false) {
  const Bitset& pairs = product.pairs;
  Bitset out(product.rank.empty() ? 0 : product.rank.back());
  constexpr std::size_t kBits = Bitset::kBits;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.num_words(), 1024), [&](const auto& r) {
    const std::size_t lo = product.rank[r.begin()], hi = product.rank[r.end()];
    std::size_t at_word = lo / kBits;
    Word gathered = 0;
    auto flush = [&] {
      if (!gathered) return;
      if (plain_ends || (at_word * kBits >= lo && (at_word + 1) * kBits <= hi))
        out.word(at_word) = gathered;  // this range's alone (under the mutation, every word)
      else
        std::atomic_ref<Word>(out.word(at_word)).fetch_or(gathered, std::memory_order_relaxed);
      gathered = 0;
    };
    for (std::size_t w = r.begin(); w != r.end(); ++w) {
      const Word reached = pairs.word(w);
      if (!reached) continue;
      const Word bits = extract_bits(pair_bits(w), reached);
      if (!bits) continue;
      const std::size_t at = product.rank[w], word = at / kBits, shift = at % kBits;
      if (word != at_word) flush(), at_word = word;
      gathered |= bits << shift;
      if (shift && (bits >> (kBits - shift))) {
        flush();
        at_word = word + 1;
        gathered = bits >> (kBits - shift);
      }
    }
    flush();
  });
  return out;
}

}  // namespace

Bitset lift_states(const Bitset& states, const ProductGame& product, bool mutation_plain_ends) {
  // A word of pairs holds the pairs of 64 >> mb consecutive old states:
  // their bits of `states`, each copied to its 2^mb pairs.
  const std::size_t mb = product.memory_bits;
  return pack_reached(product, [&](std::size_t w) {
    const std::size_t first_state = (w * Bitset::kBits) >> mb, per_word = Bitset::kBits >> mb;
    const Word old_bits = mb == 0 ? states.word(w)
                                  : (states.word(first_state / Bitset::kBits) >> (first_state % Bitset::kBits)) &
                                        ((Word{1} << per_word) - 1);
    return spread_to_pairs(old_bits, mb);
  }, mutation_plain_ends);
}

Bitset memory_column(const ProductGame& product, std::size_t j) {
  // Pair q holds memory q mod 2^mb, and a word of pairs starts at a multiple of 2^mb.
  Word pattern = 0;
  for (std::size_t p = 0; p < Bitset::kBits; ++p) pattern |= Word{(p >> j) & 1u} << p;
  return pack_reached(product, [&](std::size_t) { return pattern; });
}

Goal lift_goal(const Goal& goal, const GameGraph& previous, const ProductGame& product) {
  const GameGraph& g = product.game;
  Goal out;
  out.kind = goal.kind;
  if (goal.kind == Goal::Kind::State) {
    out.states = lift_states(goal.states, product);
  } else {
    out.edges = Bitset(g.num_edges());
    for (ChoiceId c = 0; c < g.num_choices(); ++c) {
      const BundleId b = g.choice_bundle[c];
      const ChoiceId oc = previous.bundle_choices[product.bundle_origin[b]] + (c - g.bundle_choices[b]);
      const EdgeId from = previous.choice_edges[oc];
      for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e)
        if (goal.edges.test(from + (e - g.choice_edges[c]))) out.edges.set(e);
    }
  }
  return out;
}

}  // namespace gr1x::enumeration
