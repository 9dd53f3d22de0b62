// build_indexes(): bundle → states and state → predecessor choices, by
// counting sort (see enumerate_finish.hpp).
#include <algorithm>
#include <unordered_map>
#include <utility>
#include <vector>

#include <tbb/parallel_invoke.h>

#include "enumerate_finish.hpp"

namespace gr1x::enumeration {

void index_bundle_states(GameGraph& g) {
  const std::size_t n = g.state_bundle.size();
  const std::size_t nb = g.num_bundles();
  g.bundle_states.assign(nb + 1, 0);
  for (BundleId b : g.state_bundle) ++g.bundle_states[b + 1];
  for (std::size_t b = 0; b < nb; ++b) g.bundle_states[b + 1] += g.bundle_states[b];
  g.bundle_state_ids.resize_for_overwrite(n);  // every entry is written below
  std::vector<std::uint32_t> fill(g.bundle_states.begin(), g.bundle_states.end() - 1);
  for (StateId s = 0; s < n; ++s) g.bundle_state_ids[fill[g.state_bundle[s]]++] = s;
}

namespace {
// pred[cursor[t]++] = c for each edge c → t of choices [first, last), in
// choice order. Through local pointers with the choice's end held: a
// store through `cursor` could otherwise change choice_edges for all the
// compiler knows, and a dense game (275 edges per state) reloaded it on
// every edge.
void fill_predecessors(GameGraph& g, std::size_t first, std::size_t last, std::uint32_t* cursor) {
  const EdgeId* choice_edges = g.choice_edges.data();
  const StateId* successors = g.successors.data();
  ChoiceId* pred = g.pred_choices.data();
  for (std::size_t c = first; c < last; ++c) {
    const EdgeId end = choice_edges[c + 1];
    // The cursor read, then incremented in place (one instruction where
    // cursor[t]++ kept the address and stored the sum: 4 per edge, not 6).
#pragma GCC unroll 4
    for (EdgeId e = choice_edges[c]; e < end; ++e) {
      const StateId t = successors[e];
      pred[cursor[t]] = static_cast<ChoiceId>(c);
      ++cursor[t];
    }
  }
}
// The same from the lists' ends: pred[--cursor[t]] = c, choices from last
// - 1 down to first, so each list's tail holds them in choice order.
void fill_predecessors_backwards(GameGraph& g, std::size_t first, std::size_t last, std::uint32_t* cursor) {
  const EdgeId* choice_edges = g.choice_edges.data();
  const StateId* successors = g.successors.data();
  ChoiceId* pred = g.pred_choices.data();
  for (std::size_t c = last; c-- > first;) {
    const EdgeId begin = choice_edges[c];
    // Decremented in place, then read (see fill_predecessors()).
#pragma GCC unroll 4
    for (EdgeId e = choice_edges[c + 1]; e-- > begin;) {
      const StateId t = successors[e];
      --cursor[t];
      pred[cursor[t]] = static_cast<ChoiceId>(c);
    }
  }
}
// The predecessors from the shared successor lists, when every choice took
// one (BuiltGraph::choice_lists): a state in one list, once, has the
// choices that took that list as its predecessors, in choice order, so
// they are copied, a list's uses at a time; the others are counted as in
// fill_predecessors(), over their entries in the lists only.
// example_outermost: 2,196 of 2,928 states, 588 k of 804 k edges, are in
// one list; its counting sort took 5 instructions per edge. False, with
// nothing written, when the lists are taken under 8 times each on average
// (a copy per state then costs more than counting its few edges: water_reservoir,
// robotWaiter) or under a quarter of the edges go to states of one list
// (the grid 200 8: none), where the counting sort over the edges is done.
bool fill_predecessors_from_lists(BuiltGraph& built) {
  GameGraph& g = built.graph;
  const std::size_t n = g.state_bundle.size(), choices = g.num_choices();
  const LargeArray<std::uint32_t>& choice_lists = built.choice_lists;
  if (choices == 0 || choice_lists.size() != choices || built.list_states.size() * 8 > g.successors.size())
    return false;
  const std::size_t num_lists = built.list_begin.size() - 1;
  const std::uint32_t* const list_begin = built.list_begin.data();
  const StateId* const list_states = built.list_states.data();
  std::vector<std::uint32_t> use_begin(num_lists + 1, 0);
  // Each list's uses: the choice that made it and the builder's count of
  // the others, when it passes them (a pass over the choices otherwise).
  if (built.list_reuses.size() == num_lists) {
    for (std::size_t l = 0; l < num_lists; ++l) use_begin[l + 1] = built.list_reuses[l] + 1;
  } else {
    for (std::uint32_t l : choice_lists) ++use_begin[l + 1];
  }
  std::vector<std::uint32_t> entries(n, 0);  // per state, its entries in the lists; later its cursor
  for (std::size_t i = 0; i < built.list_states.size(); ++i) ++entries[list_states[i]];
  std::size_t copied = 0;
  for (std::size_t l = 0; l < num_lists; ++l)
    for (std::uint32_t i = list_begin[l]; i < list_begin[l + 1]; ++i)
      if (entries[list_states[i]] == 1) copied += use_begin[l + 1];
  if (copied * 4 < g.successors.size()) return false;
  for (std::size_t l = 0; l < num_lists; ++l) use_begin[l + 1] += use_begin[l];
  std::vector<ChoiceId> uses(choices);  // list l's choices from use_begin[l], in choice order
  {
    std::vector<std::uint32_t> at(use_begin.begin(), use_begin.end() - 1);
    for (std::size_t c = 0; c < choices; ++c) uses[at[choice_lists[c]]++] = static_cast<ChoiceId>(c);
  }
  const std::uint32_t* const pred_begin = g.pred_begin.data();
  ChoiceId* const pred = g.pred_choices.data();
  // A state in several lists has the merge of their uses as predecessors,
  // so states in the same lists (the same sequence, with repeats) have the
  // same predecessor list: it is counted for the first of them and copied
  // to the others. example_outermost: 732 states in several lists, with
  // 216 k edges, have 61 sequences; counting their edges one by one was
  // three quarters of build_indexes().
  std::vector<StateId> counted(n);  // per state in several lists, the state whose list it copies
  std::vector<std::pair<StateId, StateId>> copies;  // (state, the state it copies)
  std::vector<std::uint32_t> member_end(n);  // per state in several lists, where its sequence ends
  std::uint32_t members = 0;
  for (StateId t = 0; t < n; ++t)
    if (entries[t] > 1) {
      counted[t] = t;
      member_end[t] = members;  // its start, until the lists are filed
      members += entries[t];
    }
  if (members) {
    std::vector<std::uint32_t> member_lists(members);
    for (std::uint32_t l = 0; l < num_lists; ++l)
      for (std::uint32_t i = list_begin[l]; i < list_begin[l + 1]; ++i)
        if (entries[list_states[i]] > 1) member_lists[member_end[list_states[i]]++] = l;
    std::unordered_map<std::uint64_t, StateId> first_of;  // a sequence's hash → its first state
    for (StateId t = 0; t < n; ++t) {
      if (entries[t] < 2) continue;
      const std::uint32_t* seq = member_lists.data() + member_end[t] - entries[t];
      std::uint64_t h = entries[t];
      for (std::uint32_t k = 0; k < entries[t]; ++k) h = (h ^ seq[k]) * 0x9e3779b97f4a7c15ull + (h >> 29);
      const auto [it, fresh] = first_of.try_emplace(h, t);
      if (fresh) continue;
      const StateId r = it->second;  // a hash shared by two sequences leaves t counted
      if (entries[r] == entries[t] &&
          std::equal(seq, seq + entries[t], member_lists.data() + member_end[r] - entries[r])) {
        counted[t] = r;
        copies.emplace_back(t, r);
      }
    }
  }
  std::vector<std::uint32_t> shared_begin(num_lists + 1, 0);  // list l's counted states from shared_begin[l]
  std::vector<StateId> shared;
  for (std::size_t l = 0; l < num_lists; ++l) {
    shared_begin[l] = static_cast<std::uint32_t>(shared.size());
    for (std::uint32_t i = list_begin[l]; i < list_begin[l + 1]; ++i) {
      const StateId t = list_states[i];
      if (entries[t] == 1) std::copy(uses.data() + use_begin[l], uses.data() + use_begin[l + 1], pred + pred_begin[t]);
      else if (counted[t] == t) shared.push_back(t);
    }
  }
  shared_begin[num_lists] = static_cast<std::uint32_t>(shared.size());
  if (shared.empty()) return true;  // every state in at most one list (CleanRooms)
  std::uint32_t* const cursor = entries.data();
  std::copy(pred_begin, pred_begin + n, cursor);
  const StateId* const shared_states = shared.data();
  for (std::size_t c = 0; c < choices; ++c) {
    const std::uint32_t l = choice_lists[c], end = shared_begin[l + 1];
    // Read, then incremented in place (see fill_predecessors()).
    for (std::uint32_t i = shared_begin[l]; i < end; ++i) {
      const StateId t = shared_states[i];
      pred[cursor[t]] = static_cast<ChoiceId>(c);
      ++cursor[t];
    }
  }
  for (const auto& [t, r] : copies) std::copy(pred + pred_begin[r], pred + pred_begin[r + 1], pred + pred_begin[t]);
  return true;
}
}  // namespace

bool build_indexes(BuiltGraph& built, unsigned threads) {
  GameGraph& g = built.graph;
  const std::size_t n = g.state_bundle.size(), edges = g.successors.size(), choices = g.num_choices();
  index_bundle_states(g);
  // state → predecessor choices, on the state table's memory (no longer
  // needed, and already written once). Every entry is written below.
  g.pred_choices = std::move(built.state_table).recycle_as<ChoiceId>();
  g.pred_choices.resize_for_overwrite(edges);
  // pred_begin[t + 1] holds t's in-degree (GraphBuilder::add_bundle).
  if (g.pred_begin.size() != n + 1) throw Error(ErrorKind::Internal, "enumerator: in-degrees not counted");
  for (std::size_t s = 0; s < n; ++s) g.pred_begin[s + 1] += g.pred_begin[s];
  const bool from_lists = fill_predecessors_from_lists(built);
  built.choice_lists = {};
  built.list_begin = {};
  built.list_states = {};
  built.list_reuses = {};
  if (from_lists) return true;
  // Sorted in one range of choices, or in two consecutive ones at once,
  // each with a cursor per state: t's list holds part 0's choices into t,
  // then part 1's, in choice order as one pass makes it. Two only with two
  // edges per state: their cursors (8 bytes per state) then fit in what
  // the budget counts for solving, which is not allocated yet
  // (GraphBuilder::estimated_bytes).
  if (threads < 2 || edges < 2 * n) {
    // pred_begin[t] serves as t's cursor, which leaves it at t+1's start;
    // shifting back restores it.
    fill_predecessors(g, 0, choices, g.pred_begin.data());
    for (std::size_t s = n; s > 0; --s) g.pred_begin[s] = g.pred_begin[s - 1];
    g.pred_begin[0] = 0;
    return false;
  }
  // Part 0: choices [0, middle), about half the edges; part 1 the rest.
  const auto middle = static_cast<std::size_t>(
      std::lower_bound(g.choice_edges.begin(), g.choice_edges.begin() + std::ptrdiff_t(choices),
                       static_cast<EdgeId>(edges / 2)) -
      g.choice_edges.begin());
  // Part 0 fills each list from its start, part 1 from its end: neither
  // needs the other's counts.
  std::vector<std::uint32_t> cursor(g.pred_begin.begin(), g.pred_begin.end() - 1);  // list starts
  std::vector<std::uint32_t> ends(g.pred_begin.begin() + 1, g.pred_begin.end());
  tbb::parallel_invoke([&] { fill_predecessors(g, 0, middle, cursor.data()); },
                       [&] { fill_predecessors_backwards(g, middle, choices, ends.data()); });
  return false;
}

}  // namespace gr1x::enumeration
