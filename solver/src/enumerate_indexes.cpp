// build_indexes(): bundle → states and state → predecessor choices, by
// counting sort (see enumerate_finish.hpp).
#include <algorithm>
#include <vector>

#include <tbb/parallel_for.h>

#include "enumerate_finish.hpp"

namespace gr1x::enumeration {

void index_bundle_states(GameGraph& g) {
  const std::size_t n = g.state_bundle.size();
  const std::size_t nb = g.num_bundles();
  g.bundle_states.assign(nb + 1, 0);
  for (BundleId b : g.state_bundle) ++g.bundle_states[b + 1];
  for (std::size_t b = 0; b < nb; ++b) g.bundle_states[b + 1] += g.bundle_states[b];
  g.bundle_state_ids.resize_for_overwrite(n);  // every entry is written below
  std::vector<std::uint32_t> fill(g.bundle_states.begin(), g.bundle_states.end() - 1);
  for (StateId s = 0; s < n; ++s) g.bundle_state_ids[fill[g.state_bundle[s]]++] = s;
}

void build_indexes(BuiltGraph& built, unsigned threads) {
  GameGraph& g = built.graph;
  const std::size_t n = g.state_bundle.size(), edges = g.successors.size(), choices = g.num_choices();
  index_bundle_states(g);
  // state → predecessor choices, on the state table's memory (no longer
  // needed, and already written once). Every entry is written below.
  g.pred_choices = std::move(built.state_table).recycle_as<ChoiceId>();
  g.pred_choices.resize_for_overwrite(edges);
  g.pred_begin.assign(n + 1, 0);
  // Sorted in `parts` consecutive ranges of choices at once, each with a
  // cursor per state: t's list holds part 0's choices into t, then part
  // 1's, ..., in choice order as one pass makes it, for any number of
  // parts. At most two, and only with two edges per state: their cursors
  // (8 bytes per state) then fit in what the budget counts for solving,
  // which is not allocated yet (GraphBuilder::estimated_bytes).
  const std::size_t parts = threads > 1 && edges >= 2 * n ? 2 : 1;
  if (parts == 1) {
    for (StateId t : g.successors) ++g.pred_begin[t + 1];
    for (std::size_t s = 0; s < n; ++s) g.pred_begin[s + 1] += g.pred_begin[s];
    // pred_begin[t] serves as t's cursor, which leaves it at t+1's start;
    // shifting back restores it. Through local pointers with the choice's
    // end held: a store through `cursor` could otherwise change
    // choice_edges for all the compiler knows, and a dense game (275 edges
    // per state) reloaded it on every edge.
    const EdgeId* choice_edges = g.choice_edges.data();
    const StateId* successors = g.successors.data();
    std::uint32_t* cursor = g.pred_begin.data();
    ChoiceId* pred = g.pred_choices.data();
    for (ChoiceId c = 0; c < choices; ++c) {
      const EdgeId end = choice_edges[c + 1];
      for (EdgeId e = choice_edges[c]; e < end; ++e) pred[cursor[successors[e]]++] = c;
    }
    for (std::size_t s = n; s > 0; --s) g.pred_begin[s] = g.pred_begin[s - 1];
    g.pred_begin[0] = 0;
    return;
  }
  // Part p: choices [first[p], first[p + 1]), about edges / parts edges each.
  std::vector<std::size_t> first(parts + 1, choices);
  for (std::size_t p = 0; p < parts; ++p)
    first[p] = static_cast<std::size_t>(
        std::lower_bound(g.choice_edges.begin(), g.choice_edges.begin() + std::ptrdiff_t(choices),
                         static_cast<EdgeId>(p * edges / parts)) -
        g.choice_edges.begin());
  std::vector<std::uint32_t> cursor(parts * n, 0);  // part p's at p·n + t
  tbb::parallel_for(std::size_t{0}, parts, [&](std::size_t p) {
    std::uint32_t* count = cursor.data() + p * n;
    for (EdgeId e = g.choice_edges[first[p]]; e < g.choice_edges[first[p + 1]]; ++e) ++count[g.successors[e]];
  });
  std::uint32_t at = 0;
  for (std::size_t t = 0; t < n; ++t) {
    g.pred_begin[t] = at;
    for (std::size_t p = 0; p < parts; ++p) {
      const std::uint32_t count = cursor[p * n + t];
      cursor[p * n + t] = at;
      at += count;
    }
  }
  g.pred_begin[n] = at;
  tbb::parallel_for(std::size_t{0}, parts, [&](std::size_t p) {
    std::uint32_t* next = cursor.data() + p * n;
    for (std::size_t c = first[p]; c < first[p + 1]; ++c)
      for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e)
        g.pred_choices[next[g.successors[e]]++] = static_cast<ChoiceId>(c);
  });
}

}  // namespace gr1x::enumeration
