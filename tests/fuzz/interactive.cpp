// Fuzz harness: the interactive protocol's command reader, served on the
// solved game of kSmallSpec.
#include <sstream>

#include "fuzz_support.hpp"
#include "gr1x/interactive.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/strategy.hpp"

namespace {
struct Solved {
  gr1x::Spec spec = gr1x::parse_slugsin(gr1x::fuzz::kSmallSpec, "small.slugsin");
  gr1x::SolveResult result = [this] {
    gr1x::SolveRequest request;
    request.threads = 1;
    return gr1x::solve_spec(spec, request);
  }();
  gr1x::SystemRanks ranks{result.game, result.solution.winning};
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Solved solved;
  std::istringstream in(gr1x::fuzz::as_text(data, size));
  std::ostringstream out, diagnostics;
  gr1x::fuzz::expect_clean("fuzz.", [&] {
    gr1x::serve_interactive(in, out, diagnostics, solved.spec, solved.ranks, solved.result.verdict.realizable);
  });
  return 0;
}
