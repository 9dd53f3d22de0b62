// Internal: the parallel engine's kernel (DirectionOptimizingKernel), shared
// by the engines that drive the fixpoint of fixpoint.hpp on oneTBB
// (`parallel`, `recycling`). How it works:
//
// An attractor starts with bundle sweeps (fixpoint.hpp): parallel sweeps over
// the open bundles, each testing a bundle's choices up to the first one that
// is still bad, with Y kept in one byte per state so that a completed bundle
// enters Y with plain stores and later bundles see it in the same sweep. No
// seeding pass, no frontier, no atomic read-modify-write, and each choice is
// read about once until it becomes good; on the grid benchmarks this reads a
// sixth of the edges that levels did, in two or three sweeps per attractor
// (threads take chunks in sweep order; sweeps alternate direction). They
// stop when Y is closed, or when a sweep reads many edges for the states it
// adds (long chains, where a sweep per step would be quadratic); then the
// attractor goes on in levels.
//
// Levels (the rest of an attractor, its extensions, and every νX round),
// direction-optimizing as in fast BFS. A level takes the states that just
// entered Y (or left X), its frontier, and propagates them either
//   * by push: over the frontier's predecessor entries, with atomic counters;
//   * by pull: a full sweep over the choices not yet settled (blocked ranges
//     of whole bitset words, so each task owns its words), re-testing their
//     successors against Y (or recounting them against X);
// and then, in a second phase, moves the states of the bundles it completed
// into Y (or out of X), which becomes the next frontier. The two phases keep
// the νX counters exact: a pull recount and a push never see the same
// removal. Pull is chosen when the frontier's predecessor entries are a
// large fraction of the edges still unsettled: sweeps stream through CSR at
// several times the rate of scattered pushes (docs/design.md §10) and they
// are what scales with threads. Tiny frontiers run the sequential worklist
// instead, so that long chains do not pay a parallel level per state.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <optional>
#include <vector>

#include "fixpoint.hpp"

namespace gr1x::fixpoint {

// Below this many predecessor entries a frontier is cheaper on one thread: a
// parallel level costs a few microseconds of fork/join, a worklist entry
// some 20 ns.
inline constexpr std::uint64_t kSerialEdges = 1024;
// ... and the single-threaded worklist hands over once it holds this many.
inline constexpr std::size_t kSerialStack = 256;
// Pull when frontier entries × this > unsettled edges. A push entry is a
// random access plus an atomic; a pulled edge is a streamed read that often
// stops early, so pushes cost several pulled edges each.
inline constexpr std::uint64_t kPullFactor = 6;
// The second phase sweeps all state words when the states it moves are more
// than 1/kSweepStates of all states.
inline constexpr std::uint64_t kSweepStates = 16;
// Grain sizes in bitset words (64 choices or bundles each) and in states.
inline constexpr std::size_t kWordGrain = 64;
inline constexpr std::size_t kStateGrain = 1024;
// Bundle sweeps: bundle words per chunk. Small, because the threads take
// chunks in sweep order and each should see what the others completed just
// before it.
inline constexpr std::size_t kBundleWordGrain = 8;
// Bundle sweeps give way to levels when a sweep reads more than this many
// edges per predecessor entry of the states it added (estimated from the
// mean in-degree): a push level would read only those entries.
inline constexpr std::uint64_t kSweepFactor = 6;

// Flagged bundles: in bundle sweeps, a bundle of at least this many states
// enters Y by one byte of its own instead of a mark per state, when such
// bundles hold at least a quarter of the states and the attractor's target
// (a state goal within Z) at least 15/16 of them; the hit test then reads
// the state's bundle's flag after a zero mark, and Y is read off the flags
// at the end (a sequential pass over state_bundle). A building's 100
// regions are 100 bundles of 16,384 states at 1.64 M states, whose marks
// are scattered byte stores, one cache line each: 60% of the attractor of
// a new patrol goal (a target of all but 1/2048 of the states), 4.2 -> 2.2
// ms with the flags. With a sparser target most tests see a zero mark and
// pay a random read of state_bundle: the cold solve of that game took 52 ms
// instead of 42 with every attractor flagged.
inline constexpr std::size_t kFlaggedBundleStates = 64;
// kFlaggedBundleStates, or what the tests set (detail::set_flagged_bundle_states).
std::size_t flagged_bundle_states();

// A vector per thread, or with `single` one vector: TBB's
// enumerable_thread_specific allocates through TBB as soon as it is
// constructed, which loads and sets up tbbmalloc (about 0.3 ms), and
// Loops::Inline must start nothing.
template <class T>
class PerThreadVectors {
 public:
  explicit PerThreadVectors(bool single) {
    if (!single) per_thread_.emplace();
  }
  std::vector<T>& local() { return per_thread_ ? per_thread_->local() : single_; }
  template <class F>
  void for_each(F&& f) {
    if (!per_thread_) return f(single_);
    for (std::vector<T>& v : *per_thread_) f(v);
  }

 private:
  std::vector<T> single_;
  std::optional<tbb::enumerable_thread_specific<std::vector<T>>> per_thread_;
};

// How the kernel runs its loops: on TBB, inside the arena Engine::solve set
// up, or inline on the calling thread without ever starting TBB, for a game
// too small to be worth it (ParallelEngine::solve_on_one_thread). Inline, its
// sweeps and direction choices still read far fewer edges than the
// sequential engine's worklists (CleanRooms: 142 k visits against 806 k).
enum class Loops { OnTbb, Inline };

template <class Counter>
class DirectionOptimizingKernel {
 public:
  DirectionOptimizingKernel(const GameGraph& game, SolveStats& stats, Loops loops = Loops::OnTbb)
      : ws_(game), stats_(stats), inline_(loops == Loops::Inline), collected_(inline_), states_(inline_) {
    marks_.resize(game.num_states());
    flag_states_ = flagged_bundle_states();
    std::size_t in_large = 0;
    for (BundleId b = 0; b < game.num_bundles(); ++b)
      if (bundle_size(b) >= flag_states_) in_large += bundle_size(b);
    if (4 * in_large >= game.num_states() && in_large > 0) bundle_in_y_.assign(game.num_bundles(), 0);
  }
  ~DirectionOptimizingKernel() { stats_.edge_visits += edges_.load(); }

  const Bitset& reached() const { return ws_.reached; }

  void attractor_start(const SysTarget& target) {
    const GameGraph& g = ws_.game;
    target_ = &target;
    exact_ = false;
    ws_.unsettled_edges = g.num_edges();
    std::fill(bundle_in_y_.begin(), bundle_in_y_.end(), std::uint8_t{0});
    flagged_.store(false, std::memory_order_relaxed);
    // The tests' setting flags every attractor's bundles, whatever its target.
    flag_now_ = !bundle_in_y_.empty() &&
                (flag_states_ != kFlaggedBundleStates ||
                 (target.states() && 16 * target.states()->count() >= 15 * g.num_states()));
    for_range(tbb::blocked_range<std::size_t>(0, ws_.reached.num_words(), kWordGrain), [&](const auto& r) {
      for (std::size_t w = r.begin(); w != r.end(); ++w) init_marks_word(g, marks_.data(), target, w);
    });
    // Every choice is pending; a bundle without choices is good at once.
    for_range(tbb::blocked_range<std::size_t>(0, ws_.bundle_open.num_words(), kWordGrain),
              [&](const auto& r) {
                for (std::size_t w = r.begin(); w != r.end(); ++w) {
                  Bitset::Word open = 0;
                  for_each_bit(valid_bits(g.num_bundles(), w), w, [&](std::size_t b, Bitset::Word bit) {
                    const std::size_t n = g.bundle_choices[b + 1] - g.bundle_choices[b];
                    ws_.bundle_pending[b] = static_cast<Counter>(n);
                    if (n) open |= bit;
                    else enter(static_cast<BundleId>(b));
                  });
                  ws_.bundle_open.word(w) = open;
                }
              });
    const bool closed = bundle_sweeps();
    const bool flagged = flagged_.load(std::memory_order_relaxed);
    for_range(tbb::blocked_range<std::size_t>(0, ws_.reached.num_words(), kWordGrain), [&](const auto& r) {
      for (std::size_t w = r.begin(); w != r.end(); ++w) {
        reached_from_marks_word(g, marks_.data(), ws_.reached, w);
        if (flagged) reached_from_flags_word(g, bundle_in_y_.data(), ws_.reached, w);
      }
    });
    if (!closed) materialize();
  }

  void attractor_extend(std::span<const StateId> added) {
    if (!exact_) materialize();
    frontier_.clear();
    for (StateId s : added)
      if (Serial::claim(ws_.reached, s)) frontier_.push_back(s);
    close_attractor();
  }

  void nu_x(const Goal& env_goal, const Bitset& candidates, std::vector<StateId>& added) {
    if (!exact_) materialize();
    begin_nu_x(ws_, candidates);
    for_range(tbb::blocked_range<std::size_t>(0, ws_.bundle_out.num_words(), kWordGrain),
              [&](const auto& r) {
                for (std::size_t w = r.begin(); w != r.end(); ++w) init_out_word(ws_, w);
              });
    auto recount = [&](std::size_t w, Visits& v, auto& dead) {
      count_live_word<Atomic>(ws_, env_goal, w, v, [&](BundleId b) { dead.push_back(b); });
    };
    sweep_words(ws_.choice_good.num_words(), recount);
    frontier_.clear();
    expand_collected(drop_);
    run_levels(
        [&](Visits& v) { nu_x_worklist(ws_, env_goal, frontier_, v, kSerialStack); },
        recount,
        [&](StateId t, Visits& v, auto& dead) {
          nu_x_push<Atomic>(ws_, env_goal, t, v, [&](BundleId b) { dead.push_back(b); });
        },
        drop_);
    ws_.remaining.for_each([&](std::size_t s) { added.push_back(static_cast<StateId>(s)); });
  }

 private:
  // Bundle sweeps (fixpoint.hpp) until Y is closed (true), or until a sweep
  // makes too little progress for what it reads (false: then pushes and
  // pulls take over).
  bool bundle_sweeps() {
    const GameGraph& g = ws_.game;
    if (flag_now_)
      return bundle_sweeps(FlaggedMarkHits(marks_.data(), *target_, bundle_in_y_.data(), g.state_bundle.data()));
    return bundle_sweeps(MarkHits(marks_.data(), *target_));
  }
  template <class Hit>
  bool bundle_sweeps(const Hit& hit) {
    const GameGraph& g = ws_.game;
    std::uint8_t* marks = marks_.data();
    const std::size_t words = ws_.bundle_open.num_words();
    const auto workers = inline_ ? std::size_t{1} : static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    // Few bundle words (a building's regions: 100 bundles of 16,384 states
    // at 1.64 M states): smaller chunks, so that every thread has some.
    const std::size_t grain = std::clamp<std::size_t>(words / (2 * workers), 1, kBundleWordGrain);
    const std::size_t chunks = (words + grain - 1) / grain;
    for (bool reverse = false;; reverse = !reverse) {
      std::atomic<std::uint64_t> stuck{0}, entered{0}, edges{0};
      // The threads take chunks of words in sweep order from one counter,
      // so that they work side by side along the sweep and each sees what
      // the others completed just before (blocked ranges would start a
      // thread in the middle, where little is complete yet).
      std::atomic<std::size_t> next{0};
      for_index(std::min(workers, chunks), [&](std::size_t) {
        Visits v;
        for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < chunks;) {
          const std::size_t chunk = reverse ? chunks - 1 - i : i;
          const std::size_t begin = chunk * grain, end = std::min(words, begin + grain);
          auto good = [&](BundleId b) { enter(b); };
          if (reverse)
            for (std::size_t w = end; w-- > begin;) bundle_pull_word(ws_, w, true, marks, hit, v, good);
          else
            for (std::size_t w = begin; w != end; ++w) bundle_pull_word(ws_, w, false, marks, hit, v, good);
        }
        account(v);
        stuck.fetch_add(v.stuck, std::memory_order_relaxed);
        entered.fetch_add(v.entered, std::memory_order_relaxed);
        edges.fetch_add(v.edges, std::memory_order_relaxed);
      });
      if (entered.load() == 0 || stuck.load() == 0) return true;
      if (edges.load() * g.num_states() > kSweepFactor * entered.load() * g.num_edges()) return false;
    }
  }

  std::size_t bundle_size(BundleId b) const { return ws_.game.bundle_states[b + 1] - ws_.game.bundle_states[b]; }

  // Bundle b is good, in bundle sweeps: its states enter Y, by its flag when
  // it is flagged, else by their marks.
  void enter(BundleId b) {
    if (flag_now_ && bundle_size(b) >= flag_states_) {
      std::atomic_ref<std::uint8_t>(bundle_in_y_[b]).store(1, std::memory_order_relaxed);
      flagged_.store(true, std::memory_order_relaxed);
    } else {
      enter_marks(ws_.game, marks_.data(), b);
    }
  }

  // Marks every good choice that the bundle sweeps left unmarked (one pull
  // over them, against the target and Y), then closes Y by levels: after
  // this, choice_good is exact, as pushes and νX need.
  void materialize() {
    for_range(tbb::blocked_range<std::size_t>(0, ws_.choice_good.num_words(), kWordGrain),
              [&](const auto& r) {
                for (std::size_t w = r.begin(); w != r.end(); ++w) good_prefix_word(ws_, w);
              });
    const Hits hit(ws_.reached, *target_);  // Y is not written during the pull
    sweep_words(ws_.choice_good.num_words(), [&](std::size_t w, Visits& v, auto& ready) {
      attractor_pull_word<Atomic>(ws_, w, v, [&](BundleId b) { ready.push_back(b); }, hit);
    });
    frontier_.clear();
    expand_collected(enter_);
    close_attractor();
    exact_ = true;
  }

  void close_attractor() {
    run_levels(
        [&](Visits& v) { attractor_worklist(ws_, frontier_, v, kSerialStack); },
        [&](std::size_t w, Visits& v, auto& ready) {
          attractor_pull_word<Atomic>(ws_, w, v, [&](BundleId b) { ready.push_back(b); });
        },
        [&](StateId t, Visits& v, auto& ready) {
          attractor_push<Atomic>(ws_, t, v, [&](BundleId b) { ready.push_back(b); });
        },
        enter_);
  }

  // Propagates frontier_ until it is empty, one level at a time.
  template <class SerialRun, class PullWord, class PushState, class Expand>
  void run_levels(SerialRun&& serial, PullWord&& pull_word, PushState&& push_state, Expand&& expand) {
    const GameGraph& g = ws_.game;
    while (!frontier_.empty()) {
      std::uint64_t entries = 0;
      for (StateId s : frontier_) entries += in_degree(g, s);
      if (entries < kSerialEdges && frontier_.size() <= kSerialStack) {
        Visits v;
        serial(v);  // leaves the unfinished stack in frontier_
        account(v);
        continue;
      }
      if (entries * kPullFactor > ws_.unsettled_edges) {
        sweep_words(ws_.choice_good.num_words(), pull_word);
      } else {
        for_range(tbb::blocked_range<std::size_t>(0, frontier_.size(), kStateGrain), [&](const auto& r) {
          Visits v;
          auto& found = collected_.local();
          for (std::size_t k = r.begin(); k != r.end(); ++k) push_state(frontier_[k], v, found);
          account(v);
        });
      }
      frontier_.clear();
      expand_collected(expand);
    }
  }

  // Runs body(w, visits, collected bundles) over every word index in parallel.
  template <class Body>
  void sweep_words(std::size_t num_words, Body&& body) {
    for_range(tbb::blocked_range<std::size_t>(0, num_words, kWordGrain), [&](const auto& r) {
      Visits v;
      auto& found = collected_.local();
      for (std::size_t w = r.begin(); w != r.end(); ++w) body(w, v, found);
      account(v);
    });
  }

  // Second phase of a level: the bundles the first phase completed hand
  // their states to expand(sync, b, out), which appends the ones that
  // changed; they become frontier_. Few bundles: one thread, plain stores.
  template <class Expand>
  void expand_collected(Expand&& expand) {
    bundles_.clear();
    collected_.for_each([&](std::vector<BundleId>& found) {
      bundles_.insert(bundles_.end(), found.begin(), found.end());
      found.clear();
    });
    if (bundles_.size() <= 64) {
      for (BundleId b : bundles_) expand(Serial{}, b, frontier_);
      return;
    }
    const GameGraph& g = ws_.game;
    std::uint64_t moved = 0;
    for (BundleId b : bundles_) moved += g.bundle_states[b + 1] - g.bundle_states[b];
    if (moved * kSweepStates > g.num_states()) {
      // Many states: stream over all state words (no atomics, sequential
      // reads of state_bundle) rather than scatter locked updates.
      for_range(tbb::blocked_range<std::size_t>(0, ws_.reached.num_words(), kWordGrain), [&](const auto& r) {
        auto& out = states_.local();
        for (std::size_t w = r.begin(); w != r.end(); ++w) expand.sweep(w, out);
      });
    } else {
      for_range(tbb::blocked_range<std::size_t>(0, bundles_.size(), 64), [&](const auto& r) {
        auto& out = states_.local();
        for (std::size_t k = r.begin(); k != r.end(); ++k) expand(Atomic{}, bundles_[k], out);
      });
    }
    states_.for_each([&](std::vector<StateId>& out) {
      frontier_.insert(frontier_.end(), out.begin(), out.end());
      out.clear();
    });
  }

  void account(const Visits& v) {
    edges_.fetch_add(v.edges, std::memory_order_relaxed);
    std::atomic_ref<std::uint64_t>(ws_.unsettled_edges).fetch_sub(v.settled, std::memory_order_relaxed);
  }

  Workspace<Counter> ws_;
  SolveStats& stats_;
  // The second-phase steps, for expand_collected.
  // Each moves states into Y (Enter) or out of X (Drop), by bundle or, for
  // large levels, by a sweep over the words of the state set.
  struct Enter {
    Workspace<Counter>* ws;
    template <class Sync>
    void operator()(Sync, BundleId b, std::vector<StateId>& out) const { enter_bundle<Sync>(*ws, b, out); }
    void sweep(std::size_t w, std::vector<StateId>& out) const { enter_good_word(*ws, w, out); }
  };
  struct Drop {
    Workspace<Counter>* ws;
    template <class Sync>
    void operator()(Sync, BundleId b, std::vector<StateId>& out) const { drop_bundle<Sync>(*ws, b, out); }
    void sweep(std::size_t w, std::vector<StateId>& out) const { drop_out_word(*ws, w, out); }
  };
  // Bundle sweeps: Y and the target states (fixpoint.hpp).
  LargeArray<std::uint8_t> marks_;
  // Flagged bundles: per bundle, in Y (empty when the bundles are small).
  std::vector<std::uint8_t> bundle_in_y_;
  std::size_t flag_states_ = kFlaggedBundleStates;
  bool flag_now_ = false;             // this attractor's sweeps flag the large bundles
  std::atomic<bool> flagged_{false};  // some flagged bundle entered Y in this attractor's sweeps
  const SysTarget* target_ = nullptr;  // of the current attractor (the driver keeps it alive)
  bool exact_ = true;                   // choice_good holds every good choice
  const Enter enter_{&ws_};
  const Drop drop_{&ws_};
  std::atomic<std::uint64_t> edges_{0};
  std::vector<StateId> frontier_;
  std::vector<BundleId> bundles_;
  const bool inline_;  // Loops::Inline
  template <class Body>
  void for_range(const tbb::blocked_range<std::size_t>& range, const Body& body) const {
    if (inline_)
      body(range);
    else
      tbb::parallel_for(range, body);
  }
  template <class Body>
  void for_index(std::size_t n, const Body& body) const {
    if (inline_)
      for (std::size_t i = 0; i < n; ++i) body(i);
    else
      tbb::parallel_for(std::size_t{0}, n, body);
  }
  PerThreadVectors<BundleId> collected_;
  PerThreadVectors<StateId> states_;
};

}  // namespace gr1x::fixpoint
