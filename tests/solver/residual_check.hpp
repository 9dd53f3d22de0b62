// Shared law of the partial-evaluator tests: a bundle's ρs residual lists,
// conjoined, are its current-reading ρs conjuncts with the bundle's current
// values put in, as functions of the next values.
#pragma once

#include <cstdint>

#include "../../solver/src/enumerate_context.hpp"
#include "../../solver/src/enumerate_partial_eval.hpp"
#include "gr1x/spec.hpp"

namespace gr1x::residual_check {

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

}  // namespace gr1x::residual_check
