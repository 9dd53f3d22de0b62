// Fuzz harness: LTLMoP's pure LTL (`parser: ltl`). The input is the Spec
// section of a .spec whose settings are fixed (two sensors, two actions, a
// custom proposition, a three-region map); a spec that parses is translated
// and its game built under a small budget.
#include "fuzz_support.hpp"
#include "gr1x/structured_english.hpp"

namespace {
constexpr const char* kSettings =
    "===== SETTINGS =====\n\nCompileOptions:\nparser: ltl\n\nRegionFile:\nfuzz.regions\n\n"
    "Sensors:\nfire, 1\nperson, 1\n\nActions:\nalarm, 1\npick_up, 1\n\nCustoms:\ncarrying\n\n"
    "===== SPECIFICATION =====\n\nSpec:\n";
constexpr const char* kRegions = "Regions:\nr1\trect\nr2\trect\nr3\trect\nTransitions:\nr1\tr2\nr2\tr3\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string spec_text = kSettings + gr1x::fuzz::as_text(data, size);
  gr1x::fuzz::expect_clean("fuzz.", [&] {
    const gr1x::Mission mission = gr1x::parse_mission_texts(spec_text, "fuzz.spec", kRegions, "fuzz.regions");
    const gr1x::Spec spec = gr1x::translate(mission, mission.initial_groups());
    gr1x::fuzz::solve_small(spec, gr1x::Semantics::Robotics);
  });
  return 0;
}
