// Shared law of the partial-evaluator tests: a bundle's ρs residual lists,
// conjoined, are its current-reading ρs conjuncts with the bundle's current
// values put in, as functions of the next values.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "../../solver/src/enumerate_context.hpp"
#include "../../solver/src/enumerate_partial_eval.hpp"
#include "gr1x/spec.hpp"

namespace gr1x::residual_check {

// Inputs x0..x(inputs-1), then outputs y0.. up to `vars` variables in all.
inline void add_variables(Spec& spec, VarId inputs, VarId vars) {
  for (VarId v = 0; v < inputs; ++v) spec.add_input("x" + std::to_string(v));
  for (VarId v = inputs; v < vars; ++v) spec.add_output("y" + std::to_string(v - inputs));
}

// A random And/Or/Xor tree over literals of the first `vars` variables,
// current or next.
inline FormulaId random_formula(FormulaStore& s, std::mt19937& rng, int depth, VarId vars) {
  if (depth == 0 || rng() % 5 == 0) {
    const FormulaId v = s.var(VarId(rng() % vars), rng() % 2);
    return rng() % 2 ? v : s.negate(v);
  }
  const FormulaId a = random_formula(s, rng, depth - 1, vars), b = random_formula(s, rng, depth - 1, vars);
  switch (rng() % 3) {
    case 0: return s.conj(a, b);
    case 1: return s.disj(a, b);
    default: return s.exclusive_or(a, b);
  }
}

// On the one-word next valuation `next`, for the bundle whose current
// values are `key` (one word).
inline bool lists_are_conjuncts_on(const enumeration::EnumerationContext& ctx,
                                   const FormulaStore& residuals,
                                   const enumeration::BundleResiduals& lists,
                                   const std::uint64_t (&key)[1], const std::uint64_t (&next)[1]) {
  bool expected = true, got = true;
  for (const enumeration::Conjunct& c : ctx.sys_conjuncts)
    if (!c.current.empty()) expected = expected && evaluate(ctx.store, c.formula, key, next);
  for (const auto* list : {&lists.core, &lists.dep})
    for (FormulaId r : *list) got = got && evaluate(residuals, r, next, next);
  return expected == got;
}

// A residual of `f` under the one-word current values `current` agrees
// with `f` on every next valuation of the first `vars` variables.
inline bool residual_agrees_on_every_next(const FormulaStore& formulas, FormulaId f,
                                          const FormulaStore& residuals, FormulaId r,
                                          const std::uint64_t (&current)[1], VarId vars) {
  for (std::uint64_t n = 0; n < (std::uint64_t{1} << vars); ++n) {
    const std::uint64_t next[1] = {n};
    if (evaluate(formulas, f, current, next) != evaluate(residuals, r, next, next)) return false;
  }
  return true;
}

}  // namespace gr1x::residual_check
