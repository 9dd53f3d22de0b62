// The environment's winning strategy on the complement L of W.
//
// Dual fixpoint, computed in blocks B = 0, 1, ... (each block blocks one
// system goal j):   Y_B = νY. ∧_i μX. epre(Z ∨ (¬Js_j ∧ Y ∧ (Je_i ∨ X)))
// where Z is the union of the earlier blocks and epre(T) holds where the
// environment has an input x' all of whose legal answers y' land in T (an x'
// without any legal answer traps the system at once). Inside block B the
// environment keeps the play in Y_B, never letting Js_j happen, and attracts
// it to each Je_i in turn (the env goal counter); any move into an earlier
// block is progress. The blocks grow until L is covered (L is exactly the
// environment's winning region, so a stall means W was wrong).
#include <algorithm>
#include <chrono>
#include <string>

#include "gr1x/error.hpp"
#include "gr1x/strategy.hpp"

namespace gr1x {

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

struct EnvBlocks {
  std::vector<std::uint32_t> block;         // state → block, kNone in W
  std::vector<std::uint32_t> block_goal;    // block → blocked system goal j
  std::vector<std::vector<std::uint32_t>> xrank;  // [i][state]: attractor rank towards Je_i inside its block
};

class EnvSolver {
 public:
  EnvSolver(const GameGraph& game, const Bitset& winning) : g_(game), w_(winning) {}

  EnvBlocks run() {
    EnvBlocks out;
    const std::size_t n = g_.num_states(), m = g_.env_goals.size();
    out.block.assign(n, kNone);
    out.xrank.assign(m, std::vector<std::uint32_t>(n, kNone));
    std::size_t losing = n - w_.count(), covered = 0;
    std::vector<std::uint8_t> in_y(n);
    std::vector<std::vector<std::uint32_t>> rank(m, std::vector<std::uint32_t>(n));
    while (covered < losing) {
      bool progress = false;
      for (std::uint32_t j = 0; j < g_.sys_goals.size() && covered < losing; ++j) {
        const Goal& js = g_.sys_goals[j];
        // νY over the unblocked losing states.
        std::size_t y_size = 0;
        for (StateId s = 0; s < n; ++s) {
          in_y[s] = !w_.test(s) && out.block[s] == kNone;
          y_size += in_y[s];
        }
        while (y_size > 0) {
          std::vector<std::uint8_t> next_y(n, 1);
          for (std::uint32_t i = 0; i < m; ++i) {
            attract(js, g_.env_goals[i], out.block, in_y, rank[i]);
            for (StateId s = 0; s < n; ++s)
              if (rank[i][s] == kNone) next_y[s] = 0;
          }
          std::size_t new_size = 0;
          bool same = true;
          for (StateId s = 0; s < n; ++s) {
            const std::uint8_t v = in_y[s] && next_y[s];
            same &= v == in_y[s];
            in_y[s] = v;
            new_size += v;
          }
          y_size = new_size;
          if (same) break;
        }
        if (y_size == 0) continue;
        const auto b = static_cast<std::uint32_t>(out.block_goal.size());
        out.block_goal.push_back(j);
        for (StateId s = 0; s < n; ++s)
          if (in_y[s]) {
            out.block[s] = b;
            for (std::uint32_t i = 0; i < m; ++i) out.xrank[i][s] = rank[i][s];
          }
        covered += y_size;
        progress = true;
      }
      if (!progress)
        throw Error(ErrorKind::Internal,
                    "counter-strategy extraction: some losing states are not winning for the environment (the "
                    "winning region is not a fixpoint of the GR(1) operator)");
    }
    return out;
  }

  // μX. epre(Z ∨ (¬Js ∧ Y ∧ (Je ∨ X))) restricted to Y, with BFS ranks.
  void attract(const Goal& js, const Goal& je, const std::vector<std::uint32_t>& block,
               const std::vector<std::uint8_t>& in_y, std::vector<std::uint32_t>& rank) {
    const std::size_t n = g_.num_states();
    rank.assign(n, kNone);
    bad_.assign(g_.num_choices(), 0);
    std::vector<std::uint8_t> bundle_done(g_.num_bundles(), 0);
    std::vector<StateId> frontier, next;
    auto enter_bundle = [&](BundleId b, std::uint32_t r, std::vector<StateId>& into) {
      if (bundle_done[b]) return;
      bundle_done[b] = 1;
      for (std::uint32_t k = g_.bundle_states[b]; k < g_.bundle_states[b + 1]; ++k) {
        StateId s = g_.bundle_state_ids[k];
        if (in_y[s] && rank[s] == kNone) { rank[s] = r; into.push_back(s); }
      }
    };
    // An edge is finished (in the target) or pending on its successor joining X.
    for (BundleId b = 0; b < g_.num_bundles(); ++b) {
      bool relevant = false;
      for (std::uint32_t k = g_.bundle_states[b]; k < g_.bundle_states[b + 1] && !relevant; ++k)
        relevant = in_y[g_.bundle_state_ids[k]];
      if (!relevant) continue;
      for (ChoiceId c = g_.bundle_choices[b]; c < g_.bundle_choices[b + 1]; ++c) {
        std::uint32_t bad = 0;
        for (EdgeId e = g_.choice_edges[c]; e < g_.choice_edges[c + 1]; ++e) {
          const StateId t = g_.successors[e];
          const bool lower = block[t] != kNone;
          const bool stays = !g_.goal_holds(js, e) && in_y[t];
          if (lower || (stays && g_.goal_holds(je, e))) continue;
          if (!stays) { bad = kNever; break; }
          ++bad;
        }
        bad_[c] = bad;
        if (bad == 0) enter_bundle(b, 0, frontier);
      }
    }
    std::uint32_t r = 0;
    while (!frontier.empty()) {
      ++r;
      next.clear();
      for (StateId t : frontier)
        for (std::uint32_t k = g_.pred_begin[t]; k < g_.pred_begin[t + 1]; ++k) {
          const ChoiceId c = g_.pred_choices[k];
          if (bad_[c] == 0 || bad_[c] >= kNever) continue;
          // Only edges pending on t count down; find this one to test its labels.
          bool pending = false;
          for (EdgeId e = g_.choice_edges[c]; e < g_.choice_edges[c + 1]; ++e)
            if (g_.successors[e] == t) {
              pending = block[t] == kNone && !g_.goal_holds(js, e) && !g_.goal_holds(je, e);
              break;
            }
          if (pending && --bad_[c] == 0) enter_bundle(g_.choice_bundle[c], r, next);
        }
      frontier.swap(next);
    }
  }

 private:
  static constexpr std::uint32_t kNever = 1u << 30;  // an edge that can never become good
  const GameGraph& g_;
  const Bitset& w_;
  std::vector<std::uint32_t> bad_;
};

std::uint32_t env_goal_after(const GameGraph& g, std::uint32_t i, EdgeId e) {
  const auto m = static_cast<std::uint32_t>(g.env_goals.size());
  std::uint32_t k = i;
  do {
    if (!g.goal_holds(g.env_goals[k], e)) break;
    k = (k + 1) % m;
  } while (k != i);
  return k;
}

// The next input of a choice without successors, recovered from the spec:
// an x' allowed by ρe that no choice with successors uses.
bool deadlock_input(const GameGraph& g, const Spec& spec, StateId s, std::vector<bool>& bits) {
  if (g.num_inputs > 20) return false;
  const BundleId b = g.state_bundle[s];
  std::vector<std::uint64_t> cur(g.valuation(s).begin(), g.valuation(s).end()), next(g.words_per_state);
  for (std::uint64_t x = 0; x < (std::uint64_t{1} << g.num_inputs); ++x) {
    std::fill(next.begin(), next.end(), 0);
    for (std::size_t v = 0; v < g.num_inputs; ++v)
      if ((x >> v) & 1u) next[v / 64] |= std::uint64_t{1} << (v % 64);
    if (!std::all_of(spec.env_safety.begin(), spec.env_safety.end(),
                     [&](FormulaId f) { return evaluate(spec.formulas, f, cur, next); }))
      continue;
    bool used = false;
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1] && !used; ++c) {
      if (g.choice_edges[c] == g.choice_edges[c + 1]) continue;
      Valuation v = g.valuation(g.successors[g.choice_edges[c]]);
      used = true;
      for (std::size_t k = 0; k < g.num_inputs && used; ++k) used = value_of(v, static_cast<VarId>(k)) == ((x >> k) & 1u);
    }
    if (used) continue;
    bits.assign(g.num_vars, false);
    for (std::size_t v = 0; v < g.num_inputs; ++v) bits[v] = (x >> v) & 1u;
    return true;
  }
  return false;
}

std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

Strategy extract_counter_strategy(const GameGraph& game, const Bitset& winning, Semantics semantics,
                                  const std::string& engine, const StrategyOptions& options, ExtractStats* stats) {
  require_full_valuations(game, "counter-strategy extraction");
  if (winning.size() != game.num_states())
    throw Error(ErrorKind::Internal, "counter-strategy extraction: winning set does not match the game");
  const auto t0 = std::chrono::steady_clock::now();
  EnvSolver solver(game, winning);
  const EnvBlocks blocks = solver.run();
  const auto t1 = std::chrono::steady_clock::now();

  Strategy st;
  st.player = Player::Environment;
  st.semantics = semantics;
  st.engine = engine;
  st.words_per_node = game.words_per_state;
  name_strategy_variables(st, game, options.spec);
  const std::size_t m = game.env_goals.size();

  std::vector<Strategy::NodeId> node_of(m * game.num_states(), Strategy::kNoState);
  auto node_for = [&](StateId s, std::uint32_t i, std::uint8_t flag) {
    Strategy::NodeId& slot = node_of[std::size_t(i) * game.num_states() + s];
    if (slot != Strategy::kNoState) return slot;
    if (options.max_nodes && st.num_nodes() >= options.max_nodes)
      throw_resource_error("counter-strategy has more than " + std::to_string(options.max_nodes) + " nodes");
    slot = static_cast<Strategy::NodeId>(st.num_nodes());
    Valuation v = game.valuation(s);
    st.valuations.insert(st.valuations.end(), v.begin(), v.end());
    st.goal.push_back(i);
    st.blocked_goal.push_back(game.sys_goals.size() ? blocks.block_goal[blocks.block[s]] : 0);
    st.flags.push_back(flag);
    st.game_state.push_back(s);
    return slot;
  };

  // Initial nodes: what the environment can start from.
  std::size_t losing_groups = 0;
  for (std::uint32_t gi = 0; gi < game.num_init_groups(); ++gi) {
    const StateId* first = game.init_states.data() + game.init_groups[gi];
    const StateId* last = game.init_states.data() + game.init_groups[gi + 1];
    const bool group_lost = std::none_of(first, last, [&](StateId s) { return winning.test(s); });
    if (semantics == Semantics::Standard && !group_lost) continue;
    losing_groups += group_lost;
    for (const StateId* s = first; s != last; ++s)
      if (!winning.test(*s)) node_for(*s, 0, Strategy::kInitial);
  }

  std::vector<std::pair<Strategy::NodeId, StateId>> deadlocks;  // (deadlock node, state it is reached from)
  bool unknown_deadlock_input = false;
  std::vector<std::uint32_t> succ_pending;
  for (Strategy::NodeId n = 0; n < st.num_nodes(); ++n) {
    if (st.is_deadlock(n)) {
      st.succ_begin.push_back(static_cast<std::uint32_t>(st.succ.size()));
      continue;
    }
    const StateId s = st.game_state[n];
    const std::uint32_t i = st.goal[n];
    const std::uint32_t b = blocks.block[s];
    const Goal& js = game.sys_goals[blocks.block_goal[b]];
    const Goal& je = game.env_goals[i];
    const std::uint32_t rs = blocks.xrank[i][s];
    // Pick the environment's input: a choice all of whose answers land in
    // the target of attractor i at a lower rank; cost = worst answer.
    ChoiceId best = 0;
    std::uint64_t best_key[2] = {~0ull, ~0ull};
    const BundleId bundle = game.state_bundle[s];
    for (ChoiceId c = game.bundle_choices[bundle]; c < game.bundle_choices[bundle + 1]; ++c) {
      std::uint64_t worst = 0;
      bool ok = true;
      for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1] && ok; ++e) {
        const StateId t = game.successors[e];
        std::uint64_t cost;
        if (blocks.block[t] != kNone && blocks.block[t] < b) cost = 0;
        else if (blocks.block[t] == b && !game.goal_holds(js, e) && game.goal_holds(je, e)) cost = 1;
        else if (blocks.block[t] == b && !game.goal_holds(js, e) && blocks.xrank[i][t] < rs) cost = 2 + blocks.xrank[i][t];
        else ok = false;
        if (ok) worst = std::max(worst, cost);
      }
      if (!ok) continue;
      const std::uint64_t key[2] = {game.choice_edges[c] == game.choice_edges[c + 1] ? 0 : worst + 1,
                                    options.seed ? mix(options.seed ^ c) : c};
      if (std::lexicographical_compare(key, key + 2, best_key, best_key + 2)) {
        std::copy(key, key + 2, best_key);
        best = c;
      }
    }
    if (best_key[0] == ~0ull)
      throw Error(ErrorKind::Internal, "counter-strategy extraction: no good input from state " + std::to_string(s));
    if (game.choice_edges[best] == game.choice_edges[best + 1]) {
      // The system has no legal answer: a successor-less deadlock node.
      std::vector<bool> bits(game.num_vars, false);
      if (!options.spec || !deadlock_input(game, *options.spec, s, bits)) unknown_deadlock_input = true;
      const auto d = static_cast<Strategy::NodeId>(st.num_nodes());
      st.add_node(bits, i, Strategy::kDeadlock, st.blocked_goal[n]);
      st.game_state.push_back(Strategy::kNoState);
      st.succ.push_back(d);
    } else {
      for (EdgeId e = game.choice_edges[best]; e < game.choice_edges[best + 1]; ++e)
        st.succ.push_back(node_for(game.successors[e], env_goal_after(game, i, e), 0));
    }
    st.succ_begin.push_back(static_cast<std::uint32_t>(st.succ.size()));
  }

  const bool empty_group = std::any_of(game.init_groups.begin(), game.init_groups.end() - (game.init_groups.empty() ? 0 : 1),
                                       [&](const std::uint32_t& begin) { return (&begin)[1] == begin; });
  if (semantics == Semantics::Standard && empty_group)
    st.notes.push_back("some initial input leaves the system no initial output allowed by its initial condition: "
                       "the environment wins before the first move");
  else if (winning.count() == game.num_states() || st.num_nodes() == 0)
    st.notes.push_back("the environment has no winning initial state: the counter-strategy has no nodes");
  if (semantics == Semantics::Standard && losing_groups && st.num_nodes() > 0)
    st.notes.push_back("the environment wins by choosing one of " + std::to_string(losing_groups) +
                       " losing initial inputs; every initial output is covered");
  if (unknown_deadlock_input)
    st.notes.push_back("some deadlock nodes could not recover the input that traps the system; their inputs are "
                       "written as 0");
  if (stats) {
    stats->rank_seconds = std::chrono::duration<double>(t1 - t0).count();
    stats->extract_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  return st;
}

}  // namespace gr1x
