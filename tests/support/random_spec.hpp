// Seeded random GR(1) specifications for differential tests.
#pragma once

#include <cstdint>
#include <map>

#include "gr1x/game.hpp"
#include "gr1x/spec.hpp"

namespace gr1x::test {

struct RandomSpecOptions {
  std::size_t max_vars = 8;    // inputs + outputs, at least 2
  std::size_t max_inputs = 4;
};

// A random spec drawn from `seed` (same seed, same spec): 0..4 inputs and at
// least one output; θe over x, θs over x, y; ρe over x, y, x' (never y');
// ρs over all four; 0..2 env and 0..3 sys liveness lines, some over primed
// variables, some mixing current and next. Safety and init parts are
// conjunctions of short clauses, dense enough that both verdicts are common;
// now and then a part is unsatisfiable, so that env and sys deadlocks occur.
Spec random_spec(std::uint64_t seed, const RandomSpecOptions& options = {});

// A random spec (max 9 vars, 5 inputs) in which some inputs are read by
// goals alone (label-only inputs, BuildOptions::reduce_choices): they are
// removed from ρe and ρs and woven into the goals so that they only help,
// only hurt, do both (xor), or come in duplicated pairs; sometimes as next
// values in a goal that also reads the current state (an edge goal); now
// and then θe reads one of them.
Spec random_spec_with_label_only_inputs(std::uint64_t seed);

// f with every occurrence (current or next; with current_only, current
// alone) of a variable v with fixed[v] >= 0 replaced by that constant;
// `memo` carries the rewritten nodes between calls on one store and mode.
FormulaId substitute(FormulaStore& f, FormulaId id, const std::vector<int>& fixed,
                     std::map<FormulaId, FormulaId>& memo, bool current_only = false);

// f of `from`, copied into `to` with variable v renamed var_map[v] (spec
// surgery: a new member shifts the variables after it).
FormulaId copy_formula(const FormulaStore& from, FormulaId f, FormulaStore& to, const std::vector<VarId>& var_map);

struct RandomGameOptions {
  std::uint32_t states = 20000;
  std::uint32_t max_states_per_bundle = 3;
  std::uint32_t max_choices = 3;     // per bundle
  std::uint32_t max_successors = 4;  // per choice
  double env_heavy = 0.35;           // bundles with ≥ 2 choices of one successor each
  // Successors are drawn within this distance of the bundle's first state
  // (0 = anywhere): small windows give long attractor chains and the
  // locality of a BFS-numbered graph.
  std::uint32_t window = 0;
};

// A random game graph built directly (no spec), with every array filled as
// game.hpp documents: bundles of 1..max_states_per_bundle consecutive states;
// a fraction env_heavy of them with 2..max_choices choices of one successor,
// the others with 1..2 choices of 1..max_successors distinct successors;
// rarely a bundle without choices (environment deadlock) or a choice without
// successors (system deadlock); 1..2 sys goals and 1..2 env goals, State or Edge kind, the sys
// goals sparse and the env goals dense. Initial state 0.
GameGraph random_game(std::uint64_t seed, const RandomGameOptions& options = {});

}  // namespace gr1x::test
