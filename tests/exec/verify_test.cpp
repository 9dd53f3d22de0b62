// The verifier rejects hand-broken strategies with the right reason.
#include <gtest/gtest.h>

#include <fstream>

#include "gr1x/slugsin.hpp"
#include "gr1x/strategy.hpp"
#include "gr1x/strategy_io.hpp"
#include "gr1x/verify.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

struct Fixture {
  Spec spec;
  Strategy st;
};

Fixture solved(const char* name, Semantics sem = Semantics::Standard) {
  Fixture f;
  f.spec = read_slugsin_file(test::data_path(name));
  const GameGraph game = build_game(f.spec);
  const Solution sol = make_engine("reference")->solve(game, SolveOptions{1, {}});
  StrategyOptions opt;
  opt.spec = &f.spec;
  f.st = extract_strategy(game, sol.winning, sem, "reference", opt);
  return f;
}

// Rebuilds the CSR with node n's successor k replaced (or removed when m is npos).
void set_successor(Strategy& st, Strategy::NodeId n, std::size_t k, std::optional<Strategy::NodeId> m) {
  std::vector<Strategy::NodeId> succ;
  std::vector<std::uint32_t> begin{0};
  for (Strategy::NodeId v = 0; v < st.num_nodes(); ++v) {
    auto s = st.successors(v);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (v == n && i == k) {
        if (m) succ.push_back(*m);
      } else {
        succ.push_back(s[i]);
      }
    }
    begin.push_back(static_cast<std::uint32_t>(succ.size()));
  }
  st.succ = succ;
  st.succ_begin = begin;
}

TEST(Verify, AcceptsExtractedStrategy) {
  const Fixture f = solved("slugs/firefighting.slugsin");
  const VerifyResult r = verify_strategy(f.spec, f.st, Semantics::Standard);
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.nodes, f.st.num_nodes());
}

TEST(Verify, RejectsAMissingInput) {
  Fixture f = solved("slugs/firefighting.slugsin");
  Strategy::NodeId n = 0;
  while (f.st.successors(n).size() < 2) ++n;
  set_successor(f.st, n, 0, std::nullopt);
  const VerifyResult r = verify_strategy(f.spec, f.st, Semantics::Standard);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.node, n);
  EXPECT_NE(r.reason.find("no successor for the admissible input"), std::string::npos) << r.reason;
}

TEST(Verify, RejectsAnIllegalEdge) {
  // simple_safety_example forbids some output changes: find an edge to a node
  // with the same input but outputs that ρs rules out.
  Fixture f = solved("slugs/firefighting.slugsin");
  bool broken = false;
  for (Strategy::NodeId n = 0; n < f.st.num_nodes() && !broken; ++n)
    for (std::size_t k = 0; k < f.st.successors(n).size() && !broken; ++k)
      for (Strategy::NodeId m = 0; m < f.st.num_nodes() && !broken; ++m) {
        Strategy copy = f.st;
        set_successor(copy, n, k, m);
        const VerifyResult r = verify_strategy(f.spec, copy, Semantics::Standard);
        if (!r.valid && r.reason.find("violates the safety guarantee") != std::string::npos) {
          EXPECT_EQ(r.node, n);
          broken = true;
        }
      }
  EXPECT_TRUE(broken);
}

TEST(Verify, RejectsAGoalNeverVisited) {
  // One state, stay forever: ρs allows everything, the goal wants y.
  const Spec spec = parse_slugsin("[OUTPUT]\ny\n[SYS_LIVENESS]\ny\n", "t");
  Strategy st;
  st.inputs = {};
  st.outputs = {"y"};
  st.add_node({false}, 0, Strategy::kInitial);
  st.succ = {0};
  st.succ_begin = {0, 1};
  const VerifyResult r = verify_strategy(spec, st, Semantics::Standard);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("never system goal 0"), std::string::npos) << r.reason;
  // Robotics also needs the initial state y=1.
  st.succ = {0};
  st.add_node({true}, 0, 0);
  st.succ_begin = {0, 1, 2};
  st.succ = {1, 1};
  const VerifyResult r2 = verify_strategy(spec, st, Semantics::Robotics);
  EXPECT_FALSE(r2.valid);
  EXPECT_NE(r2.reason.find("robotics semantics"), std::string::npos) << r2.reason;
  st.flags[1] = Strategy::kInitial;
  EXPECT_TRUE(verify_strategy(spec, st, Semantics::Robotics).valid);
}

// A k-bit counter the system must advance every step (c' = c + 1) and a
// goal that never holds: the environment wins with a counter-strategy of
// 2^k + 1 nodes, each answered by exactly one of the 2^k next outputs.
Spec counter_spec(int bits) {
  std::string text = "[INPUT]\nx\n[OUTPUT]\n";
  for (int k = 0; k < bits; ++k) text += "c" + std::to_string(k) + "\n";
  text += "[SYS_INIT]\n";
  for (int k = 0; k < bits; ++k) text += "! c" + std::to_string(k) + "\n";
  text += "[SYS_TRANS]\n";
  for (int k = 0; k < bits; ++k) {
    std::string carry = "1";  // c0 & ... & c(k-1)
    if (k > 0) {
      carry.clear();
      for (int j = 1; j < k; ++j) carry += "& ";
      for (int j = 0; j < k; ++j) carry += "c" + std::to_string(j) + " ";
    }
    text += "! ^ c" + std::to_string(k) + "' ^ c" + std::to_string(k) + " " + carry + "\n";
  }
  text += "[SYS_LIVENESS]\n& x ! x\n";
  return parse_slugsin(text, "counter.slugsin");
}

TEST(Verify, CountsTheLegalAnswersWithoutEnumeratingEveryNextOutput) {
  const Spec spec = counter_spec(12);
  const GameGraph game = build_game(spec);
  const Solution sol = make_engine("sequential")->solve(game, SolveOptions{1, {}});
  StrategyOptions opt;
  opt.spec = &spec;
  const Strategy st = extract_counter_strategy(game, sol.winning, Semantics::Standard, "", opt);
  ASSERT_EQ(st.num_nodes(), 4097u);
  const VerifyResult r = verify_strategy(spec, st, Semantics::Standard);
  EXPECT_TRUE(r.valid) << r.reason;
  // Enumerating the 2^12 next outputs per node took 16.8 M evaluations
  // (49 s in the report); splitting on them finds the one legal answer.
  EXPECT_LE(r.evaluations, 64 * (r.nodes + r.edges)) << r.evaluations;
}

TEST(Verify, RejectsACounterStrategyThatMissesALegalAnswer) {
  // The environment wins (the goal never holds); every node must answer all
  // four (x', y') the system may choose.
  const Spec spec = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\ny\n[SYS_LIVENESS]\n& a ! a\n", "t.slugsin");
  const GameGraph game = build_game(spec);
  const Solution sol = make_engine("reference")->solve(game, SolveOptions{1, {}});
  StrategyOptions opt;
  opt.spec = &spec;
  Strategy st = extract_counter_strategy(game, sol.winning, Semantics::Robotics, "", opt);
  ASSERT_TRUE(verify_strategy(spec, st, Semantics::Robotics).valid);
  ASSERT_EQ(st.successors(0).size(), 4u);
  set_successor(st, 0, 3, std::nullopt);
  const VerifyResult r = verify_strategy(spec, st, Semantics::Robotics);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.node, 0u);
  EXPECT_NE(r.reason.find("some legal system answer to the chosen input has no successor (3 successors, 1×2^2"),
            std::string::npos)
      << r.reason;
}

TEST(Verify, RejectsADeadlockTheSystemCanAnswer) {
  // The system may never answer a' = 1: the environment wins by a deadlock.
  const Spec trapped = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\n[SYS_TRANS]\n! a'\n", "t.slugsin");
  const GameGraph game = build_game(trapped);
  const Solution sol = make_engine("reference")->solve(game, SolveOptions{1, {}});
  StrategyOptions opt;
  opt.spec = &trapped;
  const Strategy st = extract_counter_strategy(game, sol.winning, Semantics::Robotics, "", opt);
  ASSERT_TRUE(verify_strategy(trapped, st, Semantics::Robotics).valid);
  // Against a spec where x' = 1 answers a' = 1, the deadlock is a lie.
  const Spec answerable = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\n[SYS_TRANS]\n| ! a' x'\n", "t.slugsin");
  const VerifyResult r = verify_strategy(answerable, st, Semantics::Robotics);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find(": the system can answer (a=1, x=1)"), std::string::npos) << r.reason;
}

TEST(Verify, RefusesPastTheMemoryBudgetBeforeAnyWork) {
  const Fixture f = solved("slugs/firefighting.slugsin");
  try {
    verify_strategy(f.spec, f.st, Semantics::Standard, 1024);
    ADD_FAILURE() << "verified";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource);
    EXPECT_NE(std::string(e.what()).find("verifying the strategy (" + std::to_string(f.st.num_nodes()) + " nodes, " +
                                         std::to_string(f.st.num_edges()) + " edges"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("past the memory budget of 1.0 KiB"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(verify_strategy(f.spec, f.st, Semantics::Standard, 16 << 20).valid);
}

TEST(Verify, CliExitCodes) {
  const std::string spec = test::data_path("slugs/firefighting.slugsin");
  const std::string out = "/tmp/gr1x-verify-test.aut";
  auto solve = test::run_gr1x("solve '" + spec + "' --strategy " + out);
  ASSERT_EQ(solve.exit_code, 10) << solve.err;
  auto ok = test::run_gr1x("verify '" + spec + "' " + out);
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("valid"), std::string::npos);
  // Drop the successors of state 0: now an input is missing.
  std::string text = test::read_file(out);
  const auto pos = text.find("With successors : ");
  text.erase(pos + 18, text.find('\n', pos) - pos - 18);
  { std::ofstream(out) << text; }
  auto bad = test::run_gr1x("verify '" + spec + "' " + out);
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("invalid: node 0"), std::string::npos) << bad.out;
  std::remove(out.c_str());
}

}  // namespace
}  // namespace gr1x
