// MoveSearch (solver/src/move_search.cpp). Emission: the decision slots a
// solution leaves free take every value, in the order of a counter whose
// bit i is the i-th free slot, slots increasing across words. The order is
// part of the graph (state ids follow it), so a carry that skips a word or
// a subset stepped in the wrong order fails the comparison below. And the
// one-word clause pass (slot masks) must find what the literal loop of
// wider valuations finds, down to the branching literal: the same clauses
// over 12 slots searched with one word and with two give the same
// solutions in the same order; also for clauses whose literals do not
// increase (a PieceSource's renumbering), which the masks cannot order.
// The compiler's own masks are its clause lists', and cube lists branch as
// a plain reference search of the documented rule does. Cube lists alone
// over disjoint slots are searched one list at a time and emitted as the
// product of their leaves: that must give what the joint search gives,
// down to the node count and the cubes each list watches afterwards.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <random>
#include <vector>

#include "../../solver/src/move_search.hpp"

namespace gr1x {
namespace {

using detail::MoveSearch;
using detail::PieceCompiler;
using detail::Word;

TEST(MoveSearchEmit, FreeSlotsCountAcrossWordsInSlotOrder) {
  constexpr std::size_t kSlots = 200;
  const std::size_t W = (kSlots + 63) / 64;
  FormulaStore store;
  PieceCompiler compiler(store, kSlots);
  MoveSearch search(compiler, kSlots);
  // Slot 5 is fixed by a unit; the rest are free, spread over four words.
  search.add_static(compiler.pieces(store.var(5)));
  const std::vector<std::uint32_t> free = {0, 3, 63, 64, 100, 127, 128, 199};
  std::vector<std::uint32_t> decision = free;
  decision.push_back(5);
  search.set_decision_slots(decision);
  std::vector<std::vector<Word>> got;
  search.enumerate(nullptr, nullptr, [&](const Word* v) {
    got.emplace_back(v, v + W);
    return true;
  });
  ASSERT_EQ(got.size(), std::size_t{1} << free.size());
  for (std::size_t m = 0; m < got.size(); ++m) {
    std::vector<Word> want(W, 0);
    want[0] |= Word{1} << 5;
    for (std::size_t i = 0; i < free.size(); ++i)
      if ((m >> i) & 1u) want[free[i] / 64] |= Word{1} << (free[i] % 64);
    ASSERT_EQ(got[m], want) << "solution " << m;
  }
}

// A clause of `length` random literals over variables 0..11.
FormulaId random_clause(FormulaStore& store, std::mt19937& rng, std::size_t length) {
  std::vector<FormulaId> lits;
  for (std::size_t i = 0; i < length; ++i) {
    const FormulaId v = store.var(static_cast<VarId>(rng() % 12));
    lits.push_back(rng() % 2 ? store.negate(v) : v);
  }
  return store.disj(lits);
}

// The search branches on slots 0..11, in order.
void decide_on_first_twelve(MoveSearch& search) {
  std::vector<std::uint32_t> decision;
  for (std::uint32_t s = 0; s < 12; ++s) decision.push_back(s);
  search.set_decision_slots(decision);
}

// Every solution of random clauses over slots 0..11, in order, with
// valuations of `slots` slots: static clauses, and dynamic ones loaded per round.
// With `unordered`, the dynamic clauses are pieces made by hand, each with
// distinct slots in a random order. Three rounds in a row load the same
// pieces alone: their first, second and third load (the masks made for
// the search, then kept with the pieces, then copied from them).
std::vector<std::vector<Word>> solutions(std::size_t slots, std::uint32_t seed, bool unordered = false) {
  std::mt19937 rng(seed);
  FormulaStore store;
  PieceCompiler compiler(store, slots);
  MoveSearch search(compiler, slots);
  auto clause = [&](std::size_t length) { return random_clause(store, rng, length); };
  std::vector<FormulaId> fixed;
  for (int i = 0; i < 6; ++i) fixed.push_back(clause(2 + rng() % 3));
  search.add_static(compiler.pieces(store.conj(fixed)));
  decide_on_first_twelve(search);
  std::vector<std::vector<Word>> out;
  constexpr std::size_t kPieces = 20;
  std::vector<FormulaId> residuals;
  std::vector<detail::Pieces> made(kPieces);  // never moved: the pieces keep their masks
  for (std::size_t round = 0; round < 3 * kPieces; ++round) {
    search.reset_dynamic();
    const std::size_t at = round / 3;
    if (round % 3) {
      search.add_dynamic(unordered ? made[at] : compiler.pieces(residuals[at]));
    } else if (unordered) {
      detail::Pieces& p = made[at];
      p.unit_pos.assign((slots + 63) / 64, 0);
      p.unit_neg = p.unit_pos;
      for (int i = 0; i < 5; ++i) {
        std::vector<std::uint32_t> picked;
        for (std::uint32_t s = 0; s < 12; ++s) picked.push_back(s);
        std::shuffle(picked.begin(), picked.end(), rng);
        const auto length = static_cast<std::uint32_t>(3 + rng() % 3);
        p.clauses.push_back(length);
        for (std::uint32_t j = 0; j < length; ++j) p.clauses.push_back(picked[j] * 2 + static_cast<std::uint32_t>(rng() % 2));
      }
      search.add_dynamic(p);
    } else {
      std::vector<FormulaId> dynamic;
      for (int i = 0; i < 5; ++i) dynamic.push_back(clause(2 + rng() % 4));
      residuals.push_back(store.conj(dynamic));
      search.add_dynamic(compiler.pieces(residuals[at]));
    }
    search.enumerate(nullptr, nullptr, [&](const Word* v) {
      out.emplace_back(1, v[0]);
      return true;
    });
    out.emplace_back(1, ~Word{0});  // the round's end
  }
  return out;
}

TEST(MoveSearchClauses, OneWordMasksSearchAsTheLiteralLoop) {
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    for (bool unordered : {false, true}) {
      const auto one_word = solutions(12, seed, unordered), two_words = solutions(100, seed, unordered);
      ASSERT_EQ(one_word, two_words) << "seed " << seed << (unordered ? ", unordered clauses" : "");
      total += one_word.size();
    }
  }
  EXPECT_GT(total, 2000u);  // enough solutions that the order says something
}

// Compiled pieces and pieces whose clauses' literals do not increase in
// one load: with one word the search then reads the dynamic clauses as
// literals, made at the load's first search from every piece loaded (not
// copied at each add_dynamic()); they must search as two words do. The
// mutation leaves the compiled pieces' clauses out of that list.
std::vector<std::vector<Word>> mixed_solutions(std::size_t slots, std::uint32_t seed, bool mutation) {
  std::mt19937 rng(seed);
  FormulaStore store;
  PieceCompiler compiler(store, slots);
  MoveSearch search(compiler, slots);
  search.set_lazy_clauses_mutation(mutation);
  decide_on_first_twelve(search);
  std::vector<std::vector<Word>> out;
  constexpr std::size_t kRounds = 12;
  std::vector<detail::Pieces> made(kRounds);  // never moved: loaded pieces outlive their load
  for (std::size_t round = 0; round < kRounds; ++round) {
    detail::Pieces& p = made[round];
    p.unit_pos.assign((slots + 63) / 64, 0);
    p.unit_neg = p.unit_pos;
    for (int i = 0; i < 2; ++i) {
      std::vector<std::uint32_t> picked;
      for (std::uint32_t s = 0; s < 12; ++s) picked.push_back(s);
      std::shuffle(picked.begin(), picked.end(), rng);
      const auto length = static_cast<std::uint32_t>(3 + rng() % 2);
      p.clauses.push_back(length);
      for (std::uint32_t j = 0; j < length; ++j) p.clauses.push_back(picked[j] * 2 + static_cast<std::uint32_t>(rng() % 2));
    }
    std::vector<FormulaId> dynamic;
    for (int i = 0; i < 6; ++i) dynamic.push_back(random_clause(store, rng, 2 + rng() % 3));
    search.reset_dynamic();
    search.add_dynamic(compiler.pieces(store.conj(dynamic)));
    search.add_dynamic(p);
    search.enumerate(nullptr, nullptr, [&](const Word* v) {
      out.emplace_back(1, v[0]);
      return true;
    });
    out.emplace_back(1, ~Word{0});
  }
  return out;
}

TEST(MoveSearchClauses, MixedLoadsReadEveryPiecesClauses) {
  bool mutation_seen = false;
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const auto two_words = mixed_solutions(100, seed, false);
    ASSERT_EQ(mixed_solutions(12, seed, false), two_words) << "seed " << seed;
    mutation_seen = mutation_seen || mixed_solutions(12, seed, true) != two_words;
    total += two_words.size();
  }
  EXPECT_GT(total, 500u);
  EXPECT_TRUE(mutation_seen);
}

// With one-word valuations pieces() leaves a residual's clause lists to
// its mask parts until they are read (PieceCompiler::fill_lists()); made
// then, they must be what wider valuations file at once (literal codes do
// not depend on the width). The mutation makes a flat clause's literals
// from the mask's positive word alone.
std::size_t lists_mismatches(bool mutation, std::size_t& compared) {
  std::mt19937 rng(21);
  FormulaStore store;
  PieceCompiler narrow(store, 12), wide(store, 100);
  narrow.set_lists_mutation(mutation);
  auto literal = [&] {
    const FormulaId v = store.var(static_cast<VarId>(rng() % 12));
    return rng() % 2 ? store.negate(v) : v;
  };
  std::size_t bad = 0;
  for (int round = 0; round < 200; ++round) {
    std::vector<FormulaId> conjuncts;
    for (int i = 0; i < 4; ++i) {
      switch (rng() % 4) {
        case 0: conjuncts.push_back(store.disj(std::vector<FormulaId>{literal(), literal(), literal()})); break;
        case 1: conjuncts.push_back(store.disj(literal(), literal())); break;
        case 2: conjuncts.push_back(store.exclusive_or(literal(), literal())); break;
        default: conjuncts.push_back(store.disj(literal(), store.exclusive_or(literal(), literal())));
      }
    }
    const FormulaId r = store.conj(conjuncts);
    const detail::Pieces& a = narrow.pieces(r);
    const detail::Pieces& b = wide.pieces(r);
    if (a.unsatisfiable || b.unsatisfiable) continue;
    narrow.fill_lists(a);
    EXPECT_FALSE(a.lists_by_parts);
    ++compared;
    if (a.binary != b.binary || a.clauses != b.clauses) ++bad;
  }
  return bad;
}

TEST(MoveSearchClauses, ListsByPartsAreTheWideLists) {
  std::size_t compared = 0, mutated = 0;
  EXPECT_EQ(lists_mismatches(false, compared), 0u);
  EXPECT_GT(compared, 100u);
  EXPECT_GT(lists_mismatches(true, mutated), 0u);
}

// The clause masks of what PieceCompiler::pieces() compiles (one-word
// valuations, its conjuncts' masks and its flat clauses' by reference)
// must be what the clause lists say, binary clauses first, in the lists'
// order: masks of a conjunct filed out of order, or missing, fail here.
TEST(MoveSearchClauses, CompiledMasksAreTheClauseLists) {
  std::mt19937 rng(12);
  FormulaStore store;
  PieceCompiler compiler(store, 12);
  auto literal = [&] {
    const FormulaId v = store.var(static_cast<VarId>(rng() % 12));
    return rng() % 2 ? store.negate(v) : v;
  };
  std::size_t clauses = 0;
  for (int round = 0; round < 200; ++round) {
    // Flat clauses, and conjuncts that the CNF walk or a truth table
    // compiles (memoised: most are shared between residuals).
    std::vector<FormulaId> conjuncts;
    for (int i = 0; i < 4; ++i) {
      switch (rng() % 4) {
        case 0: conjuncts.push_back(store.disj(std::vector<FormulaId>{literal(), literal(), literal()})); break;
        case 1: conjuncts.push_back(store.exclusive_or(literal(), literal())); break;
        case 2: conjuncts.push_back(store.disj(store.conj(literal(), literal()), store.conj(literal(), literal()))); break;
        default: conjuncts.push_back(store.disj(literal(), store.exclusive_or(literal(), store.exclusive_or(literal(), literal()))));
      }
    }
    const detail::Pieces& p = compiler.pieces(store.conj(conjuncts));
    if (p.unsatisfiable) continue;
    ASSERT_TRUE(p.masks_by_parts);
    compiler.fill_lists(p);
    std::vector<std::pair<Word, Word>> want;
    auto add = [&](const std::uint32_t* lits, std::uint32_t n) {
      Word pos = 0, neg = 0;
      for (std::uint32_t j = 0; j < n; ++j) ((lits[j] & 1u) ? neg : pos) |= Word{1} << (lits[j] / 2);
      want.emplace_back(pos, neg);
    };
    for (const auto& [a, b] : p.binary) {
      const std::uint32_t lits[2] = {a, b};
      add(lits, 2);
    }
    for (std::size_t i = 0; i < p.clauses.size(); i += 1 + p.clauses[i]) add(p.clauses.data() + i + 1, p.clauses[i]);
    std::vector<std::pair<Word, Word>> got;
    compiler.append_clause_masks(p, got);
    ASSERT_EQ(got, want) << "round " << round;
    clauses += want.size();
  }
  EXPECT_GT(clauses, 1000u);
}

// Cube lists over groups of three slots whose cubes each assign the whole
// group (so a list is satisfied exactly when one cube is), searched as the
// documented rule says: propagate (a list with one live cube forces it),
// then branch on the first open list, per-bundle lists before static ones,
// on the first unassigned literal of its first live cube (positive slots
// first, the literal first, then its negation), and emit the free decision
// slots in counter order. propagate() notes that literal for search(): a
// stale or reordered one changes the order of the solutions.
void reference_search(const std::vector<std::vector<std::pair<Word, Word>>>& lists, Word decision, Word a, Word v,
                      std::vector<Word>& out) {
  for (bool forced = true; forced;) {
    forced = false;
    for (const auto& cubes : lists) {
      int alive = 0;
      const std::pair<Word, Word>* live = nullptr;
      bool satisfied = false;
      for (const auto& c : cubes) {
        if ((c.first & a & ~v) | (c.second & a & v)) continue;
        if (!((c.first | c.second) & ~a)) { satisfied = true; break; }
        if (alive++ == 0) live = &c;
      }
      if (satisfied) continue;
      if (alive == 0) return;
      if (alive == 1) {
        a |= (live->first | live->second);
        v |= live->first;
        forced = true;
      }
    }
  }
  for (const auto& cubes : lists) {
    bool satisfied = false;
    const std::pair<Word, Word>* live = nullptr;
    for (const auto& c : cubes) {
      if ((c.first & a & ~v) | (c.second & a & v)) continue;
      if (!((c.first | c.second) & ~a)) { satisfied = true; break; }
      if (!live) live = &c;
    }
    if (satisfied) continue;
    const Word pos = live->first & ~a, neg = live->second & ~a;
    const Word slot = Word{1} << std::countr_zero(pos ? pos : neg);
    for (bool value : {pos != 0, pos == 0}) reference_search(lists, decision, a | slot, value ? v | slot : v, out);
    return;
  }
  const Word free = decision & ~a;
  Word sub = 0;
  do {
    out.push_back(v | sub);
    sub = (sub - free) & free;
  } while (sub);
}

TEST(MoveSearchCubes, BranchesOnTheFirstOpenListsFirstLiveCube) {
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    FormulaStore store;
    PieceCompiler compiler(store, 12);
    MoveSearch search(compiler, 12);
    // Groups of slots 0–2, 3–5, 6–8 (slots 9–11 stay free); each list is 3
    // to 5 of the group's 8 assignments, too many for a CNF. The reference
    // reads the cubes from the pieces, in the order the store keeps them.
    auto cube_list = [&](std::uint32_t group) {
      std::vector<std::uint32_t> rows = {0, 1, 2, 3, 4, 5, 6, 7};
      std::shuffle(rows.begin(), rows.end(), rng);
      rows.resize(3 + rng() % 3);
      std::vector<FormulaId> disjuncts;
      for (std::uint32_t row : rows) {
        std::vector<FormulaId> lits;
        for (std::uint32_t i = 0; i < 3; ++i) {
          const FormulaId x = store.var(static_cast<VarId>(3 * group + i));
          lits.push_back((row >> i) & 1u ? x : store.negate(x));
        }
        disjuncts.push_back(store.conj(lits));
      }
      return store.disj(disjuncts);
    };
    auto cubes_of = [](const detail::Pieces& p) {
      EXPECT_EQ(p.dnfs.size(), 1u);
      std::vector<std::pair<Word, Word>> cubes;
      for (std::size_t i = 0; i + 1 < p.dnfs[0].size(); i += 2) cubes.emplace_back(p.dnfs[0][i], p.dnfs[0][i + 1]);
      return cubes;
    };
    std::vector<std::uint32_t> groups = {0, 1, 2};
    std::shuffle(groups.begin(), groups.end(), rng);
    const detail::Pieces& fixed = compiler.pieces(cube_list(groups[0]));
    search.add_static(fixed);
    const auto static_cubes = cubes_of(fixed);
    search.set_decision_slots(std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
    for (int round = 0; round < 4; ++round) {
      std::vector<FormulaId> parts = {cube_list(groups[1]), cube_list(groups[2])};
      if (round % 2) std::swap(parts[0], parts[1]);
      search.reset_dynamic();
      std::vector<std::vector<std::pair<Word, Word>>> lists;
      for (FormulaId f : parts) {
        search.add_dynamic(compiler.pieces(f));
        lists.push_back(cubes_of(compiler.pieces(f)));
      }
      lists.push_back(static_cubes);
      std::vector<Word> got, want;
      search.enumerate(nullptr, nullptr, [&](const Word* v) {
        got.push_back(v[0]);
        return true;
      });
      reference_search(lists, 0xFFF, 0, 0, want);
      ASSERT_EQ(got, want) << "seed " << seed << " round " << round;
      total += got.size();
    }
  }
  EXPECT_GT(total, 5000u);
}

// Lists of 2 to 4 cubes of 1 to 3 literals each over groups of slots (0–2,
// 3–5, 6–8; 9–11 stay free): cubes overlap, so which one a list watches
// changes what the next search branches on. One static list, whose watch
// carries over from round to round, and two or three per bundle, some with
// a unit on one of their slots; the product and the joint search are
// loaded alike and compared round after round, each round searched twice.
// Searching the lists in the wrong nesting must show.
std::vector<std::uint64_t> product_rounds(MoveSearch::ProductMode mode, std::uint32_t seed) {
  std::mt19937 rng(seed);
  FormulaStore store;
  PieceCompiler compiler(store, 12);
  MoveSearch search(compiler, 12);
  search.set_product_mode(mode);
  auto cube_list = [&](std::uint32_t group) {
    detail::Pieces p;
    p.unit_pos.assign(1, 0);
    p.unit_neg.assign(1, 0);
    p.dnfs.emplace_back();
    for (std::uint32_t k = 0, cubes = 2 + static_cast<std::uint32_t>(rng() % 3); k < cubes; ++k) {
      Word pos = 0, neg = 0;
      for (const auto lits = static_cast<int>(1 + rng() % 3); std::popcount(pos | neg) < lits;) {
        const Word slot = Word{1} << (3 * group + rng() % 3);
        if (!((pos | neg) & slot)) (rng() % 2 ? neg : pos) |= slot;
      }
      p.dnfs.back().push_back(pos);
      p.dnfs.back().push_back(neg);
    }
    if (rng() % 4 == 0) (rng() % 2 ? p.unit_neg : p.unit_pos)[0] |= Word{1} << (3 * group + rng() % 3);
    return p;
  };
  std::vector<std::uint32_t> groups = {0, 1, 2};
  std::shuffle(groups.begin(), groups.end(), rng);
  const detail::Pieces fixed = cube_list(groups[0]);
  search.add_static(fixed);
  search.set_decision_slots(std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
  std::vector<std::uint64_t> out;
  std::vector<detail::Pieces> dynamic;
  for (int round = 0; round < 6; ++round) {
    dynamic.clear();
    dynamic.push_back(cube_list(groups[1]));
    if (round % 3) dynamic.push_back(cube_list(groups[2]));
    if (round % 3 == 2) {  // two lists over one group, each with its own slot
      dynamic.push_back(cube_list(groups[1]));
      for (std::size_t i = dynamic.size() - 2; i < dynamic.size(); ++i) {
        const Word keep = Word{7} << (3 * groups[1]) & (i + 2 == dynamic.size() ? ~(Word{1} << (3 * groups[1])) : Word{1} << (3 * groups[1]));
        for (Word& w : dynamic[i].dnfs[0]) w &= keep;
        dynamic[i].unit_pos[0] &= keep;
        dynamic[i].unit_neg[0] &= keep;
      }
    }
    search.reset_dynamic();
    for (const detail::Pieces& p : dynamic) search.add_dynamic(p);
    for (int again = 0; again < 2; ++again) {
      search.enumerate(nullptr, nullptr, [&](const Word* v) {
        out.push_back(v[0]);
        return true;
      });
      out.push_back(~Word{0} - search.search_nodes());  // the search's end
    }
  }
  return out;
}

TEST(MoveSearchProduct, DisjointListsSearchAsTheJointSearch) {
  bool mutation_seen = false;
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    const auto joint = product_rounds(MoveSearch::ProductMode::Joint, seed);
    ASSERT_EQ(product_rounds(MoveSearch::ProductMode::Product, seed), joint) << "seed " << seed;
    mutation_seen = mutation_seen || product_rounds(MoveSearch::ProductMode::ReversedMutation, seed) != joint;
    total += joint.size();
  }
  EXPECT_TRUE(mutation_seen);
  EXPECT_GT(total, 20000u);
}


// One round of the rounds tests below, over slots 0..11: the round's
// clauses `dynamic`, `fixed` random slots fixed to random values, then
// the round's solutions and its node count appended to `out`.
void search_round(MoveSearch& search, PieceCompiler& compiler, FormulaStore& store, std::mt19937& rng,
                  std::size_t slots, const std::vector<FormulaId>& dynamic, int fixed,
                  std::vector<std::uint64_t>& out) {
  search.reset_dynamic();
  search.add_dynamic(compiler.pieces(store.conj(dynamic)));
  const std::size_t W = (slots + 63) / 64;
  std::vector<Word> mask(W, 0), value(W, 0);
  for (int i = 0; i < fixed; ++i) {
    const auto s = static_cast<std::uint32_t>(rng() % 12);
    mask[0] |= Word{1} << s;
    if (rng() % 2) value[0] |= Word{1} << s;
  }
  search.enumerate(mask.data(), value.data(), [&](const Word* v) {
    out.push_back(v[0]);
    return true;
  });
  out.push_back(~Word{0} - search.search_nodes());  // the round's end
}

// Static binary clauses are implications, propagated with one-word
// valuations by a loop of their own (no loop over words); the one-word
// clause and cube passes test a pair of masks at once (PairTest). Chains
// of implications from fixed values, units and branches, with clauses and
// cube lists per bundle, must search with one word as with two: the same
// solutions in the same order and the same node count, round by round.
std::vector<std::uint64_t> implication_rounds(std::size_t slots, std::uint32_t seed) {
  std::mt19937 rng(seed);
  FormulaStore store;
  PieceCompiler compiler(store, slots);
  MoveSearch search(compiler, slots);
  auto literal = [&] {
    const FormulaId v = store.var(static_cast<VarId>(rng() % 12));
    return rng() % 2 ? store.negate(v) : v;
  };
  auto cube_list = [&] {
    const auto group = static_cast<VarId>(3 * (rng() % 4));
    std::vector<FormulaId> disjuncts;
    for (std::uint32_t k = 0, cubes = 3 + static_cast<std::uint32_t>(rng() % 3); k < cubes; ++k) {
      std::vector<FormulaId> lits;
      for (VarId i = 0; i < 3; ++i) {
        const FormulaId x = store.var(group + i);
        lits.push_back(rng() % 2 ? x : store.negate(x));
      }
      disjuncts.push_back(store.conj(lits));
    }
    return store.disj(disjuncts);
  };
  std::vector<FormulaId> fixed;
  for (int i = 0; i < 10; ++i) fixed.push_back(store.disj(std::vector<FormulaId>{literal(), literal()}));
  if (seed % 2) fixed.push_back(cube_list());
  search.add_static(compiler.pieces(store.conj(fixed)));
  decide_on_first_twelve(search);
  std::vector<std::uint64_t> out;
  for (int round = 0; round < 8; ++round) {
    std::vector<FormulaId> dynamic = {store.disj(std::vector<FormulaId>{literal(), literal(), literal()})};
    if (round % 2) dynamic.push_back(cube_list());
    if (round % 3 == 0) dynamic.push_back(literal());
    search_round(search, compiler, store, rng, slots, dynamic, round % 3, out);
  }
  return out;
}

TEST(MoveSearchImplications, OneWordSearchesAsTwoWords) {
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    const auto one_word = implication_rounds(12, seed);
    ASSERT_EQ(one_word, implication_rounds(100, seed)) << "seed " << seed;
    total += one_word.size();
  }
  EXPECT_GT(total, 20000u);
}

}  // namespace
}  // namespace gr1x

namespace gr1x {
namespace {

// Below its root a one-word search passes over the clauses its parent
// left open alone (MoveSearch's runs of open clause masks): random static
// and per-round clauses, long enough for the runs, searched from random
// fixed values with one word and with two (no runs) must give the same
// solutions in the same order and the same node count; a node handing its
// children its open clauses but the last (the mutation) must not.
std::vector<std::uint64_t> clause_run_rounds(std::size_t slots, std::uint32_t seed, bool mutation) {
  std::mt19937 rng(seed);
  FormulaStore store;
  PieceCompiler compiler(store, slots);
  MoveSearch search(compiler, slots);
  search.set_open_masks_mutation(mutation);
  auto clause = [&](std::size_t length) { return random_clause(store, rng, length); };
  std::vector<FormulaId> fixed;
  for (int i = 0; i < 4; ++i) fixed.push_back(clause(3 + rng() % 2));
  search.add_static(compiler.pieces(store.conj(fixed)));
  decide_on_first_twelve(search);
  std::vector<std::uint64_t> out;
  for (int round = 0; round < 10; ++round) {
    std::vector<FormulaId> dynamic;
    for (int i = 0, n = 4 + static_cast<int>(rng() % 6); i < n; ++i) dynamic.push_back(clause(2 + rng() % 3));
    search_round(search, compiler, store, rng, slots, dynamic, round % 3, out);
  }
  return out;
}

TEST(MoveSearchClauses, OpenClauseRunsSearchAsFullPasses) {
  bool mutation_seen = false;
  std::size_t total = 0;
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    const auto two_words = clause_run_rounds(100, seed, false);
    ASSERT_EQ(clause_run_rounds(12, seed, false), two_words) << "seed " << seed;
    mutation_seen = mutation_seen || clause_run_rounds(12, seed, true) != two_words;
    total += two_words.size();
  }
  EXPECT_TRUE(mutation_seen);
  EXPECT_GT(total, 20000u);
}

}  // namespace
}  // namespace gr1x
