// Fuzz harness: a Structured English .spec with its .regions as one input,
// the .spec text first, then a line holding only kRegionsSeparator, then the
// .regions text (no separator: no region text). A spec that parses is
// translated and its game built under a small budget.
#include <string_view>

#include "fuzz_support.hpp"
#include "gr1x/structured_english.hpp"

namespace {
constexpr std::string_view kRegionsSeparator = "\n%%%% regions %%%%\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input = gr1x::fuzz::as_text(data, size);
  const std::size_t cut = input.find(kRegionsSeparator);
  const std::string spec_text = input.substr(0, cut);
  const std::string regions_text = cut == std::string::npos ? "" : input.substr(cut + kRegionsSeparator.size());
  gr1x::fuzz::expect_clean("fuzz.", [&] {
    const gr1x::Mission mission =
        gr1x::parse_mission_texts(spec_text, "fuzz.spec", regions_text, "fuzz.regions");
    const gr1x::Spec spec = gr1x::translate(mission, mission.initial_groups());
    gr1x::fuzz::solve_small(spec, gr1x::Semantics::Robotics);
  });
  return 0;
}
