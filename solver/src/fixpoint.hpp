// Internal: the counter-based GR(1) fixpoint shared by the sequential and the
// parallel engine.
//
// Both engines compute W = νZ. ∧_j μY. ∨_i νX. cpre((Js_j ∧ Z) ∨ Y ∨ (¬Je_i ∧ X))
// with the same plan (winning_region() below):
//   * νZ goal by goal: Z ← Z ∩ μY_j(Z), round-robin over j, until n goals in a
//     row leave Z unchanged. Sound: the iterates decrease and stay above the
//     gfp (monotonicity), and the final Z satisfies Z ⊆ μY_j(Z) for every j,
//     so it is a post-fixpoint of the full operator, i.e. below the gfp.
//   * μY_j as an attractor (Y ∪ cpre(Js_j ∧ Z ∨ Y), closed with per-bundle
//     counters of not-yet-good choices), interleaved with the νX_i rounds:
//     each round adds X_i(Y) \ Y and the attractor is closed again on top.
//     Every such step stays below the lfp (each adds a subset of f(Y)), and we
//     stop once no νX_i adds a state, i.e. f(Y) ⊆ Y: then Y is the lfp.
//   * νX_i as the dual, removing states: per-choice counters of successors
//     still in X through ¬Je_i edges; a choice at 0 (with no edge into the
//     target or Y) makes its bundle bad and all its states leave X.
// The engines differ only in how they drive these steps: the sequential one
// with worklists, the parallel one with bundle sweeps (below) and then, where
// those stall, sweeps or frontiers (direction-optimizing). The per-item steps are written once here, parameterised by a
// synchronisation policy (Serial or Atomic).
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <unordered_map>
#include <vector>

#if defined(__BMI2__)
#include <immintrin.h>
#endif

#include "gr1x/game.hpp"
#include "gr1x/solver.hpp"
#include "progress.hpp"

namespace gr1x::fixpoint {

// ---------------------------------------------------------------------------
// Synchronisation policies: the same step code runs single-threaded (plain
// loads and stores) or inside a parallel sweep (relaxed atomics; the sweeps
// are separated by the TBB join, which orders them).

struct Serial {
  static bool test(const Bitset& set, std::size_t i) { return set.test(i); }
  // Sets bit i; true when this call changed it.
  static bool claim(Bitset& set, std::size_t i) {
    if (set.test(i)) return false;
    set.set(i);
    return true;
  }
  // Clears bit i; true when this call changed it.
  static bool release(Bitset& set, std::size_t i) {
    if (!set.test(i)) return false;
    set.reset(i);
    return true;
  }
  // Decrements and returns the new value.
  template <class Counter>
  static Counter decrement(Counter& c) { return --c; }
};

struct Atomic {
  static bool test(const Bitset& set, std::size_t i) { return set.atomic_test(i); }
  // The plain pre-check skips the read-modify-write (a locked instruction)
  // in the common case that the bit is already set.
  static bool claim(Bitset& set, std::size_t i) { return !set.atomic_test(i) && set.atomic_set(i); }
  static bool release(Bitset& set, std::size_t i) {
    std::atomic_ref<Bitset::Word> word(set.word(i / Bitset::kBits));
    const Bitset::Word bit = Bitset::Word{1} << (i % Bitset::kBits);
    return (word.load(std::memory_order_relaxed) & bit) &&
           (word.fetch_and(~bit, std::memory_order_relaxed) & bit);
  }
  template <class Counter>
  static Counter decrement(Counter& c) {
    return static_cast<Counter>(std::atomic_ref<Counter>(c).fetch_sub(1, std::memory_order_relaxed) - 1);
  }
};

// ---------------------------------------------------------------------------
// Goals on edges.

// The attractor target of system goal j: the edges on which Js_j holds and
// whose successor is in Z.
class SysTarget {
 public:
  SysTarget(const Goal& goal, const Bitset& z) : goal_(goal), z_(z) {
    if (goal.kind == Goal::Kind::State) goal_in_z_ = goal.states & z;
  }
  bool holds(EdgeId e, StateId t) const {
    return goal_.kind == Goal::Kind::State ? goal_in_z_.test(t) : goal_.edges.test(e) && z_.test(t);
  }
  // State goals: the target states Js_j ∩ Z (then holds(e, t) is a test of
  // t alone); nullptr for edge goals.
  const Bitset* states() const { return goal_.kind == Goal::Kind::State ? &goal_in_z_ : nullptr; }
  // The goal and Z, for engines that build the target their own way
  // (graphblas: an edge goal is a matrix of its edges, times Z).
  const Goal& goal() const { return goal_; }
  const Bitset& z() const { return z_; }

 private:
  const Goal& goal_;
  const Bitset& z_;
  Bitset goal_in_z_;  // State goals: Js_j ∩ Z, so that an edge costs one test
};

// ¬Je_i on edge e (into t): the edges along which the system may wait in X.
inline bool violates(const Goal& env_goal, EdgeId e, StateId t) {
  return env_goal.kind == Goal::Kind::State ? !env_goal.states.test(t) : !env_goal.edges.test(e);
}

// True when the goal holds on every edge: then ¬Je_i is empty, νX_i is just
// cpre(target ∨ Y), which the attractor already contains, and the round is
// skipped.
bool holds_on_every_edge(const GameGraph& game, const Goal& goal);

// The edge behind each entry of game.pred_choices (aligned with it): needed
// only when an env goal labels edges, because then a state leaving X lowers
// a choice's counter only if that particular edge violates Je_i.
std::vector<EdgeId> predecessor_edges(const GameGraph& game);

// The largest counter value the engines need: choices per bundle (attractor)
// and successors per choice (νX).
std::size_t max_degree(const GameGraph& game);

// Calls f with a value of the narrowest unsigned type that holds every
// counter: narrow counters keep the per-choice array small and in cache.
template <class F>
decltype(auto) with_counter_type(const GameGraph& game, F&& f) {
  const std::size_t d = max_degree(game);
  if (d <= std::numeric_limits<std::uint8_t>::max()) return f(std::uint8_t{});
  if (d <= std::numeric_limits<std::uint16_t>::max()) return f(std::uint16_t{});
  return f(std::uint32_t{});
}

// ---------------------------------------------------------------------------
// The engines' sets, outside the immutable graph.

template <class Counter>
struct Workspace {
  explicit Workspace(const GameGraph& g)
      : game(g),
        reached(g.num_states()),
        choice_good(g.num_choices()),
        bundle_pending(g.num_bundles()),
        bundle_open(g.num_bundles()) {
    for (const Goal& goal : g.env_goals)
      if (goal.kind == Goal::Kind::Edge) { pred_edges = predecessor_edges(g); break; }
  }

  const GameGraph& game;

  // μY_j (the attractor of the current sys goal, grown by the νX rounds).
  Bitset reached;                       // Y
  Bitset choice_good;                   // choices with an edge into the target or Y
  std::vector<Counter> bundle_pending;  // per bundle: choices not yet good
  Bitset bundle_open;                   // bundle sweeps: bundles with a choice not yet good
  std::uint64_t unsettled_edges = 0;    // edges of choices not yet good

  // νX_i (reset per round; sized by the first round: fresh memory is slow
  // to touch, and specs without env goals never need these).
  Bitset remaining;                     // X \ Y
  Bitset bundle_out;                    // bundles whose states are not (or no longer) in X
  std::vector<Counter> choice_live;     // per choice: successors in X through ¬Je_i edges

  std::vector<EdgeId> pred_edges;       // empty unless some env goal labels edges
};

// Work done by a step: edges (or predecessor entries) read, and the out-degree
// of choices that became good (the parallel engine's estimate of what a full
// sweep still has to read).
struct Visits {
  std::uint64_t edges = 0;
  std::uint64_t settled = 0;
  // Bundle sweeps only: bundles found with a choice that is still bad, and
  // states that entered Y.
  std::uint64_t stuck = 0;
  std::uint64_t entered = 0;
  Visits& operator+=(const Visits& o) {
    edges += o.edges;
    settled += o.settled;
    stuck += o.stuck;
    entered += o.entered;
    return *this;
  }
};

inline std::uint32_t out_degree(const GameGraph& g, ChoiceId c) { return g.choice_edges[c + 1] - g.choice_edges[c]; }
inline std::uint32_t in_degree(const GameGraph& g, StateId s) { return g.pred_begin[s + 1] - g.pred_begin[s]; }

// Choices of word w that exist (the last word is partial).
inline Bitset::Word valid_bits(std::size_t num_bits, std::size_t w) {
  const std::size_t end = (w + 1) * Bitset::kBits;
  return end <= num_bits ? ~Bitset::Word{0} : (Bitset::Word{1} << (num_bits % Bitset::kBits)) - 1;
}

// Set bits of `set` in [begin, end).
inline std::size_t count_in_range(const Bitset& set, std::size_t begin, std::size_t end) {
  std::size_t n = 0;
  while (begin < end && begin % Bitset::kBits) n += set.test(begin++);
  for (; begin + Bitset::kBits <= end; begin += Bitset::kBits)
    n += static_cast<std::size_t>(std::popcount(set.word(begin / Bitset::kBits)));
  while (begin < end) n += set.test(begin++);
  return n;
}

// Calls f(bit index) for every set bit of `bits`, which is word w.
template <class F>
inline void for_each_bit(Bitset::Word bits, std::size_t w, F&& f) {
  while (bits) {
    f(w * Bitset::kBits + static_cast<std::size_t>(std::countr_zero(bits)), bits & (~bits + 1));
    bits &= bits - 1;
  }
}

// ---------------------------------------------------------------------------
// Attractor steps.

// Seeds word w of choice_good: a choice is good when one of its edges is in
// the target. Each call owns its word, so a parallel sweep needs no atomics.
template <class Counter>
void seed_choice_word(Workspace<Counter>& ws, const SysTarget& target, std::size_t w, Visits& v) {
  const GameGraph& g = ws.game;
  Bitset::Word good = 0;
  for_each_bit(valid_bits(g.num_choices(), w), w, [&](std::size_t c, Bitset::Word bit) {
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
      ++v.edges;
      if (target.holds(e, g.successors[e])) {
        good |= bit;
        v.settled += out_degree(g, static_cast<ChoiceId>(c));
        break;
      }
    }
  });
  ws.choice_good.word(w) = good;
}

// After seeding: bundle b's count of choices not yet good. True when it is 0
// (a bundle without choices is good at once: the environment is stuck).
template <class Counter>
bool init_pending(Workspace<Counter>& ws, BundleId b) {
  const GameGraph& g = ws.game;
  const std::size_t total = g.bundle_choices[b + 1] - g.bundle_choices[b];
  const std::size_t good = count_in_range(ws.choice_good, g.bundle_choices[b], g.bundle_choices[b + 1]);
  ws.bundle_pending[b] = static_cast<Counter>(total - good);
  return total == good;
}

// Bundle b became good: its states enter Y; the new ones go to `frontier`.
template <class Sync, class Counter>
void enter_bundle(Workspace<Counter>& ws, BundleId b, std::vector<StateId>& frontier) {
  const GameGraph& g = ws.game;
  for (std::uint32_t k = g.bundle_states[b]; k < g.bundle_states[b + 1]; ++k) {
    const StateId s = g.bundle_state_ids[k];
    if (Sync::claim(ws.reached, s)) frontier.push_back(s);
  }
}

// Sweep form of enter_bundle over word w of Y, for levels that complete many
// bundles: states of every good bundle (pending 0) join Y. Equivalent,
// because the good bundles' states are all in Y already except those of the
// bundles just completed. Owns word w; reads the counters, which no one
// writes in the second phase.
template <class Counter>
void enter_good_word(Workspace<Counter>& ws, std::size_t w, std::vector<StateId>& frontier) {
  const GameGraph& g = ws.game;
  const Bitset::Word outside = ~ws.reached.word(w) & valid_bits(g.num_states(), w);
  Bitset::Word joined = 0;
  for_each_bit(outside, w, [&](std::size_t s, Bitset::Word bit) {
    if (ws.bundle_pending[g.state_bundle[s]] == 0) {
      joined |= bit;
      frontier.push_back(static_cast<StateId>(s));
    }
  });
  ws.reached.word(w) |= joined;
}

// State t entered Y: every choice with an edge into t is good; a bundle whose
// last pending choice that was is handed to ready(b).
template <class Sync, class Counter, class Ready>
void attractor_push(Workspace<Counter>& ws, StateId t, Visits& v, Ready&& ready) {
  const GameGraph& g = ws.game;
  for (std::uint32_t k = g.pred_begin[t]; k < g.pred_begin[t + 1]; ++k) {
    ++v.edges;
    const ChoiceId c = g.pred_choices[k];
    if (!Sync::claim(ws.choice_good, c)) continue;
    v.settled += out_degree(g, c);
    const BundleId b = g.choice_bundle[c];
    if (Sync::decrement(ws.bundle_pending[b]) == 0) ready(b);
  }
}

// Pull form of attractor_push over word w of choice_good: a choice not yet
// good becomes good when a successor is in Y. Reads Y, which no one writes
// during a pull sweep; owns word w.
// hit(e, t) says whether edge e into t makes its choice good (by default:
// t in Y).
template <class Sync, class Counter, class Ready, class Hit>
void attractor_pull_word(Workspace<Counter>& ws, std::size_t w, Visits& v, Ready&& ready, const Hit& hit) {
  const GameGraph& g = ws.game;
  const Bitset::Word good = ws.choice_good.word(w);
  Bitset::Word gained = 0;
  for_each_bit(~good & valid_bits(g.num_choices(), w), w, [&](std::size_t c, Bitset::Word bit) {
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
      ++v.edges;
      if (hit(e, g.successors[e])) {
        gained |= bit;
        v.settled += out_degree(g, static_cast<ChoiceId>(c));
        const BundleId b = g.choice_bundle[c];
        if (Sync::decrement(ws.bundle_pending[b]) == 0) ready(b);
        break;
      }
    }
  });
  ws.choice_good.word(w) = good | gained;
}
template <class Sync, class Counter, class Ready>
void attractor_pull_word(Workspace<Counter>& ws, std::size_t w, Visits& v, Ready&& ready) {
  attractor_pull_word<Sync>(ws, w, v, ready, [&](EdgeId, StateId t) { return ws.reached.test(t); });
}

// ---------------------------------------------------------------------------
// Bundle sweeps: the attractor without seeding, frontier or atomic
// read-modify-writes.
//
// A bundle enters Y when each of its choices has an edge into the target or
// Y. A bundle sweep visits every open bundle (bundle_open) and tests its
// choices in order from the first one not known good, stopping at the first
// one that is still bad: the bundle cannot complete before that choice is
// good, so the choices after it are not read, and the next sweep starts from
// it. So the choices known good are a prefix of the bundle's, and
// bundle_pending (the rest) says where the next test starts.
//
// During the sweeps Y lives in `marks`, one byte per state, which also marks
// the target states of a state goal, so that an edge costs one byte load. A
// bundle that completes puts its states into Y at once with relaxed byte
// stores, plain moves with no locked read-modify-write (each state has one
// bundle, so one writer), and later bundles of the same sweep see them
// (Gauss-Seidel order; the sweeps alternate direction). Every state so added is in the attractor, whatever the order,
// because Y only grows. A sweep that adds no state left Y unchanged while
// every open bundle kept a bad choice, so then Y is closed; the result is
// the attractor exactly, as with levels.
//
// Afterwards `reached` is filled from the marks (reached_from_marks_word).
// Pushes and νX need choice_good to hold every good choice: good_prefix_word
// marks the prefixes, and one pull over the remaining choices, against the
// target and Y (attractor_pull_word with Hits), marks the rest.

// Per-state marks of the bundle sweeps.
constexpr std::uint8_t kMarkTarget = 1;  // in Js_j ∩ Z (state goals)
constexpr std::uint8_t kMarkInY = 2;     // in Y

// Edge e into t leads to the target or into Y, during bundle sweeps: one
// byte load for state goals. Other tasks may add states to the marks
// meanwhile, hence the atomic loads (plain moves on x86).
class MarkHits {
 public:
  MarkHits(const std::uint8_t* marks, const SysTarget& target)
      : marks_(marks), target_(target), edge_goal_(target.states() == nullptr) {}
  bool operator()(EdgeId e, StateId t) const {
    const std::uint8_t m = std::atomic_ref<const std::uint8_t>(marks_[t]).load(std::memory_order_relaxed);
    return edge_goal_ ? (m != 0 || target_.holds(e, t)) : m != 0;
  }

 private:
  const std::uint8_t* marks_;
  const SysTarget& target_;
  bool edge_goal_;
};

// MarkHits with flagged bundles (parallel_kernel.hpp): a state of a flagged
// bundle is in Y when its bundle's flag is set, not its mark. A type of its
// own, so that sweeps without flags run MarkHits' test unchanged.
class FlaggedMarkHits {
 public:
  FlaggedMarkHits(const std::uint8_t* marks, const SysTarget& target, const std::uint8_t* bundle_in_y,
                  const BundleId* state_bundle)
      : marks_(marks, target), bundle_in_y_(bundle_in_y), state_bundle_(state_bundle) {}
  bool operator()(EdgeId e, StateId t) const {
    return marks_(e, t) ||
           std::atomic_ref<const std::uint8_t>(bundle_in_y_[state_bundle_[t]]).load(std::memory_order_relaxed) != 0;
  }

 private:
  MarkHits marks_;
  const std::uint8_t* bundle_in_y_;
  const BundleId* state_bundle_;
};

// Edge e into t leads to the target or into `reached` (Y).
class Hits {
 public:
  Hits(const Bitset& reached, const SysTarget& target) : reached_(reached), target_(target), states_(target.states()) {}
  bool operator()(EdgeId e, StateId t) const {
    if (states_) return ((reached_.word(t / Bitset::kBits) | states_->word(t / Bitset::kBits)) >> (t % Bitset::kBits)) & 1u;
    return reached_.test(t) || target_.holds(e, t);
  }

 private:
  const Bitset& reached_;
  const SysTarget& target_;
  const Bitset* states_;
};

// Tests the choices of open bundle b from the first one not known good, in
// order, up to the first bad one; true when none is left (the bundle is
// good). The caller owns b. Aligned to a cache line: its loop is the bundle
// sweeps' hot spot, and where the linker happened to put it moved evasion
// 8 10's solve by 13% (3.1 -> 3.5 ms, bundle_pull at 48 mod 64 instead of 0
// or 16) after an unrelated change elsewhere.
template <class Counter, class Hit>
[[gnu::aligned(64)]] bool bundle_pull(Workspace<Counter>& ws, BundleId b, const Hit& shared_hit, Visits& v) {
  // A local copy: `shared_hit` lives in memory that the byte marks may
  // alias, so its members were loaded again after every mark.
  const Hit hit = shared_hit;
  const GameGraph& g = ws.game;
  const ChoiceId end = g.bundle_choices[b + 1];
  ChoiceId c = end - ws.bundle_pending[b];
  // Counted in locals, for the same reason: counting in `v` stored it once per edge.
  const EdgeId* edges = g.choice_edges.data();
  const StateId* successors = g.successors.data();
  std::uint64_t visited = 0;
  const EdgeId first_settled = edges[c];
  EdgeId e = first_settled;
  for (; c < end; ++c) {
    const EdgeId stop = edges[c + 1];
    bool good = false;
    for (; e < stop; ++e) {
      ++visited;
      if (hit(e, successors[e])) {
        good = true;
        break;
      }
    }
    if (!good) break;
    e = stop;
  }
  v.edges += visited;
  v.settled += edges[c] - first_settled;
  ws.bundle_pending[b] = static_cast<Counter>(end - c);
  if (c < end) ++v.stuck;
  return c == end;
}

// Bundle b is good: its states enter Y in `marks`. Each state has one bundle,
// so one writer; the stores are atomic because other tasks may read them.
inline void enter_marks(const GameGraph& g, std::uint8_t* marks, BundleId b) {
  for (std::uint32_t i = g.bundle_states[b]; i < g.bundle_states[b + 1]; ++i) {
    std::atomic_ref<std::uint8_t> m(marks[g.bundle_state_ids[i]]);
    m.store(static_cast<std::uint8_t>(m.load(std::memory_order_relaxed) | kMarkInY), std::memory_order_relaxed);
  }
}

// Word w (64 states) of the marks before bundle sweeps: the target states of
// a state goal (none for an edge goal), none in Y.
inline void init_marks_word(const GameGraph& g, std::uint8_t* marks, const SysTarget& target, std::size_t w) {
  const std::size_t begin = w * Bitset::kBits, end = std::min(g.num_states(), begin + Bitset::kBits);
  const Bitset::Word bits = target.states() ? target.states()->word(w) : 0;
#if defined(__BMI2__)
  if (end - begin == Bitset::kBits) {  // 8 bits to 8 bytes at a time
    static_assert(kMarkTarget == 1);
    for (std::size_t j = 0; j < 8; ++j) {
      const std::uint64_t bytes = _pdep_u64(bits >> (8 * j), 0x0101010101010101ull);
      std::memcpy(marks + begin + 8 * j, &bytes, 8);
    }
    return;
  }
#endif
  for (std::size_t s = begin; s < end; ++s) marks[s] = static_cast<std::uint8_t>((bits >> (s - begin)) & kMarkTarget);
}

// One bundle sweep over word w of bundle_open, which the caller owns, in
// increasing or decreasing order, testing edges with hit (which reads
// `marks`). A bundle that completes leaves bundle_open and goes to good(b),
// which puts its states into Y at once; v.entered counts them.
template <class Counter, class Hit, class Good>
void bundle_pull_word(Workspace<Counter>& ws, std::size_t w, bool reverse, const std::uint8_t* marks, const Hit& hit,
                      Visits& v, Good&& good) {
  const GameGraph& g = ws.game;
  Bitset::Word open = ws.bundle_open.word(w);
  // The first test of each open bundle reads a choice, its edges and their
  // successors' marks, all at random once most bundles are closed: they are
  // prefetched in stages so that the word's cache misses overlap.
  ChoiceId first[Bitset::kBits];
  for (Bitset::Word t = open; t; t &= t - 1) {
    const unsigned k = static_cast<unsigned>(std::countr_zero(t));
    const BundleId b = static_cast<BundleId>(w * Bitset::kBits + k);
    first[k] = g.bundle_choices[b + 1] - ws.bundle_pending[b];
    __builtin_prefetch(g.choice_edges.data() + first[k]);
  }
  for (Bitset::Word t = open; t; t &= t - 1)
    __builtin_prefetch(g.successors.data() + g.choice_edges[first[std::countr_zero(t)]]);
  for (Bitset::Word t = open; t; t &= t - 1) {
    const ChoiceId c = first[std::countr_zero(t)];
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) __builtin_prefetch(&marks[g.successors[e]]);
  }
  for (Bitset::Word todo = open; todo;) {
    const unsigned k = reverse ? static_cast<unsigned>(Bitset::kBits - 1 - static_cast<unsigned>(std::countl_zero(todo)))
                               : static_cast<unsigned>(std::countr_zero(todo));
    const Bitset::Word bit = Bitset::Word{1} << k;
    todo &= ~bit;
    const BundleId b = static_cast<BundleId>(w * Bitset::kBits + k);
    if (todo) {
      // The next bundle's lists (its successors, choices and states), which
      // the hardware prefetcher misses in reverse sweeps: short ascending
      // runs, descending overall.
      const unsigned n = reverse ? static_cast<unsigned>(Bitset::kBits - 1 - static_cast<unsigned>(std::countl_zero(todo)))
                                 : static_cast<unsigned>(std::countr_zero(todo));
      const BundleId nb = static_cast<BundleId>(w * Bitset::kBits + n);
      const StateId* lo = g.successors.data() + g.choice_edges[first[n]];
      const StateId* hi = g.successors.data() + g.choice_edges[g.bundle_choices[nb + 1]];
      constexpr std::ptrdiff_t kLine = 64 / sizeof(StateId);
      for (int line = 0; hi - lo > 0 && line < 16; lo += std::min(kLine, hi - lo), ++line) __builtin_prefetch(lo);
      __builtin_prefetch(g.choice_edges.data() + g.bundle_choices[nb + 1]);
      __builtin_prefetch(g.bundle_state_ids.data() + g.bundle_states[nb]);
      __builtin_prefetch(g.bundle_state_ids.data() + g.bundle_states[nb + 1]);
    }
    if (!bundle_pull(ws, b, hit, v)) continue;
    open &= ~bit;
    good(b);
    v.entered += g.bundle_states[b + 1] - g.bundle_states[b];
  }
  ws.bundle_open.word(w) = open;
}

// After bundle sweeps: word w of `reached` (Y) from the marks.
inline void reached_from_marks_word(const GameGraph& g, const std::uint8_t* marks, Bitset& reached, std::size_t w) {
  const std::size_t begin = w * Bitset::kBits, end = std::min(g.num_states(), begin + Bitset::kBits);
  Bitset::Word in = 0;
#if defined(__BMI2__)
  if (end - begin == Bitset::kBits) {  // 8 bytes to 8 bits at a time
    static_assert(kMarkInY == 2);
    for (std::size_t j = 0; j < 8; ++j) {
      std::uint64_t bytes;
      std::memcpy(&bytes, marks + begin + 8 * j, 8);
      in |= _pext_u64(bytes, 0x0202020202020202ull) << (8 * j);
    }
    reached.word(w) = in;
    return;
  }
#endif
  for (std::size_t s = begin; s < end; ++s) in |= Bitset::Word{(marks[s] & kMarkInY) != 0} << (s - begin);
  reached.word(w) = in;
}

// After bundle sweeps with flagged bundles: the states of word w whose
// bundle's flag is set join word w of `reached`.
inline void reached_from_flags_word(const GameGraph& g, const std::uint8_t* bundle_in_y, Bitset& reached,
                                    std::size_t w) {
  const std::size_t begin = w * Bitset::kBits, end = std::min(g.num_states(), begin + Bitset::kBits);
  const BundleId* bundle = g.state_bundle.data();
  Bitset::Word in = 0;
  for (std::size_t s = begin; s < end; ++s) in |= Bitset::Word{bundle_in_y[bundle[s]] != 0} << (s - begin);
  reached.word(w) |= in;
}

// After bundle sweeps: word w of choice_good from the prefixes known good.
template <class Counter>
void good_prefix_word(Workspace<Counter>& ws, std::size_t w) {
  const GameGraph& g = ws.game;
  Bitset::Word good = 0;
  for_each_bit(valid_bits(g.num_choices(), w), w, [&](std::size_t c, Bitset::Word bit) {
    const BundleId b = g.choice_bundle[c];
    if (c < g.bundle_choices[b + 1] - ws.bundle_pending[b]) good |= bit;
  });
  ws.choice_good.word(w) = good;
}

// Runs the attractor's worklist single-threaded until it is empty or holds
// more than max_stack states (then the parallel engine takes over with the
// stack as its frontier: every state on it is in Y and not yet pushed).
template <class Counter>
void attractor_worklist(Workspace<Counter>& ws, std::vector<StateId>& stack, Visits& v,
                        std::size_t max_stack = std::numeric_limits<std::size_t>::max()) {
  while (!stack.empty() && stack.size() <= max_stack) {
    const StateId t = stack.back();
    stack.pop_back();
    attractor_push<Serial>(ws, t, v, [&](BundleId b) { enter_bundle<Serial>(ws, b, stack); });
  }
}

// ---------------------------------------------------------------------------
// νX steps. Invariant: for every choice c that is not good and whose bundle is
// not out, choice_live[c] counts its ¬Je_i edges into `remaining` plus into
// the states that left `remaining` and are still waiting to be pushed.

// Starts a νX round on candidates (an upper bound of the result, see
// winning_region): X = candidates \ Y.
template <class Counter>
void begin_nu_x(Workspace<Counter>& ws, const Bitset& candidates) {
  if (ws.choice_live.size() != ws.game.num_choices()) {
    ws.choice_live.resize(ws.game.num_choices());
    ws.bundle_out = Bitset(ws.game.num_bundles());
  }
  ws.remaining = candidates;
  ws.remaining.subtract(ws.reached);
}

// Word w of bundle_out: a bundle is out of the round when it is in Y already
// (all choices good) or has no state in X. Its counters are then never read.
template <class Counter>
void init_out_word(Workspace<Counter>& ws, std::size_t w) {
  const GameGraph& g = ws.game;
  Bitset::Word out = 0;
  for_each_bit(valid_bits(g.num_bundles(), w), w, [&](std::size_t b, Bitset::Word bit) {
    bool any = false;
    if (ws.bundle_pending[b] != 0)
      for (std::uint32_t k = g.bundle_states[b]; k < g.bundle_states[b + 1] && !any; ++k)
        any = ws.remaining.test(g.bundle_state_ids[k]);
    if (!any) out |= bit;
  });
  ws.bundle_out.word(w) = out;
}

// Counts, for the choices of word w that are not good and whose bundle is
// not out, the successors in X through ¬Je_i edges. A choice at 0 puts its
// bundle out; dead(b) gets each bundle put out by this call. The same sweep
// starts a round and, later, replaces a frontier push (pull): it reads X,
// which is not written during a sweep.
template <class Sync, class Counter, class Dead>
void count_live_word(Workspace<Counter>& ws, const Goal& env_goal, std::size_t w, Visits& v, Dead&& dead) {
  const GameGraph& g = ws.game;
  for_each_bit(~ws.choice_good.word(w) & valid_bits(g.num_choices(), w), w, [&](std::size_t c, Bitset::Word) {
    const BundleId b = g.choice_bundle[c];
    if (Sync::test(ws.bundle_out, b)) return;
    Counter live = 0;
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
      ++v.edges;
      const StateId t = g.successors[e];
      if (ws.remaining.test(t) && violates(env_goal, e, t)) ++live;
    }
    ws.choice_live[c] = live;
    if (live == 0 && Sync::claim(ws.bundle_out, b)) dead(b);
  });
}

// Bundle b lost a choice: its states leave X; the ones still in X go to
// `frontier`.
template <class Sync, class Counter>
void drop_bundle(Workspace<Counter>& ws, BundleId b, std::vector<StateId>& frontier) {
  const GameGraph& g = ws.game;
  for (std::uint32_t k = g.bundle_states[b]; k < g.bundle_states[b + 1]; ++k) {
    const StateId s = g.bundle_state_ids[k];
    if (Sync::release(ws.remaining, s)) frontier.push_back(s);
  }
}

// Sweep form of drop_bundle over word w of X: states of every bundle that is
// out leave X (the bundles out before this level have none left in X). Owns
// word w; reads bundle_out, which no one writes in the second phase.
template <class Counter>
void drop_out_word(Workspace<Counter>& ws, std::size_t w, std::vector<StateId>& frontier) {
  const GameGraph& g = ws.game;
  Bitset::Word kept = ws.remaining.word(w);
  for_each_bit(kept, w, [&](std::size_t s, Bitset::Word bit) {
    if (ws.bundle_out.test(g.state_bundle[s])) {
      kept &= ~bit;
      frontier.push_back(static_cast<StateId>(s));
    }
  });
  ws.remaining.word(w) = kept;
}

// State t left X: choices with a ¬Je_i edge into it lose a live successor.
template <class Sync, class Counter, class Dead>
void nu_x_push(Workspace<Counter>& ws, const Goal& env_goal, StateId t, Visits& v, Dead&& dead) {
  const GameGraph& g = ws.game;
  const bool state_goal = env_goal.kind == Goal::Kind::State;
  // Edges into a state that satisfies a state goal Je_i were never counted.
  if (state_goal && env_goal.states.test(t)) return;
  for (std::uint32_t k = g.pred_begin[t]; k < g.pred_begin[t + 1]; ++k) {
    ++v.edges;
    const ChoiceId c = g.pred_choices[k];
    if (ws.choice_good.test(c)) continue;  // not written during νX
    const BundleId b = g.choice_bundle[c];
    if (Sync::test(ws.bundle_out, b)) continue;
    if (!state_goal && env_goal.edges.test(ws.pred_edges[k])) continue;
    if (Sync::decrement(ws.choice_live[c]) == 0 && Sync::claim(ws.bundle_out, b)) dead(b);
  }
}

// Single-threaded νX worklist; same contract as attractor_worklist.
template <class Counter>
void nu_x_worklist(Workspace<Counter>& ws, const Goal& env_goal, std::vector<StateId>& stack, Visits& v,
                   std::size_t max_stack = std::numeric_limits<std::size_t>::max()) {
  while (!stack.empty() && stack.size() <= max_stack) {
    const StateId t = stack.back();
    stack.pop_back();
    nu_x_push<Serial>(ws, env_goal, t, v, [&](BundleId b) { drop_bundle<Serial>(ws, b, stack); });
  }
}

// ---------------------------------------------------------------------------
// The driver. A Kernel provides
//   const Bitset& reached() const;                          // Y
//   void attractor_start(const SysTarget&);                 // Y := attractor of the target
//   void attractor_extend(std::span<const StateId> added);  // Y ∪= added, closed again
//   void nu_x(const Goal& env_goal, const Bitset& candidates, std::vector<StateId>& added);
//                                   // added := X_i(Y) \ Y with X searched below candidates
// and adds the edges it reads to stats.edge_visits.
//
// With a warm start (solver.hpp), Z starts at warm->z and the goals it marks
// settled count as having left that Z unchanged: the round-robin stops when
// every goal is settled, and a goal is settled when its μY_j left the current
// Z unchanged. Without one, every goal starts unsettled (Z = all states), and
// this is "n goals in a row" as above.
// ---------------------------------------------------------------------------
// Fixpoint recycling (engine `recycling`; the proof is in engine_recycling.cpp):
// the X that step s of μY_j reached in an earlier νZ round bounds the X of
// step s now. One set of states per (goal j, step s), kept while the byte
// budget allows; a step without a record starts from bound[j] as before.
class NuXRecords {
 public:
  NuXRecords(std::size_t num_sys_goals, std::size_t num_states, std::size_t max_bytes)
      : sets_(num_sys_goals), num_states_(num_states), max_bytes_(max_bytes) {}
  // The X of step `step` of goal j in an earlier round, or nullptr.
  const Bitset* find(std::size_t j, std::size_t step) const {
    if (unsound_earlier_stage) {
      // Mutation checks only (tests/solver/engines_test.cpp): the same env
      // goal's X one stage earlier in this round, a lower bound, not an
      // upper one. Unsound; the equality tests must catch it.
      const std::size_t back = unsound_stage_distance;
      return step >= back ? find_exact(j, step - back) : nullptr;
    }
    return find_exact(j, step);
  }
  // Records X = y ∪ added (y: Y before the step, added: X \ Y) when the
  // budget has room; false when it has none (the step keeps no record).
  bool record(std::size_t j, std::size_t step, const Bitset& y, std::span<const StateId> added) {
    std::vector<Bitset>& goal = sets_[j];
    if (step >= goal.size()) {
      if (bytes_ + set_bytes() > max_bytes_) return false;
      goal.resize(step + 1);
    }
    Bitset& x = goal[step];
    if (x.size() != num_states_) {
      if (bytes_ + set_bytes() > max_bytes_) return false;
      bytes_ += set_bytes();
    }
    x = y;
    for (StateId s : added) x.set(s);
    return true;
  }
  std::size_t bytes() const { return bytes_; }

  bool unsound_earlier_stage = false;      // mutation check, see find()
  std::size_t unsound_stage_distance = 1;  // steps per stage (the env goals that run)

 private:
  const Bitset* find_exact(std::size_t j, std::size_t step) const {
    const std::vector<Bitset>& goal = sets_[j];
    return step < goal.size() && goal[step].size() == num_states_ ? &goal[step] : nullptr;
  }
  std::size_t set_bytes() const { return (num_states_ + Bitset::kBits - 1) / Bitset::kBits * sizeof(Bitset::Word); }

  std::vector<std::vector<Bitset>> sets_;  // per sys goal, per step; empty Bitset = no record
  std::size_t num_states_, max_bytes_, bytes_ = 0;
};

template <class Kernel>
Bitset winning_region(const GameGraph& game, Kernel& kernel, SolveStats& stats,
                      detail::ThrottledProgress report = detail::ThrottledProgress(),
                      const WarmStart* warm = nullptr, NuXRecords* records = nullptr) {
  const std::size_t num_sys = game.sys_goals.size();
  const bool warm_z = warm && warm->z && warm->z->size() == game.num_states();
  Bitset z = warm_z ? *warm->z : Bitset(game.num_states(), true);
  stats.warm_started = warm_z;
  if (num_sys == 0) return z;  // not produced by build_game; no goal to reach means every state wins
  std::vector<char> settled(num_sys, 0);
  std::size_t num_settled = 0;
  if (warm_z)
    for (std::size_t j = 0; j < num_sys && j < warm->settled.size(); ++j)
      if (warm->settled[j]) settled[j] = 1, ++num_settled;

  // Env goals whose νX round can add anything (see holds_on_every_edge).
  std::vector<std::size_t> waiting;
  for (std::size_t i = 0; i < game.env_goals.size(); ++i)
    if (!holds_on_every_edge(game, game.env_goals[i])) waiting.push_back(i);

  // Warm start of νX: bound[j] ⊇ μY_j(Z) for the current Z. It starts as all
  // states; after a complete μY_j it is μY_j(Z_then). Sound because Z only
  // shrinks and μY_j is monotone in Z, so μY_j(Z_now) ⊆ μY_j(Z_then); and
  // each X_i(Y) computed with Y ⊆ μY_j(Z) lies within f(μY_j(Z)) = μY_j(Z).
  // A gfp iteration may start from any upper bound of its result.
  // (Only kept when some νX round can run.)
  // All states, also with a warm start: μY_j(Z) may hold states outside Z.
  std::vector<Bitset> bound(waiting.empty() ? 0 : num_sys, Bitset(game.num_states(), true));
  std::vector<StateId> added;
  Bitset recycled;  // records: the start of the current νX

  // A goal with the same states (or edges) as an earlier one has its μY_j(Z)
  // for every Z: settled when that one is, in the same νZ round (it runs
  // first, and a shrinking Z unsettles both). The mailbot's letters for one
  // office are such goals in the reduced game.
  std::vector<std::size_t> twin(num_sys);
  {
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> by_hash;
    for (std::size_t j = 0; j < num_sys; ++j) {
      const Goal& g = game.sys_goals[j];
      const Bitset& b = g.kind == Goal::Kind::State ? g.states : g.edges;
      // A bucket key only (equal sets are compared in full below), so up to
      // 1,024 words spread over the set: hashing every word of every goal
      // took a tenth of a warm-started re-solve with one new goal.
      std::uint64_t h = b.size() * 2 + (g.kind == Goal::Kind::Edge);
      const std::size_t stride = std::max<std::size_t>(1, b.num_words() / 1024);
      for (std::size_t w = 0; w < b.num_words(); w += stride) h = (h ^ b.word(w)) * 0x9e3779b97f4a7c15ull + (h >> 29);
      twin[j] = j;
      auto& list = by_hash[h];
      for (std::size_t i : list) {
        const Goal& e = game.sys_goals[i];
        if (e.kind == g.kind && (g.kind == Goal::Kind::State ? e.states == g.states : e.edges == g.edges)) {
          twin[j] = i;
          break;
        }
      }
      if (twin[j] == j) list.push_back(j);
    }
  }

  for (std::size_t j = 0; num_settled < num_sys && z.any(); j = (j + 1) % num_sys) {
    if (j == 0) ++stats.outer_iterations;
    if (settled[j]) continue;
    if (twin[j] != j && settled[twin[j]]) {
      settled[j] = 1;
      ++num_settled;
      continue;
    }
    const SysTarget target(game.sys_goals[j], z);
    kernel.attractor_start(target);
    ++stats.inner_iterations;
    ++stats.goal_attractors;

    // Round-robin over the env goals until all of them in a row add nothing.
    bool complete = true;
    std::size_t idle = 0;
    // step counts the νX rounds of this μY_j; env goal waiting[step mod n]
    // runs at step `step` in every νZ round alike, which recycling needs.
    for (std::size_t k = 0, step = 0; idle < waiting.size(); k = (k + 1) % waiting.size(), ++step) {
      // Z ∩ μY_j = Z already: the rest of μY_j cannot change Z. Stopping
      // leaves Y below μY_j, so it must not become bound[j].
      if (z.is_subset_of(kernel.reached())) { complete = false; break; }
      added.clear();
      const Bitset* start = &bound[j];
      if (records) {
        if (const Bitset* earlier = records->find(j, step)) {
          recycled = *earlier;
          recycled &= bound[j];
          start = &recycled;
          ++stats.recycled_nu_x;
        }
      }
      kernel.nu_x(game.env_goals[waiting[k]], *start, added);
      if (records) records->record(j, step, kernel.reached(), added);
      ++stats.inner_iterations;
      if (added.empty()) { ++idle; continue; }
      idle = 0;  // Y grew: every νX_i, this one included, may now add more
      kernel.attractor_extend(added);
      ++stats.inner_iterations;
    }
    if (complete && !waiting.empty()) bound[j] = kernel.reached();

    if (z.is_subset_of(kernel.reached())) {
      settled[j] = 1;
      ++num_settled;
    } else {
      // Z shrank: no goal's attractor over the old Z says anything now.
      z &= kernel.reached();
      for (std::size_t k = 0; k < num_sys; ++k)
        if (!(warm_z && warm->unsound_keep_settled && k < warm->settled.size() && warm->settled[k])) settled[k] = 0;
      num_settled = 0;
      for (char f : settled) num_settled += f != 0;
    }
    if (report.enabled()) report("nu-Z rounds; states out of Z", game.num_states() - z.count(), game.num_states());
  }
  return z;
}

// What every engine built on winning_region() does: Kernel instantiated for
// the game's counter type, the options' progress and warm start. `records`
// as winning_region's; `kernel_args` go to the kernel's constructor.
template <template <class> class Kernel, class... KernelArgs>
Solution solve_with_kernel(const GameGraph& game, const SolveOptions& options, NuXRecords* records = nullptr,
                           KernelArgs... kernel_args) {
  Solution out;
  with_counter_type(game, [&](auto counter) {
    Kernel<decltype(counter)> kernel(game, out.stats, kernel_args...);
    out.winning = winning_region(game, kernel, out.stats,
                                 detail::ThrottledProgress(options.progress, options.progress_interval),
                                 options.warm_start, records);
  });
  return out;
}

}  // namespace gr1x::fixpoint
