// --max-memory bounds the process, not only the arrays it counts: solve,
// verify and --strategy on inputs past a small budget exit 3 with the counts
// reached, and the peak resident set size of the gr1x process (ru_maxrss
// through wait4) stays within the budget plus a small constant: the
// process's own baseline (binary, TBB's threads, the allocator) and
// kSlack. Issue 13, finding 8.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.hpp"

namespace gr1x {
namespace {

using test::run_gr1x_measured;

constexpr int kRealizable = 10, kResource = 3;
constexpr std::size_t kMiB = std::size_t{1} << 20;
// What may come on top of the budget and the baseline: the allocator's
// arenas and the counts' rounding.
constexpr std::size_t kSlack = 16 * kMiB;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

class LimitsDir {
 public:
  LimitsDir() {
    char name[] = "/tmp/gr1x-limits-XXXXXX";
    path_ = mkdtemp(name) ? name : "";
    EXPECT_FALSE(path_.empty());
  }
  ~LimitsDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return "'" + file(name) + "'";
  }

 private:
  std::string path_;
};

// k outputs that, once true, stay true (`| ! o o'`), and three free inputs:
// every set of true outputs is a bundle, 2^(k+3) states and 8·3^k edges.
// k = 12: 32,768 states and 4.3 M edges, far past a few MiB.
std::string latch_spec(const LimitsDir& dir, int k) {
  std::string text = "[INPUT]\ni0\ni1\ni2\n[OUTPUT]\n";
  for (int j = 0; j < k; ++j) text += "o" + std::to_string(j) + "\n";
  text += "[SYS_TRANS]\n";
  for (int j = 0; j < k; ++j) text += "| ! o" + std::to_string(j) + " o" + std::to_string(j) + "'\n";
  text += "[SYS_LIVENESS]\no0\n";
  return dir.write("latch" + std::to_string(k) + ".slugsin", text);
}

// The process with nothing to hold: the same binary on a tiny spec.
std::size_t baseline_rss(const LimitsDir& dir) {
  const auto run = run_gr1x_measured("solve " + latch_spec(dir, 1));
  EXPECT_EQ(run.result.exit_code, kRealizable) << run.result.err;
  return run.peak_rss_bytes;
}

void expect_within(const test::MeasuredRun& run, std::size_t budget, std::size_t baseline) {
  EXPECT_LE(run.peak_rss_bytes, budget + baseline + kSlack)
      << "peak " << run.peak_rss_bytes / kMiB << " MiB, budget " << budget / kMiB << " MiB, baseline "
      << baseline / kMiB << " MiB\n"
      << run.result.err;
}

TEST(PeakRss, SolvePastTheBudgetStopsWithinIt) {
  const LimitsDir dir;
  const std::size_t baseline = baseline_rss(dir);
  for (std::size_t budget : {8 * kMiB, 32 * kMiB}) {
    const auto run = run_gr1x_measured("solve " + latch_spec(dir, 13) + " --full-states --max-memory " +
                                       std::to_string(budget));
    EXPECT_EQ(run.result.exit_code, kResource) << run.result.out << run.result.err;
    EXPECT_TRUE(contains(run.result.err, "enumerated so far")) << run.result.err;
    expect_within(run, budget, baseline);
  }
}

TEST(PeakRss, ASolveThatFitsStaysWithinTheBudget) {
  const LimitsDir dir;
  const std::size_t baseline = baseline_rss(dir);
  // Fits 64 MiB; solved on every thread.
  const std::size_t budget = 64 * kMiB;
  const auto run =
      run_gr1x_measured("solve " + latch_spec(dir, 10) + " --full-states --max-memory " + std::to_string(budget));
  EXPECT_EQ(run.result.exit_code, kRealizable) << run.result.err;
  expect_within(run, budget, baseline);
}

TEST(PeakRss, AStrategyPastTheBudgetStopsWithinIt) {
  const LimitsDir dir;
  const std::size_t baseline = baseline_rss(dir);
  // 3 inputs, 10 free outputs and a goal that never holds: a game of one
  // bundle, and a counter-strategy of 8,192 nodes and 8 M edges (32 MiB of
  // edges alone), refused before it is written.
  std::string text = "[INPUT]\ni0\ni1\ni2\n[OUTPUT]\n";
  for (int k = 0; k < 10; ++k) text += "o" + std::to_string(k) + "\n";
  text += "[SYS_LIVENESS]\n& i0 ! i0\n";
  const std::string spec = dir.write("lost.slugsin", text);
  const std::size_t budget = 8 * kMiB;
  const auto run = run_gr1x_measured("solve " + spec + " --max-memory " + std::to_string(budget) +
                                     " --counter-strategy '" + dir.file("c.json") + "'");
  EXPECT_EQ(run.result.exit_code, kResource) << run.result.out << run.result.err;
  EXPECT_TRUE(contains(run.result.err, "the counter-strategy would pass the memory budget")) << run.result.err;
  EXPECT_TRUE(contains(run.result.err, "nodes and ")) << run.result.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.json")));
  expect_within(run, budget, baseline);
}

TEST(PeakRss, VerifyPastTheBudgetStopsWithinIt) {
  const LimitsDir dir;
  const std::size_t baseline = baseline_rss(dir);
  const std::string spec = latch_spec(dir, 9);
  const std::string strategy = dir.file("s.json");
  ASSERT_EQ(run_gr1x_measured("solve " + spec + " --strategy '" + strategy + "'").result.exit_code, kRealizable);
  const std::size_t file = std::filesystem::file_size(strategy);
  // Room for the text, not for the nodes and the verifier's arrays.
  const std::size_t budget = file + file / 4;
  const auto run = run_gr1x_measured("verify " + spec + " '" + strategy + "' --max-memory " + std::to_string(budget));
  EXPECT_EQ(run.result.exit_code, kResource) << run.result.out << run.result.err;
  EXPECT_TRUE(contains(run.result.err, "so far")) << run.result.err;
  expect_within(run, budget, baseline);
  // With room it verifies, still within its budget.
  const std::size_t roomy = 64 * kMiB;
  const auto ok = run_gr1x_measured("verify " + spec + " '" + strategy + "' --max-memory " + std::to_string(roomy));
  EXPECT_EQ(ok.result.exit_code, 0) << ok.result.out << ok.result.err;
  expect_within(ok, roomy, baseline);
}

}  // namespace
}  // namespace gr1x
