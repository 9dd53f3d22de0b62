// Fuzz harness: the aut strategy reader, then the verifier.
#include "strategy_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gr1x::fuzz::read_and_verify(gr1x::StrategyFormat::Aut, data, size);
  return 0;
}
