// gr1x — re-solving a mission whose groups grew (or shrank).
//
// The open-world loop (exec/include/gr1x/executor.hpp) and `gr1x solve
// --grow` translate the same mission again with other group contents and
// solve the result. resolve() does that either from scratch (Global: the
// pipeline, solve_spec) or, when it can, by reusing the previous solution
// (Local, docs/design.md §11):
//
//   * Graph reuse. When the new spec has the same variables, ρe and ρs
//     (a region or action member: new goals over the same variables), the
//     previous game graph is the new one's superset: it is closed under
//     successors and holds the new initial states (the check is made: every
//     initial state of the new spec is looked up in it), so its W, restricted
//     to what the new initial states reach, is the new game's W. Only the
//     goal sets and the initial states are computed again; goals whose
//     formula did not change are copied, and a new state goal is computed
//     word-wise from per-variable columns of the graph's states, which the
//     result keeps (SolveResult::resolve_cache) for the next re-solve.
//   * Warm start. When in addition the assumptions (env liveness) are the
//     same and every previous system goal is still there (goals were only
//     added), the new W lies inside the previous W, so νZ starts there
//     (WarmStart, solver.hpp); the previous goals' attractors over that Z
//     are known to contain it, so the first round computes only the new
//     goals'. If they leave Z unchanged the solve is done; else the
//     ordinary fixpoint goes on from the smaller Z, every goal computed.
//   * Memory product. When the new spec adds outputs m (memory members)
//     whose only new safety conjuncts are updates m' <-> u (u over current
//     values and old next values), with ρe and the old ρs conjuncts
//     unchanged, the new game is the previous graph times a deterministic
//     monitor: (s, m) → (t, u(m, s, t)) for each old edge s → t. It is
//     built from the previous CSR arrays in O(edges) over the (s, m) the new
//     initial states reach, without the move search, then labelled and
//     solved (ResolvePath::LocalProduct). With the same assumptions and
//     every previous system goal kept, νZ starts from the previous W lifted
//     (W_new projects into W_old) and the previous goals are settled (their
//     attractors lift exactly: the projection is a bisimulation for them).
//   * Anything else (a sensor member: a new input; a memory member whose
//     update the product cannot take; a changed safety formula, initial
//     states outside the previous graph, no previous solution): a global
//     solve, reported as ResolvePath::LocalFallbackGlobal with the reason.
//
// The reused graph's arrays are not copied: the new GameGraph's arrays are
// views of the previous one's (LargeArray::borrow), kept alive through
// GameGraph::storage_owner. Pass the previous solution as a shared_ptr for
// that; with a plain pointer, which may not outlive the result, the arrays
// are copied.
//
//   Resynthesis first = resolve(nullptr, spec0, request, ResolveMode::Local);
//   std::shared_ptr<const SolveResult> prev = std::move(first.result);
//   Resynthesis next = resolve(prev, spec1, request, ResolveMode::Local);
//   next.stats.path  // Local, or LocalFallbackGlobal and next.stats.fallback
//
// Both paths give the same W state by state (lifted by valuation), the same
// verdict, and strategies that pass the verifier
// (tests/solver/resolve_test.cpp checks it on random growth sequences).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gr1x/pipeline.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {

// How a grown mission is to be solved again.
enum class ResolveMode { Global, Local };
const char* to_string(ResolveMode mode);  // "global", "local"
std::optional<ResolveMode> resolve_mode_from_name(std::string_view name);

// What was done.
enum class ResolvePath {
  Global,               // asked for global
  Local,                // the previous graph reused (warm start or not: ResolveStats)
  LocalFallbackGlobal,  // asked for local; nothing reusable (ResolveStats::fallback says why)
  LocalProduct,         // memory members: the previous graph times their monitor, built without the move search
};
const char* to_string(ResolvePath path);  // "global", "local", "local-fallback-global", "local-product"

struct ResolveStats {
  ResolvePath path = ResolvePath::Global;
  std::string fallback;         // LocalFallbackGlobal: why the previous graph was not reused
  bool warm_start = false;      // νZ started from the previous W
  bool z_changed = false;       // warm start: the new goals shrank W (every goal was then recomputed)
  std::size_t goals_copied = 0;     // goal sets copied from the previous game
  std::size_t goals_labelled = 0;   // goal sets evaluated on the reused graph
  std::uint64_t attractors = 0;     // μY_j computed by the engine
  std::size_t memory_members = 0;   // LocalProduct: outputs added by the product
  double label_seconds = 0;         // Local: initial states and goal sets (SolveTimings::enumerate)
  double product_seconds = 0;       // LocalProduct: building the product (part of label_seconds)
  double solve_seconds = 0;         // engine and decide (SolveTimings::solve)
};

struct Resynthesis {
  std::unique_ptr<SolveResult> result;     // the new game, W and verdict; result->spec is set
  ResolveMode path = ResolveMode::Global;  // Local exactly when the previous graph was reused (or extended: LocalProduct)
  ResolveStats stats;
  // Local with W unchanged and the same assumptions in the same order: per
  // system goal of the new game, the previous goal it equals (-1: a new
  // one), for SystemRanks' reusing constructor (strategy.hpp). Empty when
  // the previous ranks say nothing about the new game.
  std::vector<std::int64_t> ranks_from;
};

// Solves `next` given the solution in force (`previous`, may be null: then
// the path is global). The previous solution must come from resolve() (it
// carries its spec, SolveResult::spec) to be reused. Keeps `previous`'s
// graph alive in the result when it is reused. Throws what solve_spec()
// throws.
Resynthesis resolve(std::shared_ptr<const SolveResult> previous, const Spec& next, const SolveRequest& request,
                    ResolveMode mode = ResolveMode::Global);
// The same; a reused graph is copied, as `previous` may not outlive the result.
Resynthesis resolve(const SolveResult* previous, const Spec& next, const SolveRequest& request,
                    ResolveMode mode = ResolveMode::Global);

namespace detail {
// Mutation checks (tests only): deliberately unsound variants of the local
// path, which the equality tests must catch.
enum class ResolveMutation {
  None,
  WarmStartAlways,  // warm start whenever the graph is reused (goals removed, assumptions changed)
  StaleAttractor,   // the previous goals stay settled after Z shrinks
  ProductWrongUpdate,   // the memory product: m' flipped on one edge
  ProductWrongInitial,  // the memory product: the initial memory bits flipped
  NoPieceReuse,         // not unsound: a global re-solve compiles every piece afresh (the reference for reuse)
  StalePieces,          // a residual the previous build's store lacks takes the previous pieces of its id
  ProductWrongPredecessors,  // the memory product: predecessors from one product bundle per previous bundle
  BundleColumnAnyVariable,   // a column read off one state per bundle also for a variable that keys no bundle
  StaleVerdict,              // the previous verdict kept whenever the initial states are the same (W changed or not)
  ProductLiftedGoalInAnotherSlot,  // the memory product: the lifted previous goals rotated among their new slots
  ProductWrongMemoryTable,   // the memory product: the predecessor scan's next memories read for the other values of the sets at t
  ProductPrescanMiscount,    // the memory product: a predecessor range pre-scanned for another thread counted one entry short
  ProductBundleNumbersReversed,  // the memory product: state → bundle reads the bundles' numbering (by key) reversed
  ProductBundleListsAnyMemory,   // the memory product: bundle → states off the previous lists, every memory value taken
  ProductGatherOneMemory,        // the memory product: the predecessor scan files every entry of t under memory 0
};
void set_resolve_mutation(ResolveMutation mutation);
}  // namespace detail

}  // namespace gr1x
