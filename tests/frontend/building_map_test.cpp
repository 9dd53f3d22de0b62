// Tests of the benchmark buildings (bench/building_map) and growth
// sequences (bench/growth): the .regions text goes through the front end's
// reader with every place, is connected, is the same for the same (size,
// seed), and the grown missions translate and solve.
#include <gtest/gtest.h>

#include <ctime>
#include <deque>

#include "gr1x/pipeline.hpp"
#include "gr1x/regions.hpp"
#include "gr1x/structured_english.hpp"

#include "building_map.hpp"
#include "grid_spec.hpp"
#include "growth.hpp"

namespace gr1x {
namespace {

using bench::BuildingMap;
using bench::make_building_map;

std::size_t reached_from_first(const RegionMap& map) {
  std::vector<std::vector<std::size_t>> next(map.regions.size());
  for (const auto& [a, b] : map.adjacent) next[a].push_back(b), next[b].push_back(a);
  std::vector<bool> seen(map.regions.size());
  std::deque<std::size_t> queue = {0};
  seen[0] = true;
  std::size_t count = 1;
  while (!queue.empty()) {
    const std::size_t r = queue.front();
    queue.pop_front();
    for (std::size_t q : next[r])
      if (!seen[q]) seen[q] = true, ++count, queue.push_back(q);
  }
  return count;
}

class BuildingMapSizes : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BuildingMapSizes, ParsesWithEveryRegionAndIsConnected) {
  const std::size_t n = GetParam();
  const BuildingMap b = make_building_map({n, 1});
  ASSERT_EQ(b.places.size(), n);
  const RegionMap map = parse_regions(bench::to_regions_text(b), "building.regions");
  ASSERT_EQ(map.regions.size(), n);  // `boundary` is not a place
  EXPECT_EQ(map.find("mailRoom"), 1);
  EXPECT_EQ(map.adjacent.size(), b.doors.size());  // no door twice
  EXPECT_EQ(reached_from_first(map), n);
  EXPECT_EQ(map.shapes.size(), n);
  EXPECT_EQ(map.shapes[1].points.size(), 4u);  // the rect's corners, for the SVG map
  if (n >= 12) {
    EXPECT_GE(b.rooms().size(), n / 3);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, BuildingMapSizes, ::testing::Values(2, 3, 12, 100, 1000, 100000));

TEST(BuildingMap, SameSizeAndSeedGiveTheSameMapAndOtherSeedsAnother) {
  const std::string a = bench::to_regions_text(make_building_map({500, 7}));
  EXPECT_EQ(a, bench::to_regions_text(make_building_map({500, 7})));
  EXPECT_NE(a, bench::to_regions_text(make_building_map({500, 8})));
  EXPECT_NE(a, bench::to_regions_text(make_building_map({501, 7})));
}

TEST(BuildingMap, HasCyclesBesidesTheCorridorTree) {
  // Suites (room–room doors) make loops: more doors than a tree's n − 1.
  const BuildingMap b = make_building_map({1000, 1});
  EXPECT_GT(b.doors.size(), b.places.size() - 1);
}

TEST(BuildingMap, RefusesSizesOutsideItsRange) {
  EXPECT_THROW(make_building_map({1, 1}), Error);
  EXPECT_THROW(make_building_map({1'000'001, 1}), Error);
}

TEST(BuildingMap, ParsingGrowsLinearlyInTheRegions) {
  // The reader once looked up every transition in the list so far
  // (quadratic). Four times the regions must cost about four times the
  // time (quadratic: sixteen). A ratio of CPU times, the best of three runs
  // each, rather than a time limit, so that a loaded machine does not fail it.
  auto best_seconds = [](std::size_t regions) {
    const std::string text = bench::to_regions_text(make_building_map({regions, 2}));
    double best = 1e9;
    for (int run = 0; run < 3; ++run) {
      const std::clock_t t0 = std::clock();
      const RegionMap map = parse_regions(text, "big.regions");
      best = std::min(best, double(std::clock() - t0) / CLOCKS_PER_SEC);
      EXPECT_EQ(map.regions.size(), regions);
    }
    return best;
  };
  const double small = best_seconds(5000), large = best_seconds(20000);
  EXPECT_LT(large, 10 * small) << "5,000 regions: " << small << " s, 20,000: " << large << " s";
}

TEST(GrowthSequences, MailbotStepsAddOneSensorAndItsGoal) {
  const auto seq = bench::mailbot_growth(make_building_map({40, 3}), 3, false);
  const Spec s0 = seq.spec(0), s2 = seq.spec(2);
  EXPECT_EQ(s2.inputs.size(), s0.inputs.size() + 2);
  EXPECT_EQ(s2.outputs.size(), s0.outputs.size());
  EXPECT_EQ(seq.groups(2).of("Letters"), (std::vector<std::string>{"l1", "l2"}));
  EXPECT_EQ(seq.groups(2).of("Offices").size(), 2u);
  EXPECT_EQ(seq.change(1), "sensor");
  SolveRequest r;
  r.semantics = Semantics::Robotics;
  EXPECT_TRUE(solve_spec(s2, r).verdict.realizable);
}

TEST(GrowthSequences, MemoryStepsAddASlotAndDoubleTheStates) {
  const auto seq = bench::mailbot_growth(make_building_map({12, 1}), 2, true);
  const Spec s1 = seq.spec(1), s2 = seq.spec(2);
  EXPECT_EQ(s2.outputs.size(), s1.outputs.size() + 1);  // carrying2
  EXPECT_EQ(s2.inputs.size(), s1.inputs.size() + 1);    // l2
  SolveRequest r;
  r.semantics = Semantics::Robotics;
  const SolveResult a = solve_spec(s1, r), b = solve_spec(s2, r);
  EXPECT_TRUE(a.verdict.realizable);
  EXPECT_TRUE(b.verdict.realizable);
  EXPECT_GE(b.game.num_states(), 2 * a.game.num_states());
}

TEST(GrowthSequences, PatrolStepsAddARegionGoalOnTheSameGraph) {
  const auto seq = bench::patrol_growth(make_building_map({300, 1}), 2, 1);
  const Spec s1 = seq.spec(1), s2 = seq.spec(2);
  EXPECT_EQ(s2.num_vars(), s1.num_vars());
  EXPECT_EQ(s2.part(SpecPart::SysLiveness).size(), s1.part(SpecPart::SysLiveness).size() + 1);
  EXPECT_EQ(seq.change(2), "region");
  SolveRequest r;
  r.semantics = Semantics::Robotics;
  const SolveResult a = solve_spec(s1, r), b = solve_spec(s2, r);
  EXPECT_EQ(a.game.num_states(), b.game.num_states());
  EXPECT_TRUE(b.verdict.realizable);
}

}  // namespace
}  // namespace gr1x
