// The system's per-goal ranks, computed from the winning region W.
//
// For goal j the least fixpoint μY.∨_i νX.cpre((Js_j ∧ W) ∨ Y ∨ (¬Je_i ∧ X))
// is built up in blocks, each block one rank number:
//   * attractor layers: a counter-based backward BFS. A choice (bundle, x')
//     becomes good when its first successor enters the ranked set (or an edge
//     of it reaches Js_j inside W); a bundle when its count of not-yet-good
//     choices reaches zero; then its states get the next rank;
//   * waiting blocks, when the attractor stalls: for each assumption Je_i the
//     greatest fixpoint X_i = νX.cpre(ranked ∨ (¬Je_i ∧ X)) over the unranked
//     part of W, by counter-based removal. X_i's states get one new rank and
//     may stay in it on edges that avoid Je_i; then the attractor resumes.
// Adding a block only ever uses sets already justified, and the loop stops
// at a fixpoint of the Y-operator, so the ranked set is exactly μY (= W when
// W is right). A move is good when it reaches Js_j, lowers the rank, or stays
// at a waiting rank avoiding its Je_i; on a play that stays at one rank
// forever the system therefore wins by the environment violating Je_i.
#include <algorithm>
#include <chrono>
#include <string>
#include <unordered_map>

#include "gr1x/error.hpp"
#include "gr1x/strategy.hpp"
#include "fixpoint.hpp"

namespace gr1x {

namespace {

bool trivially_true(const GameGraph& game, const Goal& g) {
  return g.kind == Goal::Kind::State ? g.states.count() == game.num_states() : g.edges.count() == game.num_edges();
}

// Working state of one goal's rank computation.
class RankBuilder {
 public:
  // `pred_edges`: the edge behind each entry of game.pred_choices, when a
  // goal labels edges (else null).
  RankBuilder(const GameGraph& game, const Bitset& winning, std::uint32_t goal,
              const std::vector<EdgeId>* pred_edges)
      : game_(game), winning_(winning), goal_(game.sys_goals[goal]), goal_index_(goal), pred_edges_(pred_edges),
        rank_(game.num_states(), SystemRanks::kUnranked),
        choice_good_(game.num_choices(), 0),
        bundle_pending_(game.num_bundles(), 0) {}

  void run(std::vector<std::uint32_t>& rank_out, std::vector<std::uint32_t>& waits_out) {
    const std::size_t to_rank = winning_.count();
    // Layer 0 of the attractor: choices with an edge reaching Js_j in W, and
    // bundles without any choice (the environment has no legal input).
    std::vector<StateId> frontier;
    for (BundleId b = 0; b < game_.num_bundles(); ++b) {
      std::uint32_t pending = 0;
      for (ChoiceId c = game_.bundle_choices[b]; c < game_.bundle_choices[b + 1]; ++c) {
        bool good = false;
        for (EdgeId e = game_.choice_edges[c]; e < game_.choice_edges[c + 1] && !good; ++e)
          good = reaches_goal(e);
        choice_good_[c] = good;
        if (!good) ++pending;
      }
      bundle_pending_[b] = pending;
      if (pending == 0) enter_bundle(b, frontier);
    }
    assign_block(frontier, SystemRanks::kNoWait);
    attract(frontier);

    std::vector<std::uint8_t> trivial(game_.env_goals.size());
    for (std::size_t i = 0; i < trivial.size(); ++i) trivial[i] = trivially_true(game_, game_.env_goals[i]);
    while (ranked_ < to_rank) {
      bool progress = false;
      for (std::uint32_t i = 0; i < game_.env_goals.size() && ranked_ < to_rank; ++i) {
        if (trivial[i]) continue;  // ¬Je_i never holds: X_i is the attractor, already closed
        std::vector<StateId> block = wait_region(i);
        if (block.empty()) continue;
        progress = true;
        assign_block(block, i);
        attract(block);
      }
      if (!progress) {
        StateId stuck = 0;
        for (StateId s = 0; s < game_.num_states(); ++s)
          if (winning_.test(s) && rank_[s] == SystemRanks::kUnranked) { stuck = s; break; }
        throw Error(ErrorKind::Internal,
                    "strategy extraction: winning state " + std::to_string(stuck) + " cannot reach system goal " +
                        std::to_string(goal_index_) + " (the winning region is not a fixpoint of the GR(1) operator)");
      }
    }
    rank_out = std::move(rank_);
    waits_out = std::move(waits_);
  }

 private:
  bool reaches_goal(EdgeId e) const { return game_.goal_holds(goal_, e) && winning_.test(game_.successors[e]); }

  // Collects the winning, unranked states of bundle b.
  void enter_bundle(BundleId b, std::vector<StateId>& out) {
    for (std::uint32_t k = game_.bundle_states[b]; k < game_.bundle_states[b + 1]; ++k) {
      StateId s = game_.bundle_state_ids[k];
      if (winning_.test(s) && rank_[s] == SystemRanks::kUnranked) out.push_back(s);
    }
  }

  void assign_block(const std::vector<StateId>& block, std::uint32_t waits_on) {
    if (block.empty()) return;
    const auto r = static_cast<std::uint32_t>(waits_.size());
    waits_.push_back(waits_on);
    for (StateId s : block) rank_[s] = r;
    ranked_ += block.size();
  }

  // Backward BFS from `frontier` (already ranked), one rank per layer.
  void attract(std::vector<StateId> frontier) {
    std::vector<StateId> next;
    while (!frontier.empty()) {
      next.clear();
      for (StateId t : frontier) {
        for (std::uint32_t k = game_.pred_begin[t]; k < game_.pred_begin[t + 1]; ++k) {
          ChoiceId c = game_.pred_choices[k];
          if (choice_good_[c]) continue;
          choice_good_[c] = 1;
          BundleId b = game_.choice_bundle[c];
          if (--bundle_pending_[b] == 0) enter_bundle(b, next);
        }
      }
      assign_block(next, SystemRanks::kNoWait);
      frontier.swap(next);
    }
  }

  // X_i = νX. cpre(ranked ∨ Good ∨ (¬Je_i ∧ X)) over the unranked part of W,
  // by counter-based removal: support[c] counts the edges of choice c that
  // keep it alive; a bundle dies with its first dead choice.
  std::vector<StateId> wait_region(std::uint32_t i) {
    const Goal& je = game_.env_goals[i];
    const bool need_edges = je.kind == Goal::Kind::Edge || goal_.kind == Goal::Kind::Edge;
    if (support_.empty()) {
      support_.assign(game_.num_choices(), 0);
      in_x_.assign(game_.num_states(), 0);
      bundle_epoch_.assign(game_.num_bundles(), 0);
      bundle_dead_.assign(game_.num_bundles(), 0);
    }
    ++epoch_;
    std::vector<StateId> candidates;
    for (StateId s = 0; s < game_.num_states(); ++s)
      if (winning_.test(s) && rank_[s] == SystemRanks::kUnranked) { candidates.push_back(s); in_x_[s] = 1; }

    auto ok_edge = [&](EdgeId e) {
      StateId t = game_.successors[e];
      return rank_[t] != SystemRanks::kUnranked || reaches_goal(e);
    };
    std::vector<BundleId> dead;
    for (StateId s : candidates) {
      BundleId b = game_.state_bundle[s];
      if (bundle_epoch_[b] == epoch_) continue;
      bundle_epoch_[b] = epoch_;
      bundle_dead_[b] = 0;
      for (ChoiceId c = game_.bundle_choices[b]; c < game_.bundle_choices[b + 1]; ++c) {
        std::uint32_t n = 0;
        for (EdgeId e = game_.choice_edges[c]; e < game_.choice_edges[c + 1]; ++e)
          if (ok_edge(e) || (in_x_[game_.successors[e]] && !game_.goal_holds(je, e))) ++n;
        support_[c] = n;
        if (n == 0 && !bundle_dead_[b]) { bundle_dead_[b] = 1; dead.push_back(b); }
      }
    }
    std::vector<StateId> removed;
    auto kill_bundle = [&](BundleId b) {
      for (std::uint32_t k = game_.bundle_states[b]; k < game_.bundle_states[b + 1]; ++k) {
        StateId s = game_.bundle_state_ids[k];
        if (in_x_[s]) { in_x_[s] = 0; removed.push_back(s); }
      }
    };
    for (BundleId b : dead) kill_bundle(b);
    while (!removed.empty()) {
      StateId t = removed.back();
      removed.pop_back();
      for (std::uint32_t k = game_.pred_begin[t]; k < game_.pred_begin[t + 1]; ++k) {
        ChoiceId c = game_.pred_choices[k];
        BundleId b = game_.choice_bundle[c];
        if (bundle_epoch_[b] != epoch_ || bundle_dead_[b]) continue;
        bool counted;
        if (!need_edges) {
          counted = !(goal_.states.test(t) && winning_.test(t)) && !je.states.test(t);
        } else {
          const EdgeId e = (*pred_edges_)[k];  // the edge c → t
          counted = !reaches_goal(e) && !game_.goal_holds(je, e);
        }
        if (counted && --support_[c] == 0) {
          bundle_dead_[b] = 1;
          kill_bundle(b);
        }
      }
    }
    std::vector<StateId> block;
    for (StateId s : candidates)
      if (in_x_[s]) { block.push_back(s); in_x_[s] = 0; }
    return block;
  }

  const GameGraph& game_;
  const Bitset& winning_;
  const Goal& goal_;
  std::uint32_t goal_index_;
  const std::vector<EdgeId>* pred_edges_;
  std::vector<std::uint32_t> rank_;
  std::vector<std::uint32_t> waits_;
  std::vector<std::uint8_t> choice_good_;
  std::vector<std::uint32_t> bundle_pending_;
  std::size_t ranked_ = 0;
  // wait_region() scratch
  std::vector<std::uint32_t> support_;
  std::vector<std::uint8_t> in_x_;
  std::vector<std::uint32_t> bundle_epoch_;
  std::vector<std::uint8_t> bundle_dead_;
  std::uint32_t epoch_ = 0;
};

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finalizer
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

SystemRanks::SystemRanks(const GameGraph& game, const Bitset& winning, std::size_t max_memory)
    : SystemRanks(game, winning, *this, {}, max_memory) {}

SystemRanks::SystemRanks(const GameGraph& game, const Bitset& winning, const SystemRanks& previous,
                         const std::vector<std::int64_t>& from, std::size_t max_memory)
    : game_(&game), winning_(&winning) {
  // A reduced game (reduce_choices) is a game in its own right: its ranks
  // are a winning strategy of it, which the executor lifts to the full game
  // by a shadow play (executor.hpp). Merged states are not valuations.
  if (game.merges_unread_variables)
    throw Error(ErrorKind::Internal, "system ranks need a game whose states are valuations "
                                     "(BuildOptions::merge_unread_variables off)");
  if (winning.size() != game.num_states())
    throw Error(ErrorKind::Internal, "strategy extraction: winning set does not match the game");
  auto labels_edges = [](const Goal& goal) { return goal.kind == Goal::Kind::Edge; };
  const bool edge_goals = std::any_of(game.sys_goals.begin(), game.sys_goals.end(), labels_edges) ||
                          std::any_of(game.env_goals.begin(), game.env_goals.end(), labels_edges);
  // The ranks; while one goal is ranked its counters and scratch; with edge
  // goals the predecessor edges (and, while they are sorted, twice that).
  const std::size_t goals = game.sys_goals.size(), states = game.num_states();
  const std::size_t need = goals * states * sizeof(std::uint32_t) + states * (2 * sizeof(std::uint32_t) + 1) +
                           game.num_choices() * (sizeof(std::uint32_t) + 1) + game.num_bundles() * 9 +
                           (edge_goals ? 3 * game.num_edges() * sizeof(EdgeId) : 0);
  if (max_memory && game.memory_bytes() + need > max_memory)
    throw_resource_error("the strategy's ranks (" + std::to_string(goals) + " goals × " + std::to_string(states) +
                         " states, " + format_bytes(need) + ") and the game (" + format_bytes(game.memory_bytes()) +
                         ") would pass the memory budget of " + format_bytes(max_memory) + " (--max-memory)");
  const auto start = std::chrono::steady_clock::now();
  rank_.resize(game.sys_goals.size());
  waits_on_.resize(game.sys_goals.size());
  // Where a goal labels edges, a state leaving X_i lowers a choice's counter
  // only through its particular edge: find each in O(1) (a scan of the
  // choice's edges per predecessor was quadratic in the choice's width).
  std::vector<EdgeId> pred_edges;
  if (edge_goals) pred_edges = fixpoint::predecessor_edges(game);
  // A goal that holds on the same states (or edges) as an earlier one has
  // its ranks: RankBuilder reads the goal through goal_holds() alone. The
  // mailbot's letters for one office are such goals (in the reduced game a
  // successor holds every letter or none).
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> same_goal;
  auto goal_hash = [](const Goal& g) {
    const Bitset& b = g.kind == Goal::Kind::State ? g.states : g.edges;
    std::uint64_t h = mix(b.size() * 2 + (g.kind == Goal::Kind::Edge));
    for (std::size_t w = 0; w < b.num_words(); ++w) h = mix(h ^ b.word(w));
    return h;
  };
  auto same_sets = [](const Goal& a, const Goal& b) {
    return a.kind == b.kind && (a.kind == Goal::Kind::State ? a.states == b.states : a.edges == b.edges);
  };
  for (std::uint32_t j = 0; j < game.sys_goals.size(); ++j) {
    auto& earlier = same_goal[goal_hash(game.sys_goals[j])];
    const std::uint32_t* twin = nullptr;
    for (const std::uint32_t& i : earlier)
      if (same_sets(game.sys_goals[i], game.sys_goals[j])) twin = &i;
    if (j < from.size() && from[j] >= 0 && static_cast<std::size_t>(from[j]) < previous.rank_.size()) {
      rank_[j] = previous.rank_[static_cast<std::size_t>(from[j])];
      waits_on_[j] = previous.waits_on_[static_cast<std::size_t>(from[j])];
      ++goals_copied_;
    } else if (twin) {
      rank_[j] = rank_[*twin];
      waits_on_[j] = waits_on_[*twin];
      continue;
    } else {
      RankBuilder(game, winning, j, pred_edges.empty() ? nullptr : &pred_edges).run(rank_[j], waits_on_[j]);
    }
    if (!twin) earlier.push_back(j);
  }
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::size_t SystemRanks::memory_bytes() const {
  std::size_t n = 0;
  for (const auto& r : rank_) n += r.capacity() * sizeof(std::uint32_t);
  for (const auto& w : waits_on_) n += w.capacity() * sizeof(std::uint32_t);
  return n;
}

std::uint32_t SystemRanks::move_class(StateId s, std::uint32_t goal, EdgeId e) const {
  const GameGraph& g = *game_;
  const StateId t = g.successors[e];
  if (!winning_->test(t)) return kBadMove;
  if (g.goal_holds(g.sys_goals[goal], e)) return 0;
  const std::uint32_t r = rank_[goal][s], rt = rank_[goal][t];
  if (rt < r) return 1;
  if (rt == r) {
    const std::uint32_t w = waits_on_[goal][r];
    if (w != kNoWait && !g.goal_holds(g.env_goals[w], e)) return 2;
  }
  return kBadMove;
}

SystemRanks::MoveCandidates SystemRanks::move_candidates(std::uint32_t goal, ChoiceId c, std::uint64_t seed) const {
  const GameGraph& g = *game_;
  const Goal& js = g.sys_goals[goal];
  const std::vector<std::uint32_t>& rank = rank_[goal];
  MoveCandidates m;
  // Keys compare (rank, tie-break, edge): the edge makes equal hashes pick
  // the first edge, as one scan keeping the first minimum does.
  std::uint64_t reach_key[2] = {~0ull, ~0ull};
  std::uint64_t lowest_key = ~0ull;
  auto tie_break = [&](EdgeId e) { return seed ? mix(seed ^ (std::uint64_t(e) << 1)) : e; };
  for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
    const StateId t = g.successors[e];
    if (!winning_->test(t)) continue;
    if (g.goal_holds(js, e)) {
      const std::uint32_t r = rank_[goal_after(goal, e)][t];
      const std::uint64_t h = tie_break(e);
      // Keep the two smallest (r, h).
      if (r < m.reach_rank[0] || (r == m.reach_rank[0] && h < reach_key[0])) {
        m.reach[1] = m.reach[0];
        m.reach_rank[1] = m.reach_rank[0];
        reach_key[1] = reach_key[0];
        m.reach[0] = e;
        m.reach_rank[0] = r;
        reach_key[0] = h;
      } else if (r < m.reach_rank[1] || (r == m.reach_rank[1] && h < reach_key[1])) {
        m.reach[1] = e;
        m.reach_rank[1] = r;
        reach_key[1] = h;
      }
    } else {
      const std::uint32_t r = rank[t];
      const std::uint64_t h = tie_break(e);
      if (r < m.lowest_rank || (r == m.lowest_rank && h < lowest_key)) {
        m.lowest = e;
        m.lowest_rank = r;
        lowest_key = h;
      }
    }
  }
  if (m.reach[0] != MoveCandidates::kNone || m.lowest == MoveCandidates::kNone) return m;
  const std::uint32_t w = waits_on_[goal][m.lowest_rank];
  if (w == kNoWait) return m;
  // Waiting moves: at the lowest rank, avoiding Je_w; the two best by tie-break.
  std::uint64_t wait_key[2] = {~0ull, ~0ull};
  for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
    const StateId t = g.successors[e];
    if (!winning_->test(t) || g.goal_holds(js, e) || rank[t] != m.lowest_rank || g.goal_holds(g.env_goals[w], e))
      continue;
    const std::uint64_t h = tie_break(e);
    if (h < wait_key[0]) {
      m.wait[1] = m.wait[0];
      wait_key[1] = wait_key[0];
      m.wait[0] = e;
      wait_key[0] = h;
    } else if (h < wait_key[1]) {
      m.wait[1] = e;
      wait_key[1] = h;
    }
  }
  return m;
}

// The order best_move() picks by is (class, rank, self-loop last,
// tie-break). Within one choice at most one edge leads back to s (the
// successors are distinct states), so the second candidate is enough.
EdgeId SystemRanks::best_move(StateId s, std::uint32_t goal, ChoiceId c, const MoveCandidates& m) const {
  const GameGraph& g = *game_;
  auto prefer_no_loop = [&](EdgeId first, EdgeId second, bool second_ties) {
    return g.successors[first] == s && second != MoveCandidates::kNone && second_ties ? second : first;
  };
  if (m.reach[0] != MoveCandidates::kNone)  // class 0: reaches the goal
    return prefer_no_loop(m.reach[0], m.reach[1], m.reach_rank[1] == m.reach_rank[0]);
  const std::uint32_t r = rank_[goal][s];
  if (m.lowest != MoveCandidates::kNone) {
    if (m.lowest_rank < r) return m.lowest;  // class 1: lowers the rank (so never a self-loop)
    if (m.lowest_rank == r && m.wait[0] != MoveCandidates::kNone)  // class 2: waits at rank r
      return prefer_no_loop(m.wait[0], m.wait[1], true);
  }
  throw Error(ErrorKind::Internal, "strategy extraction: no good move from state " + std::to_string(s) + " for goal " +
                                       std::to_string(goal) + " (choice " + std::to_string(c) + ")");
}

EdgeId SystemRanks::best_move(StateId s, std::uint32_t goal, ChoiceId c, std::uint64_t seed) const {
  return best_move(s, goal, c, move_candidates(goal, c, seed));
}

void SystemRanks::good_moves(StateId s, std::uint32_t goal, ChoiceId c, std::vector<EdgeId>& out) const {
  out.clear();
  for (EdgeId e = game_->choice_edges[c]; e < game_->choice_edges[c + 1]; ++e)
    if (move_class(s, goal, e) != kBadMove) out.push_back(e);
}

std::uint32_t SystemRanks::goal_after(std::uint32_t goal, EdgeId e) const {
  const auto n = static_cast<std::uint32_t>(game_->sys_goals.size());
  std::uint32_t k = goal;
  do {
    if (!game_->goal_holds(game_->sys_goals[k], e)) break;
    k = (k + 1) % n;
  } while (k != goal);
  return k;
}

std::optional<ChoiceId> SystemRanks::find_choice(StateId s, Valuation next_inputs) const {
  const GameGraph& g = *game_;
  const BundleId b = g.state_bundle[s];
  const std::size_t full = g.num_inputs / 64, rest = g.num_inputs % 64;
  for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c) {
    if (g.choice_edges[c] == g.choice_edges[c + 1]) continue;  // no system answer: x' unknown, never in W
    Valuation v = g.valuation(g.successors[g.choice_edges[c]]);
    bool same = true;
    for (std::size_t w = 0; w < full && same; ++w) same = v[w] == next_inputs[w];
    if (same && rest) same = ((v[full] ^ next_inputs[full]) & ((std::uint64_t{1} << rest) - 1)) == 0;
    if (same) return c;
  }
  return std::nullopt;
}

}  // namespace gr1x
