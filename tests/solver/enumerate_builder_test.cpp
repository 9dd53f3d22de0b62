#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gr1x/game.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/solver.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

// The predecessor index (pred_begin, pred_choices) read back against the
// edges: per state, the choices with an edge into it, one entry per edge,
// in choice order.
std::string predecessor_difference(const GameGraph& g) {
  std::vector<std::vector<ChoiceId>> expected(g.num_states());
  for (ChoiceId c = 0; c < g.num_choices(); ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) expected[g.successors[e]].push_back(c);
  if (g.pred_begin.size() != g.num_states() + 1) return "pred_begin has " + std::to_string(g.pred_begin.size());
  for (StateId t = 0; t < g.num_states(); ++t) {
    const std::vector<ChoiceId> got(g.pred_choices.begin() + g.pred_begin[t], g.pred_choices.begin() + g.pred_begin[t + 1]);
    if (got != expected[t])
      return "state " + std::to_string(t) + ": " + std::to_string(got.size()) + " predecessors, expected " +
             std::to_string(expected[t].size());
  }
  return "";
}

// Most of this game's edges come from successor lists that earlier choices
// made (GraphBuilder counts their in-degrees per list use, at finish()):
// an in-degree left out or counted twice misplaces every list after it.
TEST(GraphBuilder, PredecessorsOfSharedListsAreCounted) {
  const Spec s =
      read_slugsin_file(test::data_path("slugs/example_outermost_fixed_point_unrealizability.slugsin"));
  for (unsigned threads : {1u, 2u}) {
    BuildOptions opt;
    opt.threads = threads;
    const GameGraph g = build_game(s, opt);
    EXPECT_EQ(g.num_edges(), 804192u);
    EXPECT_EQ(predecessor_difference(g), "") << threads << " threads";
  }
}

}  // namespace
}  // namespace gr1x
