// gr1x — command-line entry point: a thin layer over the gr1x libraries.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "commands.hpp"
#include "gr1x/error.hpp"
#include "gr1x/large_array.hpp"

namespace {

const char* const kMainHelp =
    "usage: gr1x COMMAND [ARGS]\n"
    "\n"
    "Synthesizes correct-by-construction controllers from GR(1) specifications.\n"
    "\n"
    "commands:\n"
    "  solve FILE        decide realizability (and write strategies)\n"
    "  compile FILE      translate an LTLMoP .spec to GR(1) formulas or slugsin\n"
    "  interactive FILE  step a strategy over slugs' --interactiveStrategy protocol\n"
    "  verify SPEC STRAT check a strategy against a spec, independently of the solver\n"
    "  run FILE          run the mission on the executor (events, open world, map)\n"
    "  help [COMMAND]    show help\n"
    "\n"
    "Run 'gr1x COMMAND --help' for the options of a command.\n"
    "\n"
    "environment:\n"
    "  GR1X_HUGE_PAGES=0  keep all memory on 4 KiB pages; by default the heap and\n"
    "                     the game's big arrays are on transparent huge pages,\n"
    "                     which take far fewer page faults to fill\n"
    "  GR1X_PLUGIN_DIR    where to look for the graphblas engine's plugin\n";

struct Command {
  const char* name;
  int (*run)(const gr1x::cli::Args&);
  const char* const* help;
};

const Command kCommands[] = {
    {"solve", &gr1x::cli::cmd_solve, &gr1x::cli::kSolveHelp},
    {"compile", &gr1x::cli::cmd_compile, &gr1x::cli::kCompileHelp},
    {"interactive", &gr1x::cli::cmd_interactive, &gr1x::cli::kInteractiveHelp},
    {"verify", &gr1x::cli::cmd_verify, &gr1x::cli::kVerifyHelp},
    {"run", &gr1x::cli::cmd_run, &gr1x::cli::kRunHelp},
};

const Command* find(const char* name) {
  for (const auto& c : kCommands)
    if (std::strcmp(c.name, name) == 0) return &c;
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  gr1x::place_heap_on_huge_pages();  // before any other thread starts; GR1X_HUGE_PAGES=0 turns it off
  if (argc < 2) {
    std::fputs(kMainHelp, stderr);
    return 2;
  }
  const std::string first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") {
    if (first == "help" && argc > 2) {
      if (const Command* c = find(argv[2])) {
        std::fputs(*c->help, stdout);
        return 0;
      }
      std::fprintf(stderr, "gr1x: unknown command '%s'\n", argv[2]);
      return 2;
    }
    std::fputs(kMainHelp, stdout);
    return 0;
  }
  if (first == "--version") {
    std::puts("gr1x 0.1.0");
    return 0;
  }
  const Command* cmd = find(argv[1]);
  if (!cmd) {
    std::fprintf(stderr, "gr1x: unknown command '%s'\n\n%s", argv[1], kMainHelp);
    return 2;
  }
  gr1x::cli::Args args(argv + 2, argv + argc);
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::fputs(*cmd->help, stdout);
      return 0;
    }
  try {
    return cmd->run(args);
  } catch (const gr1x::Error& e) {
    std::fprintf(stderr, "gr1x %s: error: %s\n", cmd->name, e.what());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "gr1x %s: error: out of memory (try a smaller spec or --max-memory)\n", cmd->name);
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gr1x %s: internal error: %s\n", cmd->name, e.what());
    return 4;
  }
}
