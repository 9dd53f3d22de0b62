// Internal: what local re-solving (resolve.cpp) needs from the enumerator
// without enumerating: the masks a build of a spec would use, and the goal
// sets and initial states of a spec on a graph that is already built.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gr1x/game.hpp"
#include "gr1x/spec.hpp"

namespace gr1x::enumeration {

// The variable masks build_game(spec, merge) would use (enumerate_context.hpp):
// which current-state variables key a bundle, which a state keeps.
struct SpecMasks {
  std::vector<std::uint64_t> key_mask, state_mask;
};
SpecMasks spec_masks(const Spec& spec, bool merge_unread_variables);

// Fills out.env_goals, out.sys_goals and out's initial states (init_groups,
// init_states, init_inputs) for `spec` on the states and edges of `graph`:
// goal i of a part is copied from graph's goal env_from[i] (sys_from[i]) when
// that is ≥ 0 (the same formula), else evaluated on every state (state
// goals) or edge (edge goals). The caller has checked that `graph` is the
// game of a spec with the same variables, ρe and ρs, state mask, and a key
// mask that contains spec's. Returns false, with `why`, when an initial
// state of `spec` is not a state of `graph` (then nothing is reusable).
// With same_initial (θe and θs unchanged), graph's initial states are
// copied instead of being found again.
bool label_graph(const Spec& spec, const BuildOptions& options, const GameGraph& graph,
                 const std::vector<std::int64_t>& env_from, const std::vector<std::int64_t>& sys_from,
                 bool same_initial, GameGraph& out, std::string& why);

}  // namespace gr1x::enumeration
