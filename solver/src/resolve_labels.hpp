// Internal: what local re-solving (resolve.cpp) needs from the enumerator
// without enumerating: the masks a build of a spec would use, and the goal
// sets and initial states of a spec on a graph that is already built.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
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
}  // namespace gr1x::enumeration

namespace gr1x {

// Per variable, the set of a graph's states whose valuation has it true:
// computed when a goal first reads the variable (by 64×64 bit transposes
// of the valuations), then kept with the
// SolveResult (SolveResult::resolve_cache); a result that reuses the graph
// starts from its previous result's columns (shared bitsets), so that a
// new state goal over those variables is a few word-wise operations per
// formula node instead of an evaluation per state. Valid only for the
// states of the graph it was computed on.
struct StateColumns {
  std::mutex mutex;                                 // held while columns are added
  std::vector<std::shared_ptr<const Bitset>> of_var;  // by VarId; null until computed
  // A missing column from something cheaper than a pass over the
  // valuations, or null (the memory product derives its columns from the
  // previous game's and from its pairs); set only while the graph is labelled.
  std::function<std::shared_ptr<const Bitset>(VarId)> derive;
};

// What a local re-solve keeps with its result (SolveResult::resolve_cache)
// for the next one: the graph's columns (their bitsets shared along a chain of results
// that reuse the graph) and the masks of the spec solved.
struct ResolveCache {
  std::shared_ptr<StateColumns> columns;
  enumeration::SpecMasks masks;
};

}  // namespace gr1x

namespace gr1x::enumeration {

SpecMasks spec_masks(const Spec& spec, bool merge_unread_variables);

struct EnumerationContext;
class PartialEvaluator;
using ValuationKey = std::vector<std::uint64_t>;

// θe's solutions x and, for each, θs's valuations (x, y) masked to what a
// state keeps, in the order add_initial_states() (enumerate.cpp) finds them.
std::vector<std::pair<ValuationKey, std::vector<ValuationKey>>> initial_valuations(const EnumerationContext& ctx,
                                                                                   PartialEvaluator& eval);

// For each valuation of `keys` (graph.words_per_state words each), the
// first state of `graph` with that valuation, or 0xffffffff: one scan of
// the states through an open-addressing table of the keys.
std::vector<StateId> find_states(const GameGraph& graph, const std::vector<std::uint64_t>& keys);

// Fills out.env_goals, out.sys_goals and out's initial states (init_groups,
// init_states, init_inputs) for `spec` on the states and edges of `graph`:
// goal i of a part is copied from graph's goal env_from[i] (sys_from[i]) when
// that is ≥ 0 (the same formula), else evaluated on every state (state
// goals) or edge (edge goals). The caller has checked that `graph` is the
// game of a spec with the same variables, ρe and ρs, state mask, and a key
// mask that contains spec's. Returns false, with `why`, when an initial
// state of `spec` is not a state of `graph` (then nothing is reusable).
// With same_initial (θe and θs unchanged), graph's initial states are
// copied instead of being found again. Also returns false, with `why`,
// when spec's masks (`masks`, set) do not fit previous_masks, graph's
// spec's: another state mask, or a key variable that does not key graph's
// bundles. With `columns` (for graph's states),
// a new state goal is evaluated on the columns of the variables it reads
// (computed into `columns` when missing) rather than state by state.
// The states of `graph` where f (of `store`) holds, primed and unprimed
// variables both read from the state's valuation, word-wise over the
// columns (computed into `columns`, which must be graph's, when missing).
Bitset states_satisfying(const FormulaStore& store, FormulaId f, const GameGraph& graph, StateColumns& columns);

bool label_graph(const Spec& spec, const BuildOptions& options, const GameGraph& graph,
                 const std::vector<std::int64_t>& env_from, const std::vector<std::int64_t>& sys_from,
                 bool same_initial, const SpecMasks& previous_masks, SpecMasks& masks, GameGraph& out,
                 std::string& why, StateColumns* columns = nullptr);

}  // namespace gr1x::enumeration
