// build_game(): enumerates the reachable game graph (layout in gr1x/game.hpp).
//
// BFS from the initial states. Each new state is mapped to its bundle (its
// valuation masked to the current-state variables the transitions read); a
// new bundle gets its environment moves x' and, per move, the system answers
// (x', y') from the move searches of move_search.hpp. Successor valuations
// are looked up in (or added to) an open-addressing table over the packed
// valuations, so state ids come out in BFS order. Merging unread variables
// masks every valuation to the variables a state keeps; choices whose
// successor lists repeat get them by id instead (shared successor lists).
//
// This file is the order of the phases; each phase is its own file (the
// list is at the top of enumerate_context.hpp). Everything here runs on the
// calling thread, except what expand_bundles() hands to a producer thread
// and, on a large game, the goals and indexes, which run side by side.
#include <chrono>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "enumerate_builder.hpp"
#include "enumerate_context.hpp"
#include "enumerate_finish.hpp"
#include "enumerate_piece_cache.hpp"
#include "enumerate_pipeline.hpp"
#include "enumerate_producer.hpp"
#include "gr1x/game.hpp"

namespace gr1x {

namespace enumeration {
namespace {

// The initial states, grouped by x: θe's solutions x, and for each the
// valuations (x, y) of θs.
void add_initial_states(const EnumerationContext& ctx, PartialEvaluator& eval, GraphBuilder& builder) {
  detail::MoveSearch env_init(eval.compiler(), ctx.num_vars), sys_init(eval.compiler(), ctx.num_vars);
  for (FormulaId f : ctx.spec.env_init) env_init.add_static(eval.compiler().pieces(eval.residual(f, nullptr)));
  for (FormulaId f : ctx.spec.sys_init) sys_init.add_static(eval.compiler().pieces(eval.residual(f, nullptr)));
  env_init.set_decision_slots(ctx.init_input_slots);
  sys_init.set_decision_slots(ctx.init_output_slots);
  std::vector<Word> x(ctx.words);
  env_init.enumerate(nullptr, nullptr, [&](const Word* xv) {
    for (std::size_t w = 0; w < ctx.words; ++w) x[w] = xv[w] & ctx.input_mask[w];
    builder.begin_initial_group(x.data());
    sys_init.enumerate(ctx.input_mask.data(), x.data(), [&](const Word* xy) {
      builder.add_initial_state(xy);
      return true;
    });
    builder.end_initial_group();
    return true;
  });
}

}  // namespace
}  // namespace enumeration

GameGraph build_game(const Spec& spec, const BuildOptions& options, BuildStats* stats) {
  using namespace enumeration;
  const auto start = std::chrono::steady_clock::now();
  const EnumerationContext ctx(spec, options);
  Producer producer(ctx, options.reuse_pieces.get());
  const unsigned threads = resolve_threads(options.threads);
  BuiltGraph built;
  {
    GraphBuilder builder(ctx, detail::ThrottledProgress(options.progress, options.progress_interval));
    add_initial_states(ctx, producer.evaluator(), builder);
    expand_bundles(ctx, producer, builder, threads, options.parallel_from_edges);
    built = std::move(builder).finish();
  }
  if (threads > 1 && built.graph.successors.size() >= options.parallel_from_edges) {
    tbb::task_arena arena(static_cast<int>(threads));
    arena.execute([&] {
      tbb::parallel_invoke([&] { add_goals(ctx, producer.evaluator(), built); },
                           [&] { build_indexes(built, threads); });
    });
  } else {
    add_goals(ctx, producer.evaluator(), built);
    build_indexes(built, 1);
  }
  if (options.keep_pieces) {
    auto kept = std::make_shared<PieceCache>();
    producer.evaluator().take_pieces(*kept);
    *options.keep_pieces = std::move(kept);
  }
  if (stats) {
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats->search_nodes = producer.search_nodes();
    stats->pieces_reused = producer.evaluator().pieces_reused();
    stats->bundle_support = ctx.bundle_support();
    const ReductionCounts& r = producer.reductions();
    stats->label_only_inputs = ctx.label_only.size();
    stats->label_search_leaves = r.leaves;
    stats->label_inputs_fixed = r.inputs_fixed;
    stats->label_assignments_dropped = r.assignments_dropped;
    stats->identical_choices_removed = r.identical + producer.identical_moves_skipped();
    stats->dominated_choices_removed = r.dominated;
    stats->label_only_outputs = ctx.label_only_outputs.size();
    stats->output_search_leaves = r.output_leaves;
    stats->label_outputs_fixed = r.outputs_fixed;
    stats->output_assignments_dropped = r.output_assignments_dropped;
  }
  return std::move(built.graph);
}

}  // namespace gr1x
