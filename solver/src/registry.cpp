#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>

#include "engines.hpp"
#include "gr1x/solver.hpp"

namespace gr1x {

const std::vector<EngineInfo>& engines() {
  static const std::vector<EngineInfo> table = {
      {"graphblas", "masked matrix-vector products on SuiteSparse:GraphBLAS (OpenMP), push from the frontier; "
       "a plugin, gr1x_engine_graphblas.so, loaded on first use",
       &engine_factories::make_graphblas},
      {"parallel", "counter-based predecessor sweeps on TBB, direction-optimizing (default)",
       &engine_factories::make_parallel},
      {"recycling", "the parallel engine's sweeps; each nu-X starts from the same step's X of the previous nu-Z round",
       &engine_factories::make_recycling},
      {"reference", "textbook nested fixpoint over explicit sets: small and obviously correct",
       &engine_factories::make_reference},
      {"sequential", "counter-based predecessor worklists, one thread", &engine_factories::make_sequential},
  };
  return table;
}

std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  for (const auto& e : engines()) names.emplace_back(e.name);
  return names;
}

const EngineInfo* find_engine(std::string_view name) {
  for (const auto& e : engines())
    if (name == e.name) return &e;
  return nullptr;
}

const EngineInfo& engine_info(std::string_view name) {
  if (const EngineInfo* e = find_engine(name)) return *e;
  std::string known;
  for (const auto& e : engines()) known += std::string(known.empty() ? "" : ", ") + e.name;
  throw Error(ErrorKind::Usage, "unknown engine '" + std::string(name) + "' (known: " + known + ")");
}

std::unique_ptr<Engine> make_engine(std::string_view name) { return engine_info(name).make(); }

Solution Engine::solve(const GameGraph& game, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Solution out;
  const unsigned threads = resolve_threads(options.threads);
  // One thread, asked for or for a small game: no TBB at all. Its first
  // arena costs about 1.4 ms (loading tbbmalloc, its market, the arena),
  // more than the whole solve of most of the corpus, and an arena of one
  // thread buys nothing for it.
  if (threads == 1 || game.num_edges() < options.one_thread_below_edges) {
    SolveOptions one = options;
    one.threads = 1;
    out = solve_on_one_thread(game, one);
    out.stats.threads = 1;
  } else {
    tbb::task_arena arena(static_cast<int>(threads));
    arena.execute([&] { out = compute(game, options); });
    out.stats.threads = threads;
  }
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Solution Engine::solve_on_one_thread(const GameGraph& game, const SolveOptions& options) {
  Solution out;
  tbb::task_arena arena(1);
  arena.execute([&] { out = compute(game, options); });
  return out;
}

Verdict decide(const GameGraph& game, const Bitset& winning, Semantics semantics) {
  Verdict v;
  v.semantics = semantics;
  // Merged states (BuildOptions::merge_unread_variables) can start several groups: list each once.
  Bitset listed(game.num_states());
  for (std::uint32_t g = 0; g < game.num_init_groups(); ++g) {
    const StateId* begin = game.init_states.data() + game.init_groups[g];
    const StateId* end = game.init_states.data() + game.init_groups[g + 1];
    if (semantics == Semantics::Robotics) {
      bool group_lost = false;
      for (const StateId* s = begin; s != end; ++s)
        if (!winning.test(*s)) {
          if (!listed.test(*s)) v.losing_init_states.push_back(*s);
          listed.set(*s);
          group_lost = true;
        }
      if (group_lost) v.losing_init_groups.push_back(g);
    } else {
      bool some_win = std::any_of(begin, end, [&](StateId s) { return winning.test(s); });
      if (!some_win) {
        v.losing_init_groups.push_back(g);
        if (begin != end) v.losing_init_states.push_back(*begin);
      }
    }
  }
  v.realizable = v.losing_init_groups.empty();
  return v;
}

}  // namespace gr1x
