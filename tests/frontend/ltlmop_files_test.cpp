// LTLMoP files: .regions and .spec readers, every shipped mission loads,
// translates and gets the LTLMoP verdict, the hotel and restaurant examples,
// the bit encoding, and `gr1x compile`.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include <unistd.h>

#include "gr1x/game.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/solver.hpp"
#include "gr1x/structured_english.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

std::string data(const std::string& rel) { return test::data_path("ltlmop/" + rel); }

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// ------------------------------------------------------------------ .regions

TEST(RegionsFile, LinePerRegionFormat) {
  const RegionMap map = read_regions_file(data("CleanRooms/iRobotCreate.regions"));
  EXPECT_EQ(map.regions, (std::vector<std::string>{"r7", "origin", "r1", "r3", "r5", "r4", "r2", "r6", "center"}));
  const auto r7 = static_cast<std::size_t>(map.find("r7")), origin = static_cast<std::size_t>(map.find("origin")),
             r3 = static_cast<std::size_t>(map.find("r3"));
  EXPECT_TRUE(map.are_adjacent(r7, origin));
  EXPECT_TRUE(map.are_adjacent(origin, r7));  // symmetric
  EXPECT_TRUE(map.are_adjacent(r3, r3));      // staying is always allowed
  EXPECT_FALSE(map.are_adjacent(r7, r3));
  EXPECT_EQ(map.find("boundary"), -1);
}

TEST(RegionsFile, JsonFormatObstaclesAndBoundary) {
  const RegionMap map = read_regions_file(data("firefighting/floorplan.regions"));
  EXPECT_EQ(map.regions, (std::vector<std::string>{"kitchen", "porch", "deck", "bedroom", "dining", "living"}));
  EXPECT_EQ(map.adjacent.size(), 7u);  // the walls and the boundary are not places
  const auto at = [&](const char* r) { return static_cast<std::size_t>(map.find(r)); };
  EXPECT_TRUE(map.are_adjacent(at("kitchen"), at("porch")));
  EXPECT_TRUE(map.are_adjacent(at("living"), at("porch")));
  EXPECT_FALSE(map.are_adjacent(at("porch"), at("deck")));
  const RegionMap meals = read_regions_file(data("DeliverMeals/meals.regions"));
  EXPECT_EQ(meals.regions, (std::vector<std::string>{"kitchen", "r2", "r1"}));
  EXPECT_TRUE(meals.adjacent.empty());
}

// ------------------------------------------------------------------ .spec

TEST(SpecFile, SettingsSections) {
  std::ifstream in(data("firefighting/firefighting.spec"));
  std::stringstream ss;
  ss << in.rdbuf();
  const SpecSettings s = parse_spec_settings(ss.str(), "firefighting.spec");
  EXPECT_EQ(s.sensors.size(), 3u);
  // Each with the line and column it is declared at, for messages.
  EXPECT_EQ(s.sensors[0], (DeclaredProp{"fire", false, 32, 1}));
  EXPECT_EQ(s.actions[3], (DeclaredProp{"extinguish", false, 11, 1}));
  EXPECT_EQ(s.customs, (std::vector<DeclaredProp>{{"carrying_item", true, 26, 1}}));
  EXPECT_EQ(s.region_file, "floorplan.regions");
  EXPECT_EQ(s.compile_options.at("parser"), "structured");
  EXPECT_EQ(s.compile_options.at("use_region_bit_encoding"), "True");
  EXPECT_EQ(s.region_mapping.at("living"), (std::vector<std::string>{"p4"}));
  EXPECT_TRUE(s.region_mapping.at("others").empty());
  ASSERT_GT(s.spec_first_line, 0);
  EXPECT_EQ(s.spec_lines.at(0), "# Initial conditions");
  EXPECT_EQ(s.spec_lines.at(1), "Env starts with false");
}

TEST(SpecFile, DisabledPropositionsAreNotVariables) {
  const Mission m = load_mission(data("firefighting/firefighting.spec"));
  EXPECT_TRUE(has(m.disabled, "fire"));
  EXPECT_TRUE(has(m.disabled, "extinguish"));
  const Spec spec = translate(m, m.initial_groups());
  EXPECT_EQ(spec.inputs, (std::vector<std::string>{"person", "hazardous_item"}));
  EXPECT_EQ(spec.find_var("fire"), -1);
  EXPECT_EQ(spec.find_var("extinguish"), -1);
}

TEST(SpecFile, RegionFileIsRelativeToTheSpec) {
  const Mission m = load_mission(data("unsynth/unsynth_simple.spec"));  // ../firefighting/floorplan.regions
  EXPECT_EQ(m.regions.regions.size(), 6u);
  EXPECT_NE(m.regions.file.find("firefighting/floorplan.regions"), std::string::npos);
}

TEST(SpecFile, RegionMappingOthersIsTheFreeSpaceBetweenRegions) {
  const Mission waiter = load_mission(data("robotWaiter/robotWaiter.spec"));
  const auto& map = waiter.regions;
  ASSERT_GE(map.find("others"), 0);
  const auto others = static_cast<std::size_t>(map.find("others"));
  for (std::size_t r = 0; r < map.regions.size(); ++r) EXPECT_TRUE(map.are_adjacent(r, others));
  EXPECT_FALSE(map.notes.empty());
  EXPECT_EQ(map.find("r5"), -1);  // an obstacle
  // With an empty `others` nothing is added.
  EXPECT_EQ(load_mission(data("firefighting/firefighting.spec")).regions.find("others"), -1);
}

TEST(SpecFile, MapThatDoesNotMatchTheRegionMapping) {
  const Mission m = load_mission(data("CleanRooms/iRobotCreatewithpickup.spec"));
  EXPECT_TRUE(has(m.regions.regions, "Bedroom"));
  EXPECT_TRUE(has(m.regions.regions, "TrashCan"));
  EXPECT_FALSE(has(m.regions.regions, "r7"));
  ASSERT_EQ(m.regions.notes.size(), 1u);
  EXPECT_NE(m.regions.notes[0].find("not those of the spec's RegionMapping"), std::string::npos);
}

TEST(SpecFile, LtlParserOption) {
  const std::string dir = std::filesystem::temp_directory_path() / ("gr1x-ltlmop-files-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/l.regions") << "Regions:\nr1\trect\nr2\trect\nTransitions:\nr1\tr2\n";
  std::ofstream(dir + "/l.spec") << "===== SETTINGS =====\n\nCompileOptions:\nparser: ltl\n\nRegionFile:\nl.regions\n\n"
                                    "Sensors:\nfire, 1\n\nActions:\nalarm, 1\n\n===== SPECIFICATION =====\n\n"
                                    "Spec:\n[](next(fire) -> next(alarm))\n& []<>(r2) & []<>(!fire)\n";
  const Mission m = load_mission(dir + "/l.spec");
  EXPECT_TRUE(m.ltl);
  const Spec spec = translate(m, m.initial_groups());
  ASSERT_EQ(spec.env_liveness.size(), 1u);
  ASSERT_EQ(spec.sys_liveness.size(), 1u);
  EXPECT_EQ(spec.sys_liveness_origin[0].where.line, 19);
  EXPECT_EQ(spec.sys_safety_origin.back().text, "[](next(fire) -> next(alarm))");
}

// ------------------------------------------------------------------ every shipped mission

std::vector<std::string> shipped_specs() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::data_path("ltlmop")))
    if (e.path().extension() == ".spec") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The LTLMoP test convention.
bool expected_realizable(const std::string& path) {
  for (const char* mark : {"unsynth", "unreal", "unsat"})
    if (path.find(mark) != std::string::npos) return false;
  return true;
}

bool realizable(const Spec& spec, const char* engine) {
  const GameGraph game = build_game(spec);
  const Solution solution = make_engine(engine)->solve(game, SolveOptions{});
  return decide(game, solution.winning, Semantics::Robotics).realizable;
}

TEST(ShippedMissions, AllLoadAndTranslateWithOrigins) {
  const auto specs = shipped_specs();
  EXPECT_GE(specs.size(), 9u);
  for (const auto& path : specs) {
    SCOPED_TRACE(path);
    const Mission m = load_mission(path);
    const Spec spec = translate(m, m.initial_groups());
    EXPECT_GT(spec.num_outputs(), 0u);
    EXPECT_EQ(spec.sys_safety.size(), spec.sys_safety_origin.size());
    EXPECT_EQ(spec.sys_liveness.size(), spec.sys_liveness_origin.size());
    EXPECT_EQ(spec.env_safety.size(), spec.env_safety_origin.size());
    EXPECT_EQ(spec.sys_init.size(), spec.sys_init_origin.size());
    for (const auto& o : spec.sys_safety_origin) EXPECT_FALSE(o.text.empty());
    // load_ltlmop_spec (frontend.cpp's entry point) gives the same variables.
    EXPECT_EQ(load_ltlmop_spec(path).outputs, spec.outputs);
  }
}

class Verdict : public ::testing::TestWithParam<std::tuple<const char*, std::string>> {};

TEST_P(Verdict, ShippedMissionGetsTheLtlmopVerdict) {
  const auto& [engine, path] = GetParam();
  const Mission m = load_mission(path);
  EXPECT_EQ(realizable(translate(m, m.initial_groups()), engine), expected_realizable(path));
}

INSTANTIATE_TEST_SUITE_P(Engines, Verdict,
                         ::testing::Combine(::testing::Values("reference", "sequential"),
                                            ::testing::ValuesIn(shipped_specs())));

class EngineVerdict : public ::testing::TestWithParam<const char*> {};

TEST_P(EngineVerdict, BitEncodingGivesTheSameVerdicts) {
  for (const char* rel : {"firefighting/firefighting.spec", "unsynth/unsynth_simple.spec", "hotel/hotel.spec"}) {
    SCOPED_TRACE(rel);
    const Mission m = load_mission(data(rel));
    TranslateOptions bits;
    bits.region_encoding = RegionEncoding::Bits;
    EXPECT_EQ(realizable(translate(m, m.initial_groups(), bits), GetParam()), expected_realizable(rel));
  }
}

TEST_P(EngineVerdict, MailbotWithALetterStaysRealizable) {
  const Mission m = load_mission(data("mailbot/mailbot.spec"));
  GroupOverrides o;
  o.groups["Letters"] = {"l1"};
  o.groups["Offices"] = {"r1"};
  EXPECT_TRUE(realizable(translate(m, apply_overrides(m, o)), GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Engines, EngineVerdict, ::testing::Values("reference", "sequential"));

// ------------------------------------------------------------------ the paper's Examples 2 and 3

TEST(Examples, HotelTranslation) {
  const Mission m = load_mission(data("hotel/hotel.spec"));
  Spec spec = translate(m, m.initial_groups());
  auto& f = spec.formulas;
  auto v = [&](const char* name, bool primed = false) {
    return f.var(static_cast<VarId>(spec.find_var(name)), primed);
  };
  EXPECT_EQ(spec.inputs, (std::vector<std::string>{"occupied1", "occupied2", "occupied3"}));  // smoke is disabled
  EXPECT_EQ(spec.find_var("vacuum_loud"), -1);
  const std::vector<FormulaId> occupancy = {v("occupied1"), v("occupied2"), v("occupied3")};
  ASSERT_EQ(spec.env_liveness.size(), 1u);
  EXPECT_EQ(spec.env_liveness[0], f.negate(f.disj(occupancy)));  // none occupied, infinitely often
  const std::vector<FormulaId> goals = {f.implies(f.negate(v("occupied1")), v("room1")),
                                        f.implies(f.negate(v("occupied2")), v("room2")),
                                        f.implies(f.negate(v("occupied3")), v("room3")),
                                        f.implies(f.negate(f.disj(occupancy)), v("lobby"))};
  EXPECT_EQ(spec.sys_liveness, goals);
  const std::vector<FormulaId> tail(spec.sys_safety.end() - 5, spec.sys_safety.end());
  EXPECT_EQ(tail[0], f.implies(v("occupied1", true), f.negate(v("room1", true))));
  EXPECT_EQ(tail[2], f.implies(v("occupied3", true), f.negate(v("room3", true))));
  EXPECT_EQ(tail[3], f.iff(f.disj(std::vector<FormulaId>{v("room1", true), v("room2", true), v("room3", true)}),
                           v("clean", true)));
  EXPECT_EQ(tail[4], f.iff(f.conj(std::vector<FormulaId>{v("occupied1", true), v("occupied2", true),
                                                         v("occupied3", true)}),
                           v("full", true)));
}

TEST(Examples, RestaurantTranslation) {
  const Mission m = load_mission(data("restaurant/restaurant.spec"));
  Spec spec = translate(m, m.initial_groups());
  auto& f = spec.formulas;
  auto v = [&](const std::string& name, bool primed = false) {
    return f.var(static_cast<VarId>(spec.find_var(name)), primed);
  };
  std::vector<FormulaId> goals;
  for (const char* i : {"1", "2", "3"}) goals.push_back(f.negate(v(std::string("pending") + i)));
  for (const char* i : {"1", "2", "3"})
    goals.push_back(f.implies(v(std::string("call") + i), v(std::string("table") + i)));
  goals.push_back(v("kitchen"));
  EXPECT_EQ(spec.sys_liveness, goals);
  // Memory: pending2 is set on call2 and reset on (table2 and serve).
  const FormulaId reset = f.conj(v("table2"), v("serve"));
  EXPECT_NE(std::find(spec.sys_safety.begin(), spec.sys_safety.end(), f.implies(reset, f.negate(v("pending2", true)))),
            spec.sys_safety.end());
  EXPECT_NE(std::find(spec.sys_safety.begin(), spec.sys_safety.end(),
                      f.implies(f.conj(v("call2"), f.negate(reset)), v("pending2", true))),
            spec.sys_safety.end());
  // A fourth call, served at table1 (partners may repeat), through the memory group.
  GroupContents g = m.initial_groups();
  g.set_partner("Calls", "call4", "Pending", "pending4");
  g.set_partner("Pending", "pending4", "Tables", "table1");
  Spec grown = translate(m, g);
  EXPECT_TRUE(grown.is_input(static_cast<VarId>(grown.find_var("call4"))));
  EXPECT_FALSE(grown.is_input(static_cast<VarId>(grown.find_var("pending4"))));
  EXPECT_EQ(grown.sys_liveness.size(), goals.size() + 2);
}

// ------------------------------------------------------------------ bits and gr1x compile

TEST(BitEncoding, Bit0IsTheMostSignificant) {
  const Mission m = load_mission(data("mailbot/mailbot.spec"));  // 12 regions: 4 bits
  TranslateOptions bits;
  bits.region_encoding = RegionEncoding::Bits;
  Spec spec = translate(m, m.initial_groups(), bits);
  EXPECT_EQ(std::vector<std::string>(spec.outputs.begin(), spec.outputs.begin() + 4),
            (std::vector<std::string>{"bit0", "bit1", "bit2", "bit3"}));
  EXPECT_EQ(spec.find_var("mailRoom"), -1);
  // mailRoom is region 5 of the map (0101); its patrol goal is that code.
  ASSERT_EQ(m.regions.find("mailRoom"), 5);
  auto& f = spec.formulas;
  auto bit = [&](int i, bool one) {
    const FormulaId b = f.var(static_cast<VarId>(spec.find_var("bit" + std::to_string(i))));
    return one ? b : f.negate(b);
  };
  EXPECT_EQ(spec.sys_liveness[0], f.conj(std::vector<FormulaId>{bit(0, false), bit(1, true), bit(2, false), bit(3, true)}));
  // Codes 12..15 are no region.
  std::uint64_t code12 = 0b0011;  // bit0 = var 1, bit1 = var 2 set (inputs first: var 0 is the sensor)
  code12 <<= 1;
  std::uint64_t code11 = 0b1101 << 1;  // bit0, bit2, bit3 → 1011 = 11
  EXPECT_FALSE(evaluate(f, spec.sys_init[0], {&code12, 1}, {&code12, 1}));
  EXPECT_TRUE(evaluate(f, spec.sys_init[0], {&code11, 1}, {&code11, 1}));
}

TEST(CompileCommand, PrintsFormulasUnderTheirSentences) {
  const auto r = test::run_gr1x("compile '" + data("mailbot/mailbot.spec") + "' --group Letters=l1 --group Offices=r1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("== sys liveness (4) =="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mailbot.spec:70:1: If you are sensing any Letter then go to the corresponding Office"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[]<>(r1 | !l1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("group Letters = {l1}"), std::string::npos) << r.out;
}

TEST(CompileCommand, EmptyGroupsAndDirectCorrespondence) {
  const auto empty = test::run_gr1x("compile '" + data("mailbot/mailbot.spec") + "'");
  EXPECT_NE(empty.out.find("== sys liveness (3) =="), std::string::npos) << empty.out;
  const auto corr = test::run_gr1x("compile '" + data("mailbot/mailbot.spec") + "' --correspond Letters:l1=r4");
  EXPECT_NE(corr.out.find("[]<>(r4 | !l1)"), std::string::npos) << corr.out;
}

TEST(CompileCommand, WritesSlugsinWithEitherEncoding) {
  const std::string out =
      std::filesystem::temp_directory_path() / ("gr1x-compile-test-" + std::to_string(::getpid()) + ".slugsin");
  const auto r = test::run_gr1x("compile '" + data("firefighting/firefighting.spec") + "' -o '" + out +
                                "' --region-encoding bits");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Spec bits = read_slugsin_file(out);
  EXPECT_EQ(bits.outputs.front(), "bit0");
  EXPECT_EQ(bits.num_outputs(), 3u + 4u);
  EXPECT_EQ(bits.sys_liveness.size(), 6u);
  const auto r2 = test::run_gr1x("compile '" + data("firefighting/firefighting.spec") + "' -o '" + out + "'");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const Spec onehot = read_slugsin_file(out);
  EXPECT_EQ(onehot.outputs.front(), "kitchen");
  EXPECT_TRUE(realizable(onehot, "reference"));
  std::filesystem::remove(out);
}

TEST(CompileCommand, UsageErrorsExitWithTwo) {
  EXPECT_EQ(test::run_gr1x("compile").exit_code, 2);
  EXPECT_EQ(test::run_gr1x("compile x.spec --group Letters").exit_code, 2);
}

}  // namespace
}  // namespace gr1x
