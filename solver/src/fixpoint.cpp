#include "fixpoint.hpp"

#include <algorithm>
#include <atomic>
#include <bit>

namespace gr1x {
namespace detail {
namespace {
std::atomic<bool> predecessor_edges_mutation{false};
}  // namespace
void set_predecessor_edges_mutation(bool on) { predecessor_edges_mutation.store(on); }
}  // namespace detail

namespace fixpoint {

bool holds_on_every_edge(const GameGraph& game, const Goal& goal) {
  // Word by word: O(states / 64) for `true`, the usual case.
  if (goal.kind == Goal::Kind::State && goal.states.size() == game.num_states()) {
    // A state goal holds on every edge when every state that has a
    // predecessor satisfies it.
    for (std::size_t w = 0; w < goal.states.num_words(); ++w) {
      Bitset::Word missing = ~goal.states.word(w) & valid_bits(game.num_states(), w);
      for (; missing; missing &= missing - 1) {
        const std::size_t s = w * Bitset::kBits + static_cast<std::size_t>(std::countr_zero(missing));
        if (in_degree(game, static_cast<StateId>(s)) > 0) return false;
      }
    }
    return true;
  }
  if (goal.kind == Goal::Kind::Edge && goal.edges.size() == game.num_edges()) {
    for (std::size_t w = 0; w < goal.edges.num_words(); ++w)
      if (~goal.edges.word(w) & valid_bits(game.num_edges(), w)) return false;
    return true;
  }
  for (EdgeId e = 0; e < game.num_edges(); ++e)
    if (!game.goal_holds(goal, e)) return false;
  return true;
}

std::vector<EdgeId> predecessor_edges(const GameGraph& game) {
  // Counting sort of the edges by successor, visiting them in edge order:
  // each state's list comes out sorted by choice (choice_edges is monotone).
  const std::size_t num_states = game.num_states();
  std::vector<std::uint32_t> cursor(game.pred_begin.begin(), game.pred_begin.end() - (num_states ? 1 : 0));
  std::vector<EdgeId> out(game.num_edges());
  // game.pred_choices lists the same (choice, state) pairs, one edge each,
  // and the enumerator lists them in that order: then the sort writes its
  // answer straight into `out`, checked entry by entry, and needs no other
  // array (each fresh page costs a fault: networks, 161 k edges, spent a
  // quarter of its solve clearing the pages of two more).
  const bool trust = detail::predecessor_edges_mutation.load();
  bool in_order = true;
  for (ChoiceId c = 0; c < game.num_choices() && in_order; ++c)
    for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1]; ++e) {
      const std::uint32_t slot = cursor[game.successors[e]]++;
      if (game.pred_choices[slot] != c && !trust) {
        in_order = false;
        break;
      }
      out[slot] = e;
    }
  if (in_order) return out;
  // Some state's list is in another order: sort into by_choice and by_edge,
  // and find each entry of such a list by binary search.
  std::copy(game.pred_begin.begin(), game.pred_begin.end() - (num_states ? 1 : 0), cursor.begin());
  std::vector<ChoiceId> by_choice(game.num_edges());
  std::vector<EdgeId> by_edge(game.num_edges());
  for (ChoiceId c = 0; c < game.num_choices(); ++c)
    for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1]; ++e) {
      const std::uint32_t slot = cursor[game.successors[e]]++;
      by_choice[slot] = c;
      by_edge[slot] = e;
    }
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

}  // namespace fixpoint
}  // namespace gr1x
