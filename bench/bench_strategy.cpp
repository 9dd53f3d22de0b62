// Strategy extraction: time per strategy node and strategy size, on the grid
// family and the largest corpus specs (slugs: ~1.6 ms per node).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "gr1x/slugsin.hpp"
#include "gr1x/strategy.hpp"
#include "grid_spec.hpp"

namespace {

void extract(benchmark::State& state, const gr1x::Spec& spec) {
  const gr1x::GameGraph game = gr1x::build_game(spec);
  const gr1x::Solution sol = gr1x::make_engine("sequential")->solve(game, gr1x::SolveOptions{1, {}});
  std::size_t nodes = 0, edges = 0;
  for (auto _ : state) {
    const gr1x::Strategy st = gr1x::extract_strategy(game, sol.winning, gr1x::Semantics::Standard);
    nodes = st.num_nodes();
    edges = st.num_edges();
    benchmark::DoNotOptimize(st.succ.data());
  }
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["s_per_node"] =
      benchmark::Counter(static_cast<double>(nodes), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ExtractGrid(benchmark::State& state) {
  gr1x::bench::GridSpecOptions o;
  o.regions = static_cast<std::size_t>(state.range(0));
  o.letters = static_cast<std::size_t>(state.range(1));
  extract(state, gr1x::bench::make_grid_spec(o));
}
BENCHMARK(BM_ExtractGrid)->Args({16, 2})->Args({64, 2})->Args({64, 4})->Args({256, 4})->Unit(benchmark::kMillisecond);

void BM_ExtractCorpus(benchmark::State& state, const char* file) {
  extract(state, gr1x::read_slugsin_file((std::filesystem::path(GR1X_DATA_DIR) / "slugs" / file).string()));
}
BENCHMARK_CAPTURE(BM_ExtractCorpus, water_reservoir, "water_reservoir.slugsin")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ExtractCorpus, fastslow_orig, "fastslow_orig.slugsin")->Unit(benchmark::kMillisecond);

}  // namespace
