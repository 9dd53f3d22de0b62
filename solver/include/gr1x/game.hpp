// gr1x — the explicit game graph.
//
// Only states reachable from the initial states are enumerated. The graph has
// three levels, each a CSR array filled once, in order, by build_game():
//
//   state ──(state_bundle)──▶ bundle ──▶ choices ──▶ successor states
//
// A *bundle* is the set of states that agree on every current-state variable
// that ρe, ρs and the transition-mixed goals read: such states have the same
// environment moves x' and the same system answers y', so they share their
// choice nodes (docs/design.md §1). A *choice* is (bundle, x'); its
// successors are the states (x', y') with ρs. Because a successor's valuation
// is (x', y'), it does not depend on which state of the bundle moved.
//
// With BuildOptions::merge_unread_variables a state is a class of valuations
// instead: those that agree on every variable whose current value something
// reads (ρe, ρs, a goal) and on every variable a goal reads at all. They have
// the same goals and the same successors, so they win or lose together, and
// the game on the classes has the same verdict and winning region (lifted) as
// the game on valuations. The grid's letter sensors are read only as next
// values: 1.29 M valuations are 50 k classes (docs/design.md §3).
//
// States are numbered in BFS order from the initial states (successors sit
// near their predecessors), valuations are packed words, and the predecessor
// index (state → choices that lead to it) is built once by counting sort. The
// graph is immutable once built; engines keep their sets outside it.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gr1x/bitset.hpp"
#include "gr1x/large_array.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {

using StateId = std::uint32_t;
using BundleId = std::uint32_t;
using ChoiceId = std::uint32_t;
using EdgeId = std::uint32_t;  // index into GameGraph::successors

// A liveness formula evaluated on the game. Goals over one step (all
// unprimed, or all primed) are state sets: "infinitely often" does not care
// whether it is checked before or after a step, so both are evaluated on the
// state. Goals that mix current and next values label the edges.
struct Goal {
  enum class Kind : std::uint8_t { State, Edge };
  Kind kind = Kind::State;
  Bitset states;  // Kind::State: the states that satisfy the goal
  Bitset edges;   // Kind::Edge: the edges (choice → successor) that satisfy it
};

struct GameGraph {
  std::size_t num_vars = 0;
  std::size_t num_inputs = 0;
  std::size_t words_per_state = 1;  // valuation words per state
  // The variables a state's valuation keeps, words_per_state words. Without
  // merge_unread_variables that is every variable; with it, the others are 0
  // in `valuations`, and a state stands for every value they can take.
  std::vector<std::uint64_t> state_variables;
  bool merges_unread_variables = false;
  // The current-state variables that key a bundle (what ρe, ρs and the edge
  // goals read as current values), words_per_state words. Two states with the
  // same key have the same choices, hence the same W status.
  std::vector<std::uint64_t> bundle_variables;
  // Built with BuildOptions::reduce_choices: identical and dominated
  // environment choices are gone, so a bundle's choices no longer stand for
  // every x' (docs/design.md §3).
  bool reduces_choices = false;
  // With reduce_choices: the label-only inputs (read by goals alone), and
  // those of them that θe and θs do not mention either: initial states have
  // them at 0, standing for every value. Empty otherwise.
  std::vector<std::uint64_t> label_only_inputs, initial_free_inputs;
  // Built with BuildOptions::reduce_outputs: a choice's successors no
  // longer stand for every y' the system may answer; per successor of the
  // other outputs, only the label-only outputs' assignments whose labels no
  // other beats for the system are present (docs/design.md §3). A strategy
  // or executor that must answer with *some* legal y' may still use this
  // game (every successor is legal); one that must follow the full game's
  // successor list (or map a full game's y' to a state) must refuse it, or
  // give the label-only outputs any value: they key no bundle, so a state
  // that differs from a present one only in them has its W and its future.
  bool reduces_outputs = false;
  // With reduce_outputs: the label-only outputs (read by goals alone, and
  // not by a goal that also reads a label-only input), and those of them
  // that θs does not mention: initial states have them at 0, standing for
  // every value. Empty otherwise.
  std::vector<std::uint64_t> label_only_outputs, initial_free_outputs;

  // Level 0: states.
  LargeArray<std::uint64_t> valuations;  // num_states × words_per_state
  LargeArray<BundleId> state_bundle;     // num_states

  // Level 1: bundle → its choices [bundle_choices[b], bundle_choices[b+1]).
  std::vector<ChoiceId> bundle_choices;   // num_bundles + 1
  // bundle → its states, CSR over bundle_state_ids.
  std::vector<std::uint32_t> bundle_states;  // num_bundles + 1
  LargeArray<StateId> bundle_state_ids;     // num_states

  // Level 2: choice → successors [choice_edges[c], choice_edges[c+1]) in
  // `successors`; choice_bundle[c] is its bundle.
  LargeArray<EdgeId> choice_edges;       // num_choices + 1
  LargeArray<StateId> successors;        // num_edges
  LargeArray<BundleId> choice_bundle;    // num_choices

  // Predecessor index: state → the choices with an edge into it.
  LargeArray<std::uint32_t> pred_begin;  // num_states + 1
  LargeArray<ChoiceId> pred_choices;     // num_edges

  // Initial states, grouped by the environment's initial input x (θe): group g
  // lists the states (x, y) with θe(x) ∧ θs(x, y). A group may be empty (no y
  // fits x). Robotics semantics uses the union; standard semantics needs one
  // winning state per group.
  std::vector<std::uint32_t> init_groups;  // num_groups + 1
  LargeArray<StateId> init_states;
  std::vector<std::uint64_t> init_inputs;  // group g's x: words_per_state words from g × words_per_state

  std::vector<Goal> env_goals;  // Je_1..Je_m; at least one (`true` if the spec has none)
  std::vector<Goal> sys_goals;  // Js_1..Js_n; at least one

  // Set when the big arrays are views of another graph's (local re-solving
  // reuses a graph with new goals and initial states, resolve.hpp): keeps
  // their owner alive. Null for a graph that owns its arrays.
  std::shared_ptr<const void> storage_owner;

  std::size_t num_states() const { return state_bundle.size(); }
  std::size_t num_bundles() const { return bundle_choices.empty() ? 0 : bundle_choices.size() - 1; }
  std::size_t num_choices() const { return choice_bundle.size(); }
  std::size_t num_edges() const { return successors.size(); }
  std::size_t num_init_groups() const { return init_groups.empty() ? 0 : init_groups.size() - 1; }

  Valuation valuation(StateId s) const {
    return {valuations.data() + std::size_t(s) * words_per_state, words_per_state};
  }
  bool value(StateId s, VarId v) const { return value_of(valuation(s), v); }
  bool keeps(VarId v) const { return (state_variables[v / 64] >> (v % 64)) & 1u; }
  Valuation init_input(std::uint32_t group) const {
    return {init_inputs.data() + std::size_t(group) * words_per_state, words_per_state};
  }

  // Goal test on an edge e = (choice → successors[e]).
  bool goal_holds(const Goal& g, EdgeId e) const {
    return g.kind == Goal::Kind::State ? g.states.test(successors[e]) : g.edges.test(e);
  }

  // Bytes held by the arrays above (capacity, not just size).
  std::size_t memory_bytes() const;
};

// Progress reports for long runs: a phase name, work done so far, and a total
// when known (0 otherwise). Called at most once per progress interval (the
// options' progress_interval, kProgressInterval unless set): a short run
// reports nothing.
using ProgressFn = std::function<void(const char* phase, std::uint64_t done, std::uint64_t total)>;
inline constexpr std::chrono::milliseconds kProgressInterval{250};

// The thread count a request for `requested` threads means: `requested`
// itself, or with 0 every hardware thread TBB may use. Every option that
// takes a thread count goes through this one function.
unsigned resolve_threads(unsigned requested);

namespace enumeration {
struct PieceCache;  // solver/src/enumerate_piece_cache.hpp
}

// BuildOptions::parallel_from_edges by default.
inline constexpr std::size_t kParallelFromEdges = std::size_t{1} << 20;

struct BuildOptions {
  // Refuse (gr1x::Error, ErrorKind::Resource) before the graph's arrays would
  // pass this many bytes. 0 = default_memory_budget().
  std::size_t max_memory = 0;
  // 0 = all hardware threads. With two or more, one thread expands bundles
  // (the move searches) while another adds their edges to the graph; the
  // graph is the same for every thread count.
  unsigned threads = 0;
  // With two or more threads: the second thread starts once this many edges
  // (and the first 1,024 bundles) are in, and the goals and the predecessor
  // index are made on several threads only for a game of at least this many
  // edges. Below about 2^20 edges neither paid (docs/design.md §2). Tests
  // set it low, to run those paths on small games.
  std::size_t parallel_from_edges = kParallelFromEdges;
  // Make states classes of valuations that agree on what is read (see the
  // top of this file). Enough for verdicts and winning regions; strategies,
  // which must name every variable's value, need it off.
  bool merge_unread_variables = false;
  // Drop environment choices that cannot matter for W (docs/design.md §3):
  //  - *label-only inputs* (inputs that neither ρe nor ρs mentions at all,
  //    as current or next value; goals may read them) are not enumerated as
  //    moves: per move of the other inputs, a search over them keeps only
  //    the assignments whose goal labels no other assignment beats for the
  //    environment (see enumerate_reduce.hpp for the proof);
  //  - choices of one bundle with the same successors and labels are one;
  //  - a choice dominated by another of its bundle (same successor keys,
  //    labels no better for the environment) is dropped;
  //  - initial inputs that neither θe nor θs mentions are fixed to 0.
  // W of every reachable bundle and the verdicts stay the same; strategies,
  // which must answer every x', need it off.
  bool reduce_choices = false;
  // The system's dual (docs/design.md §3, proof in enumerate_reduce.hpp):
  // *label-only outputs* (outputs that some goal reads and neither ρe nor
  // ρs mentions, that key no bundle, and that no goal reading a label-only
  // input reads) are not enumerated as answers: per successor of the other
  // outputs, a search over them keeps only the assignments whose goal
  // labels no other beats for the system (more guarantees, fewer
  // assumptions); initial values
  // that θs does not mention are fixed to 0. W of every reachable bundle
  // and the verdicts stay the same; the game has fewer states and edges.
  // Sets GameGraph::reduces_outputs: require_full_valuations refuses it, and
  // the executor, which needs every y' the full game has, must too (or
  // treat the label-only outputs as free, see GameGraph::reduces_outputs).
  // Independent of reduce_choices.
  bool reduce_outputs = false;
  // The move-search pieces an earlier build compiled (kept through
  // keep_pieces), offered to this build's compiler: a residual with the
  // same structure over the same variables (by name) takes them instead of
  // being compiled (solver/src/enumerate_piece_cache.hpp). The graph is the
  // same with or without. resolve() passes a re-solve the previous one's.
  std::shared_ptr<const enumeration::PieceCache> reuse_pieces;
  // When set, receives this build's pieces for a later build.
  std::shared_ptr<const enumeration::PieceCache>* keep_pieces = nullptr;
  // Called with ("bundles expanded", bundles expanded, bundles found).
  ProgressFn progress;
  // At most one progress call per interval; 0 reports at every check (tests).
  std::chrono::milliseconds progress_interval = kProgressInterval;
};

// FNV-1a over every array of `game` and every goal's bits (not its
// statistics): two builds that give equal hashes built the same graph, id
// for id. For checking that a change to the builder changed nothing
// (gr1x_game_hash, the reuse tests); not a cryptographic hash.
std::uint64_t content_hash(const GameGraph& game);
// The same over a bit set's bits (a winning region, say).
std::uint64_t content_hash(const Bitset& bits);

// Throws gr1x::Error (Internal) when `game` merges unread variables,
// reduces choices or reduces outputs: `what` needs full valuations, every
// x' and every y'.
void require_full_valuations(const GameGraph& game, const char* what);

struct BuildStats {
  double seconds = 0;
  std::size_t search_nodes = 0;     // branching points in the move searches
  std::size_t pieces_reused = 0;    // residuals that took an earlier build's pieces (BuildOptions::reuse_pieces)
  std::size_t bundle_support = 0;   // current-state variables that key a bundle
  // BuildOptions::reduce_choices: what it removed.
  std::size_t label_only_inputs = 0;          // inputs searched per move instead of enumerated
  std::size_t label_search_leaves = 0;        // assignments of them the searches reached
  std::size_t label_inputs_fixed = 0;         // times an input was fixed (it could only hurt the system)
  std::size_t label_assignments_dropped = 0;  // leaves beaten by another (antichain)
  std::size_t identical_choices_removed = 0;
  std::size_t dominated_choices_removed = 0;
  // BuildOptions::reduce_outputs: what it removed.
  std::size_t label_only_outputs = 0;          // outputs searched per successor instead of enumerated
  std::size_t output_search_leaves = 0;        // assignments of them the searches reached
  std::size_t label_outputs_fixed = 0;         // times an output was fixed (it could only help the system)
  std::size_t output_assignments_dropped = 0;  // leaves beaten by another (antichain)
};

// Half of physical memory: leaves room for the engines' sets.
std::size_t default_memory_budget();
// A --max-memory value as used: 0 means default_memory_budget().
std::size_t resolve_memory_budget(std::size_t requested);

// Enumerates the reachable game. Throws gr1x::Error (Resource) with the counts
// reached so far when the graph would pass the memory budget or 2^32 ids.
GameGraph build_game(const Spec& spec, const BuildOptions& options = {}, BuildStats* stats = nullptr);

}  // namespace gr1x
