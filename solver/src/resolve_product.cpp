// build_memory_product(): a memory member's game from the previous game's
// CSR arrays (resolve_product.hpp, docs/design.md §11).
#include "resolve_product.hpp"

#include <algorithm>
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
                          const std::vector<MemoryUpdate>& updates, ProductGame& out, SpecMasks& masks,
                          std::string& why, ProductMutation mutation) {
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
  // The initial states: next's, found by their old part in previous.
  const auto groups = initial_valuations(ctx, eval);
  std::vector<Word> keys;
  const Word last_word_mask = previous_vars % 64 ? (Word{1} << (previous_vars % 64)) - 1 : ~Word{0};
  for (const auto& [x, list] : groups)
    for (const ValuationKey& v : list) {
      for (std::size_t w = 0; w < W0; ++w) keys.push_back(w + 1 == W0 ? v[w] & last_word_mask : v[w]);
    }
  const std::vector<StateId> found = find_states(previous, keys);
  if (std::find(found.begin(), found.end(), kNone) != found.end()) {
    why = "an initial state of the new spec is not a state of the previous game";
    return false;
  }
  auto memory_of = [&](const Word* v) {
    std::uint32_t m = 0;
    for (std::size_t j = 0; j < mb; ++j) m |= std::uint32_t((v[updates[j].var / 64] >> (updates[j].var % 64)) & 1u) << j;
    return m;
  };

  GameGraph& g = out.game;
  g = GameGraph{};
  g.num_vars = ctx.num_vars;
  g.num_inputs = next.num_inputs();
  g.words_per_state = W1;
  g.state_variables = ctx.state_mask;
  g.merges_unread_variables = ctx.masking;
  g.bundle_variables = ctx.key_mask;

  std::vector<std::uint32_t> id_of(std::size_t(n0) << mb, kNone);  // (old state, memory) → product state
  std::vector<StateId>& origin = out.origin;
  origin.clear();
  std::vector<std::uint8_t> memory;
  auto state_of = [&](StateId s, std::uint32_t m) {
    std::uint32_t& slot = id_of[(std::size_t(s) << mb) | m];
    if (slot == kNone) {
      slot = static_cast<std::uint32_t>(origin.size());
      origin.push_back(s);
      memory.push_back(static_cast<std::uint8_t>(m));
    }
    return slot;
  };
  {
    g.init_groups.assign(1, 0);
    std::size_t k = 0;
    for (const auto& [x, list] : groups) {
      g.init_inputs.insert(g.init_inputs.end(), x.begin(), x.end());
      std::set<StateId> in_group;
      for (const ValuationKey& v : list) {
        std::uint32_t m = memory_of(v.data());
        if (mutation == ProductMutation::WrongInitialMemory) m ^= 1u;
        const StateId p = state_of(found[k++], m);
        if (!ctx.dedupe || in_group.insert(p).second) g.init_states.push_back(p);
      }
      g.init_groups.push_back(static_cast<std::uint32_t>(g.init_states.size()));
    }
  }

  // Breadth first, as the builder numbers states: a state's bundle is
  // expanded when the first of its states is met, and its successors are
  // numbered in edge order.
  std::vector<std::uint32_t> bundle_of(std::size_t(nb0) << split.size(), kNone);  // (old bundle, split bits) → bundle
  std::map<ValuationKey, std::uint32_t> bundle_by_key;
  std::vector<Word> current(W1), next_buffer(W1);
  std::vector<const detail::Program*> programs(mb);
  std::vector<int> constant(mb);  // -1: evaluate; 0/1: the update's value in this bundle
  bool mutated = mutation != ProductMutation::WrongUpdateOnOneEdge;
  g.bundle_choices.assign(1, 0);
  g.choice_edges.push_back(0);
  auto valuation_into = [&](StateId s, std::uint32_t m, Word* v) {
    std::copy_n(previous.valuations.data() + std::size_t(s) * W0, W0, v);
    std::fill(v + W0, v + W1, Word{0});
    for (std::size_t j = 0; j < mb; ++j)
      if ((m >> j) & 1u) v[updates[j].var / 64] |= Word{1} << (updates[j].var % 64);
  };
  for (std::size_t p = 0; p < origin.size(); ++p) {
    const StateId s = origin[p];
    const std::uint32_t m = memory[p];
    valuation_into(s, m, current.data());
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
    for (std::size_t j = 0; j < mb; ++j) {
      const FormulaId r = eval.residual(updates[j].update, current.data());
      const Op op = eval.residuals().node(r).op;
      constant[j] = op == Op::True ? 1 : op == Op::False ? 0 : -1;
      if (constant[j] < 0) programs[j] = &eval.program(r);
    }
    const BundleId old_bundle = previous.state_bundle[s];
    for (ChoiceId c = previous.bundle_choices[old_bundle]; c < previous.bundle_choices[old_bundle + 1]; ++c) {
      for (EdgeId e = previous.choice_edges[c]; e < previous.choice_edges[c + 1]; ++e) {
        const StateId t = previous.successors[e];
        const Word* tv = previous.valuations.data() + std::size_t(t) * W0;
        if (W1 != W0) {
          std::copy_n(tv, W0, next_buffer.data());
          tv = next_buffer.data();
        }
        std::uint32_t m_next = 0;
        for (std::size_t j = 0; j < mb; ++j) {
          bool value = constant[j] >= 0 ? constant[j] == 1 : programs[j]->evaluate(tv);
          if (!mutated && constant[j] < 0) value = !value, mutated = true;
          m_next |= std::uint32_t(value != updates[j].negated) << j;
        }
        g.successors.push_back(state_of(t, m_next));
      }
      g.choice_edges.push_back(static_cast<EdgeId>(g.successors.size()));
      g.choice_bundle.push_back(b);
    }
    g.bundle_choices.push_back(static_cast<ChoiceId>(g.choice_bundle.size()));
  }
  const std::size_t n = origin.size();
  id_of = {};
  bundle_of = {};
  bundle_by_key = {};
  g.valuations.resize(n * W1);
  for (std::size_t p = 0; p < n; ++p) valuation_into(origin[p], memory[p], g.valuations.data() + p * W1);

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
  return true;
}

}  // namespace gr1x::enumeration
