// gr1x_game_hash — builds a spec's game as `gr1x solve` does (merged states,
// reduced choices and outputs; --full-states: the full game) and prints one
// line: the counts and an FNV-1a hash over every GameGraph array and goal
// bit. Two builds of gr1x that print the same line built the same game;
// used to check that a speed-up changed nothing (issue 10).
//
//   build/gr1x_game_hash spec.slugsin [--full-states] [--threads N]
//   build/gr1x_game_hash --executor-mailbot K
//       the executor's mailbot (data/ltlmop/mailbot) started with K-1 letters
//       and the resynthesis the K-th letter (a new sensor) causes, as
//       BM_ExecutorResynthesis runs it: the line of the game before and of
//       the game after, each with its W.
//   build/gr1x_game_hash --executor-mailbot-chain K
//       one executor started with no letter, letters 1..K arriving one by
//       one (each resynthesis follows the previous one): a line per game.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <span>
#include <string>

#include "gr1x/error.hpp"
#include "gr1x/executor.hpp"
#include "gr1x/frontend.hpp"
#include "gr1x/game.hpp"
#include "gr1x/large_array.hpp"

namespace {

std::string hash_line(const gr1x::GameGraph& g, const gr1x::Bitset* winning) {
  char line[256];
  std::snprintf(line, sizeof line, "states %zu bundles %zu choices %zu edges %zu goals %zu+%zu hash %016llx",
                g.num_states(), g.num_bundles(), g.num_choices(), g.num_edges(), g.env_goals.size(),
                g.sys_goals.size(), static_cast<unsigned long long>(gr1x::content_hash(g)));
  std::string out = line;
  if (winning) {
    std::snprintf(line, sizeof line, " W %zu hash %016llx", winning->count(),
                  static_cast<unsigned long long>(gr1x::content_hash(*winning)));
    out += line;
  }
  return out;
}

// The mailbot of bench/bench_executor.cpp with k letters known already (l01 … lk for offices r1 … r6 in turn).
gr1x::Mission mailbot(int k) {
  gr1x::Mission m = gr1x::load_mission(GR1X_DATA_DIR "/ltlmop/mailbot/dynamicletters_simple.spec");
  for (auto& g : m.groups)
    for (int i = 1; i <= k; ++i) {
      if (g.name == "Letters") g.members.push_back((i < 10 ? "l0" : "l") + std::to_string(i));
      if (g.name == "Offices") g.members.push_back("r" + std::to_string(1 + (i - 1) % 6));
    }
  return m;
}

void print_mission(const char* what, const gr1x::Executor& ex, const char* path) {
  const auto m = ex.mission();
  std::printf("%s %s path %s\n", what, hash_line(m->game(), &m->winning()).c_str(), path);
}

int executor_mailbot(int k, bool chain) {
  gr1x::ExecutorCallbacks cb;
  std::string path = "-";
  bool applied = true;
  cb.resynthesis_finished = [&](const gr1x::ResynthesisReport& r) {
    path = gr1x::to_string(r.resolve_stats.path);
    applied = r.applied && r.realizable;
  };
  gr1x::Executor ex(mailbot(chain ? 0 : k - 1), gr1x::ExecutorOptions{}, cb);
  ex.start({}, "mailRoom");
  print_mission("before", ex, "-");
  for (int i = chain ? 1 : k; i <= k; ++i) {
    const std::string name = "newcomer" + std::to_string(i);
    const std::string office = "r" + std::to_string(1 + (i - 1) % 6);
    const gr1x::Arrival letter{"", name, {{"", office}}, {{name, true}}};
    ex.step({{"newLetter", true}, {name, true}}, {&letter, 1});
    ex.step({{"newLetter", false}, {name, true}});
    std::printf("k=%d ", i);
    print_mission("after", ex, path.c_str());
    if (!applied) {
      std::fprintf(stderr, "gr1x_game_hash: the resynthesis after letter %d was not applied\n", i);
      return 1;
    }
  }
  return 0;
}

}  // namespace

namespace {
int usage(std::FILE* to, int code) {
  std::fprintf(to,
               "usage: gr1x_game_hash SPEC [--full-states] [--threads N]\n"
               "       gr1x_game_hash --executor-mailbot K | --executor-mailbot-chain K\n"
               "  one line per game: its counts and a hash of every GameGraph array (and W for the executor's)\n");
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  gr1x::place_heap_on_huge_pages();  // as the CLI does: the games must not depend on it
  if (argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) return usage(stdout, 0);
  if (argc == 3 && (!std::strcmp(argv[1], "--executor-mailbot") || !std::strcmp(argv[1], "--executor-mailbot-chain"))) {
    try {
      return executor_mailbot(std::stoi(argv[2]), !std::strcmp(argv[1], "--executor-mailbot-chain"));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gr1x_game_hash: %s\n", e.what());
      return 1;
    }
  }
  if (argc < 2) return usage(stderr, 2);
  bool full = false;
  unsigned threads = 0;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--full-states")) full = true;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      char* end = nullptr;
      threads = unsigned(std::strtoul(argv[++i], &end, 10));
      if (*end || threads == 0) {
        std::fprintf(stderr, "gr1x_game_hash: --threads needs a positive number, not '%s'\n", argv[i]);
        return 2;
      }
    }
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
    std::printf("%s\n", hash_line(g, nullptr).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gr1x_game_hash: %s\n", e.what());
    return 1;
  }
  return 0;
}
