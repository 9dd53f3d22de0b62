// Fuzz harness: the slugsin reader, then the game under a small budget.
#include "fuzz_support.hpp"
#include "gr1x/slugsin.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = gr1x::fuzz::as_text(data, size);
  gr1x::fuzz::expect_clean("fuzz.slugsin", [&] {
    const gr1x::Spec spec = gr1x::parse_slugsin(text, "fuzz.slugsin");
    gr1x::fuzz::solve_small(spec, gr1x::Semantics::Standard);
  });
  return 0;
}
