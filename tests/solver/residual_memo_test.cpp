// PartialEvaluator's support memo (solver/src/enumerate_partial_eval.cpp):
// an And/Or/Xor/Not node whose current support has at most eight variables
// takes its residual from a table indexed by their values. The law: a
// residual is the formula with the bundle's current values put in, as a
// function of the next values; checked on every next valuation, for many
// bundles (repeating, so that tables answer), on the corpus's shapes: a
// guarded adder (water_reservoir's level), a conjunct over ten current
// variables made of guarded cubes over three or four each
// (example_outermost's moves: the root has no table, its kids do), and
// random formulas. The mutation (a hit answering with the entry of the
// node's support values with the first one flipped) must be caught, and
// so must a table filled whole with two of its variables swapped.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "../../solver/src/enumerate_context.hpp"
#include "../../solver/src/enumerate_partial_eval.hpp"
#include "gr1x/spec.hpp"
#include "residual_check.hpp"

namespace gr1x {
namespace {

constexpr VarId kInputs = 4, kVars = 10;  // x0..x3, y0..y5

FormulaId literal(FormulaStore& s, VarId v, bool primed, bool positive) {
  const FormulaId x = s.var(v, primed);
  return positive ? x : s.negate(x);
}

// `bits` of v1..vn (current or next) equal to the low bits of `value`.
FormulaId cube(FormulaStore& s, const std::vector<VarId>& vars, unsigned value, bool primed) {
  std::vector<FormulaId> lits;
  for (std::size_t i = 0; i < vars.size(); ++i) lits.push_back(literal(s, vars[i], primed, (value >> i) & 1u));
  return s.conj(lits);
}

// y' (3 bits) = y (3 bits) + k when the inputs x0 x1 are k (a carry chain).
FormulaId adder(FormulaStore& s, unsigned k) {
  std::vector<FormulaId> bits;
  FormulaId carry = s.constant(false);
  for (VarId i = 0; i < 3; ++i) {
    const FormulaId a = s.var(kInputs + i), c = s.constant((k >> i) & 1u);
    const FormulaId sum = s.exclusive_or(s.exclusive_or(a, c), carry);
    const FormulaId pairs[3] = {s.conj(a, c), s.conj(a, carry), s.conj(c, carry)};
    carry = s.disj(pairs);
    bits.push_back(s.negate(s.exclusive_or(s.var(kInputs + i, true), sum)));
  }
  return s.implies(cube(s, {0, 1}, k, false), s.conj(bits));
}

// Over every current variable; each kid a guarded move over 3-4 of them.
FormulaId moves(FormulaStore& s, std::mt19937& rng) {
  std::vector<FormulaId> kids;
  for (VarId first = 0; first + 3 < kVars; first += 2) {
    const std::vector<VarId> vars = {first, VarId(first + 1), VarId(first + 2)};
    for (unsigned value = 0; value < 8; value += 3) {
      const FormulaId guard = s.conj(literal(s, VarId(first + 3), false, rng() % 2), cube(s, vars, value, false));
      const FormulaId to = s.disj(cube(s, vars, (value + 1) % 8, true), cube(s, vars, value, true));
      kids.push_back(s.implies(guard, to));
    }
  }
  return s.conj(kids);
}

Spec memo_spec() {
  Spec spec;
  residual_check::add_variables(spec, kInputs, kVars);
  std::mt19937 rng(14);
  FormulaStore& s = spec.formulas;
  auto& rho = spec.part(SpecPart::SysSafety);
  for (unsigned k = 0; k < 4; ++k) rho.push_back(adder(s, k));
  rho.push_back(moves(s, rng));
  for (int i = 0; i < 6; ++i) rho.push_back(residual_check::random_formula(s, rng, 5, kVars));
  return spec;
}

struct Outcome {
  std::size_t mismatches = 0;
  std::uint64_t hits = 0;
  std::uint64_t filled = 0;
};

enum class Mutation { None, SupportMemo, Fill };

// Residuals of every ρs conjunct for 200 random bundles, each compared with
// the formula on all 2^10 next valuations.
Outcome check(Mutation mutation) {
  const Spec spec = memo_spec();
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  enumeration::PartialEvaluator eval(ctx);
  eval.set_support_memo_mutation(mutation == Mutation::SupportMemo);
  eval.set_fill_mutation(mutation == Mutation::Fill);
  std::mt19937 rng(7);
  Outcome out;
  for (int b = 0; b < 200; ++b) {
    const std::uint64_t current[1] = {rng() % (1u << kVars)};
    for (FormulaId f : spec.part(SpecPart::SysSafety)) {
      const FormulaId r = eval.residual(f, current);
      out.mismatches +=
          !residual_check::residual_agrees_on_every_next(spec.formulas, f, eval.residuals(), r, current, kVars);
    }
  }
  out.hits = eval.support_memo_hits();
  out.filled = eval.tables_filled();
  return out;
}

TEST(ResidualSupportMemo, ResidualsAreTheFormulaOnTheCurrentValues) {
  const Outcome o = check(Mutation::None);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_GT(o.hits, 1000u);  // the tables answered
  EXPECT_GT(o.filled, 10u);  // the adders' sums and carries were filled whole
}

TEST(ResidualSupportMemo, MutationIsCaught) { EXPECT_GT(check(Mutation::SupportMemo).mismatches, 0u); }

// A table of a node that reads no next value is filled at once, from the
// node's value on every value of its support (fill_constant_table()): the
// mutation (its first two support variables swapped) must be caught.
TEST(ResidualSupportMemo, FillMutationIsCaught) { EXPECT_GT(check(Mutation::Fill).mismatches, 0u); }

// collect(): a conjunct whose table lies in one word is looked up there
// directly (conjunct_residual). The bundle's dynamic ρs residuals, together,
// must be its dynamic conjuncts on the bundle's values, on every next
// valuation; the same mutation must be caught on this path too.
enum class Path { Conjuncts, Runs };

Outcome check_collect(bool mutation, Path path = Path::Conjuncts) {
  const Spec spec = memo_spec();
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  enumeration::PartialEvaluator eval(ctx);
  eval.set_runs(path == Path::Runs);
  if (path == Path::Conjuncts) eval.set_support_memo_mutation(mutation);
  else eval.set_run_mutation(mutation);
  std::mt19937 rng(11);
  Outcome out;
  enumeration::BundleResiduals lists;
  for (int b = 0; b < 200; ++b) {
    const std::uint64_t key[1] = {rng() % (1u << kVars) & ctx.key_mask[0]};
    eval.collect(key, lists);
    bool same = true;
    for (std::uint64_t n = 0; n < (1u << kVars) && same; ++n) {
      const std::uint64_t next[1] = {n};
      same = residual_check::lists_are_conjuncts_on(ctx, eval.residuals(), lists, key, next);
    }
    out.mismatches += !same;
  }
  out.hits = path == Path::Conjuncts ? eval.support_memo_hits() : eval.run_hits();
  return out;
}

TEST(ResidualSupportMemo, CollectedResidualsAreTheConjunctsOnTheBundle) {
  const Outcome o = check_collect(false);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_GT(o.hits, 200u);
}

TEST(ResidualSupportMemo, CollectMutationIsCaught) { EXPECT_GT(check_collect(true).mismatches, 0u); }

// collect(): consecutive conjuncts over few current variables (the four
// adders, over x0 x1 y0 y1 y2) form a run, whose part of the lists is
// memoised per value of those variables; the lists must still be the
// conjuncts on the bundle's values, and a hit answering with the entry of
// the values with the first one flipped must be caught.
TEST(ResidualSupportMemo, RunResidualsAreTheConjunctsOnTheBundle) {
  const Outcome o = check_collect(false, Path::Runs);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_GT(o.hits, 100u);  // the adders' run answered
}

TEST(ResidualSupportMemo, RunMutationIsCaught) { EXPECT_GT(check_collect(true, Path::Runs).mismatches, 0u); }

// residual(): an And/Or without a table entry for the bundle whose kids all
// answer from their caches (next-only, a one-word table, a split) is
// walked by its plan, a loop over where each kid's residual is kept:
// moves()'s root, over ten variables, its kids guarded moves over four;
// the adders' guarded sums, over a level seen once. The residuals must be
// the very ids an evaluator without plans returns, called the same way,
// with its store grown the same, and a plan leaving out its last kid's
// residual must be caught.
struct PlanOutcome {
  std::size_t mismatches = 0, other_ids = 0;
  std::uint64_t hits = 0, kid_walks = 0;
  bool same_store = false;
};

// 300 bundles of memo_spec() drawn from `seed`, each ρs residual made by
// an evaluator with plans (`mutate` sets its mutation) and by one
// without, the stores compared after every residual.
template <class Mutate>
PlanOutcome plans_against_walk(std::uint32_t seed, Mutate mutate) {
  const Spec spec = memo_spec();
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  enumeration::PartialEvaluator eval(ctx), walk(ctx);
  walk.set_plans(false);
  mutate(eval);
  std::mt19937 rng(seed);
  PlanOutcome out;
  for (int b = 0; b < 300; ++b) {
    const std::uint64_t current[1] = {rng() % (1u << kVars)};
    for (FormulaId f : spec.part(SpecPart::SysSafety)) {
      const FormulaId r = eval.residual(f, current);
      out.other_ids += r != walk.residual(f, current);
      out.other_ids += eval.residuals().size() != walk.residuals().size();
      out.mismatches +=
          !residual_check::residual_agrees_on_every_next(spec.formulas, f, eval.residuals(), r, current, kVars);
    }
  }
  out.hits = eval.plan_hits();
  out.kid_walks = eval.plan_kid_walks();
  out.same_store = eval.residuals().size() == walk.residuals().size();
  return out;
}

PlanOutcome check_plans(bool mutation) {
  return plans_against_walk(5, [&](enumeration::PartialEvaluator& e) { e.set_plan_mutation(mutation); });
}

TEST(ResidualPlan, ResidualsAreTheWalksOwn) {
  const PlanOutcome o = check_plans(false);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_EQ(o.other_ids, 0u);
  EXPECT_TRUE(o.same_store);
  EXPECT_GT(o.hits, 100u);  // the plans answered
}

TEST(ResidualPlan, MutationIsCaught) { EXPECT_GT(check_plans(true).mismatches, 0u); }

// conjunct_residual(): a conjunct over more than eight current variables
// (moves()) is memoised by its values in a hash memo, given up for a
// conjunct after its first misses without a hit. The bundle's lists must
// be the ids an evaluator that keeps the memo gives, and the conjuncts on
// the bundle's values.
TEST(ResidualSupportMemo, MemoGivenUpGivesTheSameLists) {
  const Spec spec = memo_spec();
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  enumeration::PartialEvaluator eval(ctx), kept(ctx);
  kept.set_memo_give_up(false);
  std::size_t other_ids = 0, mismatches = 0;
  enumeration::BundleResiduals lists, kept_lists;
  // 300 distinct values, twice: the first pass only misses (eval gives
  // up), the second hits in `kept`'s memo.
  for (unsigned b = 0; b < 600; ++b) {
    const std::uint64_t key[1] = {(b % 300) * 389u % (1u << kVars) & ctx.key_mask[0]};
    eval.collect(key, lists);
    kept.collect(key, kept_lists);
    other_ids += lists.core != kept_lists.core || lists.dep != kept_lists.dep;
    bool same = true;
    for (std::uint64_t n = 0; n < (1u << kVars) && same; ++n) {
      const std::uint64_t next[1] = {n};
      same = residual_check::lists_are_conjuncts_on(ctx, eval.residuals(), lists, key, next);
    }
    mismatches += !same;
  }
  EXPECT_EQ(other_ids, 0u);
  EXPECT_EQ(mismatches, 0u);
}

// planned_residual(): a kid whose cache misses (an adder's sum at a level
// its table has not seen) is walked alone, in its place, and the plan goes
// on with the other kids' caches. The residuals must still be the walk's
// ids with the store grown the same (check_plans()), such kids must have
// been walked, and a walked kid taken as the unit must be caught.
PlanOutcome check_plan_walks(bool mutation) {
  return plans_against_walk(8, [&](enumeration::PartialEvaluator& e) { e.set_plan_walk_mutation(mutation); });
}

TEST(ResidualPlan, KidsMissingTheirCachesAreWalkedInPlace) {
  const PlanOutcome o = check_plan_walks(false);
  EXPECT_EQ(o.mismatches, 0u);
  EXPECT_EQ(o.other_ids, 0u);
  EXPECT_GT(o.hits, 100u);
  EXPECT_GT(o.kid_walks, 10u);
}

TEST(ResidualPlan, WalkedKidMutationIsCaught) { EXPECT_GT(check_plan_walks(true).mismatches, 0u); }

// make_plan(): a plan is made at its node's third walk, when a kid's split
// may still wait on its constant kid's table (the adders' !(y'_i ^ sum_i),
// their sums' tables settled at their second visit), so the kid goes into
// the plan as a table kid; once residual_rec() settles the split, the plan
// reads it where the table misses. The residuals must still be the walk's
// ids, with the store grown the same, such kids must have been turned, and
// a turned kid made the constant false must be caught.
TEST(ResidualPlan, TableKidsTurnToTheirSplits) {
  const Spec spec = memo_spec();
  BuildOptions options;
  const enumeration::EnumerationContext ctx(spec, options);
  for (bool mutation : {false, true}) {
    enumeration::PartialEvaluator eval(ctx), walk(ctx);
    walk.set_plans(false);
    eval.set_plan_upgrade_mutation(mutation);
    std::mt19937 rng(8);
    std::size_t mismatches = 0, other_ids = 0;
    for (int b = 0; b < 300; ++b) {
      const std::uint64_t current[1] = {rng() % (1u << kVars)};
      for (FormulaId f : spec.part(SpecPart::SysSafety)) {
        const FormulaId r = eval.residual(f, current);
        other_ids += r != walk.residual(f, current);
        mismatches +=
            !residual_check::residual_agrees_on_every_next(spec.formulas, f, eval.residuals(), r, current, kVars);
      }
    }
    EXPECT_GT(eval.plan_upgrades(), 0u);
    if (mutation) {
      EXPECT_GT(mismatches, 0u);
    } else {
      EXPECT_EQ(mismatches, 0u);
      EXPECT_EQ(other_ids, 0u);
      EXPECT_EQ(eval.residuals().size(), walk.residuals().size());
    }
  }
}

}  // namespace
}  // namespace gr1x
