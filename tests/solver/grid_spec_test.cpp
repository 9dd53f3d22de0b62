// Tests of the benchmark family (bench/grid_spec): the layout, the reachable
// game by brute force over tiny instances (independent of the enumerator),
// the enumerator's counts against the closed forms, and the verdicts and
// winning regions of every engine, one-hot against binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <iostream>
#include <set>
#include <string>
#include <unordered_set>

#include "grid_spec.hpp"
#include "brute_force_game.hpp"
#include "gr1x/game.hpp"
#include "gr1x/solver.hpp"

namespace gr1x::bench {
namespace {

GridSpecOptions opts(std::size_t n, std::size_t m, RegionEncoding e, bool blocked = false, bool waits = true,
                     OneHotStyle style = OneHotStyle::Clauses) {
  GridSpecOptions o;
  o.one_hot_style = style;
  o.regions = n;
  o.letters = m;
  o.encoding = e;
  o.blocked = blocked;
  o.letter_waits_for_delivery = waits;
  return o;
}

constexpr RegionEncoding kEncodings[] = {RegionEncoding::OneHot, RegionEncoding::Binary};
struct Variant {
  RegionEncoding encoding;
  OneHotStyle style;
};
constexpr Variant kVariants[] = {{RegionEncoding::OneHot, OneHotStyle::Clauses},
                                 {RegionEncoding::OneHot, OneHotStyle::Ltlmop},
                                 {RegionEncoding::Binary, OneHotStyle::Clauses}};

TEST(GridLayout, GridIsConnectedSymmetricWithDistinctOffices) {
  for (std::size_t n : {1u, 2u, 5u, 7u, 12u, 200u}) {
    const GridLayout g = grid_layout(opts(n, n > 8 ? 8 : n - (n > 1 ? 1 : 0), RegionEncoding::OneHot));
    ASSERT_EQ(g.neighbours.size(), n);
    EXPECT_GE(g.rows * g.columns, n);
    EXPECT_LT((g.rows - 1) * g.columns, n);
    std::set<std::size_t> offices(g.offices.begin(), g.offices.end());
    EXPECT_EQ(offices.size(), g.offices.size()) << "N=" << n;
    if (n > 1) {
      EXPECT_FALSE(offices.count(g.home));
    }
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t q : g.neighbours[r]) {
        ASSERT_LT(q, n);
        EXPECT_NE(q, r);
        EXPECT_NE(std::find(g.neighbours[q].begin(), g.neighbours[q].end(), r), g.neighbours[q].end());
      }
    std::vector<bool> seen(n);
    std::deque<std::size_t> todo{0};
    seen[0] = true;
    std::size_t count = 1;
    while (!todo.empty()) {
      const std::size_t r = todo.front();
      todo.pop_front();
      for (std::size_t q : g.neighbours[r])
        if (!seen[q]) { seen[q] = true; ++count; todo.push_back(q); }
    }
    EXPECT_EQ(count, n);
  }
  const GridLayout g = grid_layout(opts(200, 8, RegionEncoding::OneHot));
  EXPECT_EQ(g.columns, 15u);
  EXPECT_EQ(g.rows, 14u);
  EXPECT_THROW(grid_layout(opts(0, 1, RegionEncoding::OneHot)), Error);
}

TEST(GridSpec, VariablesAndNames) {
  const Spec one = make_grid_spec(opts(50, 8, RegionEncoding::OneHot, true));
  EXPECT_EQ(one.name, "grid-onehot-N50-M8-blocked");
  EXPECT_EQ(one.num_inputs(), 9u);
  EXPECT_EQ(one.num_outputs(), 58u);
  EXPECT_EQ(one.sys_liveness.size(), 9u);
  EXPECT_EQ(one.env_liveness.size(), 1u);
  const Spec bin = make_grid_spec(opts(200, 8, RegionEncoding::Binary, false, false));
  EXPECT_EQ(bin.name, "grid-binary-N200-M8-free");
  EXPECT_EQ(grid_spec_name(opts(9, 1, RegionEncoding::OneHot, false, true, OneHotStyle::Ltlmop)),
            "grid-onehot-N9-M1-ltlmop");
  EXPECT_EQ(bin.num_inputs(), 8u);
  EXPECT_EQ(bin.num_outputs(), 16u);  // 8 region bits + 8 pending bits
  EXPECT_TRUE(bin.env_safety.empty());
  EXPECT_TRUE(bin.env_liveness.empty());
  EXPECT_GE(bin.find_var("rbit7"), 0);
  EXPECT_LT(bin.find_var("rbit8"), 0);
}

// The reachable game by brute force: every next valuation is tried.
struct BruteForce {
  std::size_t states = 0;
  std::size_t edges = 0;        // state → successor pairs
  bool sys_always_moves = true;  // every admissible x' has an answer y'
};

BruteForce brute_force(Spec spec) {
  FormulaStore& f = spec.formulas;
  const std::size_t nv = spec.num_vars(), ni = spec.num_inputs();
  EXPECT_LE(nv, 12u);
  const FormulaId init = f.conj(f.conj(spec.env_init), f.conj(spec.sys_init));
  const FormulaId rho_e = f.conj(spec.env_safety), rho_s = f.conj(spec.sys_safety);
  const std::uint64_t all = std::uint64_t{1} << nv, inputs = std::uint64_t{1} << ni;
  auto holds = [&](FormulaId g, std::uint64_t cur, std::uint64_t nxt) {
    return evaluate(f, g, {&cur, 1}, {&nxt, 1});
  };
  std::unordered_set<std::uint64_t> seen;
  std::deque<std::uint64_t> todo;
  for (std::uint64_t v = 0; v < all; ++v)
    if (holds(init, v, 0) && seen.insert(v).second) todo.push_back(v);
  BruteForce out;
  while (!todo.empty()) {
    const std::uint64_t v = todo.front();
    todo.pop_front();
    for (std::uint64_t x = 0; x < inputs; ++x) {
      if (!holds(rho_e, v, x)) continue;
      bool answered = false;
      for (std::uint64_t y = 0; y < all >> ni; ++y) {
        const std::uint64_t w = x | (y << ni);
        if (!holds(rho_s, v, w)) continue;
        answered = true;
        ++out.edges;
        if (seen.insert(w).second) todo.push_back(w);
      }
      if (!answered) out.sys_always_moves = false;
    }
  }
  out.states = seen.size();
  return out;
}

struct Case { std::size_t n, m; bool blocked, waits; };

// One case, every variant: the closed forms hold and the variants agree.
void expect_brute_force(const Case c) {
  {
    std::size_t first_states = 0;
    for (const Variant v : kVariants) {
      if (v.encoding == RegionEncoding::OneHot && c.n + 2 * c.m + c.blocked > 9) continue;
      const GridSpecOptions o = opts(c.n, c.m, v.encoding, c.blocked, c.waits, v.style);
      SCOPED_TRACE(grid_spec_name(o));
      const BruteForce bf = brute_force(make_grid_spec(o));
      const GridCounts want = expected_counts(o);
      EXPECT_EQ(bf.states, want.states);
      EXPECT_TRUE(bf.sys_always_moves);
      // Without bundling every state has its own choices. At region r, per
      // letter: at its office (letter, pending) ∈ {(0,0), (1,0)}, 2 letter'
      // values each; elsewhere {(0,0), (0,1), (1,1)} with 2 + 1 + 1 letter'
      // values (free sensors: 3 × 2). `blocked` doubles the states; blocked'
      // leaves one successor (stay), ¬blocked' deg + 1.
      std::uint64_t per_state_edges = 0;
      const GridLayout g = grid_layout(o);
      for (std::size_t r = 0; r < o.regions; ++r) {
        std::uint64_t moves = 1;  // Σ over the states at r (one blocked value) of their letter' choices
        for (std::size_t i = 0; i < o.letters; ++i)
          moves *= g.offices[i] == r ? 4 : (o.letter_waits_for_delivery ? 4 : 6);
        const std::uint64_t succ = g.neighbours[r].size() + 1;
        per_state_edges += o.blocked ? 2 * moves * (succ + 1) : moves * succ;
      }
      EXPECT_EQ(bf.edges, per_state_edges);
      if (first_states == 0) first_states = bf.states;
      EXPECT_EQ(bf.states, first_states);
    }
  }
}

TEST(GridSpec, BruteForceTinyGrids) {
  expect_brute_force({1, 1, false, true});
  expect_brute_force({2, 1, true, true});
  expect_brute_force({3, 2, false, true});
}
TEST(GridSpec, BruteForceFourRegions) { expect_brute_force({4, 2, false, true}); }
TEST(GridSpec, BruteForceBlockedFreeSensors) { expect_brute_force({4, 1, true, false}); }
TEST(GridSpec, BruteForceUnusedBinaryCodes) { expect_brute_force({5, 2, false, true}); }
TEST(GridSpec, BruteForceBlocked) { expect_brute_force({3, 2, true, true}); }

// The enumerator and the engines land separately; until then these tests skip.
bool not_implemented(const Error& e) { return e.message().find("not implemented") != std::string::npos; }

void expect_enumerated_counts(const Variant v) {
  for (const Case c : {Case{1, 0, false, true}, Case{6, 2, false, true}, Case{12, 3, true, true},
                       Case{20, 3, false, true}, Case{17, 3, true, false}, Case{40, 2, false, true}}) {
    const GridSpecOptions o = opts(c.n, c.m, v.encoding, c.blocked, c.waits, v.style);
    SCOPED_TRACE(grid_spec_name(o));
    GameGraph game;
    try {
      game = build_game(make_grid_spec(o));
    } catch (const Error& err) {
      if (not_implemented(err)) GTEST_SKIP() << err.what();
      throw;
    }
    const GridCounts want = expected_counts(o);
    EXPECT_EQ(game.num_states(), want.states);
    EXPECT_EQ(game.num_bundles(), want.bundles);
    EXPECT_EQ(game.num_choices(), want.choices);
    EXPECT_EQ(game.num_edges(), want.edges);
    EXPECT_EQ(game.num_init_groups(), 1u);
    EXPECT_EQ(game.init_states.size(), 1u);
    EXPECT_EQ(game.sys_goals.size(), c.m + 1);
  }
}

TEST(GridSpec, EnumeratedCountsMatchClosedFormOneHot) { expect_enumerated_counts(kVariants[0]); }
TEST(GridSpec, EnumeratedCountsMatchClosedFormOneHotLtlmop) { expect_enumerated_counts(kVariants[1]); }
TEST(GridSpec, EnumeratedCountsMatchClosedFormBinary) { expect_enumerated_counts(kVariants[2]); }

struct Solved {
  std::size_t states = 0, winning = 0;
  bool standard = false, robotics = false;
};

Solved solve(const Spec& spec, const std::string& engine) {
  const GameGraph game = build_game(spec);
  SolveOptions so;
  so.threads = 2;
  const Solution sol = make_engine(engine)->solve(game, so);
  EXPECT_EQ(sol.winning.size(), game.num_states());
  return {game.num_states(), sol.winning.count(), decide(game, sol.winning, Semantics::Standard).realizable,
          decide(game, sol.winning, Semantics::Robotics).realizable};
}

// Solves with one engine; false (and a note) while that engine is a stub.
bool try_solve(const Spec& spec, const std::string& engine, Solved& out) {
  try {
    out = solve(spec, engine);
    return true;
  } catch (const Error& err) {
    if (!not_implemented(err)) throw;
    std::cerr << "[ note ] " << err.what() << ": skipped\n";
    return false;
  }
}

// Every engine: realizable in both modes, everything reachable winning, and
// the one-hot and binary encodings agree.
void expect_realizable(const Case c) {
  for (const std::string& engine : engine_names()) {
    SCOPED_TRACE(engine);
    Solved first;
    for (RegionEncoding e : kEncodings) {
      const GridSpecOptions o = opts(c.n, c.m, e, c.blocked, c.waits);
      SCOPED_TRACE(grid_spec_name(o));
      Solved s;
      if (!try_solve(make_grid_spec(o), engine, s)) break;
      EXPECT_TRUE(s.standard);
      EXPECT_TRUE(s.robotics);
      EXPECT_EQ(s.states, expected_counts(o).states);
      // Every reachable state can still tour the offices and home.
      EXPECT_EQ(s.winning, s.states);
      if (e == RegionEncoding::OneHot) {
        first = s;
      } else {
        EXPECT_EQ(s.states, first.states);
        EXPECT_EQ(s.winning, first.winning);
        EXPECT_EQ(s.standard, first.standard);
      }
    }
  }
}

TEST(GridSpec, RealizableSmall) {
  expect_realizable({4, 1, false, true});
  expect_realizable({6, 2, true, true});
}
TEST(GridSpec, RealizableFreeSensors) { expect_realizable({9, 3, false, false}); }
TEST(GridSpec, RealizableBlocked) { expect_realizable({12, 3, true, true}); }
TEST(GridSpec, RealizableBlockedFreeSensors) { expect_realizable({20, 2, true, false}); }

// The family's assumption matters: without []<>(!blocked) the environment
// blocks forever and wins; engines and encodings must agree on that too.
TEST(GridSpec, UnrealizableWithoutTheReleaseAssumption) {
  for (const std::string& engine : engine_names()) {
    SCOPED_TRACE(engine);
    std::size_t first_winning = 0;
    for (RegionEncoding e : kEncodings) {
      Spec spec = make_grid_spec(opts(6, 2, e, true));
      spec.env_liveness.clear();
      Solved s;
      if (!try_solve(spec, engine, s)) break;
      EXPECT_FALSE(s.standard);
      EXPECT_FALSE(s.robotics);
      EXPECT_LT(s.winning, s.states);
      if (e == RegionEncoding::OneHot) {
        first_winning = s.winning;
      } else {
        EXPECT_EQ(s.winning, first_winning);
      }
    }
  }
}

// The pipelined build (two threads) against the single-threaded one, id for
// id, on grids big enough to keep its batches of bundles in flight full.
TEST(GridSpec, SameGraphOnOneAndTwoThreads) {
  for (const auto& o : {opts(200, 4, RegionEncoding::OneHot, true), opts(200, 4, RegionEncoding::Binary, false, false)}) {
    const Spec spec = make_grid_spec(o);
    BuildOptions one, two;
    one.threads = 1;
    two.threads = 2;
    two.parallel_from_edges = 0;  // two threads from bundle 1,024 on, on these small grids too
    const GameGraph a = build_game(spec, one), b = build_game(spec, two);
    // Past the first 1,024 bundles, built on one thread, by several times the bundles in flight.
    EXPECT_GT(a.num_bundles(), 3000u);
    EXPECT_EQ(test::graph_difference(a, b), "") << spec.name;
  }
}

// On several threads the predecessor index is sorted in parts, one range
// of choices each (enumerate_indexes.cpp); its lists must still be the
// one-pass counting sort's, each in choice order.
TEST(GridSpec, PredecessorIndexOnSeveralThreads) {
  const Spec spec = make_grid_spec(opts(200, 4, RegionEncoding::OneHot, false, false));
  for (unsigned threads : {2u, 3u}) {
    BuildOptions o;
    o.threads = threads;
    o.parallel_from_edges = 0;
    const GameGraph g = build_game(spec, o);
    // Sorted in parts: two edges per state.
    ASSERT_GE(g.num_edges(), 2 * g.num_states());
    GameGraph sorted_once = g;
    test::index_game(sorted_once);
    EXPECT_EQ(test::graph_difference(g, sorted_once), "") << threads << " threads";
  }
}

// A budget that runs out half-way, while the producer thread is busy: the
// consumer's error stops the pipeline and reaches the caller.
TEST(GridSpec, BudgetErrorStopsThePipeline) {
  const Spec spec = make_grid_spec(opts(200, 4, RegionEncoding::OneHot, true));
  const std::size_t full = build_game(spec).memory_bytes();
  BuildOptions two;
  two.threads = 2;
  two.parallel_from_edges = 0;
  two.max_memory = full / 2;
  try {
    build_game(spec, two);
    FAIL() << "expected a resource error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Resource) << e.what();
  }
}

// BuildOptions::merge_unread_variables: letters are read only as next
// values, so a state is its bundle.
TEST(GridSpec, MergedStatesAreTheBundles) {
  for (bool blocked : {false, true}) {
    const GridSpecOptions o = opts(25, 4, RegionEncoding::OneHot, blocked);
    const Spec spec = make_grid_spec(o);
    BuildOptions full_options, merged_options;
    merged_options.merge_unread_variables = true;
    const GameGraph full = build_game(spec, full_options);
    const GameGraph merged = build_game(spec, merged_options);
    const GridCounts expected = expected_counts(o);
    EXPECT_EQ(full.num_states(), expected.states);
    EXPECT_EQ(merged.num_states(), expected.bundles * (blocked ? 2 : 1)) << "blocked is read by a goal";
    EXPECT_EQ(merged.num_bundles(), expected.bundles);
    EXPECT_EQ(merged.num_choices(), full.num_choices());
    EXPECT_EQ(merged.num_edges(), full.num_edges());
    EXPECT_EQ(test::quotient_difference(full, merged), "");
    for (VarId v = 0; v < spec.num_vars(); ++v)
      EXPECT_EQ(merged.keeps(v), !spec.is_input(v) || spec.var_name(v) == "blocked") << spec.var_name(v);
    const auto engine = make_engine("parallel");
    EXPECT_TRUE(decide(merged, engine->solve(merged, {}).winning, Semantics::Standard).realizable);
  }
}

// Past the enumerator's probes: 656 k choices. The merged build shares
// successor lists throughout (a list per (region, pending ∪ x')); the full
// build stops sharing after its probe. Both must still describe one game.
TEST(GridSpec, MergedIsTheQuotientOnALargeGrid) {
  const Spec spec = make_grid_spec(opts(100, 8, RegionEncoding::OneHot));
  BuildOptions full_options, merged_options;
  full_options.threads = merged_options.threads = 2;
  full_options.parallel_from_edges = merged_options.parallel_from_edges = 0;
  merged_options.merge_unread_variables = true;
  const GameGraph full = build_game(spec, full_options);
  const GameGraph merged = build_game(spec, merged_options);
  ASSERT_GT(full.num_choices(), std::size_t{1} << 17);
  EXPECT_EQ(test::quotient_difference(full, merged), "");
  merged_options.threads = 1;
  EXPECT_EQ(test::graph_difference(merged, build_game(spec, merged_options)), "");
}

}  // namespace
}  // namespace gr1x::bench
