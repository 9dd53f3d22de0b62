// PieceReuse: the previous build's pieces for the residuals of this one (see
// enumerate_piece_cache.hpp).
#include "enumerate_piece_cache.hpp"

#include <algorithm>
#include <bit>
#include <span>

#include "gr1x/resolve.hpp"

namespace gr1x::detail {
ResolveMutation g_mutation_value();  // resolve.cpp
}  // namespace gr1x::detail

namespace gr1x::enumeration {

namespace {
constexpr VarId kNoVar = ~VarId{0};

void set(Word* w, std::size_t i) { w[i / 64] |= Word{1} << (i % 64); }

// `from` (W_old words per set, `sets` of them) with slot s moved to to_new[s], into `out`.
void remap_sets(std::span<const Word> from, std::size_t old_words, std::size_t new_words,
                const std::vector<VarId>& to_new, std::pmr::vector<Word>& out) {
  const std::size_t sets = from.size() / old_words;
  out.assign(sets * new_words, 0);
  for (std::size_t k = 0; k < sets; ++k)
    for (std::size_t w = 0; w < old_words; ++w)
      for (Word bits = from[k * old_words + w]; bits; bits &= bits - 1) {
        const std::size_t slot = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
        set(out.data() + k * new_words, to_new[slot]);
      }
}
std::uint32_t remap_literal(std::uint32_t lit, const std::vector<VarId>& to_new) {
  return to_new[lit / 2] * 2 + (lit & 1u);
}
}  // namespace

PieceReuse::PieceReuse(const PieceCache& previous, const Spec& next, const FormulaStore& residuals)
    : prev_(previous), now_(residuals), words_(std::max<std::size_t>(1, (next.num_vars() + 63) / 64)) {
  // The variables both builds have, matched by name in order: a variable of
  // the previous build that is gone, or two that swapped, turn reuse off.
  to_old_.assign(next.num_vars(), kNoVar);
  to_new_.assign(prev_.variables.size(), kNoVar);
  std::size_t j = 0;
  for (VarId v = 0; v < next.num_vars(); ++v)
    if (j < prev_.variables.size() && next.var_name(v) == prev_.variables[j]) {
      to_old_[v] = static_cast<VarId>(j);
      to_new_[j] = v;
      ++j;
    }
  usable_ = j == prev_.variables.size();
}

// Bottom up, memoised per node: the previous store's node with the same
// operator, the translated children in the same order and the same variable.
// The translated children are stacked on kids_ (no vector per node).
FormulaId PieceReuse::translate(FormulaId f) {
  if (f <= FormulaStore::kTrue) return f;
  if (f >= memo_.size()) memo_.resize(now_.size() + 256, kUnknown);
  if (memo_[f] != kUnknown) return memo_[f];
  const FormulaNode n = now_.node(f);
  FormulaId out = kMiss;
  if (n.op == Op::Var) {
    if (to_old_[n.var] != kNoVar) out = prev_.residuals.find(Op::Var, {}, to_old_[n.var], n.primed);
  } else {
    const std::size_t base = kids_.size();
    bool all = true;
    for (std::size_t i = 0; all && i < n.arity; ++i) {
      const FormulaId k = translate(now_.children(f)[i]);
      all = k != kMiss;
      kids_.push_back(k);
    }
    if (all) out = prev_.residuals.find(n.op, std::span<const FormulaId>(kids_.data() + base, n.arity));
    kids_.resize(base);
  }
  if (out == FormulaStore::kNotFound) out = kMiss;
  memo_[f] = out;
  return out;
}

bool PieceReuse::find(FormulaId residual, detail::Pieces& out) {
  if (!usable_) return false;
  FormulaId old = translate(residual);
  if (old == kMiss && detail::g_mutation_value() == detail::ResolveMutation::StalePieces) old = residual;
  if (old == kMiss || old >= prev_.index.size() || prev_.index[old] < 0) return false;
  const auto entry = static_cast<std::size_t>(prev_.index[old]);
  if (!prev_.reusable[entry]) return false;
  const detail::Pieces& p = prev_.pieces[entry];
  const std::size_t W = prev_.words;
  out.unsatisfiable = p.unsatisfiable;
  remap_sets(p.unit_pos, W, words_, to_new_, out.unit_pos);
  remap_sets(p.unit_neg, W, words_, to_new_, out.unit_neg);
  out.binary.resize(p.binary.size());
  for (std::size_t i = 0; i < p.binary.size(); ++i)
    out.binary[i] = {remap_literal(p.binary[i].first, to_new_), remap_literal(p.binary[i].second, to_new_)};
  out.clauses.resize(p.clauses.size());
  for (std::size_t i = 0; i < p.clauses.size();) {  // [length, literals…]*
    const std::uint32_t length = out.clauses[i] = p.clauses[i];
    for (std::uint32_t k = 1; k <= length; ++k) out.clauses[i + k] = remap_literal(p.clauses[i + k], to_new_);
    i += 1 + length;
  }
  out.dnfs.resize(p.dnfs.size());
  for (std::size_t i = 0; i < p.dnfs.size(); ++i) remap_sets(p.dnfs[i], W, words_, to_new_, out.dnfs[i]);
  ++hits_;
  return true;
}

}  // namespace gr1x::enumeration
