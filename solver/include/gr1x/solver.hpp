// gr1x — engines that solve the GR(1) game on a GameGraph.
//
// Every engine computes the same winning region
//   W = νZ. ∧_j μY. ∨_i νX. cpre((Js_j ∧ Z) ∨ Y ∨ (¬Je_i ∧ X))
// by its own method; the verdict then follows from W and the initial-condition
// semantics. Engines are listed by name in one registry (registry.cpp) and
// are created through make_engine(); the CLI and the tests iterate over
// engine_names().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gr1x/game.hpp"
#include "gr1x/semantics.hpp"

namespace gr1x {

// A warm start for νZ (local re-solving, resolve.hpp). `z` is an upper
// bound of W, and every system goal j with settled[j] satisfies
// z ⊆ μY_j(z) already (z was the fixpoint of those goals), so the first
// round computes only the other goals' attractors; once Z shrinks every goal
// is computed again. The caller vouches for both; wrong claims give a wrong W.
struct WarmStart {
  const Bitset* z = nullptr;   // over the game's states
  std::vector<bool> settled;   // per system goal (missing entries: false)
  // Mutation checks only (tests/solver/resolve_test.cpp): goals settled at
  // the start stay settled after Z shrinks, i.e. a stale attractor is
  // reused. Unsound; the equality tests must catch it.
  bool unsound_keep_settled = false;
};

struct SolveOptions {
  unsigned threads = 0;  // 0 = all hardware threads (engines that run in parallel)
  // Called from the fixpoint driver once per νZ round at most, and at most
  // once per progress_interval: ("nu-Z rounds; states out of Z", states
  // removed from Z so far, states). Every registered engine reports.
  ProgressFn progress;
  // 0 reports every round (tests); see kProgressInterval.
  std::chrono::milliseconds progress_interval = kProgressInterval;
  // Honoured by the counter-based engines (parallel, sequential); the
  // reference engine ignores it (it stays the textbook fixpoint).
  const WarmStart* warm_start = nullptr;
  // The memory budget of the whole solve (0 = default_memory_budget()).
  // Engines that keep sets beyond their fixed workspace (recycling: the
  // recorded X per goal and step) keep them within what the game leaves.
  std::size_t max_memory = 0;
  // Games with fewer edges than this are solved on the calling thread
  // without TBB (0 = never; the pipeline sets kOneThreadBelowEdges): for a
  // game this small, starting TBB (about 1.4 ms: its allocator, its arena)
  // costs more than the solve, and two threads gain less than their
  // fork/joins cost. threads == 1 never starts TBB, whatever the size. See
  // Engine::solve_on_one_thread.
  std::size_t one_thread_below_edges = 0;
};

// What solve_spec() sets SolveOptions::one_thread_below_edges to. A game
// whose enumeration did not start TBB pays about 1.4 ms for its first arena
// (tbbmalloc, the market, the workers); below this size `parallel`'s kernel
// with its loops inline beats its sweeps on two threads even when TBB is
// already up (2026-12-25, 2 cores shared, heap on huge pages, solve phase,
// arena of 2 → inline: networks, 161 k edges, 4.6 → 3.2 ms; evasion 6 8,
// 206 k, 2.4 → 0.68; grid 20 8, 466 k, 4.8 → 2.8; example_outermost, 804 k,
// 3.3 → 1.4; evasion 8 8, 958 k, 5.5 → 2.9; at grid 40 8, 1.07 M, and
// grid 60 8, 1.68 M, the two tie; grid 200 8, 6.1 M, 37 ms either way).
inline constexpr std::size_t kOneThreadBelowEdges = std::size_t{1} << 20;

struct SolveStats {
  double seconds = 0;
  unsigned threads = 0;                // threads the engine ran on (set by Engine::solve)
  std::uint64_t outer_iterations = 0;  // νZ rounds
  std::uint64_t inner_iterations = 0;  // μY / νX rounds, summed over goals
  std::uint64_t edge_visits = 0;       // edges read by sweeps and worklists
  std::uint64_t goal_attractors = 0;   // μY_j computed (counter-based engines)
  bool warm_started = false;           // νZ started from SolveOptions::warm_start
  std::uint64_t recycled_nu_x = 0;     // νX rounds started from an earlier round's X (engine recycling)
  std::uint64_t recycled_bytes = 0;    // bytes those recorded X held at most (engine recycling)
};

struct Solution {
  Bitset winning;  // W, over states
  SolveStats stats;
};

class Engine {
 public:
  virtual ~Engine() = default;
  // W of `game`. Runs compute() inside a TBB arena of options.threads
  // threads (resolved by resolve_threads) and records the seconds it took
  // and the threads, so that every engine is timed and confined alike; a
  // game below options.one_thread_below_edges goes to solve_on_one_thread().
  Solution solve(const GameGraph& game, const SolveOptions& options);

 protected:
  // The engine's own method; stats.seconds is filled in by solve().
  virtual Solution compute(const GameGraph& game, const SolveOptions& options) = 0;
  // The same W on the calling thread alone (options.threads is 1): what
  // solve() runs for one thread, asked for or for a small game. By default
  // compute() in a TBB arena of one thread; the engines that can do without
  // TBB override it (sequential, reference: compute() itself; parallel,
  // recycling: their kernel with its loops inline, Loops::Inline).
  virtual Solution solve_on_one_thread(const GameGraph& game, const SolveOptions& options);
};

// Registry: one table in registry.cpp lists every engine (as oink's solvers.cpp).
using EngineFactory = std::unique_ptr<Engine> (*)();
struct EngineInfo {
  const char* name;
  const char* description;
  EngineFactory make;
};
const std::vector<EngineInfo>& engines();
std::vector<std::string> engine_names();
// The registered engine called `name`, or nullptr.
const EngineInfo* find_engine(std::string_view name);
// find_engine, but throws gr1x::Error (Usage) naming the known engines when
// `name` is unknown.
const EngineInfo& engine_info(std::string_view name);
// engine_info(name).make().
std::unique_ptr<Engine> make_engine(std::string_view name);

struct Verdict {
  bool realizable = false;
  Semantics semantics = Semantics::Standard;
  // Robotics: initial states outside W, each once. Standard: for each losing init group
  // (an x with no winning y), its first state — or none when the group is empty.
  std::vector<std::uint32_t> losing_init_groups;
  std::vector<StateId> losing_init_states;
};
Verdict decide(const GameGraph& game, const Bitset& winning, Semantics semantics);

namespace detail {
// Mutation checks only (tests/solver/engines_test.cpp): while on, the
// recycling engine starts each νX from the same env goal's X one stage
// earlier in the same νZ round, a lower bound of the true X rather than an
// upper one. Unsound; the equality tests against `reference` must fail.
void set_recycling_mutation(bool on);
// Tests only (tests/solver/differential_test.cpp): the parallel kernel's
// bundle sweeps flag every bundle of at least `min_states` states (0: the
// default, parallel_kernel.hpp's kFlaggedBundleStates), so that small
// random games take the flagged path too.
void set_flagged_bundle_states(std::size_t min_states);
// Mutation checks only (tests/solver/differential_test.cpp): while on,
// fixpoint::predecessor_edges trusts that every state's predecessor list is
// in choice order without checking it. Unsound for a game whose lists are
// in another order; the test must see wrong edges there.
void set_predecessor_edges_mutation(bool on);
}  // namespace detail

}  // namespace gr1x
