#include "gr1x/pipeline.hpp"

#include <chrono>

namespace gr1x {

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

SolveResult solve_spec(const Spec& spec, const SolveRequest& request) {
  const EngineInfo& engine_entry = engine_info(request.engine);  // unknown names fail before any work
  SolveResult r;
  r.engine = engine_entry.name;
  r.threads = resolve_threads(request.threads);
  r.memory_budget = resolve_memory_budget(request.max_memory);
  auto phase = [&](const std::string& name) {
    if (request.phase_started) request.phase_started(name);
  };

  phase("enumerating the game");
  auto start = std::chrono::steady_clock::now();
  BuildOptions build;
  build.max_memory = r.memory_budget;
  build.threads = r.threads;
  build.merge_unread_variables = request.merge_unread_variables;
  build.reduce_choices = request.reduce_choices;
  build.reduce_outputs = request.reduce_outputs;
  build.progress = request.progress;
  build.reuse_pieces = request.reuse_pieces;
  if (request.keep_pieces) build.keep_pieces = &r.pieces;
  r.game = build_game(spec, build, &r.build);
  r.seconds.enumerate = seconds_since(start);

  phase("solving (" + r.engine + " engine)");
  start = std::chrono::steady_clock::now();
  const auto engine = engine_entry.make();
  SolveOptions options;
  options.threads = r.threads;
  options.progress = request.progress;
  options.max_memory = r.memory_budget;
  options.one_thread_below_edges = kOneThreadBelowEdges;
  r.solution = engine->solve(r.game, options);
  r.verdict = decide(r.game, r.solution.winning, request.semantics);
  r.seconds.solve = seconds_since(start);
  return r;
}

}  // namespace gr1x
