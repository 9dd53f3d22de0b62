// Strategy extraction: hand-built games, degenerate specs, and every corpus
// spec / random spec with every engine, checked by the independent verifier.
#include <gtest/gtest.h>

#include <array>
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

// best_move() as it is defined: the least (class, rank, self-loop, tie-break)
// over the good edges, by a plain scan. The library finds it through
// move_candidates(), once per choice.
EdgeId defined_best_move(const SystemRanks& ranks, StateId s, std::uint32_t goal, ChoiceId c, std::uint64_t seed,
                         bool* found) {
  auto mix = [](std::uint64_t x) {  // splitmix64, as the library's tie-break
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  const GameGraph& g = ranks.game();
  EdgeId best = 0;
  *found = false;
  std::array<std::uint64_t, 4> best_key{};
  for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
    const std::uint32_t cls = ranks.move_class(s, goal, e);
    if (cls == SystemRanks::kBadMove) continue;
    const StateId t = g.successors[e];
    const std::uint32_t sub = cls == 0 ? ranks.rank(ranks.goal_after(goal, e), t) : cls == 1 ? ranks.rank(goal, t) : 0;
    const std::array<std::uint64_t, 4> key = {cls, sub, t == s ? 1u : 0u, seed ? mix(seed ^ (std::uint64_t(e) << 1)) : e};
    if (!*found || key < best_key) {
      best_key = key;
      best = e;
      *found = true;
    }
  }
  return best;
}

TEST(SystemRanks, BestMoveIsTheLeastGoodMoveForEveryStateGoalAndChoice) {
  std::size_t checked = 0, waiting = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const Spec spec = test::random_spec(seed);
    const GameGraph game = build_game(spec);
    const Solution sol = make_engine("reference")->solve(game, SolveOptions{1, {}});
    const SystemRanks ranks(game, sol.winning);
    for (StateId s = 0; s < game.num_states(); ++s) {
      if (!sol.winning.test(s)) continue;
      const BundleId b = game.state_bundle[s];
      for (std::uint32_t j = 0; j < ranks.num_goals(); ++j)
        for (ChoiceId c = game.bundle_choices[b]; c < game.bundle_choices[b + 1]; ++c)
          for (std::uint64_t tie_seed : {std::uint64_t{0}, seed + 1}) {
            bool found = false;
            const EdgeId expected = defined_best_move(ranks, s, j, c, tie_seed, &found);
            if (!found) {
              EXPECT_THROW(ranks.best_move(s, j, c, tie_seed), Error);
              continue;
            }
            ASSERT_EQ(ranks.best_move(s, j, c, tie_seed), expected)
                << "spec seed " << seed << " state " << s << " goal " << j << " choice " << c;
            waiting += ranks.move_class(s, j, expected) == 2;
            ++checked;
          }
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(waiting, 100u);  // the waiting class is exercised too
}

// 3 inputs and `outputs` outputs that nothing constrains: one bundle whose
// 8 choices have 2^outputs edges each, shared by every state.
Spec unconstrained_outputs(int outputs, bool realizable) {
  std::string text = "[INPUT]\ni0\ni1\ni2\n[OUTPUT]\n";
  for (int k = 0; k < outputs; ++k) text += "o" + std::to_string(k) + "\n";
  if (!realizable) text += "[SYS_LIVENESS]\n& i0 ! i0\n";  // a goal that never holds
  return parse(text);
}

TEST(Strategy, ExtractionScansEachWideChoiceOncePerGoal) {
  // 8,192 nodes, each with 8 successors, from choices of 1,024 edges: a
  // scan per node would look at 8,192 × 8 × 1,024 = 67 M edges.
  const Spec spec = unconstrained_outputs(10, true);
  const GameGraph game = build_game(spec);
  const Solution sol = make_engine("sequential")->solve(game, SolveOptions{1, {}});
  ExtractStats stats;
  const Strategy st = extract_strategy(game, sol.winning, Semantics::Standard, "", {}, &stats);
  ASSERT_EQ(st.num_nodes(), 8192u);
  ASSERT_EQ(st.num_edges(), 8u * 8192u);
  EXPECT_GT(stats.edges_scanned, 0u);
  EXPECT_LE(stats.edges_scanned, game.sys_goals.size() * game.num_edges() + 16 * st.num_edges());
  EXPECT_TRUE(verify_strategy(spec, st, Semantics::Standard).valid);
}

TEST(Strategy, CounterStrategyExtractionScansEachWideBundleOncePerBlock) {
  // 10 free inputs: one bundle of 1,024 choices × 8 edges, shared by the
  // 8,192 states; a scan per node would look at 67 M edges.
  std::string text = "[INPUT]\n";
  for (int k = 0; k < 10; ++k) text += "i" + std::to_string(k) + "\n";
  text += "[OUTPUT]\no0\no1\no2\n[SYS_LIVENESS]\n& i0 ! i0\n";
  const Spec spec = parse(text);
  const GameGraph game = build_game(spec);
  const Solution sol = make_engine("sequential")->solve(game, SolveOptions{1, {}});
  ExtractStats stats;
  const Strategy st = extract_counter_strategy(game, sol.winning, Semantics::Standard, "", {}, &stats);
  ASSERT_EQ(st.num_nodes(), 8192u);
  EXPECT_GT(stats.edges_scanned, 0u);
  EXPECT_LE(stats.edges_scanned, game.env_goals.size() * game.sys_goals.size() * game.num_edges() +
                                     64 * st.num_nodes());
  EXPECT_TRUE(verify_strategy(spec, st, Semantics::Standard).valid);
}

TEST(Strategy, AStrategyPastTheBudgetIsRefusedWithTheCountsReached) {
  const Spec spec = unconstrained_outputs(10, true);
  const GameGraph game = build_game(spec);
  const Solution sol = make_engine("sequential")->solve(game, SolveOptions{1, {}});
  StrategyOptions options;
  // Room for the game, the ranks and the node table, not for 8,192 nodes.
  options.max_memory = game.memory_bytes() + 3 * game.num_states() * 4 + 64 * 1024;
  try {
    extract_strategy(game, sol.winning, Semantics::Standard, "", options);
    ADD_FAILURE() << "extracted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource);
    const std::string what = e.what();
    EXPECT_NE(what.find("the strategy would pass the memory budget of"), std::string::npos) << what;
    EXPECT_NE(what.find("nodes and"), std::string::npos) << what;
    EXPECT_NE(what.find("edges extracted so far"), std::string::npos) << what;
  }
  // The ranks alone past the budget: refused before they are computed.
  options.max_memory = game.memory_bytes() + 16;
  EXPECT_THROW(SystemRanks(game, sol.winning, options.max_memory), Error);
  // The counter-strategy too.
  const Spec unrealizable = unconstrained_outputs(6, false);
  const GameGraph lost = build_game(unrealizable);
  const Solution none = make_engine("sequential")->solve(lost, SolveOptions{1, {}});
  options.max_memory = lost.memory_bytes() + 16;
  try {
    extract_counter_strategy(lost, none.winning, Semantics::Standard, "", options);
    ADD_FAILURE() << "extracted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource) << e.what();
  }
  // A generous budget extracts both.
  options.max_memory = 256 << 20;
  EXPECT_EQ(extract_strategy(game, sol.winning, Semantics::Standard, "", options).num_nodes(), 8192u);
  EXPECT_GT(extract_counter_strategy(lost, none.winning, Semantics::Standard, "", options).num_nodes(), 0u);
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
