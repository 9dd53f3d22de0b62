// The paper's mailbot on the executor: letters are delivered, the robot
// patrols when it carries none, every step is a checked move of the strategy
// in force, and each resynthesis is the paper's (goals gained and changed,
// Eq. 4 initial state).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "executor_check.hpp"
#include "gr1x/executor.hpp"
#include "gr1x/simulator.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

const std::string kMailbot = "ltlmop/mailbot/dynamicletters_simple.spec";

struct RunResult {
  std::vector<StepRecord> records;
  std::vector<std::shared_ptr<const SolvedMission>> missions;  // in force after each record
  std::vector<Letter> letters;
  std::vector<ResynthesisReport> reports;
};

// Runs an events script through the simulator, checking every step.
RunResult run_checked(const std::string& spec, const std::string& events, ExecutorOptions options = {}) {
  Executor ex(load_mission(test::data_path(spec)), options);
  const EventScript script = read_events_file(test::data_path(events));
  Simulation sim(ex, &script, {});
  test::StepChecker check;
  check.map_ = &ex.structured_mission()->regions;
  // The simulation owns the executor; check each step from its record.
  std::vector<AssumptionViolation> violations;
  sim.observer().violation = [&](const AssumptionViolation& v) { violations.push_back(v); };
  std::vector<std::shared_ptr<const SolvedMission>> missions;
  sim.observer().step = [&](const StepRecord& r) {
    missions.push_back(ex.mission());
    if (r.step > 0) {
      StepResult result;
      result.status = r.status;
      result.step = r.step;
      result.resynthesized = r.resynthesized;
      check.after(ex, result, violations);
    }
    check.before(ex);
  };
  sim.run();
  EXPECT_GT(check.moves, 0u);
  return {sim.records(), missions, sim.letters(), sim.reports()};
}

TEST(ExecutorMailbot, DeliversEveryLetterAndPatrolsWhenCarryingNone) {
  const RunResult run = run_checked(kMailbot, "ltlmop/mailbot/mailbot8.events");
  ASSERT_EQ(run.letters.size(), 8u);
  ASSERT_EQ(run.reports.size(), 8u);
  constexpr std::uint64_t kBound = 20;  // steps from arrival to delivery
  for (const Letter& l : run.letters) {
    ASSERT_TRUE(l.delivered) << l.name;
    EXPECT_LE(*l.delivered - l.arrived, kBound) << l.name;
    EXPECT_EQ(run.records[*l.delivered].region, l.office) << l.name << " was not delivered in its office";
  }
  // Patrolling: in every 10 consecutive steps without a letter on board, the
  // robot is in each patrol room at least once (the round is 6 steps).
  auto carrying = [&](const StepRecord& r) {
    return std::any_of(run.letters.begin(), run.letters.end(), [&](const Letter& l) {
      return r.step >= l.arrived && (!l.delivered || r.step <= *l.delivered);
    });
  };
  std::size_t windows = 0;
  for (std::size_t t = 0; t + 10 <= run.records.size(); ++t) {
    bool free = true;
    std::set<std::string> seen;
    for (std::size_t k = t; k < t + 10; ++k) {
      free &= !carrying(run.records[k]);
      seen.insert(run.records[k].region);
    }
    if (!free) continue;
    ++windows;
    for (const char* room : {"mailRoom", "hallW", "hallN"}) EXPECT_TRUE(seen.count(room)) << room << " at " << t;
  }
  EXPECT_GT(windows, 50u);
}

// Issue 11: the 16-letter scenario on the reduced game (every step checked,
// the same game size for every k), and the 8-letter one on the full game (16 letters
// there take tens of seconds: gr1x run --full-game measures it).
TEST(ExecutorMailbot, SixteenLettersOnTheReducedGameEightOnTheFull) {
  for (const bool reduced : {true, false}) {
    ExecutorOptions options;
    options.reduced_game = reduced;
    const std::size_t n = reduced ? 16 : 8;
    const RunResult run = run_checked(kMailbot, "ltlmop/mailbot/mailbot" + std::to_string(n) + ".events", options);
    ASSERT_EQ(run.letters.size(), n);
    ASSERT_EQ(run.reports.size(), n);
    // A letter goes straight to its office on both games (4–5 steps from
    // arrival to delivery in these scenarios). (On the reduced game the shadow's kept
    // choice has every letter; before the goal counter moved on past the
    // goals the robot's own step meets, it toured every office: 24 steps.)
    constexpr std::uint64_t kBound = 8;
    for (const Letter& l : run.letters) {
      ASSERT_TRUE(l.delivered) << l.name << (reduced ? " (reduced game)" : " (full game)");
      EXPECT_EQ(run.records[*l.delivered].region, l.office) << l.name;
      EXPECT_LE(*l.delivered - l.arrived, kBound) << l.name << (reduced ? " (reduced game)" : " (full game)");
    }
    for (const ResynthesisReport& r : run.reports) {
      EXPECT_TRUE(r.applied) << r.message;
      EXPECT_EQ(r.reduced_game, reduced);
      if (reduced) {
        EXPECT_EQ(r.states, run.reports.front().states) << "the reduced game grew with the letters: " << r.message;
        EXPECT_LT(r.states, 200u) << r.message;
      }
      EXPECT_NE(r.message.find(reduced ? "(reduced game)" : "(full game)"), std::string::npos) << r.message;
    }
  }
}

// The trace alone: rebuild each step's valuations from the records (region,
// sensors, actions, by name) and evaluate the safety formulas of the mission
// that step ran on, with gr1x::evaluate.
TEST(ExecutorMailbot, TheTraceKeepsEverySafetyFormula) {
  const RunResult run = run_checked(kMailbot, "ltlmop/mailbot/mailbot8.events");
  ASSERT_EQ(run.records.size(), run.missions.size());
  std::size_t checked = 0;
  for (std::size_t t = 1; t < run.records.size(); ++t) {
    const SolvedMission& m = *run.missions[t - 1];  // the strategy that made step t
    auto valuation = [&](const StepRecord& r) {
      std::vector<std::uint64_t> v((m.spec.num_vars() + 63) / 64, 0);
      auto set = [&](const std::string& name) {
        if (const auto x = m.spec.find_var(name); x >= 0) v[static_cast<std::size_t>(x) / 64] |= std::uint64_t{1} << (x % 64);
      };
      set(r.region);
      for (const auto& a : r.actions) set(a);
      for (const auto& [n, on] : r.sensors)
        if (on) set(n);
      return v;
    };
    const auto now = valuation(run.records[t - 1]), next = valuation(run.records[t]);
    for (std::size_t i = 0; i < m.spec.sys_safety.size(); ++i)
      ASSERT_TRUE(evaluate(m.spec.formulas, m.spec.sys_safety[i], now, next))
          << "step " << t << " breaks " << to_infix(m.spec, m.spec.sys_safety[i]) << " (\""
          << m.spec.sys_safety_origin[i].text << "\")";
    for (std::size_t i = 0; i < m.spec.env_safety.size(); ++i)
      ASSERT_TRUE(evaluate(m.spec.formulas, m.spec.env_safety[i], now, next));
    ++checked;
  }
  EXPECT_EQ(checked, 200u);
}

TEST(ExecutorMailbot, ResynthesisGainsOneGoalAndChangesThePatrolGoals) {
  Executor ex(load_mission(test::data_path(kMailbot)));
  std::vector<ResynthesisReport> reports;
  ExecutorCallbacks cb;
  cb.resynthesis_finished = [&](const ResynthesisReport& r) { reports.push_back(r); };
  ex.set_callbacks(cb);
  test::StepChecker check;
  check.map_ = &ex.structured_mission()->regions;
  check.new_values = {{"alice", true}};
  ex.start({{"newLetter", false}}, "mailRoom");
  for (int t = 1; t <= 3; ++t) {
    check.before(ex);
    check.after(ex, ex.step({{"newLetter", false}}));
  }
  const std::string region_before = std::string(ex.region());
  const Arrival letter{"", "alice", {{"", "r1"}}, {{"alice", true}}};
  check.before(ex);
  const StepResult r = ex.step({{"newLetter", true}}, {&letter, 1});
  check.after(ex, r);
  ASSERT_TRUE(r.resynthesized);
  ASSERT_EQ(reports.size(), 1u);
  const ResynthesisReport& rep = reports[0];
  EXPECT_TRUE(rep.realizable);
  EXPECT_TRUE(rep.applied);
  EXPECT_EQ(rep.resolve, ResolveMode::Global);  // a new letter is a new input: nothing to reuse
  EXPECT_EQ(rep.resolve_stats.path, ResolvePath::LocalFallbackGlobal);
  ASSERT_EQ(rep.changes.size(), 2u);
  EXPECT_EQ(rep.changes[0].group, "Letters");
  EXPECT_EQ(rep.changes[0].member, "alice");
  EXPECT_EQ(rep.changes[1].group, "Offices");
  EXPECT_EQ(rep.changes[1].member, "r1");
  EXPECT_EQ(rep.changes[1].partner_of, "alice");
  // The paper: the liveness gains exactly []<>(l1 -> r1), and the patrol
  // goals become []<>(!l1 -> p).
  ASSERT_EQ(rep.goals_gained.size(), 1u);
  EXPECT_EQ(rep.goals_gained[0].formula, "r1 | !alice");
  ASSERT_EQ(rep.goals_changed.size(), 3u);
  std::set<std::string> changed;
  for (const auto& c : rep.goals_changed) changed.insert(c.before.formula + " => " + c.after.formula);
  EXPECT_EQ(changed, (std::set<std::string>{"mailRoom => mailRoom | alice", "hallW => hallW | alice",
                                             "hallN => hallN | alice"}));
  EXPECT_TRUE(rep.goals_lost.empty());
  // Eq. 4: the robot is where the step took it, with the letter on board.
  EXPECT_TRUE(ex.value("alice"));
  EXPECT_TRUE(ex.value("newLetter"));
  EXPECT_TRUE(ex.value("resynthesize"));
  EXPECT_TRUE(ex.value("_add_to_letters"));
  EXPECT_EQ(ex.mission()->groups.of("Letters"), std::vector<std::string>{"alice"});
  EXPECT_EQ(ex.mission()->groups.of("Offices"), std::vector<std::string>{"r1"});
  EXPECT_NE(region_before, "");
  // The new game was solved from that state alone.
  EXPECT_EQ(ex.mission()->game().init_states.size(), 1u);
  EXPECT_EQ(ex.mission()->game().init_states[0], ex.state());
}

TEST(ExecutorMailbot, TheSecondMailbotSpecRunsTheSameWay) {
  // mailbot.spec: newLetterRecipient triggers; _add_to_letters is a custom.
  Executor ex(load_mission(test::data_path("ltlmop/mailbot/mailbot.spec")));
  const EventScript script = parse_events("start hallW\nat 3 letter alice to r4\nat 20 letter bob to r2\nsteps 40\n", "s");
  Simulation sim(ex, &script, {});
  sim.run();
  ASSERT_EQ(sim.letters().size(), 2u);
  for (const Letter& l : sim.letters()) EXPECT_TRUE(l.delivered) << l.name;
  EXPECT_EQ(ex.mission()->id, 2u);
}

TEST(ExecutorMailbot, BackgroundModeSwitchesAtAStateOfTheNewGame) {
  ExecutorOptions options;
  options.resynthesis = ResynthesisMode::Background;
  Executor ex(load_mission(test::data_path(kMailbot)), options);
  std::vector<ResynthesisReport> reports;
  ExecutorCallbacks cb;
  cb.resynthesis_finished = [&](const ResynthesisReport& r) { reports.push_back(r); };
  ex.set_callbacks(cb);
  test::StepChecker check;
  check.map_ = &ex.structured_mission()->regions;
  ex.start({}, "mailRoom");
  const char* names[] = {"alice", "bob", "carol"};
  const char* offices[] = {"r1", "r4", "r6"};
  int switches = 0;
  SensorReadings sensors = {{"newLetter", false}};
  for (std::uint64_t t = 1; t <= 48; ++t) {
    std::vector<Arrival> arrivals;
    sensors["newLetter"] = false;
    if (t % 15 == 5) {
      const int k = static_cast<int>(t / 15);
      arrivals.push_back({"Letters", names[k], {{"Offices", offices[k]}}, {{names[k], true}}});
      sensors["newLetter"] = true;
      sensors[names[k]] = true;
    }
    check.before(ex);
    const std::uint64_t mission_before = ex.mission()->id;
    const StepResult r = ex.step(sensors, arrivals);
    check.after(ex, r);
    if (r.resynthesized) ++switches;
    // Right after the trigger the robot goes on with the old strategy.
    if (t % 15 == 5) {
      EXPECT_EQ(ex.mission()->id, mission_before);
    }
    if (t % 15 == 9) {  // let the solver finish: the switch then happens in poll()
      check.before(ex);
      ex.wait_idle();
      check.after_poll(ex, ex.mission()->id != mission_before);
    }
  }
  EXPECT_EQ(ex.mission()->id, 3u);
  EXPECT_EQ(ex.mission()->groups.of("Letters"), (std::vector<std::string>{"alice", "bob", "carol"}));
  ASSERT_EQ(reports.size(), 3u);
  for (const auto& r : reports) EXPECT_TRUE(r.applied && r.realizable) << r.message;
}

TEST(ExecutorMailbot, TheTraceHasOneObjectPerStepAndPerResynthesis) {
  Executor ex(load_mission(test::data_path(kMailbot)));
  const EventScript script = parse_events("start mailRoom\nsteps 12\nat 3 letter alice to r1\n", "s");
  Simulation sim(ex, &script, {});
  sim.run();
  ASSERT_EQ(sim.records().size(), 13u);
  const nlohmann::json step = nlohmann::json::parse(trace_line(sim.records()[3]));
  EXPECT_EQ(step["type"], "step");
  EXPECT_EQ(step["step"], 3);
  EXPECT_TRUE(step["sensors"]["newLetter"].get<bool>());
  EXPECT_TRUE(step.contains("region") && step.contains("actions") && step.contains("goal"));
  ASSERT_EQ(sim.reports().size(), 1u);
  const nlohmann::json r = nlohmann::json::parse(trace_line(sim.reports()[0]));
  EXPECT_EQ(r["type"], "resynthesis");
  EXPECT_EQ(r["resolve"], "local-fallback-global");
  EXPECT_TRUE(r["realizable"].get<bool>());
  EXPECT_EQ(r["added"][0]["member"], "alice");
  EXPECT_EQ(r["goals_gained"].size(), 1u);
  EXPECT_EQ(r["goals_changed"].size(), 3u);
  EXPECT_GT(r["states"].get<int>(), 0);
  EXPECT_GE(r["seconds"]["total"].get<double>(), 0.0);
}

}  // namespace
}  // namespace gr1x

namespace gr1x {
namespace {

// step() by name (a merge walk of the readings with the known names) moves
// exactly as step_values() with the same values, with names the mission does
// not know mixed in (before, between and after its own), and with readings
// that leave some sensors out (they keep their value).
TEST(ExecutorMailbot, StepByNameEqualsStepValues) {
  Mission mission = load_mission(test::data_path(kMailbot));
  for (auto& g : mission.groups)
    for (int i = 1; i <= 4; ++i) {
      if (g.name == "Letters") g.members.push_back("l0" + std::to_string(i));
      if (g.name == "Offices") g.members.push_back("r" + std::to_string(i));
    }
  Executor by_name(mission), by_values(mission);
  by_name.start({}, "mailRoom");
  by_values.start({}, "mailRoom");
  const std::vector<std::string>& inputs = by_values.inputs();
  std::mt19937_64 rng(5);
  std::vector<std::uint8_t> values(inputs.size(), 0);
  std::set<std::string_view> regions;
  for (int step = 0; step < 300; ++step) {
    SensorReadings readings{{"AAA_unknown", true}, {"l015_unknown", rng() & 1}, {"zzz", true}};
    for (std::size_t v = 0; v < inputs.size(); ++v) {
      if (inputs[v] == "newLetter") continue;  // no resynthesis
      if (rng() % 4 == 0) continue;            // left out: keeps its value
      values[v] = rng() & 1;
      readings[inputs[v]] = values[v] != 0;
    }
    const StepResult a = by_name.step(readings);
    const StepResult b = by_values.step_values(values);
    ASSERT_EQ(a.status, b.status) << "step " << step;
    ASSERT_EQ(a.state, b.state) << "step " << step;
    ASSERT_EQ(a.goal, b.goal) << "step " << step;
    ASSERT_TRUE(std::equal(by_name.valuation().begin(), by_name.valuation().end(), by_values.valuation().begin()))
        << "step " << step;
    regions.insert(a.region);
  }
  EXPECT_GE(regions.size(), 5u);  // the robot went about (offices and patrol rooms)
}

}  // namespace
}  // namespace gr1x
