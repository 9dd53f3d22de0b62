// Every shipped slugs example gives the verdict slugs gives
// (docs/semantics.md §7, and kCorpus below), in both initial-condition modes,
// with every registered engine; and every engine's winning region is the
// reference engine's.
#include <gtest/gtest.h>

#include "gr1x/slugsin.hpp"
#include "gr1x/solver.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

struct Known {
  const char* name;
  bool standard;  // realizable in standard semantics
  bool robotics;  // realizable in robotics semantics
};

constexpr Known kCorpus[] = {
    {"firefighting", true, true},
    {"networks", true, true},
    {"optimisticRecoveryTest", true, false},
    {"semantics_diference", true, false},
    {"simple_safety_example", true, true},
    {"unrealizable1", false, false},
    {"example_outermost_fixed_point_unrealizability", false, false},
    {"unrealizable_waiter", false, false},
    {"unrealizable_waiter2", false, false},
    {"fastslow_orig", true, true},
    {"twoDimensionalCost_simple1", true, true},
    {"twoDimensionalCost_simple2", true, true},
    {"twoDimensionalCost_simple3", true, true},
    {"twoDimensionalCost_simple4", true, true},
    {"sysInitRoboticsSemanticsTwoDimensionalCostExample", true, true},
    {"maximallyPermissiveTest", true, true},
    {"maximallyPermissiveTestPre", true, true},
    {"water_reservoir", true, true},
    {"error_resilience_exampleA", true, true},
    {"section_3_2_errorneous_spec", false, false},
    {"single_robot_scenario", true, true},
};

class Corpus : public testing::TestWithParam<Known> {};

TEST_P(Corpus, KnownVerdictWithEveryEngine) {
  const Known& k = GetParam();
  const Spec spec = read_slugsin_file(test::data_path(std::string("slugs/") + k.name + ".slugsin"));
  // On valuations, and on classes of them (BuildOptions::merge_unread_variables).
  for (bool merge : {false, true}) {
    SCOPED_TRACE(merge ? "merged" : "full");
    BuildOptions options;
    options.merge_unread_variables = merge;
    const GameGraph game = build_game(spec, options);
    const Bitset reference = make_engine("reference")->solve(game, {}).winning;
    ASSERT_EQ(reference.size(), game.num_states());
    for (const EngineInfo& info : engines()) {
      SCOPED_TRACE(info.name);
      const Solution sol = info.make()->solve(game, {});
      EXPECT_TRUE(sol.winning == reference) << "W differs from the reference engine's";
      EXPECT_EQ(decide(game, sol.winning, Semantics::Standard).realizable, k.standard);
      EXPECT_EQ(decide(game, sol.winning, Semantics::Robotics).realizable, k.robotics);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Slugs, Corpus, testing::ValuesIn(kCorpus),
                         [](const testing::TestParamInfo<Known>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace gr1x
