#include "move_search.hpp"

#include <algorithm>
#include <bit>
#if defined(__SSE4_1__) || defined(__BMI2__)
#include <immintrin.h>
#endif

#include "gr1x/error.hpp"

namespace gr1x::detail {

namespace {

inline bool bit(const Word* w, std::uint32_t i) { return (w[i / 64] >> (i % 64)) & 1u; }
inline void set_bit(Word* w, std::uint32_t i) { w[i / 64] |= Word{1} << (i % 64); }

void mark_slots(const Pieces& p, Word* out);

// Whether a (first, second) word pair meets (a, b): (first & a) | (second &
// b) nonzero. The one-word passes over clause masks and cubes are mostly
// this test (9 in 10 clauses are satisfied); with SSE4.1 it is one PTEST
// of the pair as it lies in memory.
class PairTest {
 public:
#if defined(__SSE4_1__)
  PairTest(Word a, Word b) : ab_(_mm_set_epi64x(static_cast<long long>(b), static_cast<long long>(a))) {}
  bool meets(const Word* pair) const {
    return !_mm_testz_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(pair)), ab_);
  }

 private:
  __m128i ab_;
#else
  PairTest(Word a, Word b) : a_(a), b_(b) {}
  bool meets(const Word* pair) const { return ((pair[0] & a_) | (pair[1] & b_)) != 0; }

 private:
  Word a_, b_;
#endif
};

// Clauses [length, literals…]* of one-word valuations as (positive,
// negative) slot masks, appended to `out`; whether each one's literals
// increase (taken as true without `check`).
bool append_clause_masks(std::span<const std::uint32_t> clauses, std::vector<std::pair<Word, Word>>& out, bool check) {
  if (!check) {
    for (std::size_t i = 0; i < clauses.size(); i += 1 + clauses[i]) {
      Word pos = 0, neg = 0;
      for (std::uint32_t j = 1; j <= clauses[i]; ++j) ((clauses[i + j] & 1u) ? neg : pos) |= Word{1} << (clauses[i + j] / 2);
      out.emplace_back(pos, neg);
    }
    return true;
  }
  bool ordered = true;
  for (std::size_t i = 0; i < clauses.size(); i += 1 + clauses[i]) {
    Word pos = 0, neg = 0;
    std::uint32_t after_previous = 0;  // the previous literal's slot + 1
    const std::uint32_t* lits = clauses.data() + i + 1;
    for (std::uint32_t j = 0; j < clauses[i]; ++j) {
      const std::uint32_t slot = lits[j] / 2;
      ((lits[j] & 1u) ? neg : pos) |= Word{1} << slot;
      ordered &= slot + 1 > after_previous;
      after_previous = slot + 1;
    }
    out.emplace_back(pos, neg);
  }
  return ordered;
}

// The (positive, negative) slot masks of a clause of one-word valuations.
std::pair<Word, Word> clause_mask(std::span<const std::uint32_t> lits) {
  Word masks[2] = {0, 0};
  for (std::uint32_t lit : lits) masks[lit & 1u] |= Word{1} << (lit / 2);
  return {masks[0], masks[1]};
}

// p's clause masks (see Pieces::clause_masks).
void make_clause_masks(const Pieces& p) {
  p.clause_masks.clear();
  p.clause_masks.reserve(p.binary.size() + p.clauses.size() / 3);
  bool ordered = true;
  for (auto [a, b] : p.binary) {
    Word pos = 0, neg = 0;
    ((a & 1u) ? neg : pos) |= Word{1} << (a / 2);
    ((b & 1u) ? neg : pos) |= Word{1} << (b / 2);
    p.clause_masks.emplace_back(pos, neg);
    ordered = ordered && a / 2 < b / 2;
  }
  p.masks_ordered = append_clause_masks(p.clauses, p.clause_masks, !p.normalised) && ordered;
  p.has_masks = true;
}

// p's binary and then longer clauses' masks appended to `out`, as
// make_clause_masks() makes them; whether their literals increase.
bool append_piece_masks(const Pieces& p, std::vector<std::pair<Word, Word>>& out) {
  bool ordered = true;
  for (auto [a, b] : p.binary) {
    Word pos = 0, neg = 0;
    ((a & 1u) ? neg : pos) |= Word{1} << (a / 2);
    ((b & 1u) ? neg : pos) |= Word{1} << (b / 2);
    out.emplace_back(pos, neg);
    ordered = ordered && (p.normalised || a / 2 < b / 2);
  }
  return append_clause_masks(p.clauses, out, !p.normalised) && ordered;
}

// Truth tables are used for residuals without a small CNF up to this support.
constexpr std::size_t kTruthTableSlots = 6;
// Distribution (Or over And) is abandoned past this many clauses: `a -> (¬b ∧ ¬c …)`
// over a one-hot group of a few thousand members must still become binary clauses.
constexpr std::size_t kCnfClauseLimit = 4096;

}  // namespace

// ---------------------------------------------------------------- Program

Program compile_program(const FormulaStore& store, FormulaId root) {
  // Each node's instruction, stamped per call: a residual's program is
  // compiled for every bundle that makes a new one, and a hash map per call
  // was most of that.
  thread_local std::vector<std::uint32_t> stamp, at;
  thread_local std::uint32_t epoch = 0;
  thread_local std::vector<std::pair<FormulaId, bool>> stack;
  if (++epoch == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    epoch = 1;
  }
  if (stamp.size() < store.size()) {
    stamp.resize(store.size() + 2048, 0);
    at.resize(stamp.size());
  }
  auto done = [&](FormulaId f) { return stamp[f] == epoch; };
  Program p;
  stack.assign({{root, false}});
  while (!stack.empty()) {
    auto [f, expanded] = stack.back();
    if (done(f)) { stack.pop_back(); continue; }
    const auto& n = store.node(f);
    auto kids = store.children(f);
    if (!expanded && !kids.empty()) {
      stack.back().second = true;
      for (FormulaId k : kids) if (!done(k)) stack.push_back({k, false});
      continue;
    }
    stack.pop_back();
    Program::Instr ins{n.op, 0, static_cast<std::uint32_t>(kids.size())};
    if (n.op == Op::Var) ins.arg = n.var;
    if (!kids.empty()) {
      ins.arg = static_cast<std::uint32_t>(p.kids.size());
      for (FormulaId k : kids) p.kids.push_back(at[k]);
    }
    stamp[f] = epoch;
    at[f] = static_cast<std::uint32_t>(p.code.size());
    p.code.push_back(ins);
  }
  return p;
}

bool Program::evaluate(const Word* slots) const {
  thread_local std::vector<std::uint8_t> v;
  v.resize(code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instr& in = code[i];
    const std::uint32_t* k = kids.data() + (in.arity ? in.arg : 0);
    std::uint8_t r = 0;
    switch (in.op) {
      case Op::False: r = 0; break;
      case Op::True: r = 1; break;
      case Op::Var: r = bit(slots, in.arg); break;
      case Op::Not: r = !v[k[0]]; break;
      case Op::And: r = 1; for (std::uint32_t j = 0; j < in.arity && r; ++j) r = v[k[j]]; break;
      case Op::Or: r = 0; for (std::uint32_t j = 0; j < in.arity && !r; ++j) r = v[k[j]]; break;
      case Op::Xor: r = 0; for (std::uint32_t j = 0; j < in.arity; ++j) r ^= v[k[j]]; break;
    }
    v[i] = r;
  }
  return v.back() != 0;
}

Word Program::evaluate_lanes(const Word* slots, std::size_t count, std::size_t words) const {
  thread_local std::vector<Word> v;
  v.resize(code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instr& in = code[i];
    const std::uint32_t* k = kids.data() + (in.arity ? in.arg : 0);
    Word r = 0;
    switch (in.op) {
      case Op::False: r = 0; break;
      case Op::True: r = ~Word{0}; break;
      case Op::Var: {
        const Word* at = slots + in.arg / 64;
        const unsigned shift = in.arg % 64;
        for (std::size_t j = 0; j < count; ++j) r |= ((at[j * words] >> shift) & 1u) << j;
        break;
      }
      case Op::Not: r = ~v[k[0]]; break;
      case Op::And: r = ~Word{0}; for (std::uint32_t j = 0; j < in.arity; ++j) r &= v[k[j]]; break;
      case Op::Or: r = 0; for (std::uint32_t j = 0; j < in.arity; ++j) r |= v[k[j]]; break;
      case Op::Xor: r = 0; for (std::uint32_t j = 0; j < in.arity; ++j) r ^= v[k[j]]; break;
    }
    v[i] = r;
  }
  return count == 64 ? v.back() : v.back() & ((Word{1} << count) - 1);
}

std::uint8_t Program::evaluate3(const Word* assigned, const Word* value) const {
  if (memo3.empty()) {
    // A program compiled for one bundle (a region rule of the 1,000-region
    // mailbot) is evaluated a few times: it pays neither support nor table.
    if (calls3 < kMemoAfterCalls) {
      ++calls3;
      return evaluate3_uncached(assigned, value);
    }
    if (calls3 == kMemoAfterCalls) {
      ++calls3;
      for (const Instr& in : code)
        if (in.op == Op::Var) support.push_back(in.arg);
      std::sort(support.begin(), support.end());
      support.erase(std::unique(support.begin(), support.end()), support.end());
    }
    if (support.size() > kMemoSlots) return evaluate3_uncached(assigned, value);
    memo3.assign(((std::size_t{1} << (2 * support.size())) + 3) / 4, 0xFF);
    support_word = support.front() / 64;
    support_bits = 0;
    if (support.back() / 64 == support_word)
      for (std::uint32_t s : support) support_bits |= Word{1} << (s % 64);
  }
  std::size_t key = 0;
#if defined(__BMI2__)
  // The support in one word: the key's halves are the support's bits of
  // value and assigned, gathered in slot order (support increases), one
  // PEXT each (water_reservoir's level checks: 2,000 calls, a loop of 77
  // instructions each).
  if (support_bits) {
    const Word a = assigned[support_word], v = value[support_word] & a;
    const Word lo = key_mutation ? a : v, hi = key_mutation ? v : a;
    key = static_cast<std::size_t>(_pext_u64(lo, support_bits) | _pext_u64(hi, support_bits) << support.size());
  } else
#endif
  {
    for (std::size_t i = 0; i < support.size(); ++i) {
      const std::uint32_t s = support[i];
      if (bit(assigned, s)) key |= (std::size_t{bit(value, s)} | std::size_t{1} << support.size()) << i;
    }
  }
  std::uint8_t& cell = memo3[key / 4];
  const unsigned shift = 2 * (key % 4);
  const std::uint8_t known = (cell >> shift) & 3u;
  if (known != 3) return known;
  if (support.size() < 3) {
    const std::uint8_t r = evaluate3_uncached(assigned, value);
    cell = static_cast<std::uint8_t>((cell & ~(3u << shift)) | unsigned{r} << shift);
    return r;
  }
  fill_block(key / 64);
  return (cell >> shift) & 3u;
}

// Keys block·64 … block·64 + 63 of the table, one bit lane each, each value
// as the lanes where it may be true and those where it may be false
// (Kleene's And is the And of the first and the Or of the second, and so
// on): a block costs about what one evaluation does, and a search's
// successive keys mostly differ in which slots are assigned, not in their
// values, so they share blocks (water_reservoir's level checks: 690 misses
// in 23 programs).
void Program::fill_block(std::size_t block) const {
  static constexpr Word kLane[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                    0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
  // The lanes where key bit b is set.
  auto lanes = [&](std::size_t b) -> Word { return b < 6 ? kLane[b] : ((block >> (b - 6)) & 1u) ? ~Word{0} : 0; };
  if (support_index.empty()) {
    support_index.resize(code.size());
    for (std::size_t i = 0; i < code.size(); ++i)
      if (code[i].op == Op::Var)
        support_index[i] = static_cast<std::uint32_t>(std::lower_bound(support.begin(), support.end(), code[i].arg) - support.begin());
  }
  thread_local std::vector<std::pair<Word, Word>> v;  // (may be true, may be false) per instruction
  v.resize(code.size());
  const std::size_t n = support.size();
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instr& in = code[i];
    const std::uint32_t* k = kids.data() + (in.arity ? in.arg : 0);
    Word t = 0, f = 0;
    switch (in.op) {
      case Op::False: f = ~Word{0}; break;
      case Op::True: t = ~Word{0}; break;
      case Op::Var: {
        // Unassigned: either value; assigned: its value.
        const Word a = lanes(n + support_index[i]), x = lanes(support_index[i]);
        t = ~a | x;
        f = ~a | ~x;
        break;
      }
      case Op::Not: t = v[k[0]].second; f = v[k[0]].first; break;
      case Op::And:
        t = ~Word{0};
        for (std::uint32_t j = 0; j < in.arity; ++j) t &= v[k[j]].first, f |= v[k[j]].second;
        break;
      case Op::Or:
        f = ~Word{0};
        for (std::uint32_t j = 0; j < in.arity; ++j) t |= v[k[j]].first, f &= v[k[j]].second;
        break;
      case Op::Xor:
        f = ~Word{0};
        for (std::uint32_t j = 0; j < in.arity; ++j) {
          const auto [tb, fb] = v[k[j]];
          const Word nt = (t & fb) | (f & tb);
          f = (t & tb) | (f & fb);
          t = nt;
        }
        break;
    }
    v[i] = {t, f};
  }
  // Per lane 1 (true), 0 (false) or 2 (unknown), four lanes a byte.
  const auto [t, f] = v.back();
  const Word is_true = t & ~f, unknown = t & f;
  auto spread = [](Word x) {  // bit i of the low half to bit 2i
    x &= 0xFFFFFFFFull;
    x = (x | x << 16) & 0x0000FFFF0000FFFFull;
    x = (x | x << 8) & 0x00FF00FF00FF00FFull;
    x = (x | x << 4) & 0x0F0F0F0F0F0F0F0Full;
    x = (x | x << 2) & 0x3333333333333333ull;
    return (x | x << 1) & 0x5555555555555555ull;
  };
  std::uint8_t* out = memo3.data() + block * 16;
  for (unsigned half = 0; half < 2; ++half) {
    const Word cells = spread(is_true >> (32 * half)) | spread(unknown >> (32 * half)) << 1;
    for (unsigned b = 0; b < 8; ++b) out[half * 8 + b] = static_cast<std::uint8_t>(cells >> (8 * b));
  }
}

std::uint8_t Program::evaluate3_uncached(const Word* assigned, const Word* value) const {
  thread_local std::vector<std::uint8_t> v;
  v.resize(code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instr& in = code[i];
    const std::uint32_t* k = kids.data() + (in.arity ? in.arg : 0);
    std::uint8_t r = 0;
    switch (in.op) {
      case Op::False: r = 0; break;
      case Op::True: r = 1; break;
      case Op::Var: r = bit(assigned, in.arg) ? bit(value, in.arg) : 2; break;
      case Op::Not: r = v[k[0]] == 2 ? 2 : !v[k[0]]; break;
      case Op::And:
        r = 1;
        for (std::uint32_t j = 0; j < in.arity; ++j) {
          if (v[k[j]] == 0) { r = 0; break; }
          if (v[k[j]] == 2) r = 2;
        }
        break;
      case Op::Or:
        r = 0;
        for (std::uint32_t j = 0; j < in.arity; ++j) {
          if (v[k[j]] == 1) { r = 1; break; }
          if (v[k[j]] == 2) r = 2;
        }
        break;
      case Op::Xor:
        r = 0;
        for (std::uint32_t j = 0; j < in.arity; ++j) {
          if (v[k[j]] == 2) { r = 2; break; }
          r ^= v[k[j]];
        }
        break;
    }
    v[i] = r;
  }
  return v.back();
}

// ---------------------------------------------------------- PieceCompiler

PieceCompiler::PieceCompiler(FormulaStore& store, std::size_t num_slots)
    : store_(store), words_(std::max<std::size_t>(1, (num_slots + 63) / 64)) {}

void Cnf::cross(const Cnf& a, const Cnf& b, Cnf& out) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const auto x = a.clause(i);
      const auto y = b.clause(j);
      out.lits.insert(out.lits.end(), x.begin(), x.end());
      out.lits.insert(out.lits.end(), y.begin(), y.end());
      out.end_clause();
    }
}

std::size_t PieceCompiler::cnf_size(FormulaId f, bool negated, std::size_t limit) const {
  if (++cnf_size_epoch_ == 0) {
    std::fill(cnf_size_stamp_.begin(), cnf_size_stamp_.end(), 0);
    cnf_size_epoch_ = 1;
  }
  if (cnf_size_stamp_.size() < 2 * store_.size()) {
    cnf_size_stamp_.resize(2 * store_.size() + 2048, 0);
    cnf_size_value_.resize(cnf_size_stamp_.size());
  }
  return cnf_size_rec(f, negated, limit);
}

// Memoised per (node, polarity) within one cnf_size() call: residuals are
// DAGs (slugsin's `$` shares subformulas), which the plain recursion walks
// once per path: water_reservoir's adders made it a third of the build.
std::size_t PieceCompiler::cnf_size_rec(FormulaId f, bool negated, std::size_t limit) const {
  const std::size_t at = std::size_t(f) * 2 + (negated ? 1 : 0);
  if (cnf_size_stamp_[at] == cnf_size_epoch_) return cnf_size_value_[at];
  const std::size_t c = cnf_size_node(f, negated, limit);
  cnf_size_stamp_[at] = cnf_size_epoch_;
  cnf_size_value_[at] = c;
  return c;
}

std::size_t PieceCompiler::cnf_size_node(FormulaId f, bool negated, std::size_t limit) const {
  const FormulaNode& n = store_.node(f);
  const auto kids = store_.children(f);
  const std::size_t over = limit + 1;
  auto mul = [&](std::size_t a, std::size_t b) { return (a != 0 && b > over / a) ? over : std::min(over, a * b); };
  switch (n.op) {
    case Op::True:
    case Op::False:
      return (n.op == Op::False) != negated ? 1 : 0;
    case Op::Var:
      return 1;
    case Op::Not:
      return cnf_size_rec(kids[0], !negated, limit);
    case Op::Xor: {
      if (kids.size() > 3) return over;
      // As to_cnf: a ⊕ b with b = kids[1] ⊕ kids[2] for three children.
      auto size_b = [&](bool nb) {
        if (kids.size() == 2) return cnf_size_rec(kids[1], nb, limit);
        std::size_t c = 0;
        for (bool n1 : {false, true}) c += mul(cnf_size_rec(kids[1], n1, limit), cnf_size_rec(kids[2], n1 != nb, limit));
        return std::min(over, c);
      };
      std::size_t c = 0;
      for (bool na : {false, true}) c += mul(cnf_size_rec(kids[0], na, limit), size_b(na != negated));
      return std::min(over, c);
    }
    case Op::And:
    case Op::Or:
      break;
  }
  if ((n.op == Op::And) != negated) {
    std::size_t c = 0;
    for (FormulaId k : kids) {
      c += cnf_size_rec(k, negated, limit);
      if (c > limit) return over;
    }
    return c;
  }
  // Stops where to_cnf would: at the first prefix product past the limit.
  std::size_t c = 1;
  for (FormulaId k : kids) {
    c = mul(c, cnf_size_rec(k, negated, limit));
    if (c == 0 || c == over) return c;
  }
  return c;
}

// to_cnf()'s clause sets of one call, taken from the compiler's pool for
// the call's duration: a set per call and level was a malloc and free for
// each (example_outermost's 155 conjunct CNFs made 470 sets).
PieceCompiler::ScratchCnfs::ScratchCnfs(PieceCompiler& c, std::size_t count) : compiler_(c), first_(c.cnf_pool_used_) {
  c.cnf_pool_used_ += count;
  while (c.cnf_pool_.size() < c.cnf_pool_used_) c.cnf_pool_.emplace_back();
}

bool PieceCompiler::to_cnf(FormulaId f, bool negated, Cnf& out, std::size_t limit) {
  // Copied, and children re-read by position: the Xor case adds nodes, which
  // may move the store's arrays.
  const FormulaNode n = store_.node(f);
  const std::size_t arity = store_.children(f).size();
  auto kid = [&](std::size_t i) { return store_.children(f)[i]; };
  const bool conjunctive = (n.op == Op::And) != negated;
  switch (n.op) {
    case Op::True:
    case Op::False:
      if ((n.op == Op::False) != negated) out.end_clause();  // the empty clause
      return true;
    case Op::Var:
      out.lits.push_back(n.var * 2 + (negated ? 1u : 0u));
      out.end_clause();
      return true;
    case Op::Not:
      return to_cnf(kid(0), !negated, out, limit);
    case Op::Xor: {
      // a ⊕ b = (a ∨ b) ∧ (¬a ∨ ¬b); ¬(a ⊕ b) = (a ∨ ¬b) ∧ (¬a ∨ b). Longer
      // chains fold as a ⊕ (b ⊕ …).
      if (arity > 3) return false;
      const FormulaId a = kid(0);
      store_touched_ = store_touched_ || arity != 2;
      const FormulaId b = arity == 2 ? kid(1) : store_.exclusive_or(kid(1), kid(2));
      const ScratchCnfs scratch(*this, 2);
      Cnf &ca = scratch[0], &cb = scratch[1];
      for (bool na : {false, true}) {
        const bool nb = na != negated;  // xor: (a,b) then (¬a,¬b); xnor: (a,¬b) then (¬a,b)
        ca.clear();
        cb.clear();
        if (!to_cnf(a, na, ca, limit) || !to_cnf(b, nb, cb, limit)) return false;
        if (out.size() + ca.size() * cb.size() > limit) return false;
        Cnf::cross(ca, cb, out);
      }
      return true;
    }
    case Op::And:
    case Op::Or:
      break;
  }
  if (conjunctive) {
    for (std::size_t i = 0; i < arity; ++i) {
      if (!to_cnf(kid(i), negated, out, limit)) return false;
      if (out.size() > limit) return false;
    }
    return true;
  }
  // Disjunction: the cross product of the children's clause sets.
  const ScratchCnfs scratch(*this, 3);
  Cnf &acc = scratch[0], &child = scratch[1], &next = scratch[2];
  acc.clear();
  acc.end_clause();
  for (std::size_t i = 0; i < arity; ++i) {
    child.clear();
    if (!to_cnf(kid(i), negated, child, limit)) return false;
    if (acc.size() * child.size() > limit) return false;
    next.clear();
    Cnf::cross(acc, child, next);
    std::swap(acc, next);
  }
  if (out.size() + acc.size() > limit) return false;
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const auto c = acc.clause(i);
    out.lits.insert(out.lits.end(), c.begin(), c.end());
    out.end_clause();
  }
  return true;
}

// Bit a of the result: whether f holds when support[i] has the value of bit
// i of a, for every a < 2^k (k = support.size() <= 6). Over the DAG, each
// node once.
Word PieceCompiler::truth_table(FormulaId root, const std::vector<VarId>& support) {
  static constexpr Word kLane[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                    0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
  if (++table_epoch_ == 0) {
    std::fill(table_stamp_.begin(), table_stamp_.end(), 0);
    table_epoch_ = 1;
  }
  if (table_stamp_.size() < store_.size()) {
    table_stamp_.resize(store_.size() + 2048, 0);
    table_value_.resize(table_stamp_.size());
  }
  std::vector<std::pair<FormulaId, bool>>& stack = table_stack_;
  stack.assign({{root, false}});
  while (!stack.empty()) {
    auto [f, expanded] = stack.back();
    if (table_stamp_[f] == table_epoch_) {
      stack.pop_back();
      continue;
    }
    const auto kids = store_.children(f);
    if (!expanded && !kids.empty()) {
      stack.back().second = true;
      for (FormulaId c : kids)
        if (table_stamp_[c] != table_epoch_) stack.push_back({c, false});
      continue;
    }
    stack.pop_back();
    const FormulaNode& n = store_.node(f);
    Word r = 0;
    switch (n.op) {
      case Op::False: r = 0; break;
      case Op::True: r = ~Word{0}; break;
      case Op::Var: {
        const auto it = std::find(support.begin(), support.end(), n.var);
        r = it == support.end() ? 0 : kLane[it - support.begin()];
        break;
      }
      case Op::Not: r = ~table_value_[kids[0]]; break;
      case Op::And: r = ~Word{0}; for (FormulaId c : kids) r &= table_value_[c]; break;
      case Op::Or: r = 0; for (FormulaId c : kids) r |= table_value_[c]; break;
      case Op::Xor: r = 0; for (FormulaId c : kids) r ^= table_value_[c]; break;
    }
    table_stamp_[f] = table_epoch_;
    table_value_[f] = r;
  }
  return table_value_[root];
}

std::size_t PieceCompiler::literal_count(FormulaId f) const {
  std::size_t n = 0;
  std::vector<FormulaId>& todo = literal_todo_;
  todo.assign(1, f);
  while (!todo.empty() && n < kCnfClauseLimit) {
    FormulaId g = todo.back();
    todo.pop_back();
    if (store_.node(g).op == Op::Var) ++n;
    for (FormulaId k : store_.children(g)) todo.push_back(k);
  }
  return n;
}

// A disjunction whose children are literals or conjunctions of literals.
bool PieceCompiler::to_dnf(FormulaId f, std::pmr::vector<Word>& cubes) {
  if (store_.node(f).op != Op::Or) return false;
  auto literal = [&](FormulaId g, std::uint32_t& lit) {
    const auto& n = store_.node(g);
    if (n.op == Op::Var) { lit = n.var * 2; return true; }
    if (n.op == Op::Not && store_.node(store_.children(g)[0]).op == Op::Var) {
      lit = store_.node(store_.children(g)[0]).var * 2 + 1;
      return true;
    }
    return false;
  };
  cubes.clear();
  bool has_cube = false;
  for (FormulaId k : store_.children(f)) {
    const std::size_t at = cubes.size();
    cubes.resize(at + 2 * words_, 0);
    std::uint32_t lit = 0;
    auto add = [&](std::uint32_t l) { set_bit(cubes.data() + at + ((l & 1u) ? words_ : 0), l / 2); };
    if (literal(k, lit)) { add(lit); continue; }
    if (store_.node(k).op != Op::And) return false;
    for (FormulaId c : store_.children(k)) {
      if (!literal(c, lit)) return false;
      add(lit);
    }
    has_cube = true;
  }
  return has_cube;  // without: a plain clause, to_cnf handles it
}

// Sorted, without duplicates, into clause_scratch_; false for a tautology (l ∨ ¬l).
bool PieceCompiler::normalise_clause(std::span<const std::uint32_t> clause) {
  std::vector<std::uint32_t>& lits = clause_scratch_;
  lits.assign(clause.begin(), clause.end());
  // Most clauses are short (example_outermost: 1,027 of them, 180
  // instructions each through std::sort's call): sorted by insertion there.
  if (lits.size() <= 16) {
    for (std::size_t i = 1; i < lits.size(); ++i) {
      const std::uint32_t l = lits[i];
      std::size_t j = i;
      for (; j > 0 && lits[j - 1] > l; --j) lits[j] = lits[j - 1];
      lits[j] = l;
    }
  } else {
    std::sort(lits.begin(), lits.end());
  }
  lits.erase(std::unique(lits.begin(), lits.end()), lits.end());
  for (std::size_t i = 0; i + 1 < lits.size(); ++i)
    if ((lits[i] ^ 1u) == lits[i + 1]) return false;
  return true;
}

// A unit clause's literal.
void PieceCompiler::insert_unit(Pieces& p, std::uint32_t lit) {
  const std::uint32_t slot = lit / 2;
  const bool neg = lit & 1u;
  if (bit(neg ? p.unit_pos.data() : p.unit_neg.data(), slot)) p.unsatisfiable = true;
  set_bit(neg ? p.unit_neg.data() : p.unit_pos.data(), slot);
}

// Files a normalised copy of `clause`: its unit in `p`, or a part for
// compile_pieces()' second pass; marks its slots in `mentioned`.
void PieceCompiler::add_clause(Pieces& p, std::span<const std::uint32_t> clause, Word* mentioned) {
  if (!normalise_clause(clause)) return;
  const std::vector<std::uint32_t>& lits = clause_scratch_;
  if (lits.empty()) { p.unsatisfiable = true; return; }
  if (lits.size() == 1) {
    insert_unit(p, lits[0]);
  } else {
    if (words_ != 1) {
      // Pushed as lvalues: GCC outlined the rvalue emplace_back here (the
      // grid's 40,000 clauses, 23 instructions a call).
      const std::uint32_t part = static_cast<std::uint32_t>(flat_clauses_.size() << 1) | 1u;
      const auto length = static_cast<std::uint32_t>(lits.size());
      parts_.push_back(part);
      flat_clauses_.push_back(length);
      flat_clauses_.insert(flat_clauses_.end(), lits.begin(), lits.end());
      if (lits.size() == 2) ++binary_count_; else long_words_ += 1 + lits.size();
    } else {  // its mask alone (fill_lists())
      mask_parts_.push_back(static_cast<std::uint32_t>(flat_masks_.size() << 2) | (lits.size() == 2 ? 1u : 2u));
      flat_masks_.push_back(clause_mask(lits));
    }
  }
  for (std::uint32_t lit : lits) set_bit(mentioned, lit / 2);
}

// The pieces of one conjunct that is not a literal clause, memoised by id:
// residuals of different bundles share most of their conjuncts (the store
// is hash-consed). water_reservoir's level arithmetic makes 284 residuals of
// 2,402 conjuncts, 44 of them distinct: compiled once each, every other time
// replayed. A function of the conjunct alone: the CNF walk, the cube test,
// the support and truth table read only its subformula, and a node the CNF
// walk adds (a ⊕ chain) is there the next time, so the store ends the same.
const PieceCompiler::ConjunctPieces& PieceCompiler::conjunct_entry(FormulaId f) {
  if (f >= conjunct_index_.size()) conjunct_index_.resize(store_.size() + 1024, -1);
  if (conjunct_index_[f] >= 0) {
    std::size_t at = static_cast<std::size_t>(conjunct_index_[f]);
    // The test's mutation: a conjunct compiled before another one's entry.
    if (memo_mutation_ && at + 1 < conjuncts_.size()) at += 1;
    return conjuncts_[at];
  }
  ConjunctPieces e(&arena_);
  const bool touched_before = store_touched_;
  store_touched_ = false;
  compile_conjunct(f, e);
  file_clauses(e);
  e.touched = store_touched_;
  store_touched_ = touched_before;
  if (f >= conjunct_index_.size()) conjunct_index_.resize(store_.size() + 1024, -1);
  conjunct_index_[f] = static_cast<std::int32_t>(conjuncts_.size());
  e.entry = static_cast<std::uint32_t>(conjuncts_.size());
  e.has_clause_masks = !e.binary_masks.empty() || !e.long_masks.empty();
  conjuncts_.push_back(std::move(e));
  return conjuncts_.back();
}

// compile_conjunct()'s clauses as a Pieces holds them (units, binary pairs,
// longer clauses), and the slots they and the cubes mention (see ConjunctPieces).
void PieceCompiler::file_clauses(ConjunctPieces& e) {
  e.slots.assign(words_, 0);
  const std::vector<std::uint32_t>& clauses = conjunct_clauses_;
  std::size_t units = 0, binary = 0, longer = 0, long_words = 0;
  for (std::size_t i = 0; i < clauses.size(); i += 1 + clauses[i]) {
    const std::uint32_t length = clauses[i];
    units += length == 1;
    binary += length == 2;
    longer += length >= 3;
    long_words += length >= 3 ? 1 + length : 0;
  }
  e.units.reserve(units);
  e.binary.reserve(binary);
  e.long_clauses.reserve(long_words);
  if (words_ == 1) {
    e.binary_masks.reserve(binary);
    e.long_masks.reserve(longer);
  }
  for (std::size_t i = 0; i < clauses.size(); i += 1 + clauses[i]) {
    const std::uint32_t length = clauses[i];
    const std::uint32_t* lits = clauses.data() + i + 1;
    for (std::uint32_t j = 0; j < length; ++j) set_bit(e.slots.data(), lits[j] / 2);
    if (length == 0) {
      e.empty_clause = true;
    } else if (length == 1) {
      e.units.push_back(lits[0]);
    } else if (length == 2) {
      e.binary.emplace_back(lits[0], lits[1]);
      if (words_ == 1) e.binary_masks.push_back(clause_mask({lits, 2}));
    } else {
      e.long_clauses.insert(e.long_clauses.end(), lits - 1, lits + length);
      if (words_ == 1) e.long_masks.push_back(clause_mask({lits, length}));
    }
  }
  for (std::size_t i = 0; i < e.dnf.size(); i += words_)
    for (std::size_t w = 0; w < words_; ++w) e.slots[w] |= e.dnf[i + w];
}

// What inserting e's clauses one by one gives `p`'s units, and e as a part
// for compile_pieces()' second pass, which appends its lists; e's slots
// marked in `mentioned`.
void PieceCompiler::add_conjunct(Pieces& p, const ConjunctPieces& e, Word* mentioned) {
  store_touched_ = store_touched_ || e.touched;
  if (e.empty_clause) p.unsatisfiable = true;
  for (std::uint32_t lit : e.units) insert_unit(p, lit);
  const std::uint32_t at = e.entry;
  if (words_ == 1) {
    // Its clauses by their masks (fill_lists()); a part for append_parts()
    // only with a cube list or a program.
    if (e.has_clause_masks) mask_parts_.push_back(at << 2);
    mentioned[0] |= e.slots[0];
    if (e.has_dnf || e.general >= 0) {
      parts_.push_back(at << 1);
      dnf_count_ += e.has_dnf;
      general_count_ += e.general >= 0;
    }
    return;
  }
  parts_.push_back(at << 1);
  binary_count_ += e.binary.size();
  long_words_ += e.long_clauses.size();
  for (std::size_t w = 0; w < words_; ++w) mentioned[w] |= e.slots[w];
  dnf_count_ += e.has_dnf;
  general_count_ += e.general >= 0;
}

void PieceCompiler::compile_conjunct(FormulaId f, ConjunctPieces& e) {
  conjunct_clauses_.clear();
  auto keep = [&](std::span<const std::uint32_t> clause) {
    if (!normalise_clause(clause)) return;
    conjunct_clauses_.push_back(static_cast<std::uint32_t>(clause_scratch_.size()));
    conjunct_clauses_.insert(conjunct_clauses_.end(), clause_scratch_.begin(), clause_scratch_.end());
  };
  // A CNF no bigger than the formula itself propagates best (binary clauses
  // become implication masks); a disjunction of cubes whose CNF would blow
  // up is kept as cubes.
  // Counted first: most formulas whose CNF is too big would otherwise be
  // built until they pass the limit.
  cnf_scratch_.clear();
  const std::size_t limit = std::min(kCnfClauseLimit, 2 * literal_count(f) + 8);
  if (cnf_size(f, false, limit) <= limit && to_cnf(f, false, cnf_scratch_, limit)) {
    for (std::size_t i = 0; i < cnf_scratch_.size(); ++i) keep(cnf_scratch_.clause(i));
    return;
  }
  if (to_dnf(f, e.dnf)) {
    e.has_dnf = true;
    return;
  }
  e.dnf.clear();
  const Support sup = support(store_, f);
  if (sup.current.size() <= kTruthTableSlots) {
    // One blocking clause per falsifying assignment of the support, in
    // the order of the assignments; all 2^k of them evaluated at once, one
    // bit lane each (k <= 6).
    const std::size_t k = sup.current.size();
    const Word table = truth_table(f, sup.current);
    std::vector<std::uint32_t>& clause = truth_clause_;
    for (std::uint64_t a = 0; a < (std::uint64_t{1} << k); ++a) {
      if ((table >> a) & 1u) continue;
      clause.clear();
      for (std::size_t i = 0; i < k; ++i) clause.push_back(sup.current[i] * 2 + (((a >> i) & 1u) ? 1u : 0u));
      keep(clause);
    }
    return;
  }
  e.general = static_cast<std::int32_t>(generals_.size());
  generals_.push_back(compile_program(store_, f));
  general_slots_.resize(generals_.size() * words_, 0);
  Word* slots = general_slots_.data() + (generals_.size() - 1) * words_;
  for (const auto& in : generals_.back().code)
    if (in.op == Op::Var) set_bit(slots, in.arg);
}

// compile_pieces()' second pass: parts_' lists appended in their order.
void PieceCompiler::append_parts(Pieces& p) {
  // With one-word valuations the clause lists are left to their mask
  // parts, made when read (fill_lists()): a search reads masks
  // (water_reservoir's residuals copied about 900 literals each that no
  // search read); parts_ then holds only the conjuncts with a cube list or
  // a program. (One loop for both: a second copy of the cube lists'
  // emplace_back was outlined, the grid's pieces 0.4 M dearer.)
  const bool one_word = words_ == 1;
  if (one_word) {
    p.lists_by_parts = true;
  } else {
    p.binary.resize(binary_count_);
    p.clauses.resize(long_words_);
  }
  p.dnfs.reserve(dnf_count_);
  p.generals.reserve(general_count_);
  auto* binary = p.binary.data();
  std::uint32_t* clauses = p.clauses.data();
  for (std::uint32_t part : parts_) {
    if (part & 1u) {
      const std::uint32_t* c = flat_clauses_.data() + (part >> 1);
      if (c[0] == 2) {
        *binary++ = {c[1], c[2]};
      } else {
        clauses = std::copy(c, c + 1 + c[0], clauses);
      }
      continue;
    }
    const ConjunctPieces& e = conjuncts_[part >> 1];
    if (!one_word) {
      binary = std::copy(e.binary.begin(), e.binary.end(), binary);
      clauses = std::copy(e.long_clauses.begin(), e.long_clauses.end(), clauses);
    }
    if (e.has_dnf) p.dnfs.emplace_back(e.dnf.begin(), e.dnf.end());
    if (e.general >= 0) p.generals.push_back(static_cast<std::uint32_t>(e.general));
  }
}

const Pieces& PieceCompiler::compile_pieces(FormulaId residual) {
  if (residual >= index_.size()) index_.resize(store_.size() + 1024, -1);
  Pieces p(&arena_);
  if (source_ && source_->find(residual, p)) {
    keep_slots(p);
    return file(residual, p, true);
  }
  store_touched_ = false;
  p.normalised = true;
  // A literal (θ of a resynthesis is one per variable) is its unit: what
  // the CNF path below gives it, without the walk.
  const FormulaNode& top = store_.node(residual);
  const bool negated = top.op == Op::Not && store_.node(store_.children(residual)[0]).op == Op::Var;
  if (top.op == Op::Var || negated) {
    p.unit_pos.assign(words_, 0);
    p.unit_neg.assign(words_, 0);
    set_bit((negated ? p.unit_neg : p.unit_pos).data(), negated ? store_.node(store_.children(residual)[0]).var : top.var);
    keep_slots(p);
    return file(residual, p, true);
  }
  mentioned_scratch_.resize(words_);
  std::fill(mentioned_scratch_.begin(), mentioned_scratch_.end(), 0);
  Word* mentioned = mentioned_scratch_.data();
  mask_parts_.clear();
  flat_masks_.clear();
  // Two passes: the walk files units and counts what each part adds, then
  // the lists are made at their sizes and filled in the walk's order (a
  // residual of a few dozen conjuncts grew its lists a dozen times; filed
  // into scratch and copied, a pmr vector copies element by element).
  p.unsatisfiable = false;
  p.unit_pos.assign(words_, 0);
  p.unit_neg.assign(words_, 0);
  parts_.clear();
  flat_clauses_.clear();
  binary_count_ = long_words_ = dnf_count_ = general_count_ = 0;
  std::vector<FormulaId>& todo = todo_;
  todo.assign(1, residual);
  while (!todo.empty() && !p.unsatisfiable) {
    FormulaId f = todo.back();
    todo.pop_back();
    // A conjunct met before: only the last case below files it, and which
    // case a formula takes depends on its node alone.
    if (f < conjunct_index_.size() && conjunct_index_[f] >= 0) {
      add_conjunct(p, conjunct(f), mentioned);
      continue;
    }
    const FormulaNode n = store_.node(f);  // a copy: compiling may grow the store
    if (n.op == Op::True) continue;
    if (n.op == Op::False) { p.unsatisfiable = true; break; }
    if (n.op == Op::And) {  // conjuncts compile independently
      for (FormulaId k : store_.children(f)) todo.push_back(k);
      continue;
    }
    if (n.op == Op::Not && store_.node(store_.children(f)[0]).op == Op::Or) {
      const auto span = store_.children(store_.children(f)[0]);
      const std::vector<FormulaId> kids(span.begin(), span.end());  // negate() may grow the store
      store_touched_ = true;
      for (FormulaId k : kids) todo.push_back(store_.negate(k));
      continue;
    }
    // A clause of literals is its own CNF (the one-hot groups' mutual
    // exclusions: ~20 k of them for 200 regions, each once counted and
    // converted by the general route below).
    if (n.op == Op::Or) {
      std::vector<std::uint32_t>& lits = truth_clause_;
      lits.clear();
      bool flat = true;
      for (FormulaId k : store_.children(f)) {
        const FormulaNode& kn = store_.node(k);
        if (kn.op == Op::Var) {
          lits.push_back(kn.var * 2);
        } else if (kn.op == Op::Not && store_.node(store_.children(k)[0]).op == Op::Var) {
          lits.push_back(store_.node(store_.children(k)[0]).var * 2 + 1);
        } else {
          flat = false;
          break;
        }
      }
      if (flat) {
        add_clause(p, lits, mentioned);
        continue;
      }
    }
    add_conjunct(p, conjunct(f), mentioned);
  }
  append_parts(p);
  if (residual >= index_.size()) index_.resize(store_.size() + 1024, -1);
  if (words_ == 1) {
    p.mask_parts.assign(mask_parts_.begin(), mask_parts_.end());
    p.flat_masks.assign(flat_masks_.begin(), flat_masks_.end());
    p.masks_by_parts = true;
  }
  keep_slots(p, mentioned);
  return file(residual, p, !store_touched_ && p.generals.empty());
}

const Pieces& PieceCompiler::file(FormulaId residual, Pieces& p, bool reusable) {
  index_[residual] = static_cast<std::int32_t>(pieces_.size());
  reusable_.push_back(reusable);
  pieces_.push_back(new (arena_.allocate(sizeof(Pieces), alignof(Pieces))) Pieces(std::move(p)));
  return *pieces_.back();
}

PieceCompiler::~PieceCompiler() {
  for (Pieces* p : pieces_) p->~Pieces();
}

// The order make_clause_masks() gives: the binary clauses, then the longer
// ones, each in the order pieces() filed them.
void PieceCompiler::append_clause_masks(const Pieces& p, std::vector<std::pair<Word, Word>>& out) const {
  for (std::uint32_t part : p.mask_parts) {
    if ((part & 3u) == 1) out.push_back(p.flat_masks[part >> 2]);
    if ((part & 3u) != 0) continue;
    const auto& m = conjuncts_[part >> 2].binary_masks;
    out.insert(out.end(), m.begin(), m.end());
  }
  for (std::uint32_t part : p.mask_parts) {
    if ((part & 3u) == 2) out.push_back(p.flat_masks[part >> 2]);
    if ((part & 3u) != 0) continue;
    const auto& m = conjuncts_[part >> 2].long_masks;
    out.insert(out.end(), m.begin(), m.end());
  }
}

// The binary and longer clause lists of pieces filed by parts, as
// append_parts() makes them with wider valuations: the parts in order, a
// flat clause from its mask (normalised: its literals are its slots
// increasing, each negative where the mask's second word says), a
// conjunct's from its entry.
void PieceCompiler::fill_lists(const Pieces& kept) const {
  if (!kept.lists_by_parts) return;
  Pieces& p = const_cast<Pieces&>(kept);  // one of pieces_, made non-const
  std::size_t binary = 0, long_words = 0;
  for (std::uint32_t part : p.mask_parts) {
    if ((part & 3u) == 1) {
      ++binary;
    } else if ((part & 3u) == 2) {
      const auto [pos, neg] = p.flat_masks[part >> 2];
      long_words += 1 + static_cast<std::size_t>(std::popcount(pos | neg));
    } else {
      binary += conjuncts_[part >> 2].binary.size();
      long_words += conjuncts_[part >> 2].long_clauses.size();
    }
  }
  p.binary.resize(binary);
  p.clauses.resize(long_words);
  auto* b = p.binary.data();
  std::uint32_t* c = p.clauses.data();
  for (std::uint32_t part : p.mask_parts) {
    if ((part & 3u) == 0) {
      const ConjunctPieces& e = conjuncts_[part >> 2];
      b = std::copy(e.binary.begin(), e.binary.end(), b);
      c = std::copy(e.long_clauses.begin(), e.long_clauses.end(), c);
      continue;
    }
    const auto [pos, neg] = p.flat_masks[part >> 2];
    std::uint32_t lits[64];
    std::uint32_t n = 0;
    for (Word m = pos | neg; m; m &= m - 1) {
      const auto slot = static_cast<std::uint32_t>(std::countr_zero(m));
      lits[n++] = slot * 2 + static_cast<std::uint32_t>((neg >> slot) & 1u & !lists_mutation_);
    }
    if ((part & 3u) == 1) {
      *b++ = {lits[0], lits[1]};
    } else {
      *c++ = n;
      c = std::copy(lits, lits + n, c);
    }
  }
  p.lists_by_parts = false;
}

void PieceCompiler::take_pieces(std::vector<std::int32_t>& index, std::vector<Pieces>& pieces,
                                std::vector<bool>& reusable) {
  index = std::move(index_);
  pieces.clear();
  pieces.reserve(pieces_.size());
  for (Pieces* p : pieces_) {
    fill_lists(*p);
    pieces.push_back(*p);
    p->~Pieces();
  }
  reusable = std::move(reusable_);
  index_.clear();
  pieces_.clear();
  reusable_.clear();
  slots_.clear();
  for (Pieces& p : pieces) p.slots_at = Pieces::kNoSlots;
}

void PieceCompiler::keep_slots(Pieces& p) {
  p.slots_at = slots_.size();
  slots_.resize(slots_.size() + words_, 0);
  mark_slots(p, slots_.data() + p.slots_at);
}

// `mentioned`: what mark_slots() would find in p, gathered while p was built.
void PieceCompiler::keep_slots(Pieces& p, const Word* mentioned) {
  p.slots_at = slots_.size();
  slots_.insert(slots_.end(), mentioned, mentioned + words_);
}

void PieceCompiler::walk_slots(const Pieces& p, Word* out) const { mark_slots(p, out); }

// ------------------------------------------------------------- MoveSearch

MoveSearch::MoveSearch(PieceCompiler& compiler, std::size_t num_slots)
    : compiler_(compiler), slots_(num_slots), words_(compiler.words()) {
  imp_pos_.assign(2 * slots_ * words_, 0);
  imp_neg_.assign(2 * slots_ * words_, 0);
  has_imp_.assign((2 * slots_ + 63) / 64 + 1, 0);
  imp_vars_.assign(words_, 0);
  imp_from_pos_.assign(words_, 0);
  imp_from_neg_.assign(words_, 0);
  static_unit_pos_.assign(words_, 0);
  static_unit_neg_.assign(words_, 0);
  static_slots_.assign(words_, 0);
  static_general_support_.assign(words_, 0);
  decision_.assign(words_, 0);
  unit_pos_.assign(words_, 0);
  unit_neg_.assign(words_, 0);
  dynamic_slots_.assign(words_, 0);
  general_support_.assign(words_, 0);
  free_.assign(words_, 0);
  scratch_.assign(words_, 0);
  reset_dynamic();
}

MoveSearch::~MoveSearch() = default;

namespace {
void mark_slots(const Pieces& p, Word* out) {
  const std::size_t W = p.unit_pos.size();
  for (std::size_t w = 0; w < W; ++w) out[w] |= p.unit_pos[w] | p.unit_neg[w];
  for (auto [a, b] : p.binary) { set_bit(out, a / 2); set_bit(out, b / 2); }
  for (std::size_t i = 0; i < p.clauses.size(); i += 1 + p.clauses[i])
    for (std::uint32_t j = 1; j <= p.clauses[i]; ++j) set_bit(out, p.clauses[i + j] / 2);
  // A DNF's cubes are pos[W], neg[W] after one another: word by word,
  // without a division per word.
  for (const auto& d : p.dnfs)
    for (std::size_t i = 0; i < d.size(); i += W)
      for (std::size_t w = 0; w < W; ++w) out[w] |= d[i + w];
}
}  // namespace

void PieceCompiler::mention(const Pieces& p, Word* out) const {
  mentioned_slots(p, out);
  for (std::uint32_t g : p.generals)
    for (std::size_t w = 0; w < words_; ++w) out[w] |= general_slots(g)[w];
}

void MoveSearch::static_slots(Word* out) const {
  for (std::size_t w = 0; w < words_; ++w) out[w] = static_slots_[w] | static_general_support_[w];
}


void MoveSearch::set_decision_mask(const Word* mask) { std::copy(mask, mask + words_, decision_.begin()); }

void MoveSearch::constrained_slots(Word* out) const {
  for (std::size_t w = 0; w < words_; ++w) out[w] = static_slots_[w] | dynamic_slots_[w] | general_support_[w];
}

void MoveSearch::add_static(const Pieces& p) {
  if (p.lists_by_parts) compiler_.fill_lists(p);
  if (p.unsatisfiable) static_unsat_ = true;
  for (std::size_t w = 0; w < words_; ++w) {
    static_unit_pos_[w] |= p.unit_pos[w];
    static_unit_neg_[w] |= p.unit_neg[w];
    if (static_unit_pos_[w] & static_unit_neg_[w]) static_unsat_ = true;
  }
  for (auto [a, b] : p.binary) {
    // a ∨ b: when a is false b must hold, and vice versa.
    for (auto [from, to] : {std::pair{a ^ 1u, b}, std::pair{b ^ 1u, a}}) {
      Word* target = ((to & 1u) ? imp_neg_ : imp_pos_).data() + from * words_;
      set_bit(target, to / 2);
      set_bit(has_imp_.data(), from);
      set_bit(((from & 1u) ? imp_from_neg_ : imp_from_pos_).data(), from / 2);
    }
    set_bit(imp_vars_.data(), a / 2);
    set_bit(imp_vars_.data(), b / 2);
  }
  static_clauses_.insert(static_clauses_.end(), p.clauses.begin(), p.clauses.end());
  if (words_ == 1)
    static_masks_ordered_ = append_clause_masks(p.clauses, static_clause_masks_, !p.normalised) && static_masks_ordered_;
  compiler_.mentioned_slots(p, static_slots_.data());
  static_generals_.insert(static_generals_.end(), p.generals.begin(), p.generals.end());
  for (std::uint32_t g : p.generals)
    for (std::size_t w = 0; w < words_; ++w) static_general_support_[w] |= compiler_.general_slots(g)[w];
  for (const auto& d : p.dnfs) {
    static_dnfs_.push_back({static_dnf_words_.size(), nullptr, d.size() / (2 * words_)});
    static_dnf_words_.insert(static_dnf_words_.end(), d.begin(), d.end());
  }
  // The words may have moved: each list's cubes found again.
  if (!p.dnfs.empty())
    for (Dnf& d : static_dnfs_) d.at = static_dnf_words_.data() + d.offset;
  product_applies_ = -1;
}

// Word by word: the sets are sized in the constructor, and assign() and a
// vector copy were a memset or memmove call each, per bundle.
void MoveSearch::reset_dynamic() {
  for (std::size_t w = 0; w < words_; ++w) {
    unit_pos_[w] = unit_neg_[w] = dynamic_slots_[w] = 0;
    general_support_[w] = static_general_support_[w];
  }
  clauses_.clear();
  dynamic_pieces_.clear();
  clauses_loaded_ = false;
  clause_masks_.clear();
  masks_ordered_ = true;
  generals_.clear();
  dnfs_.clear();
  product_applies_ = -1;
  dynamic_unsat_ = false;
}

void MoveSearch::add_dynamic(const Pieces& p) {
  if (p.unsatisfiable) dynamic_unsat_ = true;
  product_applies_ = -1;
  for (std::size_t w = 0; w < words_; ++w) {
    unit_pos_[w] |= p.unit_pos[w];
    unit_neg_[w] |= p.unit_neg[w];
    if (unit_pos_[w] & unit_neg_[w]) dynamic_unsat_ = true;
  }
  // With one-word valuations the clauses as literals only where
  // propagate() reads them so (load_dynamic_clauses()): it reads their
  // masks, unless a list's literals need not increase. Wider ones are
  // read as literals: appended at once (a list of the pieces to append
  // them from later made the grid dearer).
  if (words_ > 1) {
    for (auto [a, b] : p.binary) clauses_.insert(clauses_.end(), {2u, a, b});
    clauses_.insert(clauses_.end(), p.clauses.begin(), p.clauses.end());
  } else {
    dynamic_pieces_.push_back(&p);
    if (!p.has_masks && p.loaded) {
      if (p.masks_by_parts) {
        compiler_.append_clause_masks(p, p.clause_masks);
        p.has_masks = p.masks_ordered = true;
      } else {
        make_clause_masks(p);
      }
    }
    if (p.masks_by_parts && !p.loaded) {
      p.loaded = true;
      compiler_.append_clause_masks(p, clause_masks_);  // their literals increase
    } else if (p.has_masks) {
      clause_masks_.insert(clause_masks_.end(), p.clause_masks.begin(), p.clause_masks.end());
      masks_ordered_ = masks_ordered_ && p.masks_ordered;
    } else {
      p.loaded = true;
      masks_ordered_ = append_piece_masks(p, clause_masks_) && masks_ordered_;
    }
  }
  compiler_.mentioned_slots(p, dynamic_slots_.data());
  // The cube words read where p keeps them (p outlives its load).
  for (const auto& d : p.dnfs) dnfs_.push_back({0, d.data(), d.size() / (2 * words_)});
  for (std::uint32_t g : p.generals) {
    generals_.push_back(g);
    for (std::size_t w = 0; w < words_; ++w) general_support_[w] |= compiler_.general_slots(g)[w];
  }
}

// The per-bundle clauses as [length, literals…]*, in their pieces' order
// (each one's binary clauses, then its longer ones).
void MoveSearch::load_dynamic_clauses() {
  clauses_.clear();
  for (const Pieces* p : dynamic_pieces_) {
    if (lazy_clauses_mutation_ && p->normalised) continue;  // the test's mutation: the ordered pieces' clauses missing
    if (p->lists_by_parts) compiler_.fill_lists(*p);
    for (auto [a, b] : p->binary) clauses_.insert(clauses_.end(), {2u, a, b});
    clauses_.insert(clauses_.end(), p->clauses.begin(), p->clauses.end());
  }
  clauses_loaded_ = true;
}

void MoveSearch::set_decision_slots(std::span<const std::uint32_t> slots) {
  std::fill(decision_.begin(), decision_.end(), 0);
  for (std::uint32_t s : slots) set_bit(decision_.data(), s);
}

namespace {
struct ClauseStatus {
  bool satisfied = false;
  int unassigned = 0;
  std::uint32_t open_literal = 0;  // an unassigned literal, when there is one
};
// `c` points at a clause [length, literals…].
inline ClauseStatus clause_status(const std::uint32_t* c, const Word* assigned, const Word* value) {
  ClauseStatus st;
  for (std::uint32_t j = 1; j <= c[0]; ++j) {
    const std::uint32_t lit = c[j], slot = lit / 2;
    if (!bit(assigned, slot)) {
      ++st.unassigned;
      st.open_literal = lit;
      continue;
    }
    if (bit(value, slot) != bool(lit & 1u)) {
      st.satisfied = true;
      return st;
    }
  }
  return st;
}
}  // namespace

bool MoveSearch::assign(Word* assigned, Word* value, std::uint32_t lit,
                        std::vector<std::uint32_t>& queue) const {
  const std::uint32_t slot = lit / 2;
  const bool v = !(lit & 1u);
  if (bit(assigned, slot)) return bit(value, slot) == v;
  set_bit(assigned, slot);
  if (v) set_bit(value, slot);
  if (bit(has_imp_.data(), lit)) queue.push_back(lit);
  return true;
}

// assign() of each literal of sign `sign` (1: negative) whose slot is in
// `m` (of word w), all unassigned: in the order assign() would see them,
// without its test per literal.
inline void MoveSearch::assign_unassigned(Word* assigned, Word* value, std::size_t w, Word m, int sign,
                                          std::vector<std::uint32_t>& queue) const {
  assigned[w] |= m;
  if (!sign) value[w] |= m;
  for (; m; m &= m - 1) {
    const auto l = static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2 + static_cast<unsigned>(sign));
    if (bit(has_imp_.data(), l)) queue.push_back(l);
  }
}

// A cube's state: 0 dead, 1 satisfied, 2 alive but open. kOneWord: W = 1,
// the loop unrolled (most specs have at most 64 variables).
template <bool kOneWord>
MoveSearch::DnfStatus MoveSearch::dnf_status_in(const Dnf& d, const Word* assigned,
                                                const Word* value, std::size_t& alive_cube) const {
  const std::size_t W = kOneWord ? 1 : words_;
  // One word: the slots assigned false and true, read once.
  const Word unassigned = ~assigned[0], assigned_false = assigned[0] & ~value[0], assigned_true = assigned[0] & value[0];
  auto cube_state = [&](std::size_t k) {
    const Word* pos = d.at + k * 2 * W;
    const Word* neg = pos + W;
    if constexpr (kOneWord) {
      if ((pos[0] & assigned_false) | (neg[0] & assigned_true)) return 0;
      return ((pos[0] | neg[0]) & unassigned) ? 2 : 1;
    }
    bool all_true = true;
    for (std::size_t w = 0; w < W; ++w) {
      if ((pos[w] & assigned[w] & ~value[w]) | (neg[w] & assigned[w] & value[w])) return 0;
      if ((pos[w] | neg[w]) & ~assigned[w]) all_true = false;
    }
    return all_true ? 1 : 2;
  };
  if (cube_state(d.watch) == 1) return DnfStatus::Satisfied;
  std::size_t alive = 0;
  for (std::size_t k = 0; k < d.cubes; ++k) {
    const int st = cube_state(k);
    if (st == 1) { d.watch = k; return DnfStatus::Satisfied; }
    if (st == 2 && alive++ == 0) alive_cube = k;
    // Two open cubes: nothing to propagate. (A satisfied cube further on is
    // found once its slots are all assigned, so stopping here stays exact.)
    if (alive >= 2) return DnfStatus::Open;
  }
  return alive == 0 ? DnfStatus::Conflict : DnfStatus::Forced;
}

inline MoveSearch::DnfStatus MoveSearch::dnf_status(const Dnf& d, const Word* assigned,
                                                    const Word* value, std::size_t& alive_cube) const {
  return words_ == 1 ? dnf_status_in<true>(d, assigned, value, alive_cube)
                     : dnf_status_in<false>(d, assigned, value, alive_cube);
}

namespace {
enum class CubeListState { Satisfied, Conflict, Open, Forced };
// dnf_pass_one_word()'s rule for one cube list of one-word valuations (per
// cube: pos, neg) against the slots unassigned, true and false: satisfied
// (its watched cube first, then the first satisfied one, which it watches
// from then on), in conflict, open (two live cubes before any satisfied
// one; `first` the first) or forcing its one live cube `first`. For
// list_search() alone: the pass written with it was 0.2 % slower on
// example_outermost (tests/solver/move_search_test.cpp compares the two).
inline CubeListState cube_list_state(const Word* cubes, std::size_t count, std::size_t& watch, Word unassigned,
                                     Word is_true, Word is_false, std::size_t& first) {
  const PairTest killed(is_false, is_true), opened(unassigned, unassigned);
  auto dead = [&](const Word* c) { return killed.meets(c); };
  auto open = [&](const Word* c) { return opened.meets(c); };
  if (const Word* c = cubes + 2 * watch; !dead(c) && !open(c)) return CubeListState::Satisfied;
  std::size_t alive = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const Word* c = cubes + 2 * k;
    if (dead(c)) continue;
    if (!open(c)) {
      watch = k;
      return CubeListState::Satisfied;
    }
    if (alive++ == 0) first = k;
    else return CubeListState::Open;  // two open cubes: nothing to propagate
  }
  return alive == 0 ? CubeListState::Conflict : CubeListState::Forced;
}

// An open list's branching literal: of its first live cube `c`, the lowest
// unassigned positive slot, else the lowest negative one.
inline std::uint32_t cube_branch(const Word* c, Word unassigned) {
  const Word pos = c[0] & unassigned;
  return pos ? static_cast<std::uint32_t>(std::countr_zero(pos)) * 2
             : static_cast<std::uint32_t>(std::countr_zero(c[1] & unassigned)) * 2 + 1;
}
}  // namespace

// propagate()'s pass over the cube lists with one-word valuations: the
// general pass below with dnf_status_in<true>() inlined, the slots assigned
// true and false held in locals (read again after a list forces its cube).
bool MoveSearch::dnf_pass_one_word(Word* assigned, Word* value, std::vector<std::uint32_t>& queue,
                                   bool& forced) const {
  Word unassigned = ~assigned[0];
  PairTest killed(assigned[0] & ~value[0], assigned[0] & value[0]), opened(unassigned, unassigned);
  bool forced_here = false;
  auto dead = [&](const Word* c) { return killed.meets(c); };
  auto open = [&](const Word* c) { return opened.meets(c); };
  // False on a conflict. Inlined by force: GCC's choice flips with the
  // size of the rest of the file (outlined, example_outermost took 1 M
  // instructions more).
  auto pass = [&](const std::vector<Dnf>& list) __attribute__((always_inline)) {
    for (const Dnf& d : list) {
      const Word* cubes = d.at;  // per cube: pos, neg
      if (const Word* c = cubes + 2 * d.watch; !dead(c) && !open(c)) continue;
      std::size_t alive = 0, first = 0;
      bool satisfied = false;
      for (std::size_t k = 0; k < d.cubes; ++k) {
        const Word* c = cubes + 2 * k;
        if (dead(c)) continue;
        if (!open(c)) {
          d.watch = k;
          satisfied = true;
          break;
        }
        if (alive++ == 0) first = k;
        else break;  // two open cubes: nothing to propagate
      }
      if (satisfied) continue;
      if (alive == 0) return false;
      const Word* c = cubes + 2 * first;
      if (alive >= 2) {
        if (dnf_branch_ == UINT32_MAX) {
          const Word pos = c[0] & unassigned;
          dnf_branch_ = pos ? static_cast<std::uint32_t>(std::countr_zero(pos)) * 2
                            : static_cast<std::uint32_t>(std::countr_zero(c[1] & unassigned)) * 2 + 1;
        }
        continue;
      }
      assign_unassigned(assigned, value, 0, c[0] & unassigned, 0, queue);
      assign_unassigned(assigned, value, 0, c[1] & ~assigned[0], 1, queue);
      d.watch = first;
      forced_here = true;
      unassigned = ~assigned[0];
      killed = PairTest(assigned[0] & ~value[0], assigned[0] & value[0]);
      opened = PairTest(unassigned, unassigned);
    }
    return true;
  };
  // The static lists only when the per-bundle ones forced nothing.
  if (!pass(dnfs_) || (!forced_here && !pass(static_dnfs_))) {
    queue.clear();
    return false;
  }
  forced = forced_here;
  return true;
}

bool MoveSearch::propagate(Word* assigned, Word* value, std::vector<std::uint32_t>& queue, std::size_t depth) const {
  const std::size_t W = words_;
  bool first_pass = true;
  const bool mask_runs = mask_runs_;
  for (;;) {
    while (!queue.empty()) {
      const std::uint32_t lit = queue.back();
      queue.pop_back();
      if (W == 1) {  // the slots in locals, no loop over words
        const Word ft = imp_pos_[lit], ff = imp_neg_[lit], a = assigned[0], v = value[0];
        if ((ft & a & ~v) | (ff & a & v)) {
          queue.clear();
          return false;
        }
        const Word nt = ft & ~a, nf = ff & ~a;
        if (!(nt | nf)) continue;
        assigned[0] = a | nt | nf;
        value[0] = v | nt;
        for (Word m = nt; m; m &= m - 1) {
          const auto l = static_cast<std::uint32_t>(std::countr_zero(m) * 2);
          if (bit(has_imp_.data(), l)) queue.push_back(l);
        }
        for (Word m = nf; m; m &= m - 1) {
          const auto l = static_cast<std::uint32_t>(std::countr_zero(m) * 2 + 1);
          if (bit(has_imp_.data(), l)) queue.push_back(l);
        }
        continue;
      }
      const Word* ft = imp_pos_.data() + lit * W;
      const Word* ff = imp_neg_.data() + lit * W;
      for (std::size_t w = 0; w < W; ++w) {
        if ((ft[w] & assigned[w] & ~value[w]) | (ff[w] & assigned[w] & value[w])) {
          queue.clear();
          return false;
        }
        const Word nt = ft[w] & ~assigned[w], nf = ff[w] & ~assigned[w];
        if (!(nt | nf)) continue;
        assigned[w] |= nt | nf;
        value[w] |= nt;
        for (Word m = nt; m; m &= m - 1) {
          const auto l = static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2);
          if (bit(has_imp_.data(), l)) queue.push_back(l);
        }
        for (Word m = nf; m; m &= m - 1) {
          const auto l = static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2 + 1);
          if (bit(has_imp_.data(), l)) queue.push_back(l);
        }
      }
    }
    bool forced = false;
    // search()'s branching clause, found on the way (the pass that forces
    // nothing sees the state search() will see): the shortest open clause,
    // the first of its length.
    branch_literal_ = UINT32_MAX;
    branch_open_ = INT32_MAX;
    // The pass on one-word masks: no loop over literals. The slots
    // unassigned and satisfying a literal are held in locals (set by
    // start_masks()), read again after a forced literal (stores through
    // `assigned` might alias the masks). False on a conflict.
    static_assert(sizeof(std::pair<Word, Word>) == 2 * sizeof(Word));
    Word unassigned = 0;
    PairTest satisfied(0, 0);
    int open_count = INT32_MAX;
    std::uint32_t open_literal = UINT32_MAX;
    auto start_masks = [&] {
      unassigned = ~assigned[0];
      satisfied = PairTest(assigned[0] & value[0], assigned[0] & ~value[0]);
      open_count = branch_open_;
      open_literal = branch_literal_;
    };
    // With `keep`, the clauses left open (not forcing) are written at `out`,
    // at most where they are read from.
    auto mask_pass = [&](const Mask* m, const Mask* end, Mask*& out, bool keep) __attribute__((always_inline)) {
      for (; m != end; ++m) {
        if (satisfied.meets(&m->first)) continue;
        const Word pos = m->first, neg = m->second;
        const Word open = (pos | neg) & unassigned;
        if (!open) return false;
        const auto slot = static_cast<std::uint32_t>(63 - std::countl_zero(open));
        const std::uint32_t lit = slot * 2 + static_cast<std::uint32_t>((neg >> slot) & 1u);
        if ((open & (open - 1)) == 0) {
          assign_unassigned(assigned, value, 0, open, static_cast<int>(lit & 1u), queue);
          forced = true;
          unassigned = ~assigned[0];
          satisfied = PairTest(assigned[0] & value[0], assigned[0] & ~value[0]);
        } else {
          if (keep) *out++ = {pos, neg};
          if (open_count > 2) {  // otherwise no open clause can be shorter
            const int count = std::popcount(open);
            if (count < open_count) {
              open_count = count;
              open_literal = lit;
            }
          }
        }
      }
      return true;
    };
    if (mask_runs) {
      // Below the root and on a second pass, the open clauses alone (open_runs_).
      start_masks();
      Mask** const runs = open_runs_.get() + depth;
      Mask* out = runs[0];
      const bool ok = !first_pass ? mask_pass(runs[0], runs[1], out, true)
                      : depth     ? mask_pass(runs[-1], runs[0], out, true)
                                  : mask_pass(static_clause_masks_.data(), static_clause_masks_.data() + static_clause_masks_.size(), out, true) &&
                                        mask_pass(clause_masks_.data(), clause_masks_.data() + clause_masks_.size(), out, true);
      if (!ok) {
        queue.clear();
        return false;
      }
      first_pass = false;
      runs[1] = out;
      branch_open_ = open_count;
      branch_literal_ = open_literal;
    } else if (W == 1 && static_masks_ordered_ && masks_ordered_) {
      // Both lists in one pass, its locals set up once (CleanRooms: 2.3
      // list passes per propagate(), 5.6 clauses per pass).
      start_masks();
      Mask* unused = nullptr;
      if (!mask_pass(static_clause_masks_.data(), static_clause_masks_.data() + static_clause_masks_.size(), unused, false) ||
          !mask_pass(clause_masks_.data(), clause_masks_.data() + clause_masks_.size(), unused, false)) {
        queue.clear();
        return false;
      }
      branch_open_ = open_count;
      branch_literal_ = open_literal;
    } else {
      for (int which = 0; which < 2; ++which) {
        const std::vector<std::uint32_t>& list = which ? clauses_ : static_clauses_;
        if (W == 1 && (which ? masks_ordered_ : static_masks_ordered_)) {
          // (clauses_ may then be empty: their masks alone are loaded.)
          const std::vector<Mask>& masks = which ? clause_masks_ : static_clause_masks_;
          if (masks.empty()) continue;
          start_masks();
          Mask* unused = nullptr;
          if (!mask_pass(masks.data(), masks.data() + masks.size(), unused, false)) {
            queue.clear();
            return false;
          }
          branch_open_ = open_count;
          branch_literal_ = open_literal;
          continue;
        }
        // Most searches have one list or none (an environment's cube lists
        // alone): an empty one costs a test.
        if (list.empty()) continue;
        const std::uint32_t* c = list.data();
        const std::uint32_t* end = c + list.size();
        for (; c < end; c += 1 + c[0]) {
          const ClauseStatus st = clause_status(c, assigned, value);
          if (st.satisfied) continue;
          if (st.unassigned == 0) { queue.clear(); return false; }
          if (st.unassigned == 1) {
            assign(assigned, value, st.open_literal, queue);
            forced = true;
          } else if (st.unassigned < branch_open_) {
            branch_open_ = st.unassigned;
            branch_literal_ = st.open_literal;
          }
        }
      }
    }
    if (forced) continue;
    // search()'s literal for an open disjunction of cubes, found on the way
    // as the branching clause is: a literal of the first open one's first
    // live cube, positive first.
    dnf_branch_ = UINT32_MAX;
    if (W == 1 && !(static_dnfs_.empty() && dnfs_.empty())) {
      if (!dnf_pass_one_word(assigned, value, queue, forced)) return false;
    }
    for (int which = W == 1 || (static_dnfs_.empty() && dnfs_.empty()) ? 2 : 0; which < 2 && !forced; ++which) {
      const auto& list = which ? static_dnfs_ : dnfs_;
      for (const Dnf& d : list) {
        std::size_t cube = 0;
        const DnfStatus st = dnf_status(d, assigned, value, cube);
        if (st == DnfStatus::Conflict) { queue.clear(); return false; }
        if (st == DnfStatus::Open && dnf_branch_ == UINT32_MAX) {
          const Word* pos = d.at + cube * 2 * W;
          for (int sign = 0; sign < 2 && dnf_branch_ == UINT32_MAX; ++sign)
            for (std::size_t w = 0; w < W; ++w)
              if (const Word m = (sign ? pos + W : pos)[w] & ~assigned[w]) {
                dnf_branch_ = static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2 + sign);
                break;
              }
        }
        if (st != DnfStatus::Forced) continue;
        const Word* pos = d.at + cube * 2 * W;
        for (int sign = 0; sign < 2; ++sign)
          for (std::size_t w = 0; w < W; ++w)
            assign_unassigned(assigned, value, w, (sign ? pos + W : pos)[w] & ~assigned[w], sign, queue);
        d.watch = cube;
        forced = true;
      }
    }
    if (forced) continue;
    open_general_ = false;
    if (static_generals_.empty() && generals_.empty()) return true;
    for (const std::vector<std::uint32_t>* list : {&static_generals_, &generals_})
      for (std::uint32_t g : *list) {
        const std::uint8_t r = compiler_.general(g).evaluate3(assigned, value);
        if (r == 0) return false;
        open_general_ = open_general_ || r == 2;
      }
    return true;
  }
}

// Every value of the free decision slots, in the order of a counter whose
// bit i is the i-th free slot (slots increasing): the next subset of the
// free mask, word 0 lowest, carrying into the next word when one wraps to 0.
bool MoveSearch::emit(const Word* assigned, const Word* value) {
  // Counted bit by bit: few are free, and without a popcount instruction
  // (x86-64 baseline builds) std::popcount is a library call.
  std::size_t free_count = 0;
  for (std::size_t w = 0; w < words_; ++w) {
    free_[w] = decision_[w] & ~assigned[w];
    for (Word m = free_[w]; m && free_count <= 40; m &= m - 1) ++free_count;
  }
  if (free_count > 40) {
    free_count = 0;
    for (std::size_t w = 0; w < words_; ++w) free_count += static_cast<std::size_t>(std::popcount(free_[w]));
    throw_resource_error("a move leaves " + std::to_string(free_count) +
                         " variables unconstrained: more than 2^40 successors from one state");
  }
  // Unassigned slots are 0 in `value`, so value | subset is the solution.
  if (words_ == 1) {  // in a register
    const Word free = free_[0];
    Word solution = value[0];
    for (;;) {
      if (!(*on_solution_)(&solution)) return false;
      const Word subset = ((solution & free) - free) & free;
      solution = (solution & ~free) | subset;
      if (!subset) return true;
    }
  }
  for (std::size_t w = 0; w < words_; ++w) scratch_[w] = value[w];
  for (;;) {
    if (!(*on_solution_)(scratch_.data())) return false;
    std::size_t w = 0;
    for (; w < words_; ++w) {
      const Word subset = ((scratch_[w] & free_[w]) - free_[w]) & free_[w];
      scratch_[w] = (scratch_[w] & ~free_[w]) | subset;
      if (subset) break;
    }
    if (w == words_) return true;
  }
}

bool MoveSearch::search(Word* assigned, Word* value, std::size_t depth) {
  ++nodes_;
  if (!propagate(assigned, value, queue_, depth)) return true;
  const std::size_t W = words_;
  // Branch on the shortest open clause (propagate() found it): propagation
  // then settles the rest.
  std::uint32_t branch = branch_literal_;
  // An open disjunction of cubes: branch on a literal of its first live cube
  // (a positive one kills the other one-hot cubes at once). Per-bundle ones
  // (adjacency) are smaller than the static ones, so propagate() looks at
  // them first.
  if (branch_open_ > 2 && dnf_branch_ != UINT32_MAX) branch = dnf_branch_;
  if (branch == UINT32_MAX) {
    // Open general constraints next, then slots bound by implications.
    for (std::size_t w = 0; w < W && branch == UINT32_MAX; ++w) {
      Word m = imp_vars_[w] & ~assigned[w];
      if (open_general_) m |= general_support_[w] & ~assigned[w];
      if (m) branch = static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2);
    }
  }
  if (branch == UINT32_MAX) return emit(assigned, value);

  if (open_masks_mutation_ && mask_runs_ && open_runs_[depth + 1] != open_runs_[depth]) --open_runs_[depth + 1];
  // Frames never move: enumerate() sized the stack for the deepest branch.
  Word* a = stack_.data() + (depth + 1) * 2 * W;
  Word* v = a + W;
  for (std::uint32_t lit : {branch, branch ^ 1u}) {
    if (W == 1) {  // no memcpy call for one word
      a[0] = assigned[0];
      v[0] = value[0];
    } else {
      std::copy(assigned, assigned + W, a);
      std::copy(value, value + W, v);
    }
    // The branching literal is unassigned (propagate() found it open):
    // assign() without its test.
    assign_unassigned(a, v, lit / 128, Word{1} << (lit / 2 % 64), static_cast<int>(lit & 1u), queue_);
    if (!search(a, v, depth + 1)) return false;
  }
  return true;
}

bool MoveSearch::enumerate(const Word* fixed_mask, const Word* fixed_value, SolutionSink on_solution) {
  if (static_unsat_ || dynamic_unsat_) return true;
  const std::size_t W = words_;
  on_solution_ = &on_solution;
  // Each branch assigns a new slot, so the depth is at most slots_ + 1.
  if (stack_.size() < (slots_ + 2) * 2 * W) stack_.resize((slots_ + 2) * 2 * W);
  Word* assigned = stack_.data();
  Word* value = assigned + W;
  queue_.clear();
  for (std::size_t w = 0; w < W; ++w) {
    assigned[w] = fixed_mask ? fixed_mask[w] : 0;
    value[w] = fixed_mask ? (fixed_value[w] & fixed_mask[w]) : 0;
  }
  // Implications of the fixed values (only slots that have any are visited).
  for (std::size_t w = 0; w < W; ++w) {
    for (Word m = assigned[w] & value[w] & imp_from_pos_[w]; m; m &= m - 1)
      queue_.push_back(static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2));
    for (Word m = assigned[w] & ~value[w] & imp_from_neg_[w]; m; m &= m - 1)
      queue_.push_back(static_cast<std::uint32_t>((w * 64 + std::countr_zero(m)) * 2 + 1));
  }
  // The unit literals, static and per bundle, word by word: none may
  // contradict another or a fixed value. (The order in which the queue
  // then holds their implications changes nothing propagate() finds.)
  for (std::size_t w = 0; w < W; ++w) {
    const Word pos = static_unit_pos_[w] | unit_pos_[w], neg = static_unit_neg_[w] | unit_neg_[w];
    if ((pos & neg) | (pos & assigned[w] & ~value[w]) | (neg & assigned[w] & value[w])) return true;
  }
  for (std::size_t w = 0; w < W; ++w) {
    const Word pos = static_unit_pos_[w] | unit_pos_[w], neg = static_unit_neg_[w] | unit_neg_[w];
    const Word open = ~assigned[w];
    assign_unassigned(assigned, value, w, pos & open, 0, queue_);
    assign_unassigned(assigned, value, w, neg & open, 1, queue_);
  }
  if (product_applies_ < 0) {  // once per load
    if (W == 1 && !masks_ordered_ && !clauses_loaded_) load_dynamic_clauses();
    product_applies_ = product_mode_ != ProductMode::Joint && product_applies();
    const std::size_t masks = static_clause_masks_.size() + clause_masks_.size();
    mask_runs_ = W == 1 && static_masks_ordered_ && masks_ordered_ && masks >= kMaskRunsFrom;
    // Room for the deepest run: each branch assigns a new slot, so a search
    // is at most slots_ + 2 nodes deep, and a run is at most the root's.
    if (const std::size_t room = (slots_ + 2) * masks; mask_runs_ && open_masks_room_ < room) {
      open_masks_room_ = std::max(room, 2 * open_masks_room_);
      open_masks_.reset(new Mask[open_masks_room_]);
      if (!open_runs_) open_runs_.reset(new Mask*[slots_ + 3]);
      open_runs_[0] = open_masks_.get();
    }
  }
  if (product_applies_) return enumerate_product(assigned, value);
  return search(assigned, value, 0);
}

// Found once per load: evasion's searches of the system's x'-reading
// part are 18,000 searches of few loads, and networks loads its adjacency
// lists for a search or two (measuring them at each load was 0.5 % of it).
bool MoveSearch::product_applies() const {
  if (dnfs_.size() + static_dnfs_.size() < 2 || words_ != 1 || !static_clauses_.empty() || !clause_masks_.empty() ||
      !static_generals_.empty() || !generals_.empty() || imp_vars_[0])
    return false;
  Word seen = 0;
  for (int which = 0; which < 2; ++which) {
    for (const Dnf& d : which ? static_dnfs_ : dnfs_) {
      Word slots = 0;
      for (const Word *c = d.at, *end = c + 2 * d.cubes; c != end; c += 2) slots |= c[0] | c[1];
      if (d.cubes == 0 || (slots & seen)) return false;
      seen |= slots;
    }
  }
  return true;
}

// The root as search() takes it; then the first list's search from the
// root's state, and below each of its leaves the next list's, and so on.
bool MoveSearch::enumerate_product(Word* assigned, Word* value) {
  if (!propagate(assigned, value, queue_, 0)) {
    ++nodes_;
    return true;
  }
  if (dnf_branch_ == UINT32_MAX) {
    ++nodes_;
    return emit(assigned, value);
  }
  product_lists_.clear();
  for (const Dnf& d : dnfs_) product_lists_.emplace_back(&d, d.at);
  for (const Dnf& d : static_dnfs_) product_lists_.emplace_back(&d, d.at);
  if (product_mode_ == ProductMode::ReversedMutation) std::reverse(product_lists_.begin(), product_lists_.end());
  product_leaves_.clear();
  product_runs_.clear();
  product_root_assigned_ = assigned[0];
  product_root_value_ = value[0];
  return product(0, assigned[0], value[0]);
}

// The combined leaves below a leaf of lists 0..j-1 (`assigned`, `value`):
// each of list j's, in order, with those of the lists after it. search()
// counts a leaf of list j as the root of list j+1's search, and leaves
// each list watching what it watched at the leaf it stopped at.
bool MoveSearch::product(std::size_t j, Word assigned, Word value) {
  const Dnf& d = *product_lists_[j].first;
  std::size_t r = 0;
  while (r < product_runs_.size() && !(product_runs_[r].list == j && product_runs_[r].start_watch == d.watch)) ++r;
  if (r == product_runs_.size()) {
    ProductRun run{j, d.watch, 0, static_cast<std::uint32_t>(product_leaves_.size()), 0, 0};
    list_search(d, product_lists_[j].second, product_root_assigned_, product_root_value_, run.nodes);
    run.final_watch = d.watch;
    run.end = static_cast<std::uint32_t>(product_leaves_.size());
    product_runs_.push_back(run);
  }
  const ProductRun run = product_runs_[r];
  d.watch = run.final_watch;
  const bool last = j + 1 == product_lists_.size();
  std::uint64_t counted = 0;
  for (std::uint32_t i = run.first; i < run.end; ++i) {
    const ProductLeaf leaf = product_leaves_[i];
    nodes_ += leaf.nodes - counted - (last ? 0 : 1);
    counted = leaf.nodes;
    const Word a = assigned | leaf.assigned, v = value | leaf.value;
    if (!(last ? emit(&a, &v) : product(j + 1, a, v))) {
      d.watch = leaf.watch;
      return false;
    }
  }
  nodes_ += run.nodes - counted;
  return true;
}

// search() with list `d` alone (at cube words `cubes`): its leaves, in
// order, appended to product_leaves_.
void MoveSearch::list_search(const Dnf& d, const Word* cubes, Word assigned, Word value, std::uint64_t& nodes) {
  ++nodes;
  for (;;) {
    const Word unassigned = ~assigned;
    std::size_t first = 0;
    const CubeListState st =
        cube_list_state(cubes, d.cubes, d.watch, unassigned, assigned & value, assigned & ~value, first);
    if (st == CubeListState::Conflict) return;
    if (st == CubeListState::Satisfied) {
      product_leaves_.push_back({assigned, value, d.watch, nodes});
      return;
    }
    const Word* c = cubes + 2 * first;
    if (st == CubeListState::Open) {
      const std::uint32_t lit = cube_branch(c, unassigned);
      const Word slot = Word{1} << (lit / 2);
      list_search(d, cubes, assigned | slot, (lit & 1u) ? value : value | slot, nodes);
      list_search(d, cubes, assigned | slot, (lit & 1u) ? value | slot : value, nodes);
      return;
    }
    // Forced, as dnf_pass_one_word() assigns it.
    value |= c[0] & unassigned;
    assigned |= c[0] & unassigned;
    assigned |= c[1] & ~assigned;
    d.watch = first;
  }
}

}  // namespace gr1x::detail
