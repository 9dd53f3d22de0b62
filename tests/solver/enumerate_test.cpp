#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>

#include "../../solver/src/enumerate_memos.hpp"
#include "../../solver/src/enumerate_reduce.hpp"
#include "brute_force_game.hpp"
#include "gr1x/game.hpp"
#include "gr1x/ltlmop.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/solver.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

// A robot on a ring of n one-hot regions that may stay or move to a neighbour.
Spec ring(std::size_t n, bool with_sensor) {
  Spec s;
  if (with_sensor) s.add_input("alarm");
  std::vector<VarId> r;
  for (std::size_t i = 0; i < n; ++i) r.push_back(s.add_output("r" + std::to_string(i)));
  auto& f = s.formulas;
  std::vector<FormulaId> any_next;
  for (std::size_t i = 0; i < n; ++i) {
    any_next.push_back(f.var(r[i], true));
    std::vector<FormulaId> others;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) others.push_back(f.negate(f.var(r[j], true)));
    s.sys_safety.push_back(f.implies(f.var(r[i], true), f.conj(others)));
    std::vector<FormulaId> moves = {f.var(r[i], true), f.var(r[(i + 1) % n], true),
                                    f.var(r[(i + n - 1) % n], true)};
    s.sys_safety.push_back(f.implies(f.var(r[i]), f.disj(moves)));
  }
  s.sys_safety.push_back(f.disj(any_next));
  s.sys_init.push_back(f.var(r[0]));
  for (std::size_t j = 1; j < n; ++j) s.sys_init.push_back(f.negate(f.var(r[j])));
  if (with_sensor) s.env_init.push_back(f.negate(f.var(0)));
  s.sys_liveness.push_back(f.var(r[n / 2]));
  return s;
}

TEST(BuildGame, TinySpecHasExpectedShape) {
  Spec s;
  VarId a = s.add_input("a");
  VarId b = s.add_output("b");
  auto& f = s.formulas;
  s.env_init.push_back(f.negate(f.var(a)));
  s.sys_init.push_back(f.negate(f.var(b)));
  s.sys_safety.push_back(f.iff(f.var(b, true), f.var(a, true)));
  GameGraph g = build_game(s);
  EXPECT_EQ(g.num_states(), 2u);   // (0,0) and (1,1)
  EXPECT_EQ(g.num_bundles(), 1u);  // ρs reads no current value
  EXPECT_EQ(g.num_choices(), 2u);  // a' = 0, a' = 1
  EXPECT_EQ(g.num_edges(), 2u);
  ASSERT_EQ(g.num_init_groups(), 1u);
  EXPECT_EQ(g.init_groups[1] - g.init_groups[0], 1u);
  EXPECT_EQ(g.sys_goals.size(), 1u);
  EXPECT_EQ(g.sys_goals[0].states.count(), 2u);
  // Predecessor index: each state is reached from exactly one choice.
  EXPECT_EQ(g.pred_begin[g.num_states()], 2u);
}

TEST(BuildGame, OneHotRingIsEnumeratedWithoutBlowUp) {
  const std::size_t n = 100;
  BuildStats stats;
  GameGraph g = build_game(ring(n, false), {}, &stats);
  EXPECT_EQ(g.num_states(), n);
  EXPECT_EQ(g.num_bundles(), n);
  EXPECT_EQ(g.num_choices(), n);
  EXPECT_EQ(g.num_edges(), 3 * n);
  // About one search node per successor, not 2^100.
  EXPECT_LT(stats.search_nodes, 20 * g.num_edges());
  for (StateId s = 0; s < g.num_states(); ++s) {
    std::size_t ones = 0;
    for (VarId v = 0; v < n; ++v) ones += g.value(s, v);
    EXPECT_EQ(ones, 1u);
  }
}

TEST(BuildGame, FreeSensorDoublesStatesButSharesBundles) {
  const std::size_t n = 10;
  GameGraph g = build_game(ring(n, true));
  EXPECT_EQ(g.num_states(), 2 * n);  // every region with alarm on and off
  EXPECT_EQ(g.num_bundles(), n);         // ρs does not read the alarm
  EXPECT_EQ(g.num_choices(), 2 * n);
  // BFS order: every successor id is discovered after its first predecessor's state.
  std::set<std::vector<std::uint64_t>> seen;
  for (StateId s = 0; s < g.num_states(); ++s) {
    auto v = g.valuation(s);
    EXPECT_TRUE(seen.insert({v.begin(), v.end()}).second);
  }
}

// build_game reports through BuildOptions::progress: with the interval at 0,
// at every budget check, the last one after the last bundle.
TEST(BuildGame, ReportsProgress) {
  const Spec s = ring(300, true);
  for (unsigned threads : {1u, 2u}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    std::size_t calls = 0;
    std::uint64_t last_done = 0, last_total = 0;
    BuildOptions options;
    options.threads = threads;
    options.parallel_from_edges = 0;
    options.progress_interval = std::chrono::milliseconds(0);
    options.progress = [&](const char* phase, std::uint64_t done, std::uint64_t total) {
      ++calls;
      EXPECT_STREQ(phase, "bundles expanded");
      EXPECT_LE(done, total);
      EXPECT_GE(done, last_done);
      EXPECT_GE(total, last_total);
      last_done = done;
      last_total = total;
    };
    const GameGraph g = build_game(s, options);
    EXPECT_EQ(g.num_bundles(), 300u);
    EXPECT_GE(calls, 1u);
    EXPECT_EQ(last_done, g.num_bundles());
    EXPECT_EQ(last_total, g.num_bundles());
    // An interval longer than the build: no report.
    calls = 0;
    options.progress_interval = std::chrono::hours(1);
    build_game(s, options);
    EXPECT_EQ(calls, 0u);
  }
}

TEST(BuildGame, RefusesPastTheMemoryBudget) {
  BuildOptions opt;
  opt.max_memory = 1024;  // bytes
  try {
    build_game(ring(200, true), opt);
    FAIL() << "expected a resource error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource);
    EXPECT_NE(std::string(e.what()).find("states"), std::string::npos) << e.what();
    EXPECT_EQ(e.exit_code(), 3);
  }
}

TEST(BuildGame, DeadlocksAreKept) {
  Spec s;
  VarId a = s.add_input("a");
  VarId b = s.add_output("b");
  auto& f = s.formulas;
  // The system cannot answer a' = 1; the environment has no move from a = 1.
  s.sys_safety.push_back(f.negate(f.var(a, true)));
  s.env_safety.push_back(f.negate(f.var(a)));
  (void)b;
  GameGraph g = build_game(s);
  EXPECT_EQ(g.num_init_groups(), 2u);  // a = 0, a = 1
  std::size_t empty_bundles = 0, dead_choices = 0;
  for (BundleId k = 0; k < g.num_bundles(); ++k) empty_bundles += g.bundle_choices[k] == g.bundle_choices[k + 1];
  for (ChoiceId c = 0; c < g.num_choices(); ++c) dead_choices += g.choice_edges[c] == g.choice_edges[c + 1];
  EXPECT_EQ(empty_bundles, 1u);
  EXPECT_EQ(dead_choices, 1u);
}

TEST(BuildGame, RejectsPrimedOutputsInEnvSafety) {
  Spec s;
  s.add_input("a");
  VarId b = s.add_output("b");
  s.env_safety.push_back(s.formulas.var(b, true));
  EXPECT_THROW(build_game(s), Error);
}

// A k-bit binary counter: each state is its own bundle and the BFS levels
// hold one bundle each, the case where the two-thread build hands the rest
// to one thread.
// `inputs` free inputs come first, read by nothing.
Spec counter(std::size_t k, std::size_t inputs = 0) {
  Spec s;
  for (std::size_t i = 0; i < inputs; ++i) s.add_input("x" + std::to_string(i));
  std::vector<VarId> bits;
  for (std::size_t i = 0; i < k; ++i) bits.push_back(s.add_output("b" + std::to_string(i)));
  auto& f = s.formulas;
  FormulaId carry = FormulaStore::kTrue;
  for (VarId b : bits) {
    s.sys_init.push_back(f.negate(f.var(b)));
    s.sys_safety.push_back(f.iff(f.var(b, true), f.exclusive_or(f.var(b), carry)));
    carry = f.conj(carry, f.var(b));
  }
  return s;
}

TEST(BuildGame, ChainIsTheSameOnOneAndTwoThreads) {
  BuildOptions one, two;
  one.threads = 1;
  two.threads = 2;
  two.parallel_from_edges = 0;  // the pipeline from bundle 1,024 on, then its fallback
  const GameGraph a = build_game(counter(12), one), b = build_game(counter(12), two);
  EXPECT_EQ(a.num_states(), 4096u);
  EXPECT_EQ(a.num_bundles(), 4096u);
  EXPECT_EQ(test::graph_difference(a, b), "");
}

// The system's answers when its x'-reading part reads k inputs: up to 12
// the completion memo finds them by a row and an index of the read inputs,
// past that by hashing the whole start (enumerate_memos.hpp). ρe pairs the
// inputs up (x_i' = x_{i mod 2}'): 4 moves; ρs: y' = ∧_i x_i', r' = ¬r (the
// core). Every choice must have exactly its one successor.
Spec wide_answers(std::size_t k) {
  Spec s;
  std::vector<VarId> x;
  for (std::size_t i = 0; i < k; ++i) x.push_back(s.add_input("x" + std::to_string(i)));
  const VarId y = s.add_output("y"), r = s.add_output("r");
  auto& f = s.formulas;
  for (std::size_t i = 2; i < k; ++i) s.env_safety.push_back(f.iff(f.var(x[i], true), f.var(x[i % 2], true)));
  std::vector<FormulaId> all;
  for (VarId v : x) all.push_back(f.var(v, true));
  s.sys_safety.push_back(f.iff(f.var(y, true), f.conj(all)));
  s.sys_safety.push_back(f.iff(f.var(r, true), f.negate(f.var(r))));
  for (VarId v : x) s.env_init.push_back(f.negate(f.var(v)));
  s.sys_init.push_back(f.negate(f.var(y)));
  s.sys_init.push_back(f.negate(f.var(r)));
  s.sys_liveness.push_back(f.var(r));
  return s;
}

void expect_wide_answers(std::size_t k) {
  const Spec s = wide_answers(k);
  const GameGraph g = build_game(s);
  auto bit = [&](StateId t, VarId v) { return static_cast<unsigned>((g.valuation(t)[v / 64] >> (v % 64)) & 1u); };
  const VarId y = static_cast<VarId>(k), r = static_cast<VarId>(k + 1);
  // (x0, x1, r) with y = x0 ∧ x1, the other inputs copies: 8 states but the initial one's x0 = x1 = 0 twins.
  EXPECT_EQ(g.num_states(), 8u) << "k = " << k;
  for (StateId t = 0; t < g.num_states(); ++t) {
    const BundleId b = g.state_bundle[t];
    std::set<std::pair<unsigned, unsigned>> moves;
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c) {
      ASSERT_EQ(g.choice_edges[c + 1] - g.choice_edges[c], 1u) << "k = " << k << ", state " << t;
      const StateId u = g.successors[g.choice_edges[c]];
      const unsigned x0 = bit(u, 0), x1 = bit(u, 1);
      for (VarId i = 2; i < k; ++i) EXPECT_EQ(bit(u, i), i % 2 ? x1 : x0) << "k = " << k;
      EXPECT_EQ(bit(u, y), x0 & x1) << "k = " << k << ", state " << t << ", x = " << x0 << x1;
      EXPECT_NE(bit(u, r), bit(t, r)) << "k = " << k;
      moves.insert({x0, x1});
    }
    EXPECT_EQ(moves.size(), 4u) << "k = " << k << ", state " << t;
  }
}

TEST(BuildGame, AnswersReadingFewInputsAreFoundByIndex) {
  expect_wide_answers(3);
  expect_wide_answers(12);
}

TEST(BuildGame, AnswersReadingManyInputsAreFoundByHash) {
  expect_wide_answers(13);
  expect_wide_answers(20);
}

// A bundle whose successors alone pass the budget: the move search fails,
// with a resource error on either thread count. (Here it is the first
// bundle, which is always expanded on the calling thread; the hand-back of
// an error from the producer thread is not reached by this test.)
// build_game refuses `s`: one state has more successors than the budget allows.
void expect_successor_budget_error(const Spec& s, std::size_t max_memory, unsigned threads) {
  BuildOptions opt;
  opt.max_memory = max_memory;
  opt.threads = threads;
  opt.parallel_from_edges = 0;
  try {
    const GameGraph g = build_game(s, opt);
    FAIL() << "expected a resource error; the game has " << g.num_states() << " states";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource) << e.what();
    EXPECT_NE(std::string(e.what()).find("successors, past the memory budget"), std::string::npos) << e.what();
  }
}

TEST(BuildGame, ProducerErrorsReachTheCaller) {
  Spec s;
  for (int i = 0; i < 18; ++i)  // one initial state, 2^18 free successors
    s.sys_init.push_back(s.formulas.negate(s.formulas.var(s.add_output("y" + std::to_string(i)))));
  for (unsigned threads : {1u, 2u}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expect_successor_budget_error(s, std::size_t{1} << 20, threads);
  }
}

// The same error from the producer thread, past the first bundles that run
// on the calling thread: the initial state leads to the 2^11 values of y,
// each its own bundle (ρs reads y) that then stays put, and only the last
// of them, all ones, lets 2^19 values of z follow: 4 MiB of successors.
TEST(BuildGame, ProducerThreadErrorsReachTheCaller) {
  Spec s;
  FormulaStore& f = s.formulas;
  std::vector<FormulaId> y;
  for (int i = 0; i < 11; ++i) y.push_back(f.var(s.add_output("y" + std::to_string(i))));
  const FormulaId all_ones = f.conj(y);
  for (int i = 0; i < 19; ++i) {
    const VarId z = s.add_output("z" + std::to_string(i));
    s.sys_init.push_back(f.negate(f.var(z)));
    s.sys_safety.push_back(f.implies(f.var(z, true), all_ones));
  }
  const FormulaId some_one = f.disj(y);
  for (std::size_t i = 0; i < y.size(); ++i) {
    s.sys_init.push_back(f.negate(y[i]));
    // From all zeros y may become anything; after that it stays.
    s.sys_safety.push_back(f.implies(some_one, f.iff(f.var(VarId(i), true), y[i])));
  }
  expect_successor_budget_error(s, std::size_t{8} << 20, 2);
}

// A game that grows by its choices alone: a 12-bit counter (4,096 states,
// each its own bundle) under 11 free inputs whose every value but zero
// leaves the system no answer, so 2,047 of each state's 2,048 choices are
// dead and add no edge (a fuzzer's slugsin input: 4 M choices, 2,048
// edges). The budget must stop it while it enumerates, not after the last
// bundle.
TEST(BuildGame, DeadChoicesCountAgainstTheBudget) {
  Spec s = counter(12, 11);
  FormulaStore& f = s.formulas;
  for (VarId x = 0; x < 11; ++x) s.sys_safety.push_back(f.negate(f.var(x, /*primed=*/true)));
  for (unsigned threads : {1u, 2u}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    BuildOptions opt;
    opt.max_memory = std::size_t{16} << 20;
    opt.threads = threads;
    opt.parallel_from_edges = 0;
    try {
      const GameGraph g = build_game(s, opt);
      FAIL() << "expected a resource error; the game has " << g.num_choices() << " choices";
    } catch (const Error& e) {
      ASSERT_EQ(e.kind(), ErrorKind::Resource) << e.what();
      const std::string what = e.what();
      const std::size_t at = what.find(" environment choices");
      ASSERT_NE(at, std::string::npos) << what;
      const std::size_t begin = what.find_last_of(' ', at - 1) + 1;
      const std::size_t choices = std::stoull(what.substr(begin, at - begin));
      // 16 MiB at 13 bytes or more per choice: refused near 1.3 M choices,
      // well before the 8.4 M of the whole game.
      EXPECT_LT(choices, std::size_t{2} << 20) << what;
    }
  }
}

// Formula walkers recurse on depth: the deepest formula the front ends
// accept (FormulaStore::kMaxDepth) is enumerated and solved by every engine,
// and one level more is refused with a message, not a stack overflow.
TEST(BuildGame, DeepestAcceptedFormulaIsSolvedAndDeeperIsRefused) {
  Spec s;
  FormulaStore& f = s.formulas;
  const FormulaId x = f.var(s.add_input("x")), y = f.var(s.add_output("y"));
  FormulaId chain = f.var(1, true);
  for (std::uint32_t d = 1; d < FormulaStore::kMaxDepth; ++d) chain = d % 2 ? f.conj(x, chain) : f.disj(y, chain);
  ASSERT_EQ(f.depth(chain), FormulaStore::kMaxDepth);
  s.sys_safety.push_back(chain);
  s.sys_liveness.push_back(y);
  const GameGraph g = build_game(s);
  Bitset first;
  for (const EngineInfo& info : engines()) {
    const Bitset w = info.make()->solve(g, {}).winning;
    if (first.size() == 0) first = w;
    EXPECT_EQ(w, first) << info.name;
  }
  // One level deeper: the other operator than the chain's top, so that it does not flatten.
  s.sys_safety.push_back(f.node(chain).op == Op::And ? f.disj(y, chain) : f.conj(x, chain));
  ASSERT_EQ(f.depth(s.sys_safety.back()), FormulaStore::kMaxDepth + 1);
  try {
    build_game(s);
    FAIL() << "expected an input error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("nested 2001 levels deep; gr1x accepts at most 2000"), std::string::npos)
        << e.what();
  }
}

// Move replay (enumerate_memos.hpp): a bundle whose group met its
// environment moves before reads their memo entries in order, without a
// lookup. CleanRooms' bundles mostly do, 16 moves each: the game must be the
// one built without replaying, id for id, and replaying the entries one move
// late must change it.
TEST(BuildGame, ReplayedMovesGiveTheSameGame) {
  const Spec s = load_ltlmop_spec(test::data_path("ltlmop/CleanRooms/iRobotCreatewithpickup.spec"));
  BuildOptions opt;
  opt.threads = 1;
  opt.merge_unread_variables = opt.reduce_choices = true;
  auto build = [&](enumeration::MoveReplayMutation m) {
    enumeration::set_move_replay_mutation(m);
    GameGraph g = build_game(s, opt);
    enumeration::set_move_replay_mutation(enumeration::MoveReplayMutation::None);
    return g;
  };
  const GameGraph replayed = build(enumeration::MoveReplayMutation::None);
  const GameGraph reference = build(enumeration::MoveReplayMutation::Off);
  EXPECT_EQ(replayed.num_states(), 586u);
  EXPECT_EQ(test::graph_difference(replayed, reference), "");
  EXPECT_NE(test::graph_difference(build(enumeration::MoveReplayMutation::Rotated), reference), "");
}

// `s`, reduced, built on `threads` with one of the enumerator's mutation
// switches set for the build (and cleared after it).
template <class Mutation>
GameGraph build_reduced_with(const Spec& s, unsigned threads, void (*set_mutation)(Mutation), Mutation m) {
  BuildOptions opt;
  opt.threads = threads;
  opt.merge_unread_variables = opt.reduce_choices = opt.reduce_outputs = true;
  set_mutation(m);
  GameGraph g = build_game(s, opt);
  set_mutation(Mutation::None);
  return g;
}

// The same for CleanRooms on one thread.
template <class Mutation>
GameGraph build_clean_rooms_with(void (*set_mutation)(Mutation), Mutation m) {
  const Spec s = load_ltlmop_spec(test::data_path("ltlmop/CleanRooms/iRobotCreatewithpickup.spec"));
  return build_reduced_with(s, 1, set_mutation, m);
}

// Move groups (enumerate_memos.hpp) are keyed by what their moves'
// completions and lists depend on (context, shape, what the context reads
// of each pattern's core solution), not by the core list: CleanRooms' 154
// (context, core list) pairs share 58 groups and their runs. The game must
// be the one built with a group per pair, with one thread and two; a key
// without the shape must change it. error_resilience has bundles without
// moves whose (context, core list) recurs in bundles with moves: a group
// keyed by the former (no patterns) handed the latter ranges past its
// entries (one choice fewer with one thread, a garbage size with two).
TEST(BuildGame, MoveGroupsSharedAcrossCoreListsGiveTheSameGame) {
  using enumeration::MoveGroupMutation;
  auto build = [](const Spec& s, unsigned threads, MoveGroupMutation m) {
    return build_reduced_with(s, threads, enumeration::set_move_group_mutation, m);
  };
  const Spec clean = load_ltlmop_spec(test::data_path("ltlmop/CleanRooms/iRobotCreatewithpickup.spec"));
  const Spec resilience = read_slugsin_file(test::data_path("slugs/error_resilience_exampleA.slugsin"));
  // The shared builds first: a read past a group's entries would find a
  // reference build's freed entries, the same ranges, in its place.
  for (const Spec* s : {&resilience, &clean}) {
    const GameGraph one = build(*s, 1, MoveGroupMutation::None), two = build(*s, 2, MoveGroupMutation::None);
    const GameGraph reference = build(*s, 1, MoveGroupMutation::PerCoreList);
    SCOPED_TRACE(s == &clean ? "CleanRooms" : "error_resilience");
    EXPECT_EQ(test::graph_difference(one, reference), "");
    EXPECT_EQ(test::graph_difference(two, reference), "");
  }
  EXPECT_NE(test::graph_difference(build(clean, 1, MoveGroupMutation::WithoutShape),
                                   build(clean, 1, MoveGroupMutation::PerCoreList)),
            "");
}

}  // namespace

// A (context, core list) pair's bundles share their masked core solutions
// and patterns (TransitionMemos::known_patterns): CleanRooms' 586 bundles
// have 154 pairs. The game must be the one built finding them per bundle,
// and handing every pair the first pair's must change it.
TEST(BuildGame, PatternsSharedPerPairGiveTheSameGame) {
  using enumeration::PairPatternsMutation;
  auto build = [](PairPatternsMutation m) { return build_clean_rooms_with(enumeration::set_pair_patterns_mutation, m); };
  const GameGraph reference = build(PairPatternsMutation::Off);
  EXPECT_EQ(test::graph_difference(build(PairPatternsMutation::None), reference), "");
  EXPECT_NE(test::graph_difference(build(PairPatternsMutation::FirstPair), reference), "");
}

// A bundle's repeated shared lists (ChoiceReducer::drop_choices) are
// dropped in place, ends and lists alone, since a repeated list has no
// successors in the batch. CleanRooms has such bundles, some with a fresh
// list (successors in the batch) after a dropped one, whose end moves: the
// game must be the one built dropping them through compact(), and keeping
// them must change it.
TEST(BuildGame, RepeatedListsDroppedInPlaceGiveTheSameGame) {
  using enumeration::ListDropMutation;
  auto build = [](ListDropMutation m) { return build_clean_rooms_with(enumeration::set_list_drop_mutation, m); };
  const GameGraph reference = build(ListDropMutation::ViaCompact);
  EXPECT_EQ(test::graph_difference(build(ListDropMutation::None), reference), "");
  EXPECT_NE(test::graph_difference(build(ListDropMutation::KeepRepeated), reference), "");
}

// The builder reserves room for the edges and choices up front
// (GraphBuilder's constructor) and gives up what the game leaves unused when
// it finishes: GameGraph::memory_bytes() counts capacities. CleanRooms'
// arrays end within a page of their sizes, and a one-state game's too.
TEST(BuildGame, EdgeAndChoiceArraysEndAtTheirSizes) {
  auto within_a_page = [](const auto& a) {
    const std::size_t bytes = a.size() * sizeof(a[0]), page = 4096;
    return a.capacity() * sizeof(a[0]) <= (bytes + page - 1) / page * page;
  };
  const Spec clean = load_ltlmop_spec(test::data_path("ltlmop/CleanRooms/iRobotCreatewithpickup.spec"));
  BuildOptions opt;
  opt.threads = 1;
  opt.merge_unread_variables = opt.reduce_choices = opt.reduce_outputs = true;
  for (const GameGraph& g : {build_game(clean, opt), build_game(parse_slugsin("[INPUT]\n[OUTPUT]\ny\n"), opt)}) {
    EXPECT_TRUE(within_a_page(g.successors)) << g.successors.size() << " of " << g.successors.capacity();
    EXPECT_TRUE(within_a_page(g.choice_edges)) << g.choice_edges.size() << " of " << g.choice_edges.capacity();
    EXPECT_TRUE(within_a_page(g.choice_bundle)) << g.choice_bundle.size() << " of " << g.choice_bundle.capacity();
  }
}

// A replayed bundle whose moves' lists are all known takes the lists
// drop_choices() kept at an earlier replay of its group's run
// (TransitionMemos::kept_lists): CleanRooms replays most of its bundles and
// drops 3.5 k repeated lists. The game, and the count of identical choices
// removed, must be the ones of dropping them afresh at every replay, and
// taking the kept lists without their last must change the game.
TEST(BuildGame, KeptListsOfReplayedBundlesGiveTheSameGame) {
  using enumeration::KeptListsMutation;
  const Spec s = load_ltlmop_spec(test::data_path("ltlmop/CleanRooms/iRobotCreatewithpickup.spec"));
  auto build = [&](KeptListsMutation m, BuildStats* stats) {
    BuildOptions opt;
    opt.threads = 1;
    opt.merge_unread_variables = opt.reduce_choices = opt.reduce_outputs = true;
    enumeration::set_kept_lists_mutation(m);
    GameGraph g = build_game(s, opt, stats);
    enumeration::set_kept_lists_mutation(KeptListsMutation::None);
    return g;
  };
  BuildStats kept, fresh;
  const GameGraph reference = build(KeptListsMutation::Off, &fresh);
  EXPECT_EQ(test::graph_difference(build(KeptListsMutation::None, &kept), reference), "");
  EXPECT_EQ(kept.identical_choices_removed, fresh.identical_choices_removed);
  EXPECT_GT(kept.identical_choices_removed, 0u);
  EXPECT_NE(test::graph_difference(build(KeptListsMutation::DropLast, nullptr), reference), "");
}

// A bundle whose residual lists equal the bundle before's keeps that
// bundle's list ids (TransitionMemos::start_bundle) instead of looking them
// up. CleanRooms' environment lists all repeat, its core lists rarely, with
// lengths that often do: the game must be the one built looking every list
// up, and taking lists of the same length for the same must change it.
TEST(BuildGame, ListIdsKeptFromTheBundleBeforeGiveTheSameGame) {
  using enumeration::LastListsMutation;
  auto build = [](LastListsMutation m) { return build_clean_rooms_with(enumeration::set_last_lists_mutation, m); };
  const GameGraph reference = build(LastListsMutation::Off);
  EXPECT_EQ(test::graph_difference(build(LastListsMutation::None), reference), "");
  EXPECT_NE(test::graph_difference(build(LastListsMutation::SizeOnly), reference), "");
}

#if defined(__BMI2__)
// The reduced build with the dense move index under `mutation`.
GameGraph build_with_dense_moves(const Spec& s, unsigned threads, enumeration::DenseMovesMutation mutation) {
  return build_reduced_with(s, threads, enumeration::set_dense_moves_mutation, mutation);
}
#endif

// A move group whose moves' keys have few bits finds a move's memo entry
// by the bits gathered into an index (MoveGroup::dense_at), not by a hash
// lookup. example_outermost's and CleanRooms' groups do: the game must be
// the one built hashing every move, with one thread and two, and gathering
// one bit fewer (moves that differ in it share an entry) must change it.
TEST(BuildGame, DenselyIndexedMovesGiveTheSameGame) {
#if !defined(__BMI2__)
  GTEST_SKIP() << "the dense move index needs BMI2";
#else
  using enumeration::DenseMovesMutation;
  const auto build = build_with_dense_moves;
  const Spec clean = load_ltlmop_spec(test::data_path("ltlmop/CleanRooms/iRobotCreatewithpickup.spec"));
  const Spec outermost =
      read_slugsin_file(test::data_path("slugs/example_outermost_fixed_point_unrealizability.slugsin"));
  for (const Spec* s : {&clean, &outermost}) {
    SCOPED_TRACE(s == &clean ? "CleanRooms" : "example_outermost");
    const GameGraph reference = build(*s, 1, DenseMovesMutation::Off);
    EXPECT_EQ(test::graph_difference(build(*s, 1, DenseMovesMutation::None), reference), "");
    EXPECT_EQ(test::graph_difference(build(*s, 2, DenseMovesMutation::None), reference), "");
    EXPECT_NE(test::graph_difference(build(*s, 1, DenseMovesMutation::DropBit), reference), "");
  }
#endif
}

// A move group whose first bundle had too few moves for its key's dense
// slots hashes until its bundles have met enough, then turns dense
// (TransitionMemos::make_dense), its slots filled from the entries its table
// holds. example_outermost's largest group (2,012 bundles) does: the game
// must be the one built with such groups kept hashing, with one thread and
// two, and filling each slot with the entry before the one its key names
// must change it.
TEST(BuildGame, MoveGroupsMadeDenseLateGiveTheSameGame) {
#if !defined(__BMI2__)
  GTEST_SKIP() << "the dense move index needs BMI2";
#else
  using enumeration::DenseMovesMutation;
  const auto build = build_with_dense_moves;
  const Spec outermost =
      read_slugsin_file(test::data_path("slugs/example_outermost_fixed_point_unrealizability.slugsin"));
  const GameGraph reference = build(outermost, 1, DenseMovesMutation::NotLate);
  EXPECT_EQ(test::graph_difference(build(outermost, 1, DenseMovesMutation::None), reference), "");
  EXPECT_EQ(test::graph_difference(build(outermost, 2, DenseMovesMutation::None), reference), "");
  EXPECT_NE(test::graph_difference(build(outermost, 1, DenseMovesMutation::LateMisplaced), reference), "");
#endif
}


}  // namespace gr1x
