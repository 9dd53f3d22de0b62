// Internal: the game of a spec that differs from the previous one by memory
// members, built from the previous game without the move search
// (resolve.cpp, docs/design.md §11 "Memory members: the product").
//
// A memory member is a new output m whose only new transition constraint is
// a ρs conjunct m' ↔ u, u over the current values of every variable and the
// next values of the old ones. With ρe unchanged and the old ρs conjuncts
// all still there, the new game is the product of the previous game with a
// deterministic monitor: state (s, m), and each edge s → t of a choice
// becomes (s, m) → (t, u(m, s, t)). The environment's choices stay: ρe does
// not read m, and for each old answer exactly one value of m' fits. A new
// bundle is an old bundle split by the new key variables (the memory bits,
// and any current variable the update or a new edge goal reads that did not
// key the previous bundles).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gr1x/game.hpp"
#include "gr1x/spec.hpp"
#include "resolve_labels.hpp"

namespace gr1x::enumeration {

// New output `var` follows m' = update (negated: m' = ¬update); `update` is
// a formula of the next spec's store.
struct MemoryUpdate {
  VarId var = 0;
  FormulaId update = 0;
  bool negated = false;
};

// The product's structure and initial states (goals are left empty), and
// what each product state and choice extends. Product state p is the p-th
// pair (s, m) of `pairs`, bit (s << memory_bits) | m, in bit order (so
// rank[w] is the id of the first pair of word w); product bundle b's
// choices are previous bundle bundle_origin[b]'s, in order. (Per-state and
// per-choice origin arrays would be written, and their memory touched,
// for a lift that these answer as fast.)
struct ProductGame {
  GameGraph game;
  Bitset pairs;                          // over previous state × memory
  std::vector<std::uint32_t> rank;       // pairs.num_words() + 1
  std::size_t memory_bits = 0;
  std::vector<BundleId> bundle_origin;   // product bundle → previous bundle
};

// Goal `goal` of the previous game on the product (a formula that does not
// read the memory has the same value on (s, m) as on s, and on an edge as
// on the edge it extends).
Goal lift_goal(const Goal& goal, const GameGraph& previous, const ProductGame& product);
// A set of previous's states on the product: (s, m) is in when s is.
// (The mutation, for a test: the words a range of pairs shares with its
// neighbours written by plain stores, so that one range's bits replace the
// other's.)
Bitset lift_states(const Bitset& states, const ProductGame& product, bool mutation_plain_ends = false);
// The product's states whose memory bit j (memory member j) is true.
Bitset memory_column(const ProductGame& product, std::size_t j);

// What a test may break on purpose (detail::ResolveMutation): the equality
// checks must catch each.
enum class ProductMutation : std::uint8_t {
  None,
  WrongUpdateOnOneEdge,  // m' flipped on the first edge whose update is not constant
  WrongInitialMemory,    // the initial states' memory bits flipped
  WrongPredecessors,     // the predecessor lists read only the first product bundle over each previous bundle
  WrongMemoryTable,      // the predecessor scan's memory table read at the complement of the sets' bits at t
  PrescanMiscount,       // the predecessor scan's pre-scan (of a range another thread took) one entry short
  BundleNumbersReversed, // state → bundle reads the bundles' numbering (by key, after the sweep) reversed
  BundleListsAnyMemory,  // bundle → states read off the previous lists with every memory value, not the key's
  GatherOneMemory,       // the predecessor scan gathers every entry of t as memory value 0
};

// Builds the product of `previous` (a game whose first `previous_vars`
// variables are next's old ones) with the monitor of `updates`, over the
// states that next's initial states reach. `previous_key` is the key mask
// previous's bundles are split by (or contained in). Returns false, with
// `why`, when the product is not next's game or cannot be built here:
// another state mask (merged states), an update that reads a next value a
// merged state does not keep or a new output's next value, an initial
// state outside previous, too many new key bits, or the memory budget.
// Sets `masks` to next's. With `memory_init` (θe unchanged, and θs the
// previous θs plus these conjuncts, which read only the memory), the
// initial states are previous's, each with every memory value they allow;
// else θe and θs are enumerated and looked up in previous.
// `previous_columns` are previous's (StateColumns): an update's residual
// is evaluated on them, word-wise, once per residual.
bool build_memory_product(const Spec& next, const BuildOptions& options, const GameGraph& previous,
                          std::size_t previous_vars, const std::vector<std::uint64_t>& previous_key,
                          const std::vector<MemoryUpdate>& updates, const std::vector<FormulaId>* memory_init,
                          StateColumns& previous_columns, ProductGame& out, SpecMasks& masks, std::string& why,
                          ProductMutation mutation = ProductMutation::None);

}  // namespace gr1x::enumeration
