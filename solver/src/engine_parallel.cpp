// Engine `parallel`: the counter-based fixpoint of fixpoint.hpp on oneTBB.
//
// The kernel (bundle sweeps, direction-optimizing levels) is in
// parallel_kernel.hpp; this engine drives it with winning_region().
#include <atomic>

#include "engines.hpp"
#include "parallel_kernel.hpp"

namespace gr1x {
namespace {
std::atomic<std::size_t> g_flagged_bundle_states{fixpoint::kFlaggedBundleStates};
}  // namespace

namespace detail {
void set_flagged_bundle_states(std::size_t min_states) {
  g_flagged_bundle_states.store(min_states ? min_states : fixpoint::kFlaggedBundleStates);
}
}  // namespace detail

std::size_t fixpoint::flagged_bundle_states() { return g_flagged_bundle_states.load(); }

namespace {

using namespace fixpoint;

class ParallelEngine final : public Engine {
 public:
  // Runs inside the arena that Engine::solve sets up with options.threads.
  Solution compute(const GameGraph& game, const SolveOptions& options) override {
    return solve_with_kernel<DirectionOptimizingKernel>(game, options);
  }
  // A game below SolveOptions::one_thread_below_edges: the same kernel with
  // its loops inline, so TBB is never started (parallel_kernel.hpp).
  Solution solve_on_one_thread(const GameGraph& game, const SolveOptions& options) override {
    return solve_with_kernel<DirectionOptimizingKernel>(game, options, nullptr, Loops::Inline);
  }
};

}  // namespace

namespace engine_factories {
std::unique_ptr<Engine> make_parallel() { return std::make_unique<ParallelEngine>(); }
}  // namespace engine_factories
}  // namespace gr1x
