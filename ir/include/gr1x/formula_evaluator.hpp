// gr1x — evaluate() (spec.hpp) for many calls: FormulaEvaluator (any
// formulas, a memo kept between calls) and CompiledFormula (one formula
// compiled once, then evaluated in a few word operations).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "gr1x/spec.hpp"

namespace gr1x {

// The evaluation evaluate() does (evaluate() runs one of these), for callers
// that evaluate often (the executor's steps on a reduced game): the memo is
// kept between calls and invalidated by a stamp, so a call costs the
// formula's size, not the store's, and does not allocate once warmed up.
// One thread at a time.
class FormulaEvaluator {
 public:
  bool operator()(const FormulaStore& store, FormulaId f, Valuation current, Valuation next) {
    start();
    return value(store, f, current, next);
  }
  // Several formulas on one (current, next) pair: start(), then value() for
  // each, with the same two valuations (unchanged in between): shared
  // subformulas are evaluated once.
  void start();
  bool value(const FormulaStore& store, FormulaId f, Valuation current, Valuation next);

 private:
  std::vector<std::uint32_t> stamp_;
  std::vector<std::int8_t> memo_;
  std::vector<std::pair<FormulaId, bool>> stack_;
  std::uint32_t now_ = 0;
};

// One formula compiled for repeated evaluation on packed valuations of
// `words` words (the executor's goals: evaluated on every lifted move). When
// its disjunctive normal form has at most `max_cubes` cubes (a goal is
// usually a clause, `!l' | r'`, or a few cubes of region bits) it is kept
// as bit masks: the single literals as one clause (any bit of four masks per
// word: current true, current false, next true, next false), the longer
// cubes as four masks per word each (all bits); an evaluation is a few word
// operations per cube, no memo, no branch per node. Otherwise (the DNF is
// larger, e.g. a long xor) a flat straight-line program over the formula's
// DAG in post-order, one register per node. Either way the value is
// evaluate(store, f, current, next)'s (tests/ir/compiled_formula_test.cpp).
// Valuations passed must have at least `words` words. operator() keeps the
// program's registers between calls: one thread at a time per object.
class CompiledFormula {
 public:
  static constexpr std::size_t kDefaultMaxCubes = 64;
  CompiledFormula() = default;  // the constant false
  CompiledFormula(const FormulaStore& store, FormulaId f, std::size_t words,
                  std::size_t max_cubes = kDefaultMaxCubes);
  bool operator()(Valuation current, Valuation next) const {
    return dnf_ ? dnf_value(current, next) : program_value(current, next);
  }
  bool is_dnf() const { return dnf_; }
  std::size_t cubes() const { return cube_count_; }  // of more than one literal (DNF form)

 private:
  bool dnf_value(Valuation current, Valuation next) const {
    if (always_true_) return true;
    for (std::size_t w = 0; w < words_; ++w) {
      const std::uint64_t* m = &clause_[4 * w];
      if ((current[w] & m[0]) | (~current[w] & m[1]) | (next[w] & m[2]) | (~next[w] & m[3])) return true;
    }
    for (std::size_t c = 0; c < cubes_.size(); c += 4 * words_) {
      bool all = true;
      for (std::size_t w = 0; w < words_ && all; ++w) {
        const std::uint64_t* m = &cubes_[c + 4 * w];
        all = (current[w] & m[0]) == m[0] && (current[w] & m[1]) == 0 && (next[w] & m[2]) == m[2] &&
              (next[w] & m[3]) == 0;
      }
      if (all) return true;
    }
    return false;
  }
  bool program_value(Valuation current, Valuation next) const;

  std::size_t words_ = 0;
  bool dnf_ = true;
  bool always_true_ = false;
  std::size_t cube_count_ = 0;
  std::vector<std::uint64_t> clause_;  // 4 masks per word: cur true, cur false, next true, next false
  std::vector<std::uint64_t> cubes_;   // per cube, the same 4 masks per word
  // The program: instruction i sets register i; And/Or/Xor/Not read the
  // registers args_[first, first + arity); Var reads bit `var` of current
  // or next (primed); True/False are constants.
  struct Instruction {
    Op op;
    bool primed;
    std::uint32_t var, first, arity;
  };
  std::vector<Instruction> program_;
  std::vector<std::uint32_t> args_;
  mutable std::vector<std::uint8_t> registers_;
};

}  // namespace gr1x
