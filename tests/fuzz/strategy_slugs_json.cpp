// Fuzz harness: the slugs-json strategy reader, then the verifier.
#include "strategy_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gr1x::fuzz::read_and_verify(gr1x::StrategyFormat::SlugsJson, data, size);
  return 0;
}
