// label_graph() and spec_masks(): the enumerator's goal and initial-state
// steps (enumerate.cpp, enumerate_goals.cpp) run on a graph that exists.
#include "resolve_labels.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <set>
#include <unordered_map>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "enumerate_context.hpp"
#include "enumerate_partial_eval.hpp"
#include "gr1x/error.hpp"
#include "gr1x/resolve.hpp"

namespace gr1x::detail {
ResolveMutation g_mutation_value();  // resolve.cpp
}  // namespace gr1x::detail

namespace gr1x::enumeration {

SpecMasks spec_masks(const Spec& spec, bool merge_unread_variables) {
  BuildOptions options;
  options.merge_unread_variables = merge_unread_variables;
  const EnumerationContext ctx(spec, options);
  return {ctx.key_mask, ctx.state_mask};
}

std::vector<std::pair<ValuationKey, std::vector<ValuationKey>>> initial_valuations(const EnumerationContext& ctx,
                                                                                   PartialEvaluator& eval) {
  detail::MoveSearch env_init(eval.compiler(), ctx.num_vars), sys_init(eval.compiler(), ctx.num_vars);
  for (FormulaId f : ctx.spec.env_init) env_init.add_static(eval.compiler().pieces(eval.residual(f, nullptr)));
  for (FormulaId f : ctx.spec.sys_init) sys_init.add_static(eval.compiler().pieces(eval.residual(f, nullptr)));
  env_init.set_decision_slots(ctx.input_slots);
  sys_init.set_decision_slots(ctx.output_slots);
  std::vector<std::pair<ValuationKey, std::vector<ValuationKey>>> groups;
  ValuationKey x(ctx.words);
  env_init.enumerate(nullptr, nullptr, [&](const Word* xv) {
    for (std::size_t w = 0; w < ctx.words; ++w) x[w] = xv[w] & ctx.input_mask[w];
    groups.emplace_back(x, std::vector<ValuationKey>{});
    sys_init.enumerate(ctx.input_mask.data(), x.data(), [&](const Word* xy) {
      ValuationKey v(xy, xy + ctx.words);
      ctx.mask_state(v.data());
      groups.back().second.push_back(std::move(v));
      return true;
    });
    return true;
  });
  return groups;
}

std::vector<StateId> find_states(const GameGraph& graph, const std::vector<Word>& keys) {
  const std::size_t W = graph.words_per_state;
  const std::size_t num_keys = keys.size() / W;
  std::uint64_t mask = 15;
  while (mask + 1 < 2 * num_keys + 2) mask = mask * 2 + 1;
  constexpr std::uint32_t kFree = 0xffffffffu;
  std::vector<std::uint32_t> table(mask + 1, kFree);
  auto hash = [&](const Word* v) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::size_t w = 0; w < W; ++w) h = (h ^ v[w]) * 0xff51afd7ed558ccdull, h ^= h >> 32;
    return h;
  };
  // The key index of v (or, with add, v added as key k); kFree when absent.
  auto find = [&](const Word* v, std::uint32_t add) -> std::uint32_t {
    for (std::uint64_t i = hash(v) & mask;; i = (i + 1) & mask) {
      const std::uint32_t k = table[i];
      if (k == kFree) {
        if (add != kFree) table[i] = add;
        return add;
      }
      if (std::equal(v, v + W, keys.data() + std::size_t(k) * W)) return k;
    }
  };
  std::vector<std::uint32_t> first(num_keys);  // the first key equal to key k
  std::size_t missing = 0;
  for (std::uint32_t k = 0; k < num_keys; ++k) {
    first[k] = find(keys.data() + std::size_t(k) * W, k);
    missing += first[k] == k;
  }
  std::vector<StateId> found(num_keys, kFree);
  for (StateId s = 0; s < graph.num_states() && missing; ++s) {
    const std::uint32_t k = find(graph.valuations.data() + std::size_t(s) * W, kFree);
    if (k != kFree && found[k] == kFree) found[k] = s, --missing;
  }
  for (std::uint32_t k = 0; k < num_keys; ++k) found[k] = found[first[k]];
  return found;
}

namespace {

// out's initial states: θe's and θs's solutions looked up in graph.
bool find_initial_states(const EnumerationContext& ctx, PartialEvaluator& eval, const GameGraph& graph,
                         GameGraph& out, std::string& why) {
  const std::size_t W = ctx.words;
  // Initial states: looked up among the graph's states by valuation, in one
  // scan (find_states; a re-solve has one initial state, Eq. 4; a replay may
  // have many).
  const auto groups = initial_valuations(ctx, eval);
  std::vector<Word> keys;  // every wanted valuation, W words each, group by group
  for (const auto& [x, list] : groups)
    for (const ValuationKey& v : list) keys.insert(keys.end(), v.data(), v.data() + W);
  const std::vector<StateId> found = find_states(graph, keys);
  if (std::find(found.begin(), found.end(), StateId{0xffffffffu}) != found.end()) {  // find_states: absent
    why = "an initial state of the new spec is not a state of the previous game";
    return false;
  }
  out.init_groups.assign(1, 0);
  out.init_states.clear();
  out.init_inputs.clear();
  std::size_t next_key = 0;
  for (const auto& [x, list] : groups) {
    out.init_inputs.insert(out.init_inputs.end(), x.begin(), x.end());
    std::set<StateId> in_group;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const StateId s = found[next_key++];
      if (!ctx.dedupe || in_group.insert(s).second) out.init_states.push_back(s);
    }
    out.init_groups.push_back(static_cast<std::uint32_t>(out.init_states.size()));
  }

  return true;
}

// Transposes a 64×64 bit matrix in place: afterwards bit i of a[b] is what
// bit b of a[i] was (Hacker's Delight §7-3, least significant bit first).
void transpose64(std::uint64_t a[64]) {
  std::uint64_t m = 0x00000000FFFFFFFFull;
  for (int j = 32; j; j >>= 1, m ^= m << j)
    for (int k = 0; k < 64; k = ((k | j) + 1) & ~j) {
      const std::uint64_t t = ((a[k] >> j) ^ a[k | j]) & m;
      a[k] ^= t << j;
      a[k | j] ^= t;
    }
}

// Whether every state of a bundle has the same value of v: v keys the
// bundles (a bundle is one value of the key, GameGraph::bundle_variables).
bool keys_bundles(const GameGraph& graph, VarId v) {
  if (detail::g_mutation_value() == detail::ResolveMutation::BundleColumnAnyVariable) return true;
  return v / 64 < graph.bundle_variables.size() && ((graph.bundle_variables[v / 64] >> (v % 64)) & 1u);
}

// The column of a variable that keys the bundles: the states of the bundles
// where it is true, read off one state per bundle. It writes only the
// smaller side (the bundles where v is false, when v holds in most states),
// so a new room's column at 100 regions sets the bits of its one bundle
// (1/100 of the states) where a pass over the valuations reads them all.
Bitset column_from_bundles(const GameGraph& graph, VarId v) {
  const std::size_t num_bundles = graph.num_bundles();
  std::vector<char> value(num_bundles, 0);
  std::size_t true_states = 0;
  for (BundleId b = 0; b < num_bundles; ++b) {
    const std::uint32_t begin = graph.bundle_states[b], end = graph.bundle_states[b + 1];
    if (begin == end) continue;
    value[b] = graph.value(graph.bundle_state_ids[begin], v);
    if (value[b]) true_states += end - begin;
  }
  const bool most = 2 * true_states > graph.num_states();
  Bitset column(graph.num_states(), most);
  for (BundleId b = 0; b < num_bundles; ++b)
    if ((value[b] != 0) != most)
      for (std::uint32_t k = graph.bundle_states[b]; k < graph.bundle_states[b + 1]; ++k)
        column.assign(graph.bundle_state_ids[k], !most);
  return column;
}

// The columns of `vars` in `columns`: first those the graph's owner can
// derive (columns.derive); a variable that keys the bundles from the
// bundles (column_from_bundles); the other missing ones of a valuation
// word in one parallel pass over that word of the valuations, 64 states at a
// time by one bit transpose. (Computing all 64 columns of the word at once,
// for later goals, made the steps that cross into a new word about three
// times slower at 1.64 M states, for writing 13 MB of columns, and the
// others faster: per-variable keeps every step under the target.)
std::vector<std::shared_ptr<const Bitset>> columns_of(StateColumns& columns, const GameGraph& graph,
                                                      const std::vector<VarId>& vars) {
  const std::lock_guard<std::mutex> lock(columns.mutex);
  if (columns.of_var.size() < graph.num_vars) columns.of_var.resize(graph.num_vars);
  if (columns.derive)
    for (VarId v : vars)
      if (!columns.of_var.at(v)) columns.of_var[v] = columns.derive(v);
  for (VarId v : vars)
    if (!columns.of_var.at(v) && keys_bundles(graph, v))
      columns.of_var[v] = std::make_shared<const Bitset>(column_from_bundles(graph, v));
  std::vector<std::size_t> words;  // valuation words with a missing column
  for (VarId v : vars)
    if (!columns.of_var.at(v) && std::find(words.begin(), words.end(), v / 64) == words.end()) words.push_back(v / 64);
  const std::size_t n = graph.num_states(), W = graph.words_per_state;
  for (std::size_t q : words) {
    std::vector<std::size_t> bits;  // of word q, missing
    for (VarId v : vars)
      if (v / 64 == q && !columns.of_var[v] && std::find(bits.begin(), bits.end(), v % 64) == bits.end())
        bits.push_back(v % 64);
    const std::size_t count = bits.size();
    std::vector<Bitset> fresh(count, Bitset(n));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, fresh[0].num_words(), 64), [&](const auto& r) {
      std::uint64_t block[64];
      for (std::size_t w = r.begin(); w != r.end(); ++w) {
        const std::size_t begin = w * Bitset::kBits, end = std::min(n, begin + Bitset::kBits);
        const Word* val = graph.valuations.data() + q;
#if defined(__AVX512F__)
        // A full block: the wanted bits of 8 states at a time, one gather
        // and one test per bit, where the transpose computes all 64 rows
        // (11 letters' columns at 1.64 M states: about 4x fewer cycles).
        if (end - begin == Bitset::kBits) {
          const auto stride = static_cast<long long>(W);
          const __m512i index = _mm512_set_epi64(7 * stride, 6 * stride, 5 * stride, 4 * stride, 3 * stride,
                                                 2 * stride, stride, 0);
          std::fill(block, block + count, std::uint64_t{0});
          for (std::size_t k = 0; k < 8; ++k) {
            const __m512i v =
                _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), 0xff, index, val + (begin + 8 * k) * W, 8);
            for (std::size_t b = 0; b < count; ++b)
              block[b] |= std::uint64_t{_mm512_test_epi64_mask(v, _mm512_set1_epi64(
                                                                     static_cast<long long>(Word{1} << bits[b])))}
                          << (8 * k);
          }
          for (std::size_t b = 0; b < count; ++b) fresh[b].word(w) = block[b];
          continue;
        }
#endif
        for (std::size_t t = begin; t < begin + 64; ++t) block[t - begin] = t < end ? val[t * W] : 0;
        transpose64(block);
        for (std::size_t b = 0; b < count; ++b) fresh[b].word(w) = block[bits[b]];
      }
    });
    for (std::size_t b = 0; b < count; ++b)
      columns.of_var[q * 64 + bits[b]] = std::make_shared<const Bitset>(std::move(fresh[b]));
  }
  std::vector<std::shared_ptr<const Bitset>> out;
  for (VarId v : vars) out.push_back(columns.of_var[v]);
  return out;
}

// The states where formula f of `store` holds, word-wise over the columns
// (a state goal: primed and unprimed variables both read the state's
// valuation, as the enumerator's add_goals reads them). Memoised on nodes:
// formulas are DAGs. A node's set is referenced, not copied (a variable's
// is its column): at 1.64 M states a copy is 205 KB of fresh memory, and
// copying every operand made a patrol goal over a dozen letters cost 2–3 ms.
class ColumnEvaluator {
 public:
  ColumnEvaluator(const FormulaStore& store, std::size_t n, const std::vector<VarId>& vars,
                  const std::vector<std::shared_ptr<const Bitset>>& cols)
      : store_(store), n_(n) {
    for (std::size_t k = 0; k < vars.size(); ++k) column_[vars[k]] = cols[k].get();
  }
  // Valid as long as the evaluator (memo_'s nodes do not move on rehash).
  const Bitset& eval(FormulaId f) {
    const FormulaNode& node = store_.node(f);
    if (node.op == Op::Var) return *column_.at(node.var);
    if (const auto it = memo_.find(f); it != memo_.end()) return it->second;
    Bitset out;
    switch (node.op) {
      case Op::Var: break;
      case Op::False: out = Bitset(n_); break;
      case Op::True: out = Bitset(n_, true); break;
      case Op::Not: out = ~eval(store_.children(f)[0]); break;
      case Op::And:
      case Op::Or:
      case Op::Xor: {
        const auto kids = store_.children(f);
        out = eval(kids[0]);
        for (std::size_t i = 1; i < kids.size(); ++i) {
          const Bitset& b = eval(kids[i]);
          if (node.op == Op::And) out &= b;
          else if (node.op == Op::Or) out |= b;
          else
            for (std::size_t w = 0; w < out.num_words(); ++w) out.word(w) ^= b.word(w);
        }
        break;
      }
    }
    return memo_.emplace(f, std::move(out)).first->second;
  }

 private:
  const FormulaStore& store_;
  std::size_t n_;
  std::unordered_map<VarId, const Bitset*> column_;
  std::unordered_map<FormulaId, Bitset> memo_;
};

// The variables f of `store` reads (primed or not).
std::vector<VarId> variables_of(const FormulaStore& store, FormulaId f) {
  const Support s = support(store, f);
  std::vector<VarId> vars(s.current.begin(), s.current.end());
  for (VarId v : s.next)
    if (std::find(vars.begin(), vars.end(), v) == vars.end()) vars.push_back(v);
  return vars;
}

}  // namespace

Bitset states_satisfying(const FormulaStore& store, FormulaId f, const GameGraph& graph, StateColumns& columns) {
  const std::vector<VarId> vars = variables_of(store, f);
  ColumnEvaluator by_columns(store, graph.num_states(), vars, columns_of(columns, graph, vars));
  return by_columns.eval(f);
}

bool label_graph(const Spec& spec, const BuildOptions& options, const GameGraph& graph,
                 const std::vector<std::int64_t>& env_from, const std::vector<std::int64_t>& sys_from,
                 bool same_initial, const SpecMasks& previous_masks, SpecMasks& masks, GameGraph& out,
                 std::string& why, StateColumns* columns) {
  const EnumerationContext ctx(spec, options);
  masks = {ctx.key_mask, ctx.state_mask};
  if (masks.state_mask != previous_masks.state_mask) {
    why = "the variables a state keeps changed (merged states)";
    return false;
  }
  for (std::size_t w = 0; w < masks.key_mask.size(); ++w)
    if (masks.key_mask[w] & ~(w < previous_masks.key_mask.size() ? previous_masks.key_mask[w] : 0)) {
      why = "a goal reads a current value that does not key the previous bundles";
      return false;
    }
  PartialEvaluator eval(ctx);
  const std::size_t W = ctx.words;
  if (W != graph.words_per_state) throw Error(ErrorKind::Internal, "label_graph: valuation width differs");

  if (same_initial) {
    out.init_groups = graph.init_groups;
    out.init_states = LargeArray<StateId>::borrow(graph.init_states);  // the caller keeps or copies it
    out.init_inputs = graph.init_inputs;
  } else if (!find_initial_states(ctx, eval, graph, out, why)) {
    return false;
  }

  // Goals.
  const std::size_t n = graph.num_states();
  if (columns) {
    // The columns every state goal to evaluate reads, in one pass per
    // valuation word (per goal, a goal reading a variable the previous
    // ones did not would cost a pass of its own).
    std::vector<VarId> wanted;
    for (int side = 0; side < 2; ++side) {
      const auto& part = side == 0 ? spec.env_liveness : spec.sys_liveness;
      const auto& from = side == 0 ? env_from : sys_from;
      for (std::size_t i = 0; i < part.size(); ++i) {
        if (i < from.size() && from[i] >= 0) continue;
        const Support s = support(ctx.store, part[i]);
        if (!s.current.empty() && !s.next.empty()) continue;  // an edge goal
        for (VarId v : variables_of(ctx.store, part[i]))
          if (std::find(wanted.begin(), wanted.end(), v) == wanted.end()) wanted.push_back(v);
      }
    }
    if (!wanted.empty()) columns_of(*columns, graph, wanted);
  }
  for (int side = 0; side < 2; ++side) {
    const auto& part = side == 0 ? spec.env_liveness : spec.sys_liveness;
    const auto& from = side == 0 ? env_from : sys_from;
    const auto& old_goals = side == 0 ? graph.env_goals : graph.sys_goals;
    auto& goals = side == 0 ? out.env_goals : out.sys_goals;
    goals.clear();
    for (std::size_t i = 0; i < part.size(); ++i) {
      if (i < from.size() && from[i] >= 0) {
        goals.push_back(old_goals[static_cast<std::size_t>(from[i])]);
        continue;
      }
      Goal goal;
      const FormulaId f = part[i];
      const Support s = support(ctx.store, f);
      if (!s.current.empty() && !s.next.empty()) {
        // An edge label: the residual on the bundle's current values (the
        // key holds every current variable the goal reads), then evaluated
        // on each successor, as the producer does.
        goal.kind = Goal::Kind::Edge;
        goal.edges = Bitset(graph.num_edges());
        for (BundleId b = 0; b < graph.num_bundles(); ++b) {
          if (graph.bundle_states[b] == graph.bundle_states[b + 1]) continue;
          const StateId first = graph.bundle_state_ids[graph.bundle_states[b]];
          const detail::Program& prog = eval.program(eval.residual(f, graph.valuation(first).data()));
          for (ChoiceId c = graph.bundle_choices[b]; c < graph.bundle_choices[b + 1]; ++c)
            for (EdgeId e = graph.choice_edges[c]; e < graph.choice_edges[c + 1]; ++e)
              if (prog.evaluate(graph.valuation(graph.successors[e]).data())) goal.edges.set(e);
        }
      } else if (columns) {
        const FormulaId residual = eval.residual(f, nullptr);
        const std::vector<VarId> vars = variables_of(eval.residuals(), residual);
        ColumnEvaluator by_columns(eval.residuals(), n, vars, columns_of(*columns, graph, vars));
        goal.states = by_columns.eval(residual);
      } else {
        goal.states = Bitset(n);
        const detail::Program prog = detail::compile_program(eval.residuals(), eval.residual(f, nullptr));
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, goal.states.num_words(), 64), [&](const auto& r) {
          for (std::size_t w = r.begin(); w != r.end(); ++w) {
            Bitset::Word bits = 0;
            const std::size_t begin = w * Bitset::kBits, end = std::min(n, begin + Bitset::kBits);
            for (std::size_t t = begin; t < end; ++t)
              if (prog.evaluate(graph.valuations.data() + t * W)) bits |= Bitset::Word{1} << (t - begin);
            goal.states.word(w) = bits;
          }
        });
      }
      goals.push_back(std::move(goal));
    }
    if (goals.empty()) {
      Goal all;
      all.states = Bitset(n, true);
      goals.push_back(std::move(all));
    }
  }
  return true;
}

}  // namespace gr1x::enumeration
