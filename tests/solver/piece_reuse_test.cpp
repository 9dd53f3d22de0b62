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

using test::copy_formula;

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
        if (content_hash(fresh) != content_hash(reused)) {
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
        EXPECT_EQ(content_hash(r.result->game), content_hash(fresh.game)) << "seed " << seed;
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
