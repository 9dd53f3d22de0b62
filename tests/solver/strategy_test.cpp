// Strategy extraction: hand-built games, degenerate specs, and every corpus
// spec / random spec with every engine, checked by the independent verifier.
#include <gtest/gtest.h>

#include <filesystem>

#include "gr1x/frontend.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/strategy.hpp"
#include "gr1x/verify.hpp"
#include "random_spec.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

// No inputs, one output y; states s0 (y=0) and s1 (y=1), each its own bundle
// with one choice whose successors are both states. Sys goal: y. Env goal: true.
GameGraph two_state_game() {
  GameGraph g;
  g.num_vars = 1;
  g.num_inputs = 0;
  g.words_per_state = 1;
  g.valuations = {0, 1};
  g.state_bundle = {0, 1};
  g.bundle_choices = {0, 1, 2};
  g.bundle_states = {0, 1, 2};
  g.bundle_state_ids = {0, 1};
  g.choice_edges = {0, 2, 4};
  g.successors = {0, 1, 0, 1};
  g.choice_bundle = {0, 1};
  g.pred_begin = {0, 2, 4};
  g.pred_choices = {0, 1, 0, 1};
  g.init_groups = {0, 1};
  g.init_states = {0};
  Goal env;
  env.states = Bitset(2, true);
  g.env_goals = {env};
  Goal sys;
  sys.states = Bitset(2);
  sys.states.set(1);
  g.sys_goals = {sys};
  return g;
}

TEST(SystemRanks, HandBuiltGameReachesGoal) {
  const GameGraph g = two_state_game();
  const Bitset w(2, true);
  SystemRanks ranks(g, w);
  EXPECT_EQ(ranks.rank(0, 0), 0u);  // both states can step into y=1
  EXPECT_EQ(ranks.rank(0, 1), 0u);
  EXPECT_EQ(ranks.move_class(0, 0, 0), SystemRanks::kBadMove);  // s0 → s0 neither reaches y nor progresses
  EXPECT_EQ(ranks.move_class(0, 0, 1), 0u);
  EXPECT_EQ(ranks.best_move(0, 0, 0), 1u);
  const Strategy st = extract_strategy(ranks, Semantics::Standard);
  ASSERT_EQ(st.num_nodes(), 2u);
  EXPECT_TRUE(st.is_initial(0));
  EXPECT_FALSE(st.is_initial(1));
  ASSERT_EQ(st.successors(0).size(), 1u);
  EXPECT_EQ(st.successors(0)[0], 1u);
  EXPECT_EQ(st.successors(1)[0], 1u);
  EXPECT_EQ(st.game_state[1], 1u);
}

TEST(SystemRanks, RejectsAWinningRegionThatIsNoFixpoint) {
  GameGraph g = two_state_game();
  g.sys_goals[0].states = Bitset(2);  // goal false: nothing is winning
  EXPECT_THROW(SystemRanks(g, Bitset(2, true)), Error);
}

Spec parse(const std::string& text) { return parse_slugsin(text, "test.slugsin"); }

Strategy solve_and_extract(const Spec& spec, Semantics sem, const std::string& engine, bool* realizable,
                           std::uint64_t seed = 0) {
  const GameGraph game = build_game(spec);
  const Solution sol = make_engine(engine)->solve(game, SolveOptions{1, {}});
  const Verdict v = decide(game, sol.winning, sem);
  *realizable = v.realizable;
  StrategyOptions opt;
  opt.spec = &spec;
  opt.seed = seed;
  return v.realizable ? extract_strategy(game, sol.winning, sem, engine, opt)
                      : extract_counter_strategy(game, sol.winning, sem, engine, opt);
}

TEST(Strategy, WaitsOnAnAssumption) {
  // The system may raise y only while x holds; x recurs by assumption.
  const Spec spec = parse(
      "[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\n| ! y' x'\n[ENV_LIVENESS]\nx\n[SYS_LIVENESS]\ny\n");
  bool realizable = false;
  const Strategy st = solve_and_extract(spec, Semantics::Standard, "reference", &realizable);
  ASSERT_TRUE(realizable);
  EXPECT_TRUE(verify_strategy(spec, st, Semantics::Standard).valid);
  // Whenever x' = 1 the strategy raises y (progress beats stuttering).
  for (Strategy::NodeId n = 0; n < st.num_nodes(); ++n)
    for (Strategy::NodeId m : st.successors(n))
      if (st.value(m, 0)) {
        EXPECT_TRUE(st.value(m, 1)) << "node " << m;
      }
}

TEST(Strategy, DegenerateSpecsGetAnswersAndNotes) {
  bool realizable = false;
  // Env init false: vacuous, no nodes.
  Spec a = parse("[INPUT]\nx\n[OUTPUT]\ny\n[ENV_INIT]\n0\n[SYS_LIVENESS]\ny\n");
  Strategy st = solve_and_extract(a, Semantics::Standard, "reference", &realizable);
  EXPECT_TRUE(realizable);
  EXPECT_EQ(st.num_nodes(), 0u);
  ASSERT_FALSE(st.notes.empty());
  EXPECT_NE(st.notes[0].find("unsatisfiable"), std::string::npos);
  EXPECT_TRUE(verify_strategy(a, st, Semantics::Standard).valid);
  // Env without moves after the start.
  Spec b = parse("[INPUT]\nx\n[OUTPUT]\ny\n[ENV_TRANS]\n0\n[SYS_LIVENESS]\ny\n");
  st = solve_and_extract(b, Semantics::Robotics, "reference", &realizable);
  EXPECT_TRUE(realizable);
  EXPECT_EQ(st.num_edges(), 0u);
  EXPECT_GT(st.num_nodes(), 0u);
  EXPECT_TRUE(verify_strategy(b, st, Semantics::Robotics).valid);
  bool noted = false;
  for (const auto& n : st.notes) noted |= n.find("no legal next input") != std::string::npos;
  EXPECT_TRUE(noted);
  // No goals at all, and goals that are trivially true.
  for (const char* text : {"[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\n| y' ! y\n",
                           "[INPUT]\nx\n[OUTPUT]\ny\n[SYS_LIVENESS]\n1\n| y ! y\n"}) {
    Spec c = parse(text);
    st = solve_and_extract(c, Semantics::Robotics, "sequential", &realizable);
    EXPECT_TRUE(realizable);
    EXPECT_TRUE(verify_strategy(c, st, Semantics::Robotics).valid) << text;
    bool trivial = false;
    for (const auto& n : st.notes) trivial |= n.find("every system goal holds") != std::string::npos;
    EXPECT_TRUE(trivial) << text;
  }
}

TEST(Strategy, SameSeedSameStrategy) {
  const Spec spec = read_slugsin_file(test::data_path("slugs/water_reservoir.slugsin"));
  bool r1 = false, r2 = false;
  const Strategy a = solve_and_extract(spec, Semantics::Standard, "sequential", &r1, 7);
  const Strategy b = solve_and_extract(spec, Semantics::Standard, "sequential", &r2, 7);
  EXPECT_EQ(a.valuations, b.valuations);
  EXPECT_EQ(a.succ, b.succ);
  EXPECT_EQ(a.goal, b.goal);
}

class CorpusStrategies : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusStrategies, EveryEngineBothSemanticsVerifies) {
  const Spec spec = read_slugsin_file(GetParam());
  for (const std::string& engine : engine_names())
    for (Semantics sem : {Semantics::Standard, Semantics::Robotics}) {
      bool realizable = false;
      const Strategy st = solve_and_extract(spec, sem, engine, &realizable);
      const VerifyResult r = verify_strategy(spec, st, sem);
      EXPECT_TRUE(r.valid) << engine << " " << to_string(sem) << (realizable ? " strategy" : " counter-strategy")
                           << ": node " << r.node << ": " << r.reason;
      EXPECT_EQ(st.player, realizable ? Player::System : Player::Environment);
    }
}

std::vector<std::string> corpus() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(test::data_path("slugs")))
    if (e.path().extension() == ".slugsin") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

INSTANTIATE_TEST_SUITE_P(Slugs, CorpusStrategies, ::testing::ValuesIn(corpus()),
                         [](const auto& param_info) {
                           return std::filesystem::path(param_info.param).stem().string();
                         });

TEST(Strategy, RandomSpecsVerify) {
  std::size_t strategies = 0, counter = 0;
  for (std::uint64_t seed = 0; seed < 1500; ++seed) {
    const Spec spec = test::random_spec(seed);
    const Semantics sem = seed % 2 ? Semantics::Robotics : Semantics::Standard;
    bool realizable = false;
    const Strategy st = solve_and_extract(spec, sem, seed % 3 == 0 ? "reference" : "sequential", &realizable, seed);
    const VerifyResult r = verify_strategy(spec, st, sem);
    ASSERT_TRUE(r.valid) << "seed " << seed << " " << to_string(sem) << (realizable ? " strategy" : " counter")
                         << ": node " << r.node << ": " << r.reason;
    (realizable ? strategies : counter)++;
  }
  EXPECT_GT(strategies, 100u);
  EXPECT_GT(counter, 100u);
}

}  // namespace
}  // namespace gr1x
