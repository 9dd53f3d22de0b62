// The executor's re-solving modes: a patrol group that grows one region at
// a time is re-solved locally (the previous game reused, warm-started from
// its W), gives the same winning region as a global re-solve from the same
// state, and the robot goes on to visit the new room; a letter (a new
// sensor) falls back to global and says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "executor_check.hpp"
#include "gr1x/executor.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

RegionMap ring_map(std::size_t n) {
  RegionMap map;
  map.file = "<ring map>";
  for (std::size_t i = 0; i < n; ++i) map.regions.push_back("r" + std::to_string(i));
  // As parse_regions() gives them: pairs (i < j), sorted.
  for (std::size_t i = 0; i < n; ++i) map.adjacent.push_back({std::min(i, (i + 1) % n), std::max(i, (i + 1) % n)});
  std::sort(map.adjacent.begin(), map.adjacent.end());
  return map;
}

const char* const kPatrol =
    "Group Patrol is r1\n"
    "Visit each Patrol\n"
    "If you are sensing newRoom then add to group Patrol and resynthesize\n"
    "Robot starts in r0\n";

struct PatrolRun {
  std::vector<ResynthesisReport> reports;
  std::vector<std::string> regions;
  std::shared_ptr<const SolvedMission> last;
};

PatrolRun patrol(ResolveMode mode) {
  const RegionMap map = ring_map(6);
  ExecutorOptions options;
  options.resolve = mode;
  options.threads = 1;
  options.reduced_game = false;  // local re-solving reuses full games only
  Executor ex(mission_from_text(kPatrol, {"newRoom"}, {}, {}, map), options);
  PatrolRun run;
  ExecutorCallbacks cb;
  cb.resynthesis_finished = [&](const ResynthesisReport& r) { run.reports.push_back(r); };
  ex.set_callbacks(cb);
  test::StepChecker check;
  check.map_ = &map;
  ex.start({}, "r0");
  for (int t = 0; t < 40; ++t) {
    const bool arrive = t == 3 || t == 12 || t == 20;
    const std::string room = t == 3 ? "r4" : t == 12 ? "r2" : "r5";
    std::vector<Arrival> arrivals;
    if (arrive) arrivals.push_back({"Patrol", room, {}, {}});
    check.before(ex);
    const StepResult r = ex.step({{"newRoom", arrive}}, arrivals);
    check.after(ex, r);
    run.regions.emplace_back(r.region);
  }
  run.last = ex.mission();
  return run;
}

TEST(ExecutorResolve, APatrolRoomIsResolvedLocallyAndMatchesGlobal) {
  const PatrolRun local = patrol(ResolveMode::Local);
  const PatrolRun global = patrol(ResolveMode::Global);
  ASSERT_EQ(local.reports.size(), 3u);
  ASSERT_EQ(global.reports.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const ResynthesisReport& l = local.reports[k];
    EXPECT_TRUE(l.applied) << l.message;
    EXPECT_EQ(l.resolve, ResolveMode::Local) << l.message;
    EXPECT_EQ(l.resolve_stats.path, ResolvePath::Local) << l.resolve_stats.fallback;
    EXPECT_TRUE(l.resolve_stats.warm_start);
    EXPECT_EQ(l.resolve_stats.goals_labelled, 1u);  // the new room's goal only
    EXPECT_NE(l.message.find("(local)"), std::string::npos) << l.message;
    EXPECT_EQ(global.reports[k].resolve_stats.path, ResolvePath::Global);
    EXPECT_EQ(global.reports[k].ranks_copied, 0u);
    // W did not change (every room is reachable): the old goals' ranks are reused.
    EXPECT_EQ(l.ranks_copied, k + 1) << l.message;
  }
  // The reused ranks are the ranks a fresh computation gives.
  const SystemRanks fresh(local.last->game(), local.last->winning());
  ASSERT_EQ(fresh.num_goals(), local.last->ranks->num_goals());
  for (std::uint32_t j = 0; j < fresh.num_goals(); ++j) {
    ASSERT_EQ(fresh.num_ranks(j), local.last->ranks->num_ranks(j)) << j;
    for (StateId s = 0; s < local.last->game().num_states(); ++s)
      ASSERT_EQ(fresh.rank(j, s), local.last->ranks->rank(j, s)) << "goal " << j << " state " << s;
  }
  // Same W on the states of the global game (lifted by valuation).
  const GameGraph& g = global.last->game();
  const GameGraph& l = local.last->game();
  std::map<std::vector<std::uint64_t>, StateId> index;
  for (StateId s = 0; s < l.num_states(); ++s)
    index.emplace(std::vector<std::uint64_t>(l.valuation(s).begin(), l.valuation(s).end()), s);
  for (StateId s = 0; s < g.num_states(); ++s) {
    const auto it = index.find(std::vector<std::uint64_t>(g.valuation(s).begin(), g.valuation(s).end()));
    ASSERT_NE(it, index.end());
    EXPECT_EQ(global.last->winning().test(s), local.last->winning().test(it->second)) << s;
  }
  // The robot visits every room of the grown group after the last update.
  for (const char* room : {"r1", "r2", "r4", "r5"})
    EXPECT_NE(std::find(local.regions.begin() + 21, local.regions.end(), room), local.regions.end()) << room;
}

}  // namespace
}  // namespace gr1x

namespace gr1x {
namespace {

// gr1x solve --grow: one line per step with the path taken.
// The executor keeps released big buffers mapped for the next re-solve
// (large_array.hpp): its games two re-solves back are freed at about the
// size of the next one.
TEST(ExecutorResolve, KeepsReleasedBuffersForTheNextGame) {
  const std::size_t before = keep_released_buffers(0);
  {
    ExecutorOptions options;
    options.threads = 1;
    Executor ex(mission_from_text(kPatrol, {"newRoom"}, {}, {}, ring_map(6)), options);
  }
  EXPECT_GT(keep_released_buffers(before), 0u);
}

TEST(SolveGrowCli, ReplaysAGrowthSequenceWithThePathOfEachStep) {
  const std::string spec = "'" + test::data_path("ltlmop/mailbot/mailbot.spec") + "'";
  auto r = test::run_gr1x("solve " + spec +
                          " --grow PatrolRooms=r1 --grow Letters=alice,Offices=r3 --grow PatrolRooms=r2 --stats");
  EXPECT_EQ(r.exit_code, 10) << r.err;
  EXPECT_NE(r.out.find("step 0 [as declared]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("step 1 [+PatrolRooms=r1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("path local, realizable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("path local-fallback-global (the variables changed (1 new input: a sensor member))"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("warm start yes"), std::string::npos) << r.out;
  const auto global = test::run_gr1x("solve " + spec + " --grow PatrolRooms=r1 --resolve global");
  EXPECT_EQ(global.exit_code, 10) << global.err;
  EXPECT_NE(global.out.find("step 1 [+PatrolRooms=r1]"), std::string::npos) << global.out;
  EXPECT_NE(global.out.find("path global, realizable"), std::string::npos) << global.out;
  r = test::run_gr1x("solve " + spec + " --grow Nope=x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out.find("step 0"), std::string::npos) << "refused before any work";
  EXPECT_NE(r.err.find("declares no group 'Nope'"), std::string::npos) << r.err;
  r = test::run_gr1x("solve " + spec + " --resolve local");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resolve needs --grow"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gr1x
