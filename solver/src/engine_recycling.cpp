// Engine `recycling`: the parallel engine's kernel (parallel_kernel.hpp) and
// driver (fixpoint::winning_region), with fixpoint recycling of the νX
// rounds: each νX starts from the X that the same step reached in the
// previous νZ round instead of from μY_j of that round (the parallel
// engine's bound[j]) or from all states. Recycling for GR(1) is described by
// Firman, Maoz and Ringert, "Performance heuristics for GR(1) synthesis and
// related algorithms", Acta Informatica (2020), who evaluate it in Spectra
// Tools. It computes the same sets as `parallel` at every step, so W, the
// counts of rounds and (through W) the strategies are the same; only the
// edges that a νX reads change.
//
// Why the start is sound. Write the driver's μY_j for a fixed Z as the
// sequence it computes (fixpoint.hpp, winning_region):
//   Y_0(Z)     = Attr(T(Z)),                    T(Z) = Js_j ∧ Z on successors
//   X_s(Z)     = νX. cpre(T(Z) ∨ Y_s(Z) ∨ (¬Je_{i(s)} ∧ X)),   i(s) = waiting[s mod n]
//   Y_{s+1}(Z) = Attr(T(Z) ∨ Y_s(Z) ∨ X_s(Z))
// where Attr is the least fixpoint of Y ↦ Y ∪ cpre(target ∨ Y). The env goal
// of step s depends only on s (the round-robin does not skip: an idle step
// keeps Y and still counts), so the same index means the same operator in
// every νZ round. Every map here is monotone in its arguments (cpre is, and
// lfp/gfp of monotone maps are monotone in their parameters). νZ only
// shrinks: Z' ⊆ Z for any later round. By induction on s, Y_s(Z') ⊆ Y_s(Z)
// and X_s(Z') ⊆ X_s(Z): T(Z') ⊆ T(Z), so the operator whose gfp is X_s(Z'),
// f'(X) = cpre(T(Z') ∨ Y_s(Z') ∨ (¬Je ∧ X)), lies below f(X) of X_s(Z), and
// gfp f' ⊆ gfp f. The kernel's νX computes the greatest X ⊆ S with
// X ⊆ f'(X) for its start S; when gfp f' ⊆ S this is gfp f' itself (gfp f'
// is such an X, and any such X is a post-fixpoint, so below gfp f').
// Hence S = X_s(Z) ∩ bound[j] gives exactly X_s(Z'): the recorded X_s of any
// earlier round (the record is overwritten each round, but an older one is
// as good, Z only shrinks) and bound[j] ⊇ μY_j(Z') (fixpoint.hpp). Steps
// past the last one recorded (the old μY_j was closed sooner, or stopped
// early because Z ⊆ Y) have no record and start from bound[j] as in
// `parallel`.
//
// Memory: one bit per state per recorded (goal, step). The records share
// what the budget (SolveOptions::max_memory) leaves after the game, a
// quarter of it; a step that finds no room keeps no record and its next
// round starts from bound[j] (stats.recycled_bytes says what was kept).
//
// Mutation check: NuXRecords::unsound_earlier_stage (set through
// detail::set_recycling_mutation) starts step s from the same env goal's X
// one stage earlier in the same round, a subset of the true X_s; the
// engine tests must then see a wrong W.
#include <atomic>

#include "engines.hpp"
#include "parallel_kernel.hpp"

namespace gr1x {
namespace detail {
namespace {
std::atomic<bool> recycling_mutation{false};
}  // namespace
void set_recycling_mutation(bool on) { recycling_mutation.store(on); }
}  // namespace detail

namespace {

using namespace fixpoint;

class RecyclingEngine final : public Engine {
 public:
  Solution compute(const GameGraph& game, const SolveOptions& options) override {
    return run(game, options, Loops::OnTbb);
  }
  // As the parallel engine's: its kernel with the loops inline, no TBB.
  Solution solve_on_one_thread(const GameGraph& game, const SolveOptions& options) override {
    return run(game, options, Loops::Inline);
  }

 private:
  Solution run(const GameGraph& game, const SolveOptions& options, Loops loops) {
    const std::size_t budget = resolve_memory_budget(options.max_memory);
    const std::size_t game_bytes = game.memory_bytes();
    NuXRecords records(game.sys_goals.size(), game.num_states(), budget > game_bytes ? (budget - game_bytes) / 4 : 0);
    if (detail::recycling_mutation.load()) {
      records.unsound_earlier_stage = true;
      std::size_t running = 0;
      for (const Goal& goal : game.env_goals) running += !holds_on_every_edge(game, goal);
      records.unsound_stage_distance = running ? running : 1;
    }
    Solution out = solve_with_kernel<DirectionOptimizingKernel>(game, options, &records, loops);
    out.stats.recycled_bytes = records.bytes();
    return out;
  }
};

}  // namespace

namespace engine_factories {
std::unique_ptr<Engine> make_recycling() { return std::make_unique<RecyclingEngine>(); }
}  // namespace engine_factories
}  // namespace gr1x
