#include "brute_force_game.hpp"

#include <tuple>

#include <algorithm>
#include <map>
#include <deque>
#include <stdexcept>

namespace gr1x::test {

namespace {

// A formula tabulated over its support with gr1x::evaluate: the enumeration
// asks each conjunct about up to 2^(2·vars) pairs, but a conjunct usually
// reads a handful of variables.
class TruthTable {
 public:
  TruthTable(const FormulaStore& store, FormulaId f) : store_(store), formula_(f) {
    const Support sup = support(store, f);
    current_ = sup.current;
    next_ = sup.next;
    const std::size_t k = current_.size() + next_.size();
    if (k > kMaxTabulated) return;
    table_.resize(std::size_t{1} << k);
    for (std::uint64_t key = 0; key < table_.size(); ++key) {
      std::uint64_t cur = 0, nxt = 0;
      for (std::size_t i = 0; i < current_.size(); ++i) cur |= ((key >> i) & 1u) << current_[i];
      for (std::size_t i = 0; i < next_.size(); ++i) nxt |= ((key >> (current_.size() + i)) & 1u) << next_[i];
      table_[key] = evaluate(store, f, {&cur, 1}, {&nxt, 1});
    }
  }
  bool operator()(std::uint64_t current, std::uint64_t next) const {
    if (table_.empty()) return evaluate(store_, formula_, {&current, 1}, {&next, 1});
    std::uint64_t key = 0;
    for (std::size_t i = 0; i < current_.size(); ++i) key |= ((current >> current_[i]) & 1u) << i;
    for (std::size_t i = 0; i < next_.size(); ++i) key |= ((next >> next_[i]) & 1u) << (current_.size() + i);
    return table_[key];
  }

 private:
  static constexpr std::size_t kMaxTabulated = 16;
  const FormulaStore& store_;
  FormulaId formula_;
  std::vector<VarId> current_, next_;
  std::vector<std::uint8_t> table_;
};

// A conjunction of formulas (one spec part).
class Part {
 public:
  Part(const Spec& spec, const std::vector<FormulaId>& formulas) {
    for (FormulaId f : formulas) tables_.emplace_back(spec.formulas, f);
  }
  bool operator()(std::uint64_t current, std::uint64_t next) const {
    for (const TruthTable& t : tables_)
      if (!t(current, next)) return false;
    return true;
  }

 private:
  std::vector<TruthTable> tables_;
};

Goal liveness_goal(const Spec& spec, const GameGraph& game, FormulaId f) {
  const Support sup = support(spec.formulas, f);
  Goal goal;
  if (!sup.current.empty() && !sup.next.empty()) {
    goal.kind = Goal::Kind::Edge;
    goal.edges = Bitset(game.num_edges());
    const TruthTable holds(spec.formulas, f);
    for (ChoiceId c = 0; c < game.num_choices(); ++c) {
      const std::uint64_t from = game.valuations[game.bundle_state_ids[game.bundle_states[game.choice_bundle[c]]]];
      for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1]; ++e) {
        const std::uint64_t to = game.valuations[game.successors[e]];
        goal.edges.assign(e, holds(from, to));
      }
    }
    return goal;
  }
  // One side only: read the state's valuation on both sides, whichever the
  // formula looks at.
  goal.kind = Goal::Kind::State;
  goal.states = Bitset(game.num_states());
  for (StateId s = 0; s < game.num_states(); ++s) {
    const std::uint64_t v = game.valuations[s];
    goal.states.assign(s, evaluate(spec.formulas, f, {&v, 1}, {&v, 1}));
  }
  return goal;
}

std::vector<Goal> liveness_goals(const Spec& spec, const GameGraph& game, const std::vector<FormulaId>& part) {
  std::vector<Goal> goals;
  for (FormulaId f : part) goals.push_back(liveness_goal(spec, game, f));
  if (goals.empty()) {
    Goal always;
    always.states = Bitset(game.num_states(), true);
    goals.push_back(std::move(always));
  }
  return goals;
}

}  // namespace

GameGraph brute_force_game(const Spec& spec) {
  const std::size_t nv = spec.num_vars(), ni = spec.num_inputs();
  if (nv > kMaxBruteForceVars) throw std::invalid_argument("brute_force_game: too many variables");
  const std::uint64_t num_x = std::uint64_t{1} << ni, num_y = std::uint64_t{1} << (nv - ni);

  GameGraph g;
  g.num_vars = nv;
  g.num_inputs = ni;
  g.words_per_state = 1;

  const Part env_init(spec, spec.env_init), sys_init(spec, spec.sys_init);
  const Part env_safety(spec, spec.env_safety), sys_safety(spec, spec.sys_safety);
  std::vector<std::int64_t> id_of(std::size_t{1} << nv, -1);
  std::deque<StateId> queue;
  auto state_of = [&](std::uint64_t valuation) {
    std::int64_t& id = id_of[valuation];
    if (id < 0) {
      id = static_cast<std::int64_t>(g.valuations.size());
      g.valuations.push_back(valuation);
      queue.push_back(static_cast<StateId>(id));
    }
    return static_cast<StateId>(id);
  };

  g.init_groups.push_back(0);
  for (std::uint64_t x = 0; x < num_x; ++x) {
    if (!env_init(x, x)) continue;
    for (std::uint64_t y = 0; y < num_y; ++y) {
      const std::uint64_t v = x | (y << ni);
      if (sys_init(v, v)) g.init_states.push_back(state_of(v));
    }
    g.init_groups.push_back(static_cast<std::uint32_t>(g.init_states.size()));
  }

  // BFS: ids are handed out in queue order, so states are expanded in id
  // order and each state's choices and edges come out contiguous.
  g.bundle_choices.push_back(0);
  g.choice_edges.push_back(0);
  while (!queue.empty()) {
    const StateId s = queue.front();
    queue.pop_front();
    const std::uint64_t current = g.valuations[s];
    g.state_bundle.push_back(s);
    for (std::uint64_t x = 0; x < num_x; ++x) {
      if (!env_safety(current, x)) continue;
      for (std::uint64_t y = 0; y < num_y; ++y) {
        const std::uint64_t next = x | (y << ni);
        if (sys_safety(current, next)) g.successors.push_back(state_of(next));
      }
      g.choice_edges.push_back(static_cast<EdgeId>(g.successors.size()));
    }
    g.bundle_choices.push_back(static_cast<ChoiceId>(g.choice_edges.size() - 1));
  }
  index_game(g);
  g.env_goals = liveness_goals(spec, g, spec.env_liveness);
  g.sys_goals = liveness_goals(spec, g, spec.sys_liveness);
  return g;
}

void index_game(GameGraph& g) {
  const std::size_t num_states = g.state_bundle.size(), num_bundles = g.num_bundles();
  g.bundle_states.assign(num_bundles + 1, 0);
  for (BundleId b : g.state_bundle) ++g.bundle_states[b + 1];
  for (std::size_t b = 0; b < num_bundles; ++b) g.bundle_states[b + 1] += g.bundle_states[b];
  g.bundle_state_ids.assign(num_states, 0);
  {
    std::vector<std::uint32_t> cursor(g.bundle_states.begin(), g.bundle_states.end() - 1);
    for (StateId s = 0; s < num_states; ++s) g.bundle_state_ids[cursor[g.state_bundle[s]]++] = s;
  }
  g.choice_bundle.assign(g.bundle_choices.back(), 0);
  for (BundleId b = 0; b < num_bundles; ++b)
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c) g.choice_bundle[c] = b;

  g.pred_begin.assign(num_states + 1, 0);
  for (StateId t : g.successors) ++g.pred_begin[t + 1];
  for (std::size_t s = 0; s < num_states; ++s) g.pred_begin[s + 1] += g.pred_begin[s];
  g.pred_choices.assign(g.successors.size(), 0);
  std::vector<std::uint32_t> cursor(g.pred_begin.begin(), g.pred_begin.end() - 1);
  for (ChoiceId c = 0; c < g.num_choices(); ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) g.pred_choices[cursor[g.successors[e]]++] = c;
}

std::string graph_difference(const GameGraph& a, const GameGraph& b) {
  if (a.num_vars != b.num_vars || a.num_inputs != b.num_inputs || a.words_per_state != b.words_per_state)
    return "variables";
  if (!(a.valuations == b.valuations)) return "valuations";
  if (!(a.state_bundle == b.state_bundle)) return "state_bundle";
  if (a.bundle_choices != b.bundle_choices) return "bundle_choices";
  if (a.bundle_states != b.bundle_states) return "bundle_states";
  if (!(a.bundle_state_ids == b.bundle_state_ids)) return "bundle_state_ids";
  if (!(a.choice_edges == b.choice_edges)) return "choice_edges";
  if (!(a.successors == b.successors)) return "successors";
  if (!(a.choice_bundle == b.choice_bundle)) return "choice_bundle";
  if (!(a.pred_begin == b.pred_begin)) return "pred_begin";
  if (!(a.pred_choices == b.pred_choices)) return "pred_choices";
  if (a.init_groups != b.init_groups || a.init_states != b.init_states || a.init_inputs != b.init_inputs)
    return "initial states";
  if (a.state_variables != b.state_variables || a.merges_unread_variables != b.merges_unread_variables)
    return "state variables";
  for (const auto& [x, y, name] : {std::tuple{&a.env_goals, &b.env_goals, "env goals"},
                                   std::tuple{&a.sys_goals, &b.sys_goals, "sys goals"}}) {
    if (x->size() != y->size()) return name;
    for (std::size_t i = 0; i < x->size(); ++i)
      if ((*x)[i].kind != (*y)[i].kind || !((*x)[i].states == (*y)[i].states) || !((*x)[i].edges == (*y)[i].edges))
        return name;
  }
  return "";
}

std::string quotient_difference(const GameGraph& full, const GameGraph& merged) {
  const std::size_t W = merged.words_per_state;
  if (full.words_per_state != W || merged.state_variables.size() != W) return "variables";
  std::map<std::vector<std::uint64_t>, StateId> by_valuation;
  for (StateId c = 0; c < merged.num_states(); ++c) {
    const Valuation v = merged.valuation(c);
    if (!by_valuation.emplace(std::vector<std::uint64_t>(v.begin(), v.end()), c).second)
      return "merged states " + std::to_string(by_valuation[{v.begin(), v.end()}]) + " and " + std::to_string(c) +
             " have one valuation";
  }
  constexpr StateId kNone = ~StateId{0};
  std::vector<StateId> class_of(full.num_states(), kNone);
  std::vector<char> covered(merged.num_states(), 0);
  for (StateId s = 0; s < full.num_states(); ++s) {
    std::vector<std::uint64_t> v(full.valuation(s).begin(), full.valuation(s).end());
    for (std::size_t w = 0; w < W; ++w) v[w] &= merged.state_variables[w];
    const auto it = by_valuation.find(v);
    if (it == by_valuation.end()) return "full state " + std::to_string(s) + " has no merged state";
    class_of[s] = it->second;
    covered[it->second] = 1;
  }
  for (StateId c = 0; c < merged.num_states(); ++c)
    if (!covered[c]) return "merged state " + std::to_string(c) + " stands for no full state";
  if (full.env_goals.size() != merged.env_goals.size() || full.sys_goals.size() != merged.sys_goals.size())
    return "goal counts";
  std::vector<char> bundle_done(full.num_bundles(), 0);
  for (StateId s = 0; s < full.num_states(); ++s) {
    const StateId c = class_of[s];
    const std::string at = " at full state " + std::to_string(s) + " (merged " + std::to_string(c) + ")";
    for (const auto& [f, m] : {std::pair{&full.env_goals, &merged.env_goals}, std::pair{&full.sys_goals, &merged.sys_goals}})
      for (std::size_t i = 0; i < f->size(); ++i) {
        if ((*f)[i].kind != (*m)[i].kind) return "goal kinds";
        if ((*f)[i].kind == Goal::Kind::State && (*f)[i].states.test(s) != (*m)[i].states.test(c))
          return "state goal " + std::to_string(i) + at;
      }
    const BundleId fb = full.state_bundle[s], mb = merged.state_bundle[c];
    if (bundle_done[fb]) continue;
    bundle_done[fb] = 1;
    const std::size_t n = full.bundle_choices[fb + 1] - full.bundle_choices[fb];
    if (merged.bundle_choices[mb + 1] - merged.bundle_choices[mb] != n) return "choice count" + at;
    for (std::size_t i = 0; i < n; ++i) {
      const ChoiceId fc = full.bundle_choices[fb] + ChoiceId(i), mc = merged.bundle_choices[mb] + ChoiceId(i);
      // The full list mapped to classes, each class once (the first edge to it).
      std::vector<StateId> expected;
      std::vector<EdgeId> first_edge;
      for (EdgeId e = full.choice_edges[fc]; e < full.choice_edges[fc + 1]; ++e) {
        const StateId t = class_of[full.successors[e]];
        if (std::find(expected.begin(), expected.end(), t) != expected.end()) continue;
        expected.push_back(t);
        first_edge.push_back(e);
      }
      std::vector<StateId> actual(merged.successors.begin() + merged.choice_edges[mc],
                                  merged.successors.begin() + merged.choice_edges[mc + 1]);
      if (actual != expected) return "successors of choice " + std::to_string(i) + at;
      for (const auto& [f, m] :
           {std::pair{&full.env_goals, &merged.env_goals}, std::pair{&full.sys_goals, &merged.sys_goals}})
        for (std::size_t g = 0; g < f->size(); ++g)
          if ((*f)[g].kind == Goal::Kind::Edge)
            for (std::size_t k = 0; k < first_edge.size(); ++k)
              if ((*f)[g].edges.test(first_edge[k]) != (*m)[g].edges.test(merged.choice_edges[mc] + EdgeId(k)))
                return "edge goal " + std::to_string(g) + " of choice " + std::to_string(i) + at;
    }
  }
  if (full.init_groups.size() != merged.init_groups.size() || full.init_inputs != merged.init_inputs)
    return "initial groups";
  for (std::size_t g = 0; g + 1 < full.init_groups.size(); ++g) {
    std::vector<StateId> expected;
    for (std::uint32_t k = full.init_groups[g]; k < full.init_groups[g + 1]; ++k) {
      const StateId t = class_of[full.init_states[k]];
      if (std::find(expected.begin(), expected.end(), t) == expected.end()) expected.push_back(t);
    }
    std::vector<StateId> actual(merged.init_states.begin() + merged.init_groups[g],
                                merged.init_states.begin() + merged.init_groups[g + 1]);
    std::sort(expected.begin(), expected.end());
    std::sort(actual.begin(), actual.end());
    if (actual != expected) return "initial group " + std::to_string(g);
  }
  return "";
}

GameGraph make_game(const std::vector<BundleId>& state_bundle,
                    const std::vector<std::vector<std::vector<StateId>>>& moves,
                    const std::vector<StateId>& initial) {
  GameGraph g;
  g.num_vars = 32;
  g.num_inputs = 0;
  g.words_per_state = 1;
  g.state_bundle.assign(state_bundle.begin(), state_bundle.end());
  for (StateId s = 0; s < state_bundle.size(); ++s) g.valuations.push_back(s);
  g.bundle_choices.push_back(0);
  g.choice_edges.push_back(0);
  for (const auto& choices : moves) {
    for (const auto& succ : choices) {
      g.successors.insert(g.successors.end(), succ.begin(), succ.end());
      g.choice_edges.push_back(static_cast<EdgeId>(g.successors.size()));
    }
    g.bundle_choices.push_back(static_cast<ChoiceId>(g.choice_edges.size() - 1));
  }
  index_game(g);
  g.init_groups = {0, static_cast<std::uint32_t>(initial.size())};
  g.init_states.assign(initial.begin(), initial.end());
  Goal always;
  always.states = Bitset(g.num_states(), true);
  g.env_goals = {always};
  g.sys_goals = {always};
  return g;
}

GameGraph make_game(const std::vector<std::vector<std::vector<StateId>>>& moves, const std::vector<StateId>& initial) {
  std::vector<BundleId> state_bundle(moves.size());
  for (BundleId s = 0; s < moves.size(); ++s) state_bundle[s] = s;
  return make_game(state_bundle, moves, initial);
}

Goal state_goal(const GameGraph& game, const std::vector<StateId>& states) {
  Goal goal;
  goal.states = Bitset(game.num_states());
  for (StateId s : states) goal.states.set(s);
  return goal;
}

Goal edge_goal(const GameGraph& game, const std::vector<std::pair<ChoiceId, StateId>>& edges) {
  Goal goal;
  goal.kind = Goal::Kind::Edge;
  goal.edges = Bitset(game.num_edges());
  for (auto [c, t] : edges) {
    bool found = false;
    for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1]; ++e)
      if (game.successors[e] == t) { goal.edges.set(e); found = true; }
    if (!found) throw std::invalid_argument("edge_goal: no such edge");
  }
  return goal;
}

std::string game_invariant_violation(const GameGraph& g) {
  const std::size_t ns = g.num_states(), nb = g.num_bundles(), nc = g.num_choices(), ne = g.num_edges();
  auto csr_ok = [](const auto& offsets, std::size_t rows, std::size_t total) {
    if (offsets.size() != rows + 1 || offsets.front() != 0 || offsets.back() != total) return false;
    return std::is_sorted(offsets.begin(), offsets.end());
  };
  if (g.words_per_state == 0 || g.valuations.size() != ns * g.words_per_state) return "valuations size";
  if (g.num_inputs > g.num_vars || g.words_per_state * 64 < g.num_vars) return "num_vars/num_inputs";
  if (g.bundle_choices.empty() || !csr_ok(g.bundle_choices, nb, nc)) return "bundle_choices is not a CSR over choices";
  if (!csr_ok(g.bundle_states, nb, ns) || g.bundle_state_ids.size() != ns) return "bundle_states is not a CSR over states";
  if (!csr_ok(g.choice_edges, nc, ne)) return "choice_edges is not a CSR over edges";
  if (!csr_ok(g.pred_begin, ns, ne) || g.pred_choices.size() != ne) return "pred_begin is not a CSR over edges";
  for (StateId s = 0; s < ns; ++s)
    if (g.state_bundle[s] >= nb) return "state_bundle out of range at state " + std::to_string(s);
  for (BundleId b = 0; b < nb; ++b) {
    for (std::uint32_t k = g.bundle_states[b]; k < g.bundle_states[b + 1]; ++k) {
      const StateId s = g.bundle_state_ids[k];
      if (s >= ns || g.state_bundle[s] != b) return "bundle_state_ids disagrees with state_bundle at bundle " + std::to_string(b);
    }
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c)
      if (g.choice_bundle[c] != b) return "choice_bundle disagrees with bundle_choices at choice " + std::to_string(c);
  }
  for (StateId t : g.successors)
    if (t >= ns) return "successor out of range";
  // The predecessor index lists exactly the (choice, successor) pairs.
  std::vector<std::pair<StateId, ChoiceId>> forward, backward;
  for (ChoiceId c = 0; c < nc; ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) forward.emplace_back(g.successors[e], c);
  for (StateId t = 0; t < ns; ++t)
    for (std::uint32_t k = g.pred_begin[t]; k < g.pred_begin[t + 1]; ++k) {
      if (g.pred_choices[k] >= nc) return "pred_choices out of range";
      backward.emplace_back(t, g.pred_choices[k]);
    }
  std::sort(forward.begin(), forward.end());
  std::sort(backward.begin(), backward.end());
  if (forward != backward) return "predecessor index does not match the successors";
  if (std::adjacent_find(forward.begin(), forward.end()) != forward.end()) return "a choice lists a successor twice";
  if (g.init_groups.empty() || !csr_ok(g.init_groups, g.num_init_groups(), g.init_states.size())) return "init_groups";
  for (StateId s : g.init_states)
    if (s >= ns) return "init state out of range";
  if (g.env_goals.empty() || g.sys_goals.empty()) return "a side has no goal";
  for (const auto* side : {&g.env_goals, &g.sys_goals})
    for (const Goal& goal : *side) {
      if (goal.kind == Goal::Kind::State && goal.states.size() != ns) return "State goal of the wrong size";
      if (goal.kind == Goal::Kind::Edge && goal.edges.size() != ne) return "Edge goal of the wrong size";
    }
  return {};
}

}  // namespace gr1x::test
