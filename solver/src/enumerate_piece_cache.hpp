// The compiled move-search pieces of one build, kept for the next build of a
// spec that differs from it only a little (the executor's resynthesis after
// a new letter: the same mission text, one more sensor; issue 12).
//
// A build compiles each residual of ρe, ρs and θ into Pieces (move_search.hpp):
// CNF conversion, cube masks. Between two resyntheses the region map's
// conjuncts are the same formulas, but the variables are renumbered (inputs
// come first: a new sensor shifts every output by one), and the residual
// store is a fresh one. PieceReuse finds, for a residual of the new build,
// the residual of the previous build with the same structure — the same
// operators, the same children in the same order, and variables that are
// the same by name — and gives the previous pieces with their slots renamed.
//
// Why that is the compile's own result: PieceCompiler::pieces() is a function
// of the residual's structure (ordered children, as the store keeps them)
// and of the order of the slots it mentions; the variable map is required to
// keep the order of the variables both builds have, so literal codes keep
// their order and clauses stay sorted. Pieces whose compile added nodes to
// the store (the new build would add them too, and later ids depend on
// them) or needed a general program are not offered; nor is anything when
// a variable of the previous build is gone or the order changed. The
// previous build's store is kept with the pieces, so matching is exact:
// anything else is a miss, and a miss compiles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gr1x/game.hpp"
#include "move_search.hpp"

namespace gr1x::enumeration {

using detail::Word;

struct PieceCache {
  std::vector<std::string> variables;  // the build's variable names, by id (inputs, then outputs)
  std::size_t words = 1;               // the build's slot words
  FormulaStore residuals;              // the build's residual store
  std::vector<std::int32_t> index;     // residual id → entry, -1: none
  std::vector<detail::Pieces> pieces;
  std::vector<bool> reusable;          // per entry (PieceCompiler::take_pieces)
};

class PieceReuse final : public detail::PieceSource {
 public:
  // For a build of `next` whose residuals live in `residuals`.
  PieceReuse(const PieceCache& previous, const Spec& next, const FormulaStore& residuals);
  bool find(FormulaId residual, detail::Pieces& out) override;
  bool usable() const { return usable_; }
  std::size_t hits() const { return hits_; }

 private:
  static constexpr FormulaId kMiss = FormulaId(-1);
  static constexpr FormulaId kUnknown = FormulaId(-2);
  FormulaId translate(FormulaId f);  // new residual → the previous build's, or kMiss

  const PieceCache& prev_;
  const FormulaStore& now_;
  std::size_t words_;
  bool usable_ = false;
  std::vector<VarId> to_old_;  // new variable → previous id, kNoVar when it is new
  std::vector<VarId> to_new_;  // previous variable → new id
  std::vector<FormulaId> memo_;
  std::vector<FormulaId> kids_;
  std::size_t hits_ = 0;
};

}  // namespace gr1x::enumeration
