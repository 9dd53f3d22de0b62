// build_memory_product(): a memory member's game from the previous game's
// CSR arrays (resolve_product.hpp, docs/design.md §11).
#include "resolve_product.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "enumerate_context.hpp"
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
  const auto t0 = std::chrono::steady_clock::now();
  auto lap = [&](const char* what) {
    if (std::getenv("GR1X_RESOLVE_TIMES"))
      std::fprintf(stderr, "  %s %.4f\n", what, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  const EnumerationContext ctx(next, options);
  lap("context");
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
  lap("evaluator");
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

  // (old state, memory) → product state; LargeArrays take huge pages.
  LargeArray<std::uint32_t> id_of(std::size_t(n0) << mb, kNone);
  LargeArray<StateId>& origin = out.origin;
  std::vector<ChoiceId>& choice_origin = out.choice_origin;
  origin.clear();
  choice_origin.clear();
  origin.reserve(n0);
  LargeArray<std::uint8_t> memory;
  memory.reserve(n0);
  auto state_of = [&](StateId s, std::uint32_t m) {
    std::uint32_t& slot = id_of[(std::size_t(s) << mb) | m];
    if (slot == kNone) {
      slot = static_cast<std::uint32_t>(origin.size());
      origin.push_back(s);
      memory.push_back(static_cast<std::uint8_t>(m));
    }
    return slot;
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

  lap("initial");
  // Breadth first, as the builder numbers states: a state's bundle is
  // expanded when the first of its states is met, and its successors are
  // numbered in edge order.
  std::vector<std::uint32_t> bundle_of(std::size_t(nb0) << split.size(), kNone);  // (old bundle, split bits) → bundle
  std::map<ValuationKey, std::uint32_t> bundle_by_key;
  std::vector<Word> current(W1);
  // A residual of an update, over next values only, as the set of previous
  // states t where it holds: word-wise on previous's columns, once per
  // residual; then an edge costs one bit test.
  std::map<FormulaId, Bitset> update_sets;
  std::vector<const Bitset*> programs(mb);
  std::vector<int> constant(mb);  // -1: evaluate; 0/1: the update's value in this bundle
  bool mutated = mutation != ProductMutation::WrongUpdateOnOneEdge;
  g.state_bundle.reserve(n0);
  g.successors.reserve(previous.num_edges() << mb);
  g.choice_edges.reserve(previous.num_choices() + 1);
  g.choice_bundle.reserve(previous.num_choices());
  choice_origin.reserve(previous.num_choices());
  g.bundle_choices.assign(1, 0);
  g.choice_edges.push_back(0);
  for (std::size_t p = 0; p < origin.size(); ++p) {
    const StateId s = origin[p];
    const std::uint32_t m = memory[p];
    std::copy_n(previous.valuations.data() + std::size_t(s) * W0, W0, current.data());
    set_memory(current.data(), m);
    std::size_t key = previous.state_bundle[s];
    for (VarId v : split) key = (key << 1) | ((current[v / 64] >> (v % 64)) & 1u);
    std::uint32_t& b = bundle_of[key];
    if (b != kNone) {
      g.state_bundle.push_back(b);
      continue;
    }
    // A bundle is a value of next's key. Previous bundles split by a
    // variable next's key no longer holds (an edge goal gone) are one
    // bundle here, with the choices of the first of them met: they have the
    // same moves.
    ValuationKey masked(current);
    for (std::size_t w = 0; w < W1; ++w) masked[w] &= ctx.key_mask[w];
    const auto [at, fresh] = bundle_by_key.emplace(std::move(masked), static_cast<std::uint32_t>(g.num_bundles()));
    b = at->second;
    g.state_bundle.push_back(b);
    if (!fresh) continue;
    bool all_constant = true;
    std::uint32_t m_constant = 0;
    for (std::size_t j = 0; j < mb; ++j) {
      const FormulaId r = eval.residual(updates[j].update, current.data());
      const Op op = eval.residuals().node(r).op;
      constant[j] = op == Op::True ? 1 : op == Op::False ? 0 : -1;
      if (constant[j] < 0) {
        auto it = update_sets.find(r);
        if (it == update_sets.end())
          it = update_sets.emplace(r, states_satisfying(eval.residuals(), r, previous, previous_columns)).first;
        programs[j] = &it->second;
        all_constant = false;
      }
      else m_constant |= std::uint32_t((constant[j] == 1) != updates[j].negated) << j;
    }
    const BundleId old_bundle = previous.state_bundle[s];
    const ChoiceId c_begin = previous.bundle_choices[old_bundle], c_end = previous.bundle_choices[old_bundle + 1];
    if (all_constant) {
      // m' is the same on every edge (the update reads current values only):
      // the old lists, with one memory value.
      for (ChoiceId c = c_begin; c < c_end; ++c) {
        for (EdgeId e = previous.choice_edges[c]; e < previous.choice_edges[c + 1]; ++e)
          g.successors.push_back(state_of(previous.successors[e], m_constant));
        g.choice_edges.push_back(static_cast<EdgeId>(g.successors.size()));
        g.choice_bundle.push_back(b);
        choice_origin.push_back(c);
      }
    } else {
      for (ChoiceId c = c_begin; c < c_end; ++c) {
        for (EdgeId e = previous.choice_edges[c]; e < previous.choice_edges[c + 1]; ++e) {
          const StateId t = previous.successors[e];
          std::uint32_t m_next = 0;
          for (std::size_t j = 0; j < mb; ++j) {
            bool value = constant[j] >= 0 ? constant[j] == 1 : programs[j]->test(t);
            if (!mutated && constant[j] < 0) value = !value, mutated = true;
            m_next |= std::uint32_t(value != updates[j].negated) << j;
          }
          g.successors.push_back(state_of(t, m_next));
        }
        g.choice_edges.push_back(static_cast<EdgeId>(g.successors.size()));
        g.choice_bundle.push_back(b);
        choice_origin.push_back(c);
      }
    }
    g.bundle_choices.push_back(static_cast<ChoiceId>(g.choice_bundle.size()));
  }
  lap("bfs");
  const std::size_t n = origin.size();
  id_of = LargeArray<std::uint32_t>();
  bundle_of = {};
  bundle_by_key = {};
  g.valuations.resize(n * W1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const auto& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      Word* val = g.valuations.data() + p * W1;
      std::copy_n(previous.valuations.data() + std::size_t(origin[p]) * W0, W0, val);
      std::fill(val + W0, val + W1, Word{0});
      set_memory(val, memory[p]);
    }
  });
  lap("valuations");
  // bundle → states and state → predecessor choices, by counting sort, as
  // build_indexes() (enumerate_indexes.cpp) makes them.
  const std::size_t nb = g.num_bundles();
  g.bundle_states.assign(nb + 1, 0);
  for (BundleId b : g.state_bundle) ++g.bundle_states[b + 1];
  for (std::size_t b = 0; b < nb; ++b) g.bundle_states[b + 1] += g.bundle_states[b];
  g.bundle_state_ids.resize(n);
  {
    std::vector<std::uint32_t> fill(g.bundle_states.begin(), g.bundle_states.end() - 1);
    for (StateId q = 0; q < n; ++q) g.bundle_state_ids[fill[g.state_bundle[q]]++] = q;
  }
  g.pred_begin.assign(n + 1, 0);
  for (StateId t : g.successors) ++g.pred_begin[t + 1];
  for (std::size_t q = 0; q < n; ++q) g.pred_begin[q + 1] += g.pred_begin[q];
  g.pred_choices.resize(g.successors.size());
  for (ChoiceId c = 0; c < g.num_choices(); ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e)
      g.pred_choices[g.pred_begin[g.successors[e]]++] = c;
  for (std::size_t q = n; q > 0; --q) g.pred_begin[q] = g.pred_begin[q - 1];
  g.pred_begin[0] = 0;
  lap("indexes");
  return true;
}

Goal lift_goal(const Goal& goal, const GameGraph& previous, const ProductGame& product) {
  const GameGraph& g = product.game;
  Goal out;
  out.kind = goal.kind;
  if (goal.kind == Goal::Kind::State) {
    const std::size_t n = g.num_states();
    out.states = Bitset(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.states.num_words(), 256), [&](const auto& r) {
      for (std::size_t w = r.begin(); w != r.end(); ++w) {
        Bitset::Word bits = 0;
        const std::size_t begin = w * Bitset::kBits, end = std::min(n, begin + Bitset::kBits);
        for (std::size_t p = begin; p < end; ++p)
          bits |= Bitset::Word{goal.states.test(product.origin[p])} << (p - begin);
        out.states.word(w) = bits;
      }
    });
  } else {
    out.edges = Bitset(g.num_edges());
    for (ChoiceId c = 0; c < g.num_choices(); ++c) {
      const EdgeId from = previous.choice_edges[product.choice_origin[c]];
      for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e)
        if (goal.edges.test(from + (e - g.choice_edges[c]))) out.edges.set(e);
    }
  }
  return out;
}

}  // namespace gr1x::enumeration
