// gr1x — strategies: what controls the robot once the game is solved.
//
// Engines return only the winning region W. This header turns (GameGraph, W)
// into something that can be executed:
//
//   SystemRanks     the system's per-goal ranks, computed here from W by a
//                   counter-based attractor pass. They are a positional
//                   strategy per goal: from a state pursuing goal j, a move is
//                   good when it reaches Js_j, lowers the rank, or (in a
//                   "waiting" rank) stays put while avoiding the assumption
//                   Je_i the system waits on. The interactive protocol and
//                   the executor step on these directly, without
//                   materializing a Mealy machine (docs/design.md §8).
//   Strategy        an explicit Mealy machine (nodes = (state, goal counter),
//                   one successor per admissible next input), as written to
//                   files. extract_strategy() builds it from SystemRanks;
//                   extract_counter_strategy() builds the environment's
//                   winning strategy from the dual fixpoint.
//
// Semantics of goals and counters: docs/semantics.md §5.
// A goal is tested on the edge a move takes (GameGraph::goal_holds), so the
// counter of a node says which goal the system pursues *from* that node; it
// moves on when the edge into the node satisfied the previous goal, skipping
// further goals that edge also satisfies (slugs' "stuttering avoidance").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gr1x/game.hpp"
#include "gr1x/solver.hpp"

namespace gr1x {

// ---------------------------------------------------------------------------
// Per-goal ranks (the system's positional strategies)

class SystemRanks {
 public:
  static constexpr std::uint32_t kUnranked = 0xffffffffu;
  static constexpr std::uint32_t kNoWait = 0xffffffffu;

  // Computes the ranks of every state of `winning` for every system goal.
  // `winning` must be the winning region of `game` (from any engine); when it
  // is not a fixpoint of the GR(1) operator — some state of W cannot be
  // ranked for some goal — throws gr1x::Error (Internal) naming the state.
  // With max_memory, refuses (Resource) before the game and the ranks would
  // pass that many bytes.
  SystemRanks(const GameGraph& game, const Bitset& winning, std::size_t max_memory = 0);
  // The same, but goal j's ranks are copied from previous's goal from[j]
  // where from[j] ≥ 0 (local re-solving, resolve.hpp: Resynthesis::ranks_from).
  // The caller vouches that `game` has previous's states and edges, the same
  // W, the same env goals in the same order, and goal j equal to previous's
  // goal from[j]: then the ranks are the ones this would compute.
  SystemRanks(const GameGraph& game, const Bitset& winning, const SystemRanks& previous,
              const std::vector<std::int64_t>& from, std::size_t max_memory = 0);
  // Bytes the ranks hold.
  std::size_t memory_bytes() const;

  const GameGraph& game() const { return *game_; }
  const Bitset& winning() const { return *winning_; }
  std::size_t num_goals() const { return rank_.size(); }

  // Rank of state s for goal j; kUnranked outside W. Lower is closer to Js_j.
  std::uint32_t rank(std::uint32_t goal, StateId s) const { return rank_[goal][s]; }
  // For a rank r of goal j: the env assumption Je_i the states of that rank
  // wait on (they may stay at rank r on edges that avoid Je_i), or kNoWait
  // when the rank was reached by the attractor (every move must progress).
  std::uint32_t waits_on(std::uint32_t goal, std::uint32_t r) const { return waits_on_[goal][r]; }
  std::uint32_t num_ranks(std::uint32_t goal) const { return static_cast<std::uint32_t>(waits_on_[goal].size()); }

  // How good edge e is as a move of a state s (in W, rank r for goal j):
  // 0 reaches Js_j inside W, 1 lowers the rank, 2 stays at a waiting rank
  // without meeting the awaited assumption; kBadMove otherwise.
  static constexpr std::uint32_t kBadMove = 3;
  std::uint32_t move_class(StateId s, std::uint32_t goal, EdgeId e) const;

  // The move the strategy makes from (s, goal) for choice c (an admissible
  // next input of s's bundle): the best class, then the lowest successor rank,
  // then no self-loop, then a seeded hash. Throws Internal when no successor
  // of c is good (cannot happen for a correct W). Scans c's edges.
  EdgeId best_move(StateId s, std::uint32_t goal, ChoiceId c, std::uint64_t seed = 0) const;

  // best_move() in two steps, for callers that step many states of one
  // bundle: a state's best move depends on the state only through its rank
  // and the no-self-loop tie-break, so the candidates of (goal, choice) are
  // found once, by one scan of the choice's edges, and the pick for each
  // state is then O(1). best_move(s, j, c, seed) is exactly
  // best_move(s, j, c, move_candidates(j, c, seed)).
  struct MoveCandidates {
    static constexpr EdgeId kNone = 0xffffffffu;
    EdgeId reach[2] = {kNone, kNone};  // the two best edges reaching Js_j inside W, by (rank after, tie-break)
    std::uint32_t reach_rank[2] = {kUnranked, kUnranked};
    EdgeId lowest = kNone;  // else: the best other edge into W, by (rank, tie-break)
    std::uint32_t lowest_rank = kUnranked;
    EdgeId wait[2] = {kNone, kNone};  // the two best at lowest_rank avoiding the Je_i that rank waits on
  };
  MoveCandidates move_candidates(std::uint32_t goal, ChoiceId c, std::uint64_t seed = 0) const;
  EdgeId best_move(StateId s, std::uint32_t goal, ChoiceId c, const MoveCandidates& candidates) const;
  // All good moves of (s, goal) for choice c (for random stepping).
  void good_moves(StateId s, std::uint32_t goal, ChoiceId c, std::vector<EdgeId>& out) const;
  // The goal counter after taking edge e while pursuing `goal`.
  std::uint32_t goal_after(std::uint32_t goal, EdgeId e) const;

  // The choice of state s's bundle for a next input (the first num_inputs
  // bits of `next_inputs`, packed like a valuation), or nullopt when that
  // input is not admissible from s.
  std::optional<ChoiceId> find_choice(StateId s, Valuation next_inputs) const;

  double seconds() const { return seconds_; }
  std::size_t goals_copied() const { return goals_copied_; }  // by the second constructor

 private:
  const GameGraph* game_;
  const Bitset* winning_;
  std::vector<std::vector<std::uint32_t>> rank_;      // [goal][state]
  std::vector<std::vector<std::uint32_t>> waits_on_;  // [goal][rank]
  double seconds_ = 0;
  std::size_t goals_copied_ = 0;
};

// ---------------------------------------------------------------------------
// Explicit strategies

enum class Player : std::uint8_t { System, Environment };

struct Strategy {
  using NodeId = std::uint32_t;
  static constexpr std::uint32_t kNoState = 0xffffffffu;

  Player player = Player::System;
  Semantics semantics = Semantics::Standard;
  std::string engine;  // engine that computed W ("" when unknown, e.g. read from a slugs file)
  std::string spec_name;
  std::vector<std::string> inputs, outputs;  // variable names, inputs first in valuations

  std::size_t words_per_node = 1;
  std::vector<std::uint64_t> valuations;  // num_nodes × words_per_node
  // System strategy: the system goal the node pursues. Environment strategy:
  // the environment assumption it drives the play towards.
  std::vector<std::uint32_t> goal;
  // Environment strategy only: the system goal the environment blocks.
  std::vector<std::uint32_t> blocked_goal;
  std::vector<std::uint8_t> flags;  // kInitial | kDeadlock
  // Successors, CSR: node n → succ[succ_begin[n] .. succ_begin[n+1]).
  // System strategy: one per admissible next input. Environment strategy:
  // one per legal system answer to the input the environment picked.
  std::vector<std::uint32_t> succ_begin{0};
  std::vector<NodeId> succ;
  // Game state of each node when extracted from a game (empty when read).
  std::vector<StateId> game_state;
  // Plain-language remarks about degenerate cases (empty strategy, etc.).
  std::vector<std::string> notes;
  // False when read from a format that does not mark initial nodes (slugs'
  // formats): then any node whose state satisfies θe ∧ θs may start a play.
  bool marks_initial = true;

  static constexpr std::uint8_t kInitial = 1;
  // Environment strategy: the system has no legal answer to the node's
  // input; only the input bits are meaningful and there are no successors.
  static constexpr std::uint8_t kDeadlock = 2;

  std::size_t num_vars() const { return inputs.size() + outputs.size(); }
  std::size_t num_nodes() const { return goal.size(); }
  std::size_t num_edges() const { return succ.size(); }
  Valuation valuation(NodeId n) const { return {valuations.data() + std::size_t(n) * words_per_node, words_per_node}; }
  bool value(NodeId n, VarId v) const { return value_of(valuation(n), v); }
  bool is_initial(NodeId n) const { return flags[n] & kInitial; }
  bool is_deadlock(NodeId n) const { return flags[n] & kDeadlock; }
  std::span<const NodeId> successors(NodeId n) const {
    return {succ.data() + succ_begin[n], succ_begin[n + 1] - succ_begin[n]};
  }
  std::vector<NodeId> initial_nodes() const;
  // Bytes held by the arrays (capacity, not just size), for memory budgets.
  std::size_t memory_bytes() const;

  // Appends a node (valuation bits given as a bool per variable) and returns
  // its id; successors are added with add_successor() in node order.
  NodeId add_node(const std::vector<bool>& bits, std::uint32_t goal_counter, std::uint8_t node_flags = 0,
                  std::uint32_t blocked = 0);
};

struct StrategyOptions {
  std::uint64_t seed = 0;     // tie-break among equally good moves; same seed, same strategy
  std::size_t max_nodes = 0;  // refuse (Resource) beyond this many nodes; 0 = no limit
  // Refuse (Resource), with the counts reached, before the game, the ranks
  // (or the dual fixpoint) and the strategy together would pass this many
  // bytes; 0 = no limit.
  std::size_t max_memory = 0;
  // Variable names and spec name for the strategy; without a spec the
  // variables are called i0.. (inputs) and o0.. (outputs).
  const Spec* spec = nullptr;
};

struct ExtractStats {
  double rank_seconds = 0;     // SystemRanks / dual fixpoint
  double extract_seconds = 0;  // building the Mealy machine
  // Game edges looked at while choosing the strategy's moves. Each choice's
  // edges are scanned once per goal (or, for narrow choices, once per node):
  // about goals × game edges + nodes × a small constant, not nodes × edges.
  std::uint64_t edges_scanned = 0;
};

// The system's winning strategy, reachable part only: its initial nodes are
// every winning initial state (state, goal 0) — for standard semantics the
// executor picks one per initial input, for robotics all must be present.
// Works for unrealizable specs too (then covering the winning initial states
// only). `engine` is recorded in the strategy.
Strategy extract_strategy(const SystemRanks& ranks, Semantics semantics, const std::string& engine = "",
                          const StrategyOptions& options = {}, ExtractStats* stats = nullptr);
// Convenience: computes the ranks first.
Strategy extract_strategy(const GameGraph& game, const Bitset& winning, Semantics semantics,
                          const std::string& engine = "", const StrategyOptions& options = {},
                          ExtractStats* stats = nullptr);

// The environment's winning strategy from the losing initial states (the
// dual fixpoint μZ.∨_j νY.∧_i μX.epre(...) over the complement of W). Each
// node picks one next input; its successors are every legal system answer.
// When the system has no legal answer, the successor is a kDeadlock node.
// Initial nodes: robotics — every losing initial state; standard — every
// initial state of each losing initial input.
Strategy extract_counter_strategy(const GameGraph& game, const Bitset& winning, Semantics semantics,
                                  const std::string& engine = "", const StrategyOptions& options = {},
                                  ExtractStats* stats = nullptr);

// Fills st.inputs/outputs/spec_name from the spec (when it matches the
// game's variable counts), else with the names i0.., o0...
void name_strategy_variables(Strategy& st, const GameGraph& game, const Spec* spec);

}  // namespace gr1x
