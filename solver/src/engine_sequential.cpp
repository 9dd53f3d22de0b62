// Engine `sequential`: the counter-based fixpoint of fixpoint.hpp driven by
// single-threaded worklists. Each attractor and each νX round costs O(edges):
// one sweep to seed the counters, then every predecessor entry is read at
// most once by the worklist.

#include "engines.hpp"
#include "fixpoint.hpp"

namespace gr1x {
namespace {

using namespace fixpoint;

template <class Counter>
class WorklistKernel {
 public:
  WorklistKernel(const GameGraph& game, SolveStats& stats) : ws_(game), stats_(stats) {}

  const Bitset& reached() const { return ws_.reached; }

  void attractor_start(const SysTarget& target) {
    const GameGraph& g = ws_.game;
    Visits v;
    ws_.reached.fill(false);
    for (std::size_t w = 0; w < ws_.choice_good.num_words(); ++w) seed_choice_word(ws_, target, w, v);
    stack_.clear();
    for (BundleId b = 0; b < g.num_bundles(); ++b)
      if (init_pending(ws_, b)) enter_bundle<Serial>(ws_, b, stack_);
    attractor_worklist(ws_, stack_, v);
    stats_.edge_visits += v.edges;
  }

  void attractor_extend(std::span<const StateId> added) {
    Visits v;
    stack_.clear();
    for (StateId s : added)
      if (Serial::claim(ws_.reached, s)) stack_.push_back(s);
    attractor_worklist(ws_, stack_, v);
    stats_.edge_visits += v.edges;
  }

  void nu_x(const Goal& env_goal, const Bitset& candidates, std::vector<StateId>& added) {
    Visits v;
    begin_nu_x(ws_, candidates);
    for (std::size_t w = 0; w < ws_.bundle_out.num_words(); ++w) init_out_word(ws_, w);
    // Count first, remove after: removing during the sweep would let the
    // worklist decrement counters that were counted without those states.
    dead_.clear();
    for (std::size_t w = 0; w < ws_.choice_good.num_words(); ++w)
      count_live_word<Serial>(ws_, env_goal, w, v, [&](BundleId b) { dead_.push_back(b); });
    stack_.clear();
    for (BundleId b : dead_) drop_bundle<Serial>(ws_, b, stack_);
    nu_x_worklist(ws_, env_goal, stack_, v);
    ws_.remaining.for_each([&](std::size_t s) { added.push_back(static_cast<StateId>(s)); });
    stats_.edge_visits += v.edges;
  }

 private:
  Workspace<Counter> ws_;
  SolveStats& stats_;
  std::vector<StateId> stack_;
  std::vector<BundleId> dead_;
};

class SequentialEngine final : public Engine {
 public:
  Solution compute(const GameGraph& game, const SolveOptions& options) override {
    return solve_with_kernel<WorklistKernel>(game, options);
  }
  // No TBB in here: no arena either.
  Solution solve_on_one_thread(const GameGraph& game, const SolveOptions& options) override {
    return compute(game, options);
  }
};

}  // namespace

namespace engine_factories {
std::unique_ptr<Engine> make_sequential() { return std::make_unique<SequentialEngine>(); }
}  // namespace engine_factories
}  // namespace gr1x
