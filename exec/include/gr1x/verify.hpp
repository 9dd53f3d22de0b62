// gr1x — an independent check that a strategy implements a specification.
//
// Shares no fixpoint or game-graph code with the solver: every condition is
// evaluated on the Spec's formulas (gr1x::evaluate) over the strategy's own
// nodes and edges. For a system strategy it checks
//   1. initial coverage: robotics — every (x, y) with θe ∧ θs is an initial
//      node; standard — every x with θe has an initial node (x, y); initial
//      nodes satisfy θe ∧ θs. Strategies from slugs' formats do not mark
//      initial nodes: there every node satisfying θe ∧ θs counts as one;
//   2. every node has exactly one successor per next input x' allowed by ρe,
//      and none for inputs ρe forbids;
//   3. every edge satisfies ρs;
//   4. no cycle on which every assumption Je_i recurs misses a guarantee
//      Js_j: per j, drop the edges satisfying Js_j and look for a strongly
//      connected component whose internal edges still meet every Je_i.
// Goals are evaluated on edges (current = source node, next = target), which
// covers goals over x, y, their primed copies, or both.
// An environment (counter-)strategy is checked dually: initial nodes losing
// per semantics, one legal input per node with every legal system answer (or
// a deadlock), ρe on every edge, and no cycle meeting every Js_j whose
// environment assumptions are not all met.
#pragma once

#include <cstdint>
#include <string>

#include "gr1x/solver.hpp"
#include "gr1x/spec.hpp"
#include "gr1x/strategy.hpp"

namespace gr1x {

struct VerifyResult {
  bool valid = false;
  static constexpr std::uint32_t kNoNode = 0xffffffffu;
  std::uint32_t node = kNoNode;  // the offending node, when one is to blame
  std::string reason;            // empty when valid
  std::size_t nodes = 0, edges = 0;
  double seconds = 0;
  // Formula evaluations made (two- and three-valued): about a constant per
  // edge and per node, not 2^k per node for the k next values a safety
  // condition reads.
  std::uint64_t evaluations = 0;
};

// Throws gr1x::Error (Input) when the strategy's variables do not match the
// spec's, and (Resource) when an initial condition or ρe reads more than 24
// variables that would have to be enumerated, or when the strategy and the
// verifier's arrays (edge labels per goal, the SCC search) would pass
// `max_memory` bytes (0 = no limit), before any work.
VerifyResult verify_strategy(const Spec& spec, const Strategy& strategy, Semantics semantics,
                             std::size_t max_memory = 0);

}  // namespace gr1x
