// PartialEvaluator's split nodes (solver/src/enumerate_partial_eval.hpp): an
// And/Or/Xor whose kids read only next values or only current ones (or a
// Not of one) answers from the residual its walk gave for the same value
// of its selector, the And/Or/parity of its constant kids. Two laws: the
// residual is the formula on the bundle's current values (on sampled next
// valuations), and it is the very id the walk alone returns, with the
// residual store grown the same (an evaluator without splits, called the
// same way, is the reference). Shapes: guarded moves over 11–13 current
// variables (CleanRooms' modes: no table), `!(y'_i ^ sum_i)` (water_reservoir),
// Ands and Ors with constant and next-only kids interleaved (the walk stops
// at the first absorbing kid, wherever it is), and random formulas. The
// mutation (a split answering with its other selector value's residual)
// must be caught on residual() and on collect().
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "../../solver/src/enumerate_context.hpp"
#include "../../solver/src/enumerate_partial_eval.hpp"
#include "gr1x/spec.hpp"
#include "residual_check.hpp"

namespace gr1x {
namespace {

constexpr VarId kInputs = 4, kVars = 14;  // x0..x3, y0..y9

FormulaId y(FormulaStore& s, VarId i, bool primed = false) { return s.var(kInputs + i, primed); }
FormulaId x(FormulaStore& s, VarId i) { return s.var(i); }

Spec split_spec() {
  Spec spec;
  residual_check::add_variables(spec, kInputs, kVars);
  FormulaStore& s = spec.formulas;
  auto& rho = spec.part(SpecPart::SysSafety);
  // Guarded moves: next(y0) | !(guard over 11 and 13 current variables).
  const FormulaId rooms[5] = {y(s, 3), y(s, 4), y(s, 5), y(s, 6), y(s, 7)};
  const FormulaId guard[6] = {x(s, 0), x(s, 1), s.negate(x(s, 2)), y(s, 1), y(s, 2), s.disj(rooms)};
  rho.push_back(s.implies(s.conj(guard), y(s, 0, true)));
  const FormulaId wider[3] = {s.conj(guard), s.negate(x(s, 3)), s.disj(y(s, 8), y(s, 9))};
  rho.push_back(s.disj(s.negate(s.conj(wider)), s.negate(y(s, 1, true))));
  // !(y'_i ^ sum_i): a next-only kid and a constant one.
  for (VarId i = 0; i < 4; ++i) {
    const FormulaId sum = s.exclusive_or(y(s, i + 1), s.conj(y(s, i + 2), x(s, i)));
    rho.push_back(s.negate(s.exclusive_or(s.exclusive_or(y(s, i, true), y(s, i + 1, true)), sum)));
  }
  // Kids interleaved by id: next-only, constant, next-only, constant.
  const FormulaId n1 = s.disj(y(s, 5, true), y(s, 6, true));
  const FormulaId c1 = s.disj(x(s, 1), y(s, 2));
  const FormulaId n2 = s.exclusive_or(y(s, 7, true), y(s, 8, true));
  const FormulaId c2 = s.exclusive_or(y(s, 3), x(s, 2));
  const FormulaId mixed[4] = {n1, c1, n2, c2};
  rho.push_back(s.conj(mixed));
  rho.push_back(s.disj(mixed));
  rho.push_back(s.exclusive_or(n1, c1));
  rho.push_back(s.exclusive_or(c2, n2));
  std::mt19937 rng(24);
  for (int i = 0; i < 8; ++i) rho.push_back(residual_check::random_formula(s, rng, 5, kVars));
  return spec;
}

bool same_on_samples(const FormulaStore& store, FormulaId f, const std::uint64_t* current,
                     const FormulaStore& residuals, FormulaId r, std::mt19937& rng) {
  for (int k = 0; k < 256; ++k) {
    const std::uint64_t next[1] = {rng() % (1u << kVars)};
    if (evaluate(store, f, {current, 1}, {next, 1}) != evaluate(residuals, r, {next, 1}, {next, 1})) return false;
  }
  return true;
}

struct Outcome {
  std::size_t mismatches = 0;  // residuals not the formula on the bundle
  std::size_t other_ids = 0;   // residuals not the walk's id
  std::uint64_t hits = 0;
};

// residual() of every ρs conjunct over 300 random bundles (repeating, so
// that splits answer), against the formula and against the walk alone.
// split_spec()'s evaluator under test and the walk alone beside it.
struct Evaluators {
  Spec spec = split_spec();
  BuildOptions options;
  enumeration::EnumerationContext ctx{spec, options};
  enumeration::PartialEvaluator eval{ctx}, walk{ctx};
  explicit Evaluators(bool mutation) {
    eval.set_split_mutation(mutation);
    walk.set_splits(false);
  }
};

Outcome check(bool mutation) {
  Evaluators e(mutation);
  const Spec& spec = e.spec;
  enumeration::PartialEvaluator &eval = e.eval, &walk = e.walk;
  std::mt19937 rng(3), samples(5);
  Outcome out;
  for (int b = 0; b < 300; ++b) {
    const std::uint64_t current[1] = {rng() % (1u << kVars)};
    for (FormulaId f : spec.part(SpecPart::SysSafety)) {
      const FormulaId r = eval.residual(f, current);
      out.other_ids += r != walk.residual(f, current);
      out.mismatches += !same_on_samples(spec.formulas, f, current, eval.residuals(), r, samples);
      // The same nodes added at the same time, not only in the end.
      out.other_ids += eval.residuals().size() != walk.residuals().size();
    }
  }
  out.hits = eval.split_hits();
  EXPECT_EQ(walk.split_hits(), 0u);
  return out;
}

TEST(ResidualSplit, ResidualsAreTheWalksOwn) {
  const Outcome o = check(false);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_EQ(o.other_ids, 0u);
  EXPECT_GT(o.hits, 300u);  // the splits answered (tables, filled from them, answer the rest)
}

TEST(ResidualSplit, MutationIsCaught) { EXPECT_GT(check(true).mismatches, 0u); }

// An And whose next-only kid lies between constant ones: a walk that stops
// at the first (false) never reaches it. Had that walk's False been
// recorded for the absorbing selector value, a later bundle with the first
// constant true and the last false would skip the kid, which the walk alone
// reaches there and adds to the store: a split answers only once every
// next-only kid has been walked (`ready`).
TEST(ResidualSplit, AnswersOnlyOnceEveryNextOnlyKidWasWalked) {
  Spec spec;
  residual_check::add_variables(spec, kInputs, kVars);
  FormulaStore& s = spec.formulas;
  const FormulaId first = s.disj(x(s, 0), x(s, 1));
  const FormulaId between = s.exclusive_or(y(s, 2, true), y(s, 4, true));
  const FormulaId last = s.disj(y(s, 8), y(s, 9));
  const FormulaId kids[3] = {first, between, last};
  const FormulaId f = s.conj(kids);
  ASSERT_EQ(s.children(f)[1], between);  // kids in id order
  spec.part(SpecPart::SysSafety).push_back(f);
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  enumeration::PartialEvaluator eval(ctx), walk(ctx);
  walk.set_splits(false);
  // x0 x1 = 00 twice (the second miss makes the split), then 10 with y8 y9 = 00.
  const std::uint64_t bundles[3] = {0, std::uint64_t{1} << (kInputs + 8), 1};
  for (std::uint64_t b : bundles) {
    const std::uint64_t current[1] = {b};
    EXPECT_EQ(eval.residual(f, current), walk.residual(f, current));
    EXPECT_EQ(eval.residuals().size(), walk.residuals().size());
  }
}

// collect(): a wide conjunct that is a split answers in conjunct_residual(),
// before its memo key is made. The bundle's lists must be the walk's (and
// their conjunction the conjuncts on the bundle), and the mutation must be
// caught there too.
Outcome check_collect(bool mutation) {
  Evaluators e(mutation);
  const enumeration::EnumerationContext& ctx = e.ctx;
  enumeration::PartialEvaluator &eval = e.eval, &walk = e.walk;
  std::mt19937 rng(9), samples(13);
  Outcome out;
  enumeration::BundleResiduals lists, walked;
  for (int b = 0; b < 300; ++b) {
    const std::uint64_t key[1] = {rng() % (1u << kVars) & ctx.key_mask[0]};
    eval.collect(key, lists);
    walk.collect(key, walked);
    out.other_ids += lists.core != walked.core || lists.dep != walked.dep;
    bool same = true;
    for (int k = 0; k < 256 && same; ++k) {
      const std::uint64_t next[1] = {samples() % (1u << kVars)};
      same = residual_check::lists_are_conjuncts_on(ctx, eval.residuals(), lists, key, next);
    }
    out.mismatches += !same;
  }
  out.hits = eval.split_hits();
  return out;
}

TEST(ResidualSplit, CollectedResidualsAreTheWalksOwn) {
  const Outcome o = check_collect(false);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_EQ(o.other_ids, 0u);
  EXPECT_GT(o.hits, 300u);
}

// The lists' conjunction hides a wrong conjunct wherever another one is
// false: the lists themselves must differ from the walk's.
TEST(ResidualSplit, CollectMutationIsCaught) {
  const Outcome o = check_collect(true);
  EXPECT_GT(o.mismatches + o.other_ids, 0u);
  EXPECT_GT(o.other_ids, 0u);
}

// find_split(): a constant kid that is a cube or a clause of literals (or
// the Not of one) has its selector made in one pass over its words
// (cube_selector()), not by the general walk: guards over 10 to 13 current
// variables, so that the literals on the seventh variable and on pick
// words. The residuals must be the walk's ids and the formulas on the
// bundle, with the selectors made so or the general way alike, and a
// selector leaving out its cube's last literal must be caught.
struct CubeOutcome {
  std::size_t mismatches = 0, other_ids = 0;
  std::uint64_t cube_selectors = 0, general_cubes = 0, hits = 0;
};

CubeOutcome check_cube_selectors(bool mutation) {
  Spec spec;
  residual_check::add_variables(spec, kInputs, kVars);
  FormulaStore& s = spec.formulas;
  auto& rho = spec.part(SpecPart::SysSafety);
  std::mt19937 rng(31);
  std::vector<FormulaId> guards;  // each conjunct's cube or clause
  for (int i = 0; i < 12; ++i) {
    std::vector<FormulaId> literals;
    for (VarId v = 0; v < kVars; ++v)
      if (rng() % 8 != 0 && literals.size() < 10u + VarId(i % 4)) literals.push_back(rng() % 2 ? s.var(v) : s.negate(s.var(v)));
    const FormulaId move = s.disj(s.var(VarId(i % kVars), true), s.negate(s.var(VarId((i + 3) % kVars), true)));
    const FormulaId guard = i % 3 == 2 ? s.disj(literals) : s.conj(literals);
    guards.push_back(guard);
    switch (i % 3) {
      case 0: rho.push_back(s.implies(guard, move)); break;  // the Not of a cube beside next-only kids
      case 1: rho.push_back(s.disj(guard, move)); break;     // a cube
      default: rho.push_back(s.conj(guard, s.conj(move, s.var(1, true))));  // a clause
    }
  }
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  enumeration::PartialEvaluator eval(ctx), general(ctx), walk(ctx);
  eval.set_cube_selector_mutation(mutation);
  general.set_cube_selectors(false);
  walk.set_splits(false);
  std::mt19937 samples(7);
  CubeOutcome out;
  for (int b = 0; b < 600; ++b) {
    // Random values, but a guard's literals all at the value that leaves
    // its last one deciding (true in a cube, false in a clause), that one
    // at random: where a selector without it would be wrong.
    std::uint64_t value = rng() % (1u << kVars);
    const FormulaId g = guards[rng() % guards.size()];
    const bool cube = s.node(g).op == Op::And;
    for (FormulaId l : s.children(g)) {
      const bool negated = s.node(l).op == Op::Not;
      const VarId v = s.node(negated ? s.children(l)[0] : l).var;
      const bool literal_value = l == s.children(g).back() ? rng() % 2 == 0 : cube;
      if (literal_value != negated) value |= std::uint64_t{1} << v;
      else value &= ~(std::uint64_t{1} << v);
    }
    const std::uint64_t current[1] = {value};
    for (FormulaId f : rho) {
      const FormulaId r = eval.residual(f, current);
      out.other_ids += r != walk.residual(f, current);
      out.other_ids += r != general.residual(f, current);
      out.other_ids += eval.residuals().size() != walk.residuals().size();
      out.mismatches += !same_on_samples(spec.formulas, f, current, eval.residuals(), r, samples);
    }
  }
  out.cube_selectors = eval.cube_selectors();
  out.general_cubes = general.cube_selectors();
  out.hits = eval.split_hits();
  return out;
}

TEST(ResidualSplit, CubeSelectorsAreTheWalksOwn) {
  const CubeOutcome o = check_cube_selectors(false);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_EQ(o.other_ids, 0u);
  EXPECT_GE(o.cube_selectors, 12u);  // every guard's selector made in one pass
  EXPECT_EQ(o.general_cubes, 0u);
  EXPECT_GT(o.hits, 1000u);
}

TEST(ResidualSplit, CubeSelectorMutationIsCaught) { EXPECT_GT(check_cube_selectors(true).mismatches, 0u); }

}  // namespace
}  // namespace gr1x
