// Model counting by splitting with three-valued evaluation (model_counter.hpp).
#include "model_counter.hpp"

#include <algorithm>

namespace gr1x::detail {

ModelCounter::ModelCounter(const FormulaStore& store) : store_(store), stamp_(store.size(), 0), value_(store.size()) {}

std::uint64_t ModelCounter::count(FormulaId f, std::vector<std::uint64_t>& cur, std::vector<std::uint64_t>& next,
                                  const std::vector<VarId>& vars, bool primed, std::uint64_t enough) {
  f_ = f;
  cur_ = &cur;
  next_ = &next;
  vars_ = &vars;
  primed_ = primed;
  enough_ = enough;
  unknown_.assign(std::max(cur.size(), next.size()), 0);
  for (VarId v : vars) unknown_[v / 64] |= std::uint64_t{1} << (v % 64);
  evaluations_ = 0;
  return split(0);
}

std::uint64_t ModelCounter::split(std::size_t k) {
  const std::uint8_t v = evaluate3();
  if (v == kFalse) return 0;
  if (v == kTrue) return std::uint64_t{1} << (vars_->size() - k);
  const VarId var = (*vars_)[k];  // some variable is still unknown, so k < vars_.size()
  std::vector<std::uint64_t>& words = primed_ ? *next_ : *cur_;
  const std::uint64_t bit = std::uint64_t{1} << (var % 64);
  unknown_[var / 64] &= ~bit;
  words[var / 64] &= ~bit;
  std::uint64_t n = split(k + 1);
  if (n < enough_) {
    words[var / 64] |= bit;
    n += split(k + 1);
    if (n < enough_) words[var / 64] &= ~bit;
  }
  if (n < enough_) unknown_[var / 64] |= bit;
  return n;
}

std::uint8_t ModelCounter::evaluate3() {
  ++evaluations_;
  if (++epoch_ == 0) {  // wrapped: forget every stamp
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  return rec(f_);
}

std::uint8_t ModelCounter::rec(FormulaId f) {
  if (stamp_[f] == epoch_) return value_[f];
  const FormulaNode& n = store_.node(f);
  std::uint8_t v = kUnknown;
  switch (n.op) {
    case Op::False: v = kFalse; break;
    case Op::True: v = kTrue; break;
    case Op::Var: {
      const bool unknown = n.primed == primed_ && ((unknown_[n.var / 64] >> (n.var % 64)) & 1u);
      v = unknown ? kUnknown : value_of(n.primed ? Valuation(*next_) : Valuation(*cur_), n.var) ? kTrue : kFalse;
      break;
    }
    case Op::Not: {
      const std::uint8_t c = rec(store_.children(f)[0]);
      v = c == kUnknown ? kUnknown : c == kTrue ? kFalse : kTrue;
      break;
    }
    case Op::And:
    case Op::Or: {
      // One absorbing child decides; otherwise any unknown child leaves it unknown.
      const std::uint8_t absorbing = n.op == Op::And ? kFalse : kTrue;
      bool unknown = false;
      v = n.op == Op::And ? kTrue : kFalse;
      for (FormulaId c : store_.children(f)) {
        const std::uint8_t x = rec(c);
        if (x == absorbing) {
          v = absorbing;
          unknown = false;
          break;
        }
        unknown |= x == kUnknown;
      }
      if (unknown) v = kUnknown;
      break;
    }
    case Op::Xor: {
      std::uint8_t parity = kFalse;
      for (FormulaId c : store_.children(f)) {
        const std::uint8_t x = rec(c);
        if (x == kUnknown) {
          parity = kUnknown;
          break;
        }
        parity ^= x;
      }
      v = parity;
      break;
    }
  }
  stamp_[f] = epoch_;
  value_[f] = v;
  return v;
}

}  // namespace gr1x::detail
