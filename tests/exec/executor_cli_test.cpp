// `gr1x run` end to end, and the events format's errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gr1x/simulator.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gr1x-run-" + std::to_string(::getpid()) + "-" + name)).string();
}

TEST(ExecutorCli, RunsTheMailbotScenarioWithTraceAndMap) {
  const std::string trace = tmp("trace.jsonl"), svg = tmp("map.svg");
  const auto r = test::run_gr1x("run '" + test::data_path("ltlmop/mailbot/dynamicletters_simple.spec") + "' --events '" +
                                test::data_path("ltlmop/mailbot/mailbot8.events") + "' --trace '" + trace + "' --svg '" +
                                svg + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("summary: 200 steps; 8 letters, 8 delivered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resynthesis #8 (local-fallback-global)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a letter for alice (office r1) arrives: newLetter rises"), std::string::npos);
  EXPECT_NE(r.out.find("delivered alice's letter to r1"), std::string::npos);
  std::istringstream lines(test::read_file(trace));
  std::string line;
  std::size_t steps = 0, resyntheses = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "step") {
      EXPECT_EQ(j["step"].get<std::size_t>(), steps);
      ++steps;
    }
    if (j["type"] == "resynthesis") {
      ++resyntheses;
      // A letter is a sensor member (a new input): the default local mode
      // falls back to a global solve and says why.
      EXPECT_EQ(j["resolve"], "local-fallback-global");
      EXPECT_NE(j["resolve_fallback"].get<std::string>().find("sensor member"), std::string::npos);
      EXPECT_TRUE(j["realizable"].get<bool>());
    }
  }
  EXPECT_EQ(steps, 201u);
  EXPECT_EQ(resyntheses, 8u);
  EXPECT_TRUE(test::read_file(svg).starts_with("<svg"));
  std::filesystem::remove(trace);
  std::filesystem::remove(svg);
}

TEST(ExecutorCli, BackgroundResynthesisOnPacedSteps) {
  // 10 ms a step: the 8th letter's solve (15,360 states, tens of
  // milliseconds) has 97 steps, about a second, to finish.
  const auto r = test::run_gr1x("run '" + test::data_path("ltlmop/mailbot/dynamicletters_simple.spec") + "' --events '" +
                                test::data_path("ltlmop/mailbot/mailbot8.events") +
                                "' --resynthesis background --step-ms 10 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("resynthesis in the background"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 letters, 8 delivered"), std::string::npos) << r.out;
}

TEST(ExecutorCli, RandomSensorsWithoutEvents) {
  const auto r = test::run_gr1x("run '" + test::data_path("ltlmop/mailbot/dynamicletters_simple.spec") +
                                "' --steps 60 --seed 3 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("summary: 60 steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("random (seed 3)"), std::string::npos);
  const auto s = test::run_gr1x("run '" + test::data_path("slugs/firefighting.slugsin") + "' --steps 30 --quiet");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("summary: 30 steps"), std::string::npos) << s.out;
}

TEST(ExecutorCli, BadInputIsAClearErrorWithExitCode2) {
  const std::string spec = "'" + test::data_path("ltlmop/mailbot/dynamicletters_simple.spec") + "'";
  const std::string events = tmp("bad.events");
  std::ofstream(events) << "start mailRoom\nat 3 letter\n";
  auto r = test::run_gr1x("run " + spec + " --events '" + events + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(events + ":2:6: expected the recipient's name after 'letter'"), std::string::npos) << r.err;
  std::filesystem::remove(events);
  r = test::run_gr1x("run " + spec + " --events /nonexistent.events");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot read events file"), std::string::npos) << r.err;
  r = test::run_gr1x("run '" + test::data_path("slugs/firefighting.slugsin") + "' --svg x.svg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--svg needs a .spec mission"), std::string::npos) << r.err;
  r = test::run_gr1x("run " + spec + " --resolve fast");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resolve expects one of local, global"), std::string::npos) << r.err;
  r = test::run_gr1x("run");
  EXPECT_EQ(r.exit_code, 2);
  r = test::run_gr1x("help run");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("usage: gr1x run FILE"), std::string::npos);
}

TEST(ExecutorEvents, ParsesEveryLineKindAndSortsByStep) {
  const EventScript s = parse_events(
      "# comment\nstart hallW\nsteps 50\nat 9 letter bob to r4 via newLetter  # trailing\nat 2 set a=1 b=0 c=true\n"
      "at 9 letter carol\n",
      "e");
  EXPECT_EQ(s.start_region, "hallW");
  EXPECT_EQ(s.steps, 50u);
  ASSERT_EQ(s.entries.size(), 3u);
  EXPECT_EQ(s.entries[0].step, 2u);
  EXPECT_EQ(s.entries[0].values, (std::vector<std::pair<std::string, bool>>{{"a", true}, {"b", false}, {"c", true}}));
  EXPECT_EQ(s.entries[1].member, "bob");
  EXPECT_EQ(s.entries[1].office, "r4");
  EXPECT_EQ(s.entries[1].via, "newLetter");
  EXPECT_EQ(s.entries[2].member, "carol");
  EXPECT_EQ(s.entries[2].office, "");
}

TEST(ExecutorEvents, ErrorsNameLineAndColumn) {
  const std::pair<const char*, const char*> cases[] = {
      {"at x set a=1", "e:1:4: expected a step number"},
      {"at 1 set a=2", "e:1:10: expected NAME=0 or NAME=1"},
      {"at 1 jump", "e:1:6: expected 'set' or 'letter'"},
      {"at 0 letter bob", "e:1:4: a letter arrives at step 1 or later"},
      {"at 1 letter bob from r1", "e:1:17: expected 'to REGION' or 'via SENSOR'"},
      {"steps 0", "e:1:7: expected a number of steps"},
      {"\n\nfly away", "e:3:1: expected 'at STEP set"},
  };
  for (const auto& [text, message] : cases) {
    try {
      parse_events(text, "e");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gr1x
