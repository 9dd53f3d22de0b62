// The strategy harnesses (one per readable row of the format table): read
// the input with that row's reader against kSmallSpec under a small budget,
// then verify what was read.
#pragma once

#include "fuzz_support.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/strategy_io.hpp"
#include "gr1x/verify.hpp"

namespace gr1x::fuzz {

inline void read_and_verify(StrategyFormat format, const std::uint8_t* data, std::size_t size) {
  static const Spec spec = parse_slugsin(kSmallSpec, "small.slugsin");
  const std::string text = as_text(data, size);
  expect_clean("fuzz.strategy", [&] {
    StrategyReadOptions options;
    options.file = "fuzz.strategy";
    options.spec = &spec;
    options.max_memory = kBudget;
    const Strategy strategy = format_info(format).read(text, options);
    for (Semantics semantics : {Semantics::Standard, Semantics::Robotics})
      (void)verify_strategy(spec, strategy, semantics, kBudget);
  });
}

}  // namespace gr1x::fuzz
