// gr1x_game_hash — builds a spec's game as `gr1x solve` does (merged states,
// reduced choices and outputs; --full-states: the full game) and prints one
// line: the counts and an FNV-1a hash over every GameGraph array and goal
// bit. Two builds of gr1x that print the same line built the same game;
// used to check that a speed-up changed nothing (issue 10).
//
//   build/gr1x_game_hash spec.slugsin [--full-states] [--threads N]
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>

#include "gr1x/error.hpp"
#include "gr1x/frontend.hpp"
#include "gr1x/game.hpp"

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
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gr1x_game_hash SPEC [--full-states] [--threads N]\n");
    return 2;
  }
  bool full = false;
  unsigned threads = 0;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--full-states")) full = true;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = unsigned(std::stoul(argv[++i]));
    else {
      std::fprintf(stderr, "gr1x_game_hash: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  try {
    const gr1x::LoadedSpec loaded = gr1x::load_spec_file(argv[1]);
    gr1x::BuildOptions o;
    o.threads = threads;
    o.merge_unread_variables = o.reduce_choices = o.reduce_outputs = !full;
    const gr1x::GameGraph g = gr1x::build_game(loaded.spec, o);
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
      for (const gr1x::Goal& goal : *goals) {
        const auto kind = static_cast<std::uint8_t>(goal.kind);
        f.bytes(&kind, 1);
        const gr1x::Bitset& b = goal.kind == gr1x::Goal::Kind::State ? goal.states : goal.edges;
        for (std::size_t i = 0; i < b.size(); ++i) {
          const unsigned char bit = b.test(i);
          f.bytes(&bit, 1);
        }
      }
    std::printf("states %zu bundles %zu choices %zu edges %zu goals %zu+%zu hash %016llx\n", g.num_states(),
                g.num_bundles(), g.num_choices(), g.num_edges(), g.env_goals.size(), g.sys_goals.size(),
                static_cast<unsigned long long>(f.h));
  } catch (const gr1x::Error& e) {
    std::fprintf(stderr, "gr1x_game_hash: %s\n", e.what());
    return 1;
  }
  return 0;
}
