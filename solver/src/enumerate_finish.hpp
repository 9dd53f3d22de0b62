// After the last bundle: the goals (enumerate_goals.cpp) and the indexes
// (enumerate_indexes.cpp) of a BuiltGraph. The pipeline has stopped; the
// two write different arrays of the graph and may run at once.
#pragma once

#include "enumerate_builder.hpp"
#include "enumerate_context.hpp"
#include "enumerate_partial_eval.hpp"

namespace gr1x::enumeration {

// Fills graph.env_goals and graph.sys_goals: state goals evaluated on the
// states (once per bundle when they read only the bundle key), edge goals
// from the producer's labels; `true` for a part without goals.
void add_goals(const EnumerationContext& ctx, PartialEvaluator& eval, BuiltGraph& built);

// Fills graph.bundle_states / bundle_state_ids and the predecessor index
// (pred_begin / pred_choices), by counting sort, the latter on up to
// `threads` threads of the current TBB arena (the index is the same for
// any number; more than one only with two edges per state); the
// predecessor lists take the memory of the state table. When every choice
// took a shared successor list, most states' predecessor lists may be
// copied from the lists' uses instead (true then; the index is the same).
bool build_indexes(BuiltGraph& built, unsigned threads);
// bundle → states (bundle_states, bundle_state_ids) from state_bundle, by
// counting sort.
void index_bundle_states(GameGraph& g);

}  // namespace gr1x::enumeration
