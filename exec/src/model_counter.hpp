// The verifier's model counter (verify.cpp): how many assignments of a few
// variables satisfy a formula, the others fixed.
#pragma once

#include <cstdint>
#include <vector>

#include "gr1x/spec.hpp"

namespace gr1x::detail {

// Counts by splitting on the variables one at a time with a three-valued
// evaluation (false, true, not yet known): a subtree whose value is known
// is counted without enumerating it. Counting the legal answers of a node
// by enumerating all 2^k next outputs made a 4,097-node counter-strategy
// over a 12-bit counter take tens of seconds; splitting meets a wrong bit
// at once. Still at most 2^(k+1) evaluations. Independent of the solver:
// it reads the formula DAG only.
class ModelCounter {
 public:
  // `store` must not grow afterwards (the memo is sized by it).
  explicit ModelCounter(const FormulaStore& store);

  // Assignments of `vars` (primed copies when `primed`, else current
  // values) that satisfy f, with every other variable read from cur and
  // next; stops early once `enough` are found. The words of `vars` are
  // overwritten: after an early stop they hold the model found last (the
  // first one for enough = 1).
  std::uint64_t count(FormulaId f, std::vector<std::uint64_t>& cur, std::vector<std::uint64_t>& next,
                      const std::vector<VarId>& vars, bool primed, std::uint64_t enough = ~0ull);
  // Formula evaluations made by the last count().
  std::uint64_t evaluations() const { return evaluations_; }

 private:
  static constexpr std::uint8_t kFalse = 0, kTrue = 1, kUnknown = 2;

  std::uint64_t split(std::size_t k);
  std::uint8_t evaluate3();
  std::uint8_t rec(FormulaId f);

  const FormulaStore& store_;
  std::vector<std::uint32_t> stamp_;  // per node: the evaluation its value_ is from
  std::vector<std::uint8_t> value_;
  std::uint32_t epoch_ = 0;
  FormulaId f_ = 0;
  std::vector<std::uint64_t>* cur_ = nullptr;
  std::vector<std::uint64_t>* next_ = nullptr;
  const std::vector<VarId>* vars_ = nullptr;
  bool primed_ = false;
  std::uint64_t enough_ = ~0ull;
  std::vector<std::uint64_t> unknown_;  // the variables of vars_ not yet split on
  std::uint64_t evaluations_ = 0;
};

}  // namespace gr1x::detail
