// Fuzz harness: the .regions reader (both formats) and the map geometry.
#include "fuzz_support.hpp"
#include "gr1x/regions.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = gr1x::fuzz::as_text(data, size);
  gr1x::fuzz::expect_clean("fuzz.regions", [&] { (void)gr1x::parse_regions(text, "fuzz.regions"); });
  return 0;
}
