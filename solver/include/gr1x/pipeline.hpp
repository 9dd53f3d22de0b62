// gr1x — the one pipeline from a specification to a verdict.
//
//   Spec ──build_game──▶ GameGraph ──Engine::solve──▶ W ──decide──▶ Verdict
//
// Every caller that solves a spec goes through solve_spec(): `gr1x solve`,
// `gr1x interactive`, the benchmarks and the executor. Each option is
// resolved here once (thread count, memory budget, engine name), and the
// result says what was used, so that what is reported is what ran.
//
//   SolveRequest request;
//   request.semantics = Semantics::Robotics;
//   request.merge_unread_variables = true;   // a verdict only, no strategy
//   request.reduce_choices = true;           // likewise
//   SolveResult r = solve_spec(spec, request);
//   if (r.verdict.realizable) …
//
// Threads: solve_spec runs on the calling thread and blocks until the game
// is solved; the enumerator and the engine start their own workers (up to
// `threads`) and stop them before it returns.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "gr1x/game.hpp"
#include "gr1x/semantics.hpp"
#include "gr1x/solver.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {

inline constexpr const char* kDefaultEngine = "parallel";

struct SolveRequest {
  Semantics semantics = Semantics::Standard;
  std::string engine = kDefaultEngine;  // a name from engine_names()
  unsigned threads = 0;                 // 0 = all hardware threads
  std::size_t max_memory = 0;           // 0 = default_memory_budget()
  // States as classes of valuations (game.hpp). Enough for the verdict and
  // W; strategies and SystemRanks need it off.
  bool merge_unread_variables = false;
  // Identical and dominated environment choices dropped, label-only inputs
  // searched instead of enumerated (BuildOptions::reduce_choices). Same
  // verdict and W; strategies need it off.
  bool reduce_choices = false;
  // Label-only outputs searched instead of enumerated
  // (BuildOptions::reduce_outputs). Same verdict and W; strategies need it off.
  bool reduce_outputs = false;
  // Counts during long phases (see ProgressFn), and the start of each phase
  // ("enumerating the game", "solving (parallel engine)"), for progress lines.
  ProgressFn progress;
  std::function<void(const std::string& phase)> phase_started;
  // The enumerator's compiled pieces of an earlier solve (SolveResult::pieces)
  // to reuse (BuildOptions::reuse_pieces); and whether to keep this solve's
  // in SolveResult::pieces. Same game either way. resolve() sets both.
  std::shared_ptr<const enumeration::PieceCache> reuse_pieces;
  bool keep_pieces = false;
};

struct SolveTimings {
  double enumerate = 0;  // build_game
  double solve = 0;      // the engine and decide()
};

struct ResolveCache;  // resolve()'s (solver/src/resolve_labels.hpp)

struct SolveResult {
  GameGraph game;
  Solution solution;  // W and the engine's counts
  Verdict verdict;
  // What the request resolved to.
  std::string engine;
  unsigned threads = 0;
  std::size_t memory_budget = 0;
  BuildStats build;
  SolveTimings seconds;
  // The spec solved, kept by resolve() (gr1x/resolve.hpp) so that the next
  // re-solve can compare against it; null from solve_spec().
  std::shared_ptr<const Spec> spec;
  // What a local re-solve keeps for the next one (per-variable state sets of
  // this game's states, shared by the results that reuse the graph; the
  // spec's variable masks): set by resolve()'s local path, else null.
  std::shared_ptr<const ResolveCache> resolve_cache;
  // The enumerator's compiled move-search pieces, for the next re-solve's
  // build (SolveRequest::keep_pieces; a local re-solve carries the previous
  // result's forward): null unless asked for.
  std::shared_ptr<const enumeration::PieceCache> pieces;
};

// Builds the game of `spec`, solves it with the requested engine and decides
// the verdict. Throws gr1x::Error: Usage for an unknown engine (before any
// work), Input for a malformed spec, Resource past the memory budget.
SolveResult solve_spec(const Spec& spec, const SolveRequest& request);

}  // namespace gr1x
