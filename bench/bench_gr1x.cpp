// gr1x_bench — the Google Benchmark suite, on the grid mailbot family
// (grid_spec.hpp), through the public API users call: make a Spec,
// build_game(), make_engine(name)->solve(), decide(); end to end through solve_spec().
//
// Families (benchmark names are parsed by plot.py; keep the shape):
//   enumerate/threads:<t>/<enc>/N:<n>/M:<m>          build_game() alone (BuildOptions::threads)
//   solve/<engine>/threads:<t>/<enc>/N:<n>/M:<m>     one engine's solve() on a prebuilt game
//   end_to_end/<engine>/threads:<t>/onehot/N:200/M:8[/merged] generate → solve_spec (build, solve, decide)
//   (…/merged: BuildOptions::merge_unread_variables, and for end_to_end also
//   reduce_choices, as `gr1x solve` builds without -o;
//   enumerate/… has the same suffix at M = 8)
//   throughput/<engine>/threads:<t>/<enc>/N/M        solve() on the largest instance (edge visits/s)
//   speedup/<engine>/<enc>/N/M                       1 and 2 threads alternated in every iteration:
//                                                    counter `speedup` = Σ t1 / Σ t2, side by side
// Counters: states, bundles, choices, edges (of the game), graph_MB,
// edge_visits (per solve, SolveStats::edge_visits), edge_visits_per_s (rate
// over wall time), iterations of the fixpoints.
//
// `reference` is run only on instances of at most kReferenceMaxStates states.
// The large instance is one-hot N=400 M=8 unless GR1X_BENCH_LARGE=enc,N,M
// says otherwise (e.g. GR1X_BENCH_LARGE=onehot,200,10).
//
// Not here: global vs local re-solving of growing missions (mailbot with k
// letters growing to k+1, patrol rooms, the grid's letters). That is a chain
// of distinct instances with a per-step CSV: tools/resolve_bench.cpp
// (gr1x_resolve_bench, scripts/bench_resolve.sh).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gr1x/error.hpp"
#include "gr1x/game.hpp"
#include "gr1x/large_array.hpp"
#include "gr1x/pipeline.hpp"
#include "gr1x/solver.hpp"
#include "grid_spec.hpp"

namespace {

using gr1x::bench::GridSpecOptions;
using gr1x::bench::RegionEncoding;
using Clock = std::chrono::steady_clock;

constexpr std::uint64_t kReferenceMaxStates = 60'000;
constexpr std::size_t kMaxGraphBytes = std::size_t{6} << 30;  // a shared machine: stay well inside RAM
constexpr unsigned kThreads[] = {1, 2};

GridSpecOptions grid(RegionEncoding e, std::size_t n, std::size_t m) {
  GridSpecOptions o;
  o.encoding = e;
  o.regions = n;
  o.letters = m;
  return o;
}

std::string instance_name(const GridSpecOptions& o) {
  std::string s = std::string(gr1x::bench::to_string(o.encoding)) + "/N:" + std::to_string(o.regions) +
                  "/M:" + std::to_string(o.letters);
  if (o.blocked) s += "/blocked";
  if (!o.letter_waits_for_delivery) s += "/free";
  if (o.encoding == RegionEncoding::OneHot && o.one_hot_style == gr1x::bench::OneHotStyle::Ltlmop) s += "/ltlmop";
  return s;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// States as `gr1x solve` builds them without strategy outputs: merged, one
// per class of valuations that agree on what is read (game.hpp).
enum class States { Full, Merged };
std::string suffix(States s) { return s == States::Merged ? "/merged" : ""; }

gr1x::BuildOptions build_options(unsigned threads = 0, States states = States::Full) {
  gr1x::BuildOptions b;
  b.max_memory = kMaxGraphBytes;
  b.threads = threads;
  b.merge_unread_variables = states == States::Merged;
  return b;
}

// The game of the instance last asked for. Benchmarks of one instance are
// registered together, and repetitions run back to back, so one cached game
// is enough — and keeps at most one large graph in memory.
struct CachedGame {
  std::string name;
  std::unique_ptr<gr1x::GameGraph> game;
  bool realizable_checked = false;
};
CachedGame& cache() {
  static CachedGame c;
  return c;
}

const gr1x::GameGraph& game_for(const GridSpecOptions& o) {
  CachedGame& c = cache();
  const std::string name = gr1x::bench::grid_spec_name(o);
  if (c.name != name || !c.game) {
    c.game.reset();
    c.name.clear();
    c.realizable_checked = false;
    c.game = std::make_unique<gr1x::GameGraph>(gr1x::build_game(gr1x::bench::make_grid_spec(o), build_options()));
    c.name = name;
  }
  return *c.game;
}

void game_counters(benchmark::State& state, const gr1x::GameGraph& g) {
  state.counters["states"] = static_cast<double>(g.num_states());
  state.counters["bundles"] = static_cast<double>(g.num_bundles());
  state.counters["choices"] = static_cast<double>(g.num_choices());
  state.counters["edges"] = static_cast<double>(g.num_edges());
  state.counters["graph_MB"] = static_cast<double>(g.memory_bytes()) / double(1 << 20);
}

// Runs f, turning a gr1x::Error (not implemented yet, over the memory budget)
// into a skipped benchmark instead of an aborted run.
template <class F>
void guarded(benchmark::State& state, F&& f) {
  try {
    f();
  } catch (const gr1x::Error& e) {
    state.SkipWithError(e.what());
  }
}

void bm_enumerate(benchmark::State& state, unsigned threads, GridSpecOptions o, States states_kind) {
  guarded(state, [&] {
    const gr1x::Spec spec = gr1x::bench::make_grid_spec(o);
    std::size_t states = 0;
    for (auto _ : state) {
      gr1x::GameGraph g = gr1x::build_game(spec, build_options(threads, states_kind));
      states = g.num_states();
      benchmark::DoNotOptimize(g.successors.data());
      state.PauseTiming();
      game_counters(state, g);
      { gr1x::GameGraph drop = std::move(g); }  // free outside the timed region
      state.ResumeTiming();
    }
    state.counters["states_per_s"] =
        benchmark::Counter(static_cast<double>(states), benchmark::Counter::kIsIterationInvariantRate);
  });
}

struct SolveTotals {
  double engine_seconds = 0;
  std::uint64_t edge_visits = 0, outer = 0, inner = 0;
  void add(const gr1x::SolveStats& s) {
    engine_seconds += s.seconds;
    edge_visits += s.edge_visits;
    outer += s.outer_iterations;
    inner += s.inner_iterations;
  }
};

void solve_counters(benchmark::State& state, const SolveTotals& t) {
  using C = benchmark::Counter;
  state.counters["edge_visits"] = C(static_cast<double>(t.edge_visits), C::kAvgIterations);
  state.counters["edge_visits_per_s"] = C(static_cast<double>(t.edge_visits), C::kIsRate);
  state.counters["engine_s"] = C(t.engine_seconds, C::kAvgIterations);
  state.counters["outer_iterations"] = C(static_cast<double>(t.outer), C::kAvgIterations);
  state.counters["inner_iterations"] = C(static_cast<double>(t.inner), C::kAvgIterations);
}

// A benchmark that reports a wrong answer is worse than none.
bool check_realizable(benchmark::State& state, const gr1x::GameGraph& g, const gr1x::Solution& sol) {
  const bool ok = gr1x::decide(g, sol.winning, gr1x::Semantics::Standard).realizable &&
                  gr1x::decide(g, sol.winning, gr1x::Semantics::Robotics).realizable;
  if (!ok) state.SkipWithError("the grid spec came out unrealizable: engine bug?");
  return ok;
}

void bm_solve(benchmark::State& state, std::string engine_name, unsigned threads, GridSpecOptions o) {
  guarded(state, [&] {
    const gr1x::GameGraph& g = game_for(o);
    auto engine = gr1x::make_engine(engine_name);
    gr1x::SolveOptions so;
    so.threads = threads;
    if (!check_realizable(state, g, engine->solve(g, so))) return;
    SolveTotals t;
    for (auto _ : state) {
      gr1x::Solution sol = engine->solve(g, so);
      t.add(sol.stats);
      benchmark::DoNotOptimize(sol.winning.data());
    }
    game_counters(state, g);
    solve_counters(state, t);
  });
}

void bm_end_to_end(benchmark::State& state, std::string engine_name, unsigned threads, GridSpecOptions o,
                   States states) {
  guarded(state, [&] {
    double gen = 0, build = 0, solve = 0;
    bool realizable = true;
    gr1x::SolveRequest request;
    request.engine = engine_name;
    request.threads = threads;
    request.max_memory = kMaxGraphBytes;
    request.merge_unread_variables = states == States::Merged;
    request.reduce_choices = states == States::Merged;  // as `gr1x solve` does for a verdict
    for (auto _ : state) {
      auto t0 = Clock::now();
      const gr1x::Spec spec = gr1x::bench::make_grid_spec(o);
      auto t1 = Clock::now();
      // The pipeline `gr1x solve` runs: build_game, the engine, decide().
      gr1x::SolveResult r = gr1x::solve_spec(spec, request);
      gen += std::chrono::duration<double>(t1 - t0).count();
      build += r.seconds.enumerate;
      solve += r.seconds.solve;
      realizable = realizable && r.verdict.realizable;
      state.PauseTiming();
      game_counters(state, r.game);
      { gr1x::SolveResult drop = std::move(r); }
      state.ResumeTiming();
    }
    if (!realizable) state.SkipWithError("the grid spec came out unrealizable: engine bug?");
    using C = benchmark::Counter;
    state.counters["generate_s"] = C(gen, C::kAvgIterations);
    state.counters["enumerate_s"] = C(build, C::kAvgIterations);
    state.counters["solve_s"] = C(solve, C::kAvgIterations);  // the engine and decide()
  });
}

// 1 and 2 threads alternated within every iteration, so that the ratio is
// measured side by side under the same machine load.
void bm_speedup(benchmark::State& state, std::string engine_name, GridSpecOptions o) {
  guarded(state, [&] {
    const gr1x::GameGraph& g = game_for(o);
    auto engine = gr1x::make_engine(engine_name);
    gr1x::SolveOptions one, two;
    one.threads = 1;
    two.threads = 2;
    if (!check_realizable(state, g, engine->solve(g, two))) return;
    double s1 = 0, s2 = 0;
    SolveTotals t2;
    for (auto _ : state) {
      auto t0 = Clock::now();
      gr1x::Solution a = engine->solve(g, one);
      s1 += seconds_since(t0);
      benchmark::DoNotOptimize(a.winning.data());
      t0 = Clock::now();
      gr1x::Solution b = engine->solve(g, two);
      s2 += seconds_since(t0);
      t2.add(b.stats);
      benchmark::DoNotOptimize(b.winning.data());
    }
    using C = benchmark::Counter;
    game_counters(state, g);
    state.counters["t1_s"] = C(s1, C::kAvgIterations);
    state.counters["t2_s"] = C(s2, C::kAvgIterations);
    state.counters["speedup"] = s2 > 0 ? s1 / s2 : 0;
    state.counters["edge_visits_per_s_2t"] = s2 > 0 ? static_cast<double>(t2.edge_visits) / s2 : 0;
  });
}

bool fits_reference(const GridSpecOptions& o) {
  return gr1x::bench::expected_counts(o).states <= kReferenceMaxStates;
}

GridSpecOptions large_instance() {
  // 2.6M states, 12M edges, ~0.3 GB: memory would allow 10-20× more, but
  // enumeration (~10 µs/state today) makes a bigger default too slow to run.
  GridSpecOptions o = grid(RegionEncoding::OneHot, 400, 8);
  if (const char* env = std::getenv("GR1X_BENCH_LARGE")) {
    const std::string s(env);
    const auto c1 = s.find(','), c2 = s.find(',', c1 + 1);
    if (c1 != std::string::npos && c2 != std::string::npos) {
      o.encoding = s.substr(0, c1) == "onehot" ? RegionEncoding::OneHot : RegionEncoding::Binary;
      o.regions = std::stoul(s.substr(c1 + 1, c2 - c1 - 1));
      o.letters = std::stoul(s.substr(c2 + 1));
    }
  }
  return o;
}

void register_all() {
  using benchmark::RegisterBenchmark;
  // Time vs N at M = 8 (the target's M), one-hot; at M = 4 for every
  // encoding and style (binary and the LTLMoP one-hot style are far slower to
  // enumerate). Solving isomorphic graphs again is pointless, so the solve
  // sweeps are one-hot (clause style) only.
  std::vector<GridSpecOptions> sweep8, sweep4, sweep4_all;
  for (std::size_t n : {25, 50, 100, 200}) sweep8.push_back(grid(RegionEncoding::OneHot, n, 8));
  for (std::size_t n : {25, 50, 100, 200, 400}) {
    sweep4.push_back(grid(RegionEncoding::OneHot, n, 4));
    sweep4_all.push_back(grid(RegionEncoding::OneHot, n, 4));
    GridSpecOptions l = grid(RegionEncoding::OneHot, n, 4);
    l.one_hot_style = gr1x::bench::OneHotStyle::Ltlmop;
    sweep4_all.push_back(l);
    sweep4_all.push_back(grid(RegionEncoding::Binary, n, 4));
  }
  // Small instances, where the reference engine runs too.
  std::vector<GridSpecOptions> small;
  for (std::size_t n : {9, 16, 36}) small.push_back(grid(RegionEncoding::OneHot, n, 4));

  for (const auto* group : {&sweep8, &sweep4_all})
    for (const auto& o : *group)
      for (States st : {States::Full, States::Merged}) {
        if (st == States::Merged && group != &sweep8) continue;
        for (unsigned t : kThreads)
          RegisterBenchmark(("enumerate/threads:" + std::to_string(t) + "/" + instance_name(o) + suffix(st)).c_str(),
                            bm_enumerate, t, o, st)
              ->Unit(benchmark::kMillisecond)->UseRealTime();
      }

  for (const auto* group : {&small, &sweep4, &sweep8})
    for (const auto& o : *group)
      for (const auto& info : gr1x::engines()) {
        const std::string engine = info.name;
        if (engine == "reference" && !fits_reference(o)) continue;
        for (unsigned t : kThreads) {
          if (engine == "reference" && t != 1) continue;  // one thread by construction
          RegisterBenchmark(("solve/" + engine + "/threads:" + std::to_string(t) + "/" + instance_name(o)).c_str(),
                            bm_solve, engine, t, o)
              ->Unit(benchmark::kMillisecond)->UseRealTime();
        }
      }

  const GridSpecOptions target = grid(RegionEncoding::OneHot, 200, 8);
  for (const auto& info : gr1x::engines()) {
    const std::string engine = info.name;
    if (engine == "reference") continue;
    for (States st : {States::Full, States::Merged})
      for (unsigned t : kThreads)
        RegisterBenchmark(
            ("end_to_end/" + engine + "/threads:" + std::to_string(t) + "/" + instance_name(target) + suffix(st)).c_str(),
            bm_end_to_end, engine, t, target, st)
            ->Unit(benchmark::kMillisecond)->UseRealTime();
  }

  const GridSpecOptions large = large_instance();
  for (const auto& info : gr1x::engines()) {
    const std::string engine = info.name;
    if (engine == "reference") continue;
    for (unsigned t : kThreads)
      RegisterBenchmark(("throughput/" + engine + "/threads:" + std::to_string(t) + "/" + instance_name(large)).c_str(),
                        bm_solve, engine, t, large)
          ->Unit(benchmark::kMillisecond)->UseRealTime();
    RegisterBenchmark(("speedup/" + engine + "/" + instance_name(large)).c_str(), bm_speedup, engine, large)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
}

}  // namespace

int main(int argc, char** argv) {
  gr1x::place_heap_on_huge_pages();  // as the CLI does (GR1X_HUGE_PAGES=0 turns it off)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("hardware_threads", std::to_string(std::thread::hardware_concurrency()));
  std::string names;
  for (const auto& e : gr1x::engine_names()) names += (names.empty() ? "" : ",") + e;
  benchmark::AddCustomContext("engines", names);
  benchmark::AddCustomContext("large_instance", gr1x::bench::grid_spec_name(large_instance()));
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
