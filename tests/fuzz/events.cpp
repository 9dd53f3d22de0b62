// Fuzz harness: the events file of `gr1x run` (docs/events.md).
#include "fuzz_support.hpp"
#include "gr1x/simulator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = gr1x::fuzz::as_text(data, size);
  gr1x::fuzz::expect_clean("fuzz.events", [&] { (void)gr1x::parse_events(text, "fuzz.events"); });
  return 0;
}
