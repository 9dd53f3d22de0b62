// The executor on the paper's mailbot: the cost of a step with k letters
// known (target ≤ 1 µs median at k = 16), of the resynthesis after the k-th
// letter end to end, translation included (target ≤ 1 ms for k ≤ 64 on the
// reduced game, issue 12), and of the whole 16-letter
// scenario (target ≤ 1 s).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "gr1x/executor.hpp"
#include "gr1x/simulator.hpp"

namespace {

std::string data(const std::string& relative) {
  return (std::filesystem::path(GR1X_DATA_DIR) / relative).string();
}

// The mailbot with k letters known already (l01 … lk for offices r1 … r6 in turn).
gr1x::Mission mailbot(int k) {
  gr1x::Mission m = gr1x::load_mission(data("ltlmop/mailbot/dynamicletters_simple.spec"));
  for (auto& g : m.groups)
    for (int i = 1; i <= k; ++i) {
      if (g.name == "Letters") g.members.push_back((i < 10 ? "l0" : "l") + std::to_string(i));
      if (g.name == "Offices") g.members.push_back("r" + std::to_string(1 + (i - 1) % 6));
    }
  return m;
}

// One started executor per k, kept for every repetition (k = 16 takes
// seconds and most of a gigabyte to solve).
gr1x::Executor& started(int k) {
  static std::map<int, std::unique_ptr<gr1x::Executor>> cache;
  auto& ex = cache[k];
  if (!ex) {
    ex = std::make_unique<gr1x::Executor>(mailbot(k));
    ex->start({}, "mailRoom");
  }
  return *ex;
}

// Steps with random letter sensors (newLetter off: no resynthesis).
void BM_ExecutorStep(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  gr1x::Executor& ex = started(k);
  const std::size_t n = ex.inputs().size();
  std::mt19937_64 rng(1);
  std::vector<std::vector<std::uint8_t>> readings(4096, std::vector<std::uint8_t>(n));
  for (auto& r : readings)
    for (std::size_t v = 0; v < n; ++v) r[v] = ex.inputs()[v] != "newLetter" && (rng() & 1);
  std::size_t i = 0;
  for (auto _ : state) {
    const gr1x::StepResult r = ex.step_values(readings[i++ & 4095]);
    benchmark::DoNotOptimize(r.state);
  }
  state.counters["states"] = static_cast<double>(ex.mission()->game().num_states());
  state.counters["choices_per_bundle"] =
      static_cast<double>(ex.mission()->game().num_choices()) / static_cast<double>(ex.mission()->game().num_bundles());
}
BENCHMARK(BM_ExecutorStep)->Arg(0)->Arg(4)->Arg(8)->Arg(12)->Arg(14)->Arg(16)->Unit(benchmark::kNanosecond);

// As a robot's sensors behave: each letter's sensor changes now and then
// (probability 1/32 per step), so consecutive steps stay in nearby states.
void BM_ExecutorStepSteadySensors(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  gr1x::Executor& ex = started(k);
  const std::size_t n = ex.inputs().size();
  std::mt19937_64 rng(3);
  std::vector<std::vector<std::uint8_t>> readings(4096, std::vector<std::uint8_t>(n));
  std::vector<std::uint8_t> now(n, 0);
  for (auto& r : readings) {
    for (std::size_t v = 0; v < n; ++v)
      if (ex.inputs()[v] != "newLetter" && rng() % 32 == 0) now[v] ^= 1;
    r = now;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const gr1x::StepResult r = ex.step_values(readings[i++ & 4095]);
    benchmark::DoNotOptimize(r.state);
  }
}
BENCHMARK(BM_ExecutorStepSteadySensors)->Arg(0)->Arg(8)->Arg(12)->Arg(16)->Unit(benchmark::kNanosecond);

// The same through the by-name interface (a map lookup per sensor).
void BM_ExecutorStepByName(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  gr1x::Executor& ex = started(k);
  std::mt19937_64 rng(2);
  std::vector<gr1x::SensorReadings> readings(1024);
  for (auto& r : readings)
    for (const auto& name : ex.inputs()) r[name] = name != "newLetter" && (rng() & 1);
  std::size_t i = 0;
  for (auto _ : state) {
    const gr1x::StepResult r = ex.step(readings[i++ & 1023]);
    benchmark::DoNotOptimize(r.state);
  }
}
BENCHMARK(BM_ExecutorStepByName)->Arg(0)->Arg(8)->Arg(16)->Unit(benchmark::kNanosecond);

// The resynthesis the k-th letter causes: the robot knows k-1 letters, a
// letter for a new recipient arrives; timed from the report (translation,
// enumeration, solving, ranks and the step index: what the step waits for;
// target ≤ 1 ms for every k ≤ 64, issue 12). Each iteration is a fresh
// executor started on the mission with k-1 letters, and the real step that
// raises newLetter triggers the resynthesis. The counters are the medians of
// the iterations (the time column is their mean).
void BM_ExecutorResynthesis(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  gr1x::ResynthesisReport report;
  std::vector<double> total, translate, enumerate, solve, ranks;
  for (auto _ : state) {
    state.PauseTiming();
    gr1x::ExecutorCallbacks cb;
    cb.resynthesis_finished = [&](const gr1x::ResynthesisReport& r) { report = r; };
    auto ex = std::make_unique<gr1x::Executor>(mailbot(k - 1), gr1x::ExecutorOptions{}, cb);
    ex->start({}, "mailRoom");
    const gr1x::Arrival letter{"", "newcomer", {{"", "r2"}}, {{"newcomer", true}}};
    report = {};
    state.ResumeTiming();
    ex->step({{"newLetter", true}, {"newcomer", true}}, {&letter, 1});
    state.SetIterationTime(report.seconds.total);
    state.PauseTiming();
    if (!report.realizable || !report.applied) {
      state.SkipWithError("the grown mailbot should be realizable and the resynthesis applied");
      break;
    }
    total.push_back(report.seconds.total);
    translate.push_back(report.seconds.translate);
    enumerate.push_back(report.seconds.enumerate);
    solve.push_back(report.seconds.solve);
    ranks.push_back(report.seconds.ranks);
    ex.reset();
    state.ResumeTiming();
  }
  auto median_ms = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2] * 1e3;
  };
  state.counters["states"] = static_cast<double>(report.states);
  state.counters["median_ms"] = median_ms(total);
  state.counters["translate_ms"] = median_ms(translate);
  state.counters["enumerate_ms"] = median_ms(enumerate);
  state.counters["solve_ms"] = median_ms(solve);
  state.counters["ranks_ms"] = median_ms(ranks);
  state.SetLabel(gr1x::to_string(report.resolve_stats.path));
}
BENCHMARK(BM_ExecutorResynthesis)
    ->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(24)->Arg(32)->Arg(48)->Arg(64)
    ->Iterations(7)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The whole scenario: start, patrols, letters one by one, resyntheses,
// deliveries, as `gr1x run … --events mailbotN.events` runs it (no output).
void BM_MailbotScenario(benchmark::State& state) {
  const std::string events = "ltlmop/mailbot/mailbot" + std::to_string(state.range(0)) + ".events";
  std::size_t delivered = 0;
  for (auto _ : state) {
    gr1x::Executor ex(gr1x::load_mission(data("ltlmop/mailbot/dynamicletters_simple.spec")));
    const gr1x::EventScript script = gr1x::read_events_file(data(events));
    gr1x::Simulation sim(ex, &script, {});
    sim.run();
    delivered = 0;
    for (const auto& l : sim.letters()) delivered += l.delivered.has_value();
  }
  state.counters["letters_delivered"] = static_cast<double>(delivered);
}
BENCHMARK(BM_MailbotScenario)->Arg(8)->Arg(16)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
