// Test oracles for the game graph: a brute-force enumerator for small specs,
// hand-made games, and a checker of the GameGraph invariants.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gr1x/game.hpp"
#include "gr1x/spec.hpp"

namespace gr1x::test {

// The reachable game of a spec with at most kMaxBruteForceVars variables,
// by enumerating every valuation and evaluating the formulas with
// gr1x::evaluate. One bundle per state; states numbered in BFS order from the
// initial states; choices ordered by x', successors by y'. Init groups: one
// per x with θe(x), in increasing x, listing the (x, y) with θs(x, y) in
// increasing y. θe is read with y = 0 and ρe with y' = 0 (they must not
// read those). Goals: a liveness formula over unprimed variables only is a
// State goal on the state as current valuation, over primed ones only a State
// goal on the state as next valuation, a mixed one an Edge goal on (s, t); no
// liveness formula gives one `true` State goal. Throws std::invalid_argument
// for larger specs.
constexpr std::size_t kMaxBruteForceVars = 12;
GameGraph brute_force_game(const Spec& spec);

// A hand-made game. moves[b] lists bundle b's choices, each the list of its
// successor states; state_bundle[s] is state s's bundle. Valuations are the
// state ids (num_vars = 32); the initial states form one init group. Goals
// start as one `true` State goal on each side: tests replace them.
GameGraph make_game(const std::vector<BundleId>& state_bundle,
                    const std::vector<std::vector<std::vector<StateId>>>& moves,
                    const std::vector<StateId>& initial = {0});
// Same with one bundle per state: moves[s] are state s's choices.
GameGraph make_game(const std::vector<std::vector<std::vector<StateId>>>& moves,
                    const std::vector<StateId>& initial = {0});

// Goals for hand-made games.
Goal state_goal(const GameGraph& game, const std::vector<StateId>& states);
// The edges given as (choice, successor state) pairs.
Goal edge_goal(const GameGraph& game, const std::vector<std::pair<ChoiceId, StateId>>& edges);

// Fills bundle_states/bundle_state_ids from state_bundle, choice_bundle from
// bundle_choices, and the predecessor index from the successors (counting
// sort in edge order).
void index_game(GameGraph& game);

// Empty when every array of the graph has the size and the structure that
// game.hpp documents; otherwise a description of the first violation.
// The first array in which two graphs differ ("" when they are identical,
// id for id): for checking that a build does not depend on the thread count.
std::string graph_difference(const GameGraph& a, const GameGraph& b);

std::string game_invariant_violation(const GameGraph& game);

// Empty when `merged` (BuildOptions::merge_unread_variables) is the quotient
// of `full`: every full state has its class; a full bundle's choices, in
// order, lead to the classes of their successors (each once, in the order of
// first appearance) with the same edge labels; goals and initial groups
// agree. Otherwise the first difference.
std::string quotient_difference(const GameGraph& full, const GameGraph& merged);

}  // namespace gr1x::test
