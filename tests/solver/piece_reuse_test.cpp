// The enumerator's compiled pieces reused across builds
// (BuildOptions::reuse_pieces, solver/src/enumerate_piece_cache.hpp):
// equality is the law. A build of a grown spec (a new input, which shifts
// every variable after it, as a sensor member does) that takes the previous
// build's pieces must give the game a fresh build gives, array for array;
// and a deliberately stale cache (detail::ResolveMutation::StalePieces: a
// residual the previous store lacks takes the previous pieces of its id)
// must be caught by the same comparison once ρs changed between the builds.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "gr1x/game.hpp"
#include "gr1x/pipeline.hpp"
#include "gr1x/resolve.hpp"
#include "random_spec.hpp"

namespace gr1x {
namespace {

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  }
  template <class T>
  void array(const T& a) {
    const std::uint64_t n = a.size();
    bytes(&n, sizeof n);
    if (n) bytes(a.data(), n * sizeof(a.data()[0]));
  }
};

// Every GameGraph array and goal bit (as bench/tools/game_hash.cpp).
std::uint64_t graph_hash(const GameGraph& g) {
  Fnv f;
  f.array(g.state_variables);
  f.array(g.bundle_variables);
  f.array(g.label_only_inputs);
  f.array(g.initial_free_inputs);
  f.array(g.label_only_outputs);
  f.array(g.initial_free_outputs);
  f.array(g.valuations);
  f.array(g.state_bundle);
  f.array(g.bundle_choices);
  f.array(g.bundle_states);
  f.array(g.bundle_state_ids);
  f.array(g.choice_edges);
  f.array(g.successors);
  f.array(g.choice_bundle);
  f.array(g.pred_begin);
  f.array(g.pred_choices);
  f.array(g.init_groups);
  f.array(g.init_states);
  f.array(g.init_inputs);
  for (const auto* goals : {&g.env_goals, &g.sys_goals})
    for (const Goal& goal : *goals) {
      const Bitset& b = goal.kind == Goal::Kind::State ? goal.states : goal.edges;
      for (std::size_t i = 0; i < b.size(); ++i) {
        const unsigned char bit = b.test(i);
        f.bytes(&bit, 1);
      }
    }
  return f.h;
}

FormulaId copy_formula(const FormulaStore& from, FormulaId f, FormulaStore& to, const std::vector<VarId>& var_map) {
  const FormulaNode& n = from.node(f);
  switch (n.op) {
    case Op::False: return to.constant(false);
    case Op::True: return to.constant(true);
    case Op::Var: return to.var(var_map[n.var], n.primed);
    case Op::Not: return to.negate(copy_formula(from, from.children(f)[0], to, var_map));
    default: break;
  }
  std::vector<FormulaId> kids;
  for (FormulaId k : from.children(f)) kids.push_back(copy_formula(from, k, to, var_map));
  if (n.op == Op::And) return to.conj(kids);
  if (n.op == Op::Or) return to.disj(kids);
  FormulaId x = kids[0];
  for (std::size_t i = 1; i < kids.size(); ++i) x = to.exclusive_or(x, kids[i]);
  return x;
}

// `spec` with a new first input (every variable shifts by one: what a new
// sensor does to the outputs) and a new system goal reading it; with
// `change_rho_s`, one conjunct of ρs replaced by its conjunction with a
// literal (a region-map change).
Spec grown(const Spec& spec, std::uint64_t seed, bool change_rho_s) {
  Spec out;
  out.name = spec.name;
  const VarId fresh = out.add_input("newcomer");
  std::vector<VarId> map(spec.num_vars());
  for (VarId v = 0; v < spec.num_inputs(); ++v) map[v] = out.add_input(spec.inputs[v]);
  for (VarId v = 0; v < spec.num_outputs(); ++v) map[spec.num_inputs() + v] = out.add_output(spec.outputs[v]);
  for (SpecPart p : kSpecParts) {
    for (FormulaId f : spec.part(p)) out.part(p).push_back(copy_formula(spec.formulas, f, out.formulas, map));
    out.origins(p) = spec.origins(p);
  }
  const VarId some_output = static_cast<VarId>(out.num_inputs() + seed % out.num_outputs());
  out.sys_liveness.push_back(out.formulas.disj(out.formulas.var(fresh), out.formulas.var(some_output)));
  out.origins(SpecPart::SysLiveness).push_back({});
  if (change_rho_s && !out.sys_safety.empty()) {
    FormulaId& c = out.sys_safety[seed % out.sys_safety.size()];
    const FormulaId lit = out.formulas.var(some_output, true);
    c = out.formulas.disj(c, seed & 1 ? lit : out.formulas.negate(lit));
  }
  return out;
}

struct Outcome {
  std::size_t builds = 0, mismatches = 0, reused = 0;
  std::string first;
};

Outcome compare(std::uint64_t seeds, bool change_rho_s) {
  Outcome o;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const Spec s0 = test::random_spec(seed);
    const Spec s1 = grown(s0, seed, change_rho_s);
    for (int reduce = 0; reduce < 2; ++reduce) {
      BuildOptions options;
      options.threads = 1 + seed % 2;
      options.merge_unread_variables = options.reduce_choices = reduce != 0;
      std::shared_ptr<const enumeration::PieceCache> kept;
      try {
        BuildOptions first = options;
        first.keep_pieces = &kept;
        build_game(s0, first);
        const GameGraph fresh = build_game(s1, options);
        BuildOptions again = options;
        again.reuse_pieces = kept;
        BuildStats stats;
        const GameGraph reused = build_game(s1, again, &stats);
        ++o.builds;
        o.reused += stats.pieces_reused;
        if (graph_hash(fresh) != graph_hash(reused)) {
          ++o.mismatches;
          if (o.first.empty()) o.first = "seed " + std::to_string(seed) + (reduce ? " reduced" : " full");
        }
      } catch (const Error&) {  // a spec past the limits: skipped alike
      }
    }
  }
  return o;
}

TEST(PieceReuse, ANewInputRebuildsTheFreshGame) {
  const Outcome o = compare(300, false);
  EXPECT_EQ(o.mismatches, 0u) << o.first;
  EXPECT_GT(o.builds, 500u);
  std::printf("%zu builds, %zu pieces reused\n", o.builds, o.reused);
  EXPECT_GT(o.reused, o.builds);  // the cache is used, not just sound
}

TEST(PieceReuse, ARegionMapChangeRebuildsTheFreshGame) {
  const Outcome o = compare(300, true);
  EXPECT_EQ(o.mismatches, 0u) << o.first;
  EXPECT_GT(o.reused, 0u);
}

TEST(PieceReuse, MutationStalePiecesIsCaught) {
  detail::set_resolve_mutation(detail::ResolveMutation::StalePieces);
  const Outcome o = compare(300, true);
  detail::set_resolve_mutation(detail::ResolveMutation::None);
  EXPECT_GT(o.mismatches, 0u);
}

// Through resolve(): a global re-solve after a new input reuses the
// previous solve's pieces and builds the game solve_spec builds afresh.
TEST(PieceReuse, ResolveCarriesThePiecesForward) {
  std::size_t reused = 0, steps = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const Spec s0 = test::random_spec(seed);
    const Spec s1 = grown(s0, seed, false);
    const Spec s2 = grown(s1, seed + 1, false);
    SolveRequest request;
    request.threads = 1;
    request.reduce_choices = request.merge_unread_variables = seed % 2 == 0;
    try {
      std::shared_ptr<const SolveResult> prev(resolve(nullptr, s0, request, ResolveMode::Local).result);
      ASSERT_NE(prev->pieces, nullptr);
      for (const Spec* next : {&s1, &s2}) {
        Resynthesis r = resolve(prev, *next, request, ResolveMode::Local);
        const SolveResult fresh = solve_spec(*next, request);
        EXPECT_EQ(graph_hash(r.result->game), graph_hash(fresh.game)) << "seed " << seed;
        EXPECT_EQ(r.result->solution.winning, fresh.solution.winning) << "seed " << seed;
        reused += r.result->build.pieces_reused;
        ++steps;
        prev = std::move(r.result);
      }
    } catch (const Error&) {
    }
  }
  EXPECT_GT(steps, 60u);
  EXPECT_GT(reused, steps);
}

}  // namespace
}  // namespace gr1x
