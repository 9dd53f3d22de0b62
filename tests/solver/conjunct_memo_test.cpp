// PieceCompiler's conjunct memo (solver/src/move_search.cpp): a residual's
// pieces are assembled from its conjuncts' memoised pieces. Equality is the
// law: every residual compiled by one compiler that has seen many residuals
// sharing conjuncts must give exactly the pieces a fresh compiler gives it
// alone (clauses, implications, cubes, and general programs compared by
// their code). The mutation (the memo answering with the next entry) must
// be caught by the same comparison.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "../../solver/src/move_search.hpp"

namespace gr1x {
namespace {

using detail::PieceCompiler;
using detail::Pieces;
using detail::Program;

constexpr std::size_t kSlots = 9;

// Bit i of x + k, x = slots 0..bits-1, k a constant: water_reservoir's level
// adders once the current level is known (a carry chain of And/Or/Xor).
FormulaId sum_bit(FormulaStore& s, unsigned k, std::size_t i) {
  FormulaId carry = s.constant(false);
  FormulaId bit = s.constant(false);
  for (std::size_t j = 0; j <= i; ++j) {
    const FormulaId x = s.var(static_cast<VarId>(j));
    const FormulaId c = s.constant((k >> j) & 1u);
    const FormulaId xs[3] = {x, c, carry};
    bit = s.exclusive_or(s.exclusive_or(x, c), carry);
    const FormulaId pairs[3] = {s.conj(xs[0], xs[1]), s.conj(xs[0], xs[2]), s.conj(xs[1], xs[2])};
    carry = s.disj(pairs);
  }
  return bit;
}

FormulaId literal(FormulaStore& s, std::mt19937& rng) {
  const FormulaId v = s.var(static_cast<VarId>(rng() % kSlots));
  return rng() % 2 ? s.negate(v) : v;
}

// Conjuncts of every kind the compiler tells apart: small CNFs, cube
// disjunctions, truth tables (support <= 6), general programs (support 7+).
std::vector<FormulaId> conjunct_pool(FormulaStore& s, std::mt19937& rng) {
  std::vector<FormulaId> pool;
  for (unsigned k = 0; k < 6; ++k)
    for (std::size_t i = 0; i < 8; ++i) {
      const FormulaId b = sum_bit(s, k * 37 + 5, i);
      pool.push_back((k + i) % 2 ? s.negate(b) : b);
    }
  for (int n = 0; n < 12; ++n) {  // cubes
    std::vector<FormulaId> cubes;
    for (int c = 0; c < 4; ++c) {
      const FormulaId lits[3] = {literal(s, rng), literal(s, rng), literal(s, rng)};
      cubes.push_back(s.conj(lits));
    }
    pool.push_back(s.disj(cubes));
  }
  for (int n = 0; n < 12; ++n) {  // an implication onto an xor, small support
    const FormulaId a = s.disj(literal(s, rng), literal(s, rng));
    pool.push_back(s.implies(a, s.exclusive_or(literal(s, rng), literal(s, rng))));
  }
  return pool;
}

bool same_program(const Program& a, const Program& b) {
  if (a.code.size() != b.code.size() || a.kids != b.kids) return false;
  for (std::size_t i = 0; i < a.code.size(); ++i)
    if (a.code[i].op != b.code[i].op || a.code[i].arg != b.code[i].arg || a.code[i].arity != b.code[i].arity)
      return false;
  return true;
}

// pieces() with its clause lists made (one-word valuations leave them to
// the mask parts until read: PieceCompiler::fill_lists()).
const Pieces& filled(PieceCompiler& c, FormulaId r) {
  const Pieces& p = c.pieces(r);
  c.fill_lists(p);
  return p;
}

bool same_pieces(const PieceCompiler& ca, const Pieces& a, const PieceCompiler& cb, const Pieces& b) {
  if (a.unsatisfiable != b.unsatisfiable || a.unit_pos != b.unit_pos || a.unit_neg != b.unit_neg ||
      a.binary != b.binary || a.clauses != b.clauses || a.dnfs != b.dnfs || a.generals.size() != b.generals.size())
    return false;
  for (std::size_t i = 0; i < a.generals.size(); ++i)
    if (!same_program(ca.general(a.generals[i]), cb.general(b.generals[i]))) return false;
  return true;
}

// 200 random conjunctions of 1 to 6 conjuncts of the pool, many sharing
// conjuncts.
std::vector<FormulaId> conjunctions_of(FormulaStore& store, const std::vector<FormulaId>& pool, std::mt19937& rng) {
  std::vector<FormulaId> residuals;
  for (int r = 0; r < 200; ++r) {
    std::vector<FormulaId> kids;
    const std::size_t n = 1 + rng() % 6;
    for (std::size_t i = 0; i < n; ++i) kids.push_back(pool[rng() % pool.size()]);
    residuals.push_back(store.conj(kids));
  }
  return residuals;
}

// Residuals: random conjunctions over the pool, many sharing conjuncts.
// Returns how many of them the memoised compiler got differently from a
// fresh compile.
std::size_t mismatches(bool mutation, std::size_t* compared_kinds = nullptr) {
  std::mt19937 rng(14);
  FormulaStore store;
  const std::vector<FormulaId> pool = conjunct_pool(store, rng);
  const std::vector<FormulaId> residuals = conjunctions_of(store, pool, rng);
  PieceCompiler memoised(store, kSlots);
  memoised.set_memo_mutation(mutation);
  std::size_t bad = 0, dnfs = 0, generals = 0, clauses = 0;
  for (FormulaId r : residuals) {
    const Pieces got = filled(memoised, r);  // a copy: later compiles may move the memo
    PieceCompiler fresh(store, kSlots);
    const Pieces& want = filled(fresh, r);
    // The slots gathered while assembling are the ones the pieces mention.
    Pieces walked_copy = got;
    walked_copy.slots_at = Pieces::kNoSlots;
    std::vector<detail::Word> kept(1, 0), walked(1, 0);
    memoised.mentioned_slots(got, kept.data());
    memoised.mentioned_slots(walked_copy, walked.data());
    if (!same_pieces(memoised, got, fresh, want) || kept != walked) ++bad;
    dnfs += !want.dnfs.empty();
    generals += !want.generals.empty();
    clauses += !want.clauses.empty() || !want.binary.empty();
  }
  if (compared_kinds) *compared_kinds = (dnfs > 0) + (generals > 0) + (clauses > 0);
  return bad;
}

TEST(ConjunctMemo, SameWhatAFreshCompileGives) {
  std::size_t kinds = 0;
  EXPECT_EQ(mismatches(false, &kinds), 0u);
  EXPECT_EQ(kinds, 3u);  // cubes, general programs and clauses all compared
}

TEST(ConjunctMemo, AWrongEntryIsCaught) { EXPECT_GT(mismatches(true), 0u); }

// Pieces live in their compiler's arena; take_pieces() hands the next
// build copies that must outlive the compiler (PieceCache keeps them across
// builds). Pieces moved out instead would point into the freed arena, which
// the allocations after it overwrite.
TEST(ConjunctMemo, TakenPiecesOutliveTheirCompiler) {
  std::mt19937 rng(15);
  FormulaStore store;
  const std::vector<FormulaId> pool = conjunct_pool(store, rng);
  const std::vector<FormulaId> residuals = conjunctions_of(store, pool, rng);
  std::vector<std::int32_t> index;
  std::vector<Pieces> taken;
  std::vector<bool> reusable;
  {
    auto compiler = std::make_unique<PieceCompiler>(store, kSlots);
    for (FormulaId r : residuals) compiler->pieces(r);
    compiler->take_pieces(index, taken, reusable);
  }
  std::vector<std::vector<unsigned char>> overwrite;
  for (std::size_t bytes = 1024; bytes <= (std::size_t{1} << 20); bytes += bytes / 2)
    for (int k = 0; k < 4; ++k) overwrite.emplace_back(bytes, static_cast<unsigned char>(0xA5));
  PieceCompiler again(store, kSlots);  // the same compiles in the same order: the same program ids
  std::size_t bad = 0;
  for (FormulaId r : residuals) {
    ASSERT_LT(r, index.size());
    ASSERT_GE(index[r], 0);
    if (!same_pieces(again, taken[static_cast<std::size_t>(index[r])], again, filled(again, r))) ++bad;
  }
  EXPECT_EQ(bad, 0u);
}


// compile_pieces() files a residual in two passes (units and counts, then
// each list made at its size and filled): its lists must be its conjuncts'
// own, concatenated in the walk's order (the last child first), with
// clauses of literals (filed as they are) between memoised conjuncts.
// Checked against each child compiled alone by a fresh compiler. Breaking
// the fill (flat clauses after the conjuncts, or a conjunct's lists
// appended twice) fails it.
TEST(ConjunctMemo, ResidualListsAreItsChildrensInWalkOrder) {
  std::mt19937 rng(16);
  FormulaStore store;
  std::vector<FormulaId> pool = conjunct_pool(store, rng);
  for (int n = 0; n < 24; ++n) {  // clauses of literals, two to four of them
    std::vector<FormulaId> lits;
    for (std::size_t i = 0, k = 2 + rng() % 3; i < k; ++i) lits.push_back(literal(store, rng));
    pool.push_back(store.disj(lits));
  }
  PieceCompiler memoised(store, kSlots);
  std::size_t bad = 0, compared = 0, mixed = 0;
  for (int r = 0; r < 300; ++r) {
    std::vector<FormulaId> kids;
    for (std::size_t i = 0, n = 2 + rng() % 6; i < n; ++i) kids.push_back(pool[rng() % pool.size()]);
    const FormulaId residual = store.conj(kids);
    if (store.node(residual).op != Op::And) continue;
    const Pieces got = filled(memoised, residual);
    if (got.unsatisfiable) continue;
    Pieces want;
    want.unit_pos.assign(1, 0);
    want.unit_neg.assign(1, 0);
    bool flat = false, other = false;
    const auto span = store.children(residual);
    const std::vector<FormulaId> children(span.begin(), span.end());
    for (auto k = children.rbegin(); k != children.rend(); ++k) {
      PieceCompiler alone(store, kSlots);
      const Pieces& c = filled(alone, *k);
      want.unit_pos[0] |= c.unit_pos[0];
      want.unit_neg[0] |= c.unit_neg[0];
      want.binary.insert(want.binary.end(), c.binary.begin(), c.binary.end());
      want.clauses.insert(want.clauses.end(), c.clauses.begin(), c.clauses.end());
      for (const auto& d : c.dnfs) want.dnfs.emplace_back(d.begin(), d.end());
      const bool is_flat = store.node(*k).op == Op::Or && c.dnfs.empty() && c.generals.empty();
      flat = flat || (is_flat && (!c.binary.empty() || !c.clauses.empty()));
      other = other || !is_flat;
    }
    ++compared;
    mixed += flat && other;
    if (got.unit_pos != want.unit_pos || got.unit_neg != want.unit_neg || got.binary != want.binary ||
        got.clauses != want.clauses || got.dnfs != want.dnfs)
      ++bad;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(compared, 100u);
  EXPECT_GT(mixed, 20u);  // flat clauses and memoised conjuncts in one residual
}

}  // namespace
}  // namespace gr1x
