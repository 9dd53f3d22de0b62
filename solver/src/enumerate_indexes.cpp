// build_indexes(): bundle → states and state → predecessor choices, by
// counting sort (see enumerate_finish.hpp). Calling thread.
#include <vector>

#include "enumerate_finish.hpp"

namespace gr1x::enumeration {

void index_bundle_states(GameGraph& g) {
  const std::size_t n = g.state_bundle.size();
  const std::size_t nb = g.num_bundles();
  g.bundle_states.assign(nb + 1, 0);
  for (BundleId b : g.state_bundle) ++g.bundle_states[b + 1];
  for (std::size_t b = 0; b < nb; ++b) g.bundle_states[b + 1] += g.bundle_states[b];
  g.bundle_state_ids.resize(n);
  std::vector<std::uint32_t> fill(g.bundle_states.begin(), g.bundle_states.end() - 1);
  for (StateId s = 0; s < n; ++s) g.bundle_state_ids[fill[g.state_bundle[s]]++] = s;
}

void build_indexes(BuiltGraph& built) {
  GameGraph& g = built.graph;
  const std::size_t n = g.state_bundle.size();
  index_bundle_states(g);
  // state → predecessor choices, on the state table's memory (no longer
  // needed, and already written once).
  g.pred_begin.assign(n + 1, 0);
  for (StateId t : g.successors) ++g.pred_begin[t + 1];
  for (std::size_t s = 0; s < n; ++s) g.pred_begin[s + 1] += g.pred_begin[s];
  g.pred_choices = std::move(built.state_table).recycle_as<ChoiceId>();
  g.pred_choices.resize(g.successors.size());
  // pred_begin[t] serves as t's cursor, which leaves it at t+1's start;
  // shifting back restores it.
  for (ChoiceId c = 0; c < g.num_choices(); ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e)
      g.pred_choices[g.pred_begin[g.successors[e]]++] = c;
  for (std::size_t s = n; s > 0; --s) g.pred_begin[s] = g.pred_begin[s - 1];
  g.pred_begin[0] = 0;
}

}  // namespace gr1x::enumeration
