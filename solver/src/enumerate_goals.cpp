// add_goals(): the game's goal sets, once every state and edge is known
// (see enumerate_finish.hpp). Calling thread.
#include <vector>

#include "enumerate_finish.hpp"

namespace gr1x::enumeration {

void add_goals(const EnumerationContext& ctx, PartialEvaluator& eval, BuiltGraph& built) {
  GameGraph& g = built.graph;
  const std::size_t n = g.state_bundle.size();
  const std::size_t W = ctx.words;
  for (int side = 0; side < 2; ++side) {
    const auto& part = side == 0 ? ctx.spec.env_liveness : ctx.spec.sys_liveness;
    auto& goals = side == 0 ? g.env_goals : g.sys_goals;
    for (std::size_t i = 0; i < part.size(); ++i) {
      Goal goal;
      const FormulaId f = part[i];
      const Support s = support(ctx.store, f);
      if (!s.current.empty() && !s.next.empty()) {
        goal.kind = Goal::Kind::Edge;
        goal.edges = Bitset(g.successors.size());
        const auto& bits = built.edge_labels[ctx.edge_goal_index(side == 0, i)];
        for (std::size_t w = 0; w < goal.edges.num_words() && w < bits.size(); ++w) goal.edges.word(w) = bits[w];
      } else {
        // One-step goals are state sets: unprimed ones read the state as
        // current, primed ones as next; both are just the state's valuation.
        goal.states = Bitset(n);
        const detail::Program prog = detail::compile_program(eval.residuals(), eval.residual(f, nullptr));
        // A goal over bundle-key variables only (the grid's pending bits and
        // region) is one evaluation per bundle.
        bool on_key = true;
        for (const auto* vars : {&s.current, &s.next})
          for (VarId v : *vars) on_key = on_key && has_var(ctx.key_mask, v);
        if (on_key) {
          std::vector<char> holds(g.num_bundles());
          for (std::size_t b = 0; b < holds.size(); ++b) holds[b] = prog.evaluate(built.bundle_keys.data() + b * W);
          for (StateId t = 0; t < n; ++t)
            if (holds[g.state_bundle[t]]) goal.states.set(t);
        } else {
          for (StateId t = 0; t < n; ++t)
            if (prog.evaluate(g.valuations.data() + std::size_t(t) * W)) goal.states.set(t);
        }
      }
      goals.push_back(std::move(goal));
    }
    if (goals.empty()) {
      Goal all;
      all.states = Bitset(n, true);
      goals.push_back(std::move(all));
    }
  }
}

}  // namespace gr1x::enumeration
