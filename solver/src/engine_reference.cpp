// Engine `reference`: the textbook nested fixpoint
//   W = νZ. ∧_j μY. ∨_i νX. cpre((Js_j ∧ Z) ∨ Y ∨ (¬Je_i ∧ X))
// computed literally over explicit sets, with a cpre that loops over every
// state, its bundle's choices and their edges. No counters, no warm starts,
// no shortcuts: it is the oracle the other engines are tested against, so it
// must stay small enough to check by reading.
#include "engines.hpp"
#include "progress.hpp"

namespace gr1x {
namespace {

// cpre(good): s is in it iff every choice of its bundle has some good edge.
// A bundle without choices (the environment is stuck) is in every cpre; a
// choice without successors (the system is stuck) is never good.
template <class GoodEdge>
Bitset cpre(const GameGraph& game, GoodEdge&& good, SolveStats& stats) {
  Bitset out(game.num_states());
  for (StateId s = 0; s < game.num_states(); ++s) {
    const BundleId b = game.state_bundle[s];
    bool all_choices_good = true;
    for (ChoiceId c = game.bundle_choices[b]; c < game.bundle_choices[b + 1]; ++c) {
      bool some_edge_good = false;
      for (EdgeId e = game.choice_edges[c]; e < game.choice_edges[c + 1]; ++e) {
        ++stats.edge_visits;
        if (good(e, game.successors[e])) some_edge_good = true;
      }
      if (!some_edge_good) all_choices_good = false;
    }
    out.assign(s, all_choices_good);
  }
  return out;
}

Bitset winning_region(const GameGraph& game, SolveStats& stats, detail::ThrottledProgress report) {
  const std::size_t n = game.num_states();
  Bitset z(n, true);
  while (true) {
    ++stats.outer_iterations;
    report("nu-Z rounds; states out of Z", n - z.count(), n);
    Bitset z_next(n, true);
    for (const Goal& sys_goal : game.sys_goals) {
      Bitset y(n, false);
      while (true) {
        Bitset y_next(n, false);
        for (const Goal& env_goal : game.env_goals) {
          Bitset x(n, true);
          while (true) {
            ++stats.inner_iterations;
            auto good = [&](EdgeId e, StateId t) {
              return (game.goal_holds(sys_goal, e) && z.test(t)) || y.test(t) ||
                     (!game.goal_holds(env_goal, e) && x.test(t));
            };
            Bitset x_next = cpre(game, good, stats);
            if (x_next == x) break;
            x = std::move(x_next);
          }
          y_next |= x;
        }
        if (y_next == y) break;
        y = std::move(y_next);
      }
      z_next &= y;
    }
    if (z_next == z) return z;
    z = std::move(z_next);
  }
}

class ReferenceEngine final : public Engine {
 public:
  Solution compute(const GameGraph& game, const SolveOptions& options) override {
    Solution out;
    out.winning = winning_region(game, out.stats, detail::ThrottledProgress(options.progress, options.progress_interval));
    return out;
  }
  // No TBB in here: no arena either.
  Solution solve_on_one_thread(const GameGraph& game, const SolveOptions& options) override {
    return compute(game, options);
  }
};

}  // namespace

namespace engine_factories {
std::unique_ptr<Engine> make_reference() { return std::make_unique<ReferenceEngine>(); }
}  // namespace engine_factories
}  // namespace gr1x
