// Seeded random GR(1) specifications for differential tests.
#pragma once

#include <cstdint>

#include "gr1x/spec.hpp"

namespace gr1x::test {

struct RandomSpecOptions {
  std::size_t max_vars = 8;    // inputs + outputs, at least 2
  std::size_t max_inputs = 4;
};

// A random spec drawn from `seed` (same seed, same spec): 0..4 inputs and at
// least one output; θe over x, θs over x, y; ρe over x, y, x' (never y');
// ρs over all four; 0..2 env and 0..3 sys liveness lines, some over primed
// variables, some mixing current and next. Safety and init parts are
// conjunctions of short clauses, dense enough that both verdicts are common;
// now and then a part is unsatisfiable, so that env and sys deadlocks occur.
Spec random_spec(std::uint64_t seed, const RandomSpecOptions& options = {});

}  // namespace gr1x::test
