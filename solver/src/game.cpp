// GameGraph's methods and the options' defaults (gr1x/game.hpp); the graph
// itself is built by build_game() (enumerate.cpp).
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <thread>

#include "gr1x/game.hpp"

namespace gr1x {

std::size_t GameGraph::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t n = bytes(valuations) + bytes(state_bundle) + bytes(bundle_choices) + bytes(bundle_states) +
                  bytes(bundle_state_ids) + bytes(choice_edges) + bytes(successors) + bytes(choice_bundle) +
                  bytes(pred_begin) + bytes(pred_choices) + bytes(init_groups) + bytes(init_states) +
                  bytes(init_inputs) + bytes(state_variables);
  for (const auto* goals : {&env_goals, &sys_goals})
    for (const Goal& g : *goals) n += (g.states.num_words() + g.edges.num_words()) * sizeof(std::uint64_t);
  return n;
}

namespace {
struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  }
  template <class T>
  void array(const T& a) {
    const std::uint64_t n = a.size();
    bytes(&n, sizeof n);
    if (n) bytes(a.data(), n * sizeof(a.data()[0]));
  }
  void bits(const Bitset& b) {
    for (std::size_t i = 0; i < b.size(); ++i) {
      const unsigned char bit = b.test(i);
      bytes(&bit, 1);
    }
  }
};
}  // namespace

std::uint64_t content_hash(const GameGraph& g) {
  Fnv f;
  f.array(g.state_variables);
  f.array(g.bundle_variables);
  f.array(g.label_only_inputs);
  f.array(g.initial_free_inputs);
  f.array(g.label_only_outputs);
  f.array(g.initial_free_outputs);
  f.array(g.valuations);
  f.array(g.state_bundle);
  f.array(g.bundle_choices);
  f.array(g.bundle_states);
  f.array(g.bundle_state_ids);
  f.array(g.choice_edges);
  f.array(g.successors);
  f.array(g.choice_bundle);
  f.array(g.pred_begin);
  f.array(g.pred_choices);
  f.array(g.init_groups);
  f.array(g.init_states);
  f.array(g.init_inputs);
  for (const auto* goals : {&g.env_goals, &g.sys_goals})
    for (const Goal& goal : *goals) {
      const auto kind = static_cast<std::uint8_t>(goal.kind);
      f.bytes(&kind, 1);
      f.bits(goal.kind == Goal::Kind::State ? goal.states : goal.edges);
    }
  return f.h;
}

std::uint64_t content_hash(const Bitset& bits) {
  Fnv f;
  f.bits(bits);
  return f.h;
}

void require_full_valuations(const GameGraph& game, const char* what) {
  if (game.merges_unread_variables || game.reduces_choices || game.reduces_outputs)
    throw Error(ErrorKind::Internal, std::string(what) +
                                         " needs a game built with every variable's value "
                                         "(BuildOptions::merge_unread_variables, reduce_choices and "
                                         "reduce_outputs off)");
}

std::size_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::size_t{4} << 30;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2;
}

std::size_t resolve_memory_budget(std::size_t requested) {
  return requested ? requested : default_memory_budget();
}

unsigned resolve_threads(unsigned requested) {
  if (requested) return requested;
  // The CPUs this process may run on: what tbb::info::default_concurrency()
  // answers, without starting TBB (a small game never needs it).
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) > 0)
    return static_cast<unsigned>(CPU_COUNT(&cpus));
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace gr1x
