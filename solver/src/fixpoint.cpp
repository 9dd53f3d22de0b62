#include "fixpoint.hpp"

#include <algorithm>

namespace gr1x::fixpoint {

bool holds_on_every_edge(const GameGraph& game, const Goal& goal) {
  for (EdgeId e = 0; e < game.num_edges(); ++e)
    if (!game.goal_holds(goal, e)) return false;
  return true;
}

std::vector<EdgeId> predecessor_edges(const GameGraph& game) {
  // Counting sort of the edges by successor, visiting them in edge order:
  // each state's list comes out sorted by choice (choice_edges is monotone).
  const std::size_t num_states = game.num_states();
  std::vector<std::uint32_t> cursor(game.pred_begin.begin(), game.pred_begin.end() - (num_states ? 1 : 0));
  std::vector<ChoiceId> by_choice(game.num_edges());
  std::vector<EdgeId> by_edge(game.num_edges());
  for (ChoiceId c = 0; c < game.num_choices(); ++c)
    for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1]; ++e) {
      const std::uint32_t slot = cursor[game.successors[e]]++;
      by_choice[slot] = c;
      by_edge[slot] = e;
    }
  // game.pred_choices lists the same (choice, state) pairs, one edge each;
  // if a state's list is in another order, find each entry by binary search.
  std::vector<EdgeId> out(game.num_edges());
  for (StateId t = 0; t < num_states; ++t) {
    const std::uint32_t begin = game.pred_begin[t], end = game.pred_begin[t + 1];
    if (std::equal(game.pred_choices.begin() + begin, game.pred_choices.begin() + end, by_choice.begin() + begin)) {
      std::copy(by_edge.begin() + begin, by_edge.begin() + end, out.begin() + begin);
      continue;
    }
    for (std::uint32_t k = begin; k < end; ++k) {
      auto it = std::lower_bound(by_choice.begin() + begin, by_choice.begin() + end, game.pred_choices[k]);
      out[k] = by_edge[static_cast<std::size_t>(it - by_choice.begin())];
    }
  }
  return out;
}

std::size_t max_degree(const GameGraph& game) {
  std::size_t d = 0;
  for (std::size_t b = 0; b < game.num_bundles(); ++b)
    d = std::max<std::size_t>(d, game.bundle_choices[b + 1] - game.bundle_choices[b]);
  for (std::size_t c = 0; c < game.num_choices(); ++c)
    d = std::max<std::size_t>(d, game.choice_edges[c + 1] - game.choice_edges[c]);
  return d;
}

}  // namespace gr1x::fixpoint
