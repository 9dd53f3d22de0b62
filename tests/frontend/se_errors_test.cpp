// Structured English errors: each is a gr1x::Error (Input) at
// file:line:column that quotes the sentence, never a crash or a guess.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "gr1x/structured_english.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

RegionMap small_map() {
  return parse_regions("Regions: # …\nkitchen\trect\nporch\trect\nTransitions: # …\nkitchen\tporch\n",
                       "house.regions");
}

// The message of the error that translating `text` raises ("" if none).
std::string error_of(const std::string& text, const GroupOverrides& overrides = {}) {
  try {
    const Mission m = mission_from_text(text, {"fire", "person"}, {"drop", "radio"}, {"carrying"},
                                        small_map(), "house.spec");
    translate(m, apply_overrides(m, overrides));
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
    return e.what();
  }
  return "";
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(SeErrors, UnknownPropositionSuggestsTheClosestName) {
  const std::string e = error_of("Visit porch\nIf you are sensing fyre then do drop\n");
  EXPECT_TRUE(contains(e, "house.spec:2:20: unknown proposition 'fyre' (did you mean 'fire'?)")) << e;
  EXPECT_TRUE(contains(e, "\"If you are sensing fyre then do drop\"")) << e;
}

TEST(SeErrors, UnknownRegionNamesTheMap) {
  const std::string e = error_of("Robot starts in garage\n");
  EXPECT_TRUE(contains(e, "house.spec:1:17: region 'garage' is not in the map house.regions")) << e;
  EXPECT_TRUE(contains(error_of("Go to kitchn\n"), "(did you mean 'kitchen'?)"));
}

TEST(SeErrors, DisabledPropositionIsNotAProposition) {
  try {
    SpecSettings s;
    s.sensors = {{"fire", true}, {"smoke", false}};
    s.spec_lines = {"Always not smoke"};
    s.spec_first_line = 7;
    parse_mission(s, small_map(), "x.spec");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "x.spec:7:12: proposition 'smoke' is disabled")) << e.what();
  }
}

TEST(SeErrors, GroupMixingKinds) {
  const std::string e = error_of("Group Stuff is fire, drop\n");
  EXPECT_TRUE(contains(e, "house.spec:1:22: group 'Stuff' mixes kinds: 'fire' is a sensor, 'drop' is an action"))
      << e;
  // Also when the contents come from outside (open world).
  GroupOverrides o;
  o.groups["Stuff"] = {"kitchen", "fire"};
  const std::string e2 = error_of("Group Stuff is empty\nIf you are in any Stuff then do drop\n", o);
  EXPECT_TRUE(contains(e2, "house.spec:1:1: group 'Stuff' mixes kinds")) << e2;
}

TEST(SeErrors, CorrespondenceBetweenGroupsOfDifferentSizes) {
  const std::string e = error_of("Group A is fire, person\nGroup B is kitchen\nA correspond to B\n");
  EXPECT_TRUE(contains(e, "house.spec:3:1: groups A (2 members) and B (1 member) correspond but have "
                          "different sizes in \"A correspond to B\"")) << e;
  EXPECT_TRUE(contains(error_of("fire, person correspond to kitchen\n"), "pairs 2 propositions with 1"));
}

TEST(SeErrors, CorrespondingWithoutAQuantifiedPartner) {
  const std::string e = error_of("Group A is fire\nGroup B is kitchen\nA correspond to B\n"
                                 "If you are sensing fire then go to the corresponding B\n");
  EXPECT_TRUE(contains(e, "house.spec:4:1: 'the corresponding …' needs 'any G' or 'each G'")) << e;
  // Quantified, but over a group that does not correspond to B.
  const std::string e2 = error_of("Group A is fire\nGroup B is kitchen\nGroup C is person\nA correspond to B\n"
                                  "If you are sensing any C then go to the corresponding B\n");
  EXPECT_TRUE(contains(e2, "house.spec:5:1: 'the corresponding B' needs 'any G' or 'each G'")) << e2;
}

TEST(SeErrors, SentenceMatchingNoForm) {
  const std::string e = error_of("Please tidy the kitchen\n");
  EXPECT_TRUE(contains(e, "house.spec:1:1: the sentence matches no form")) << e;
  EXPECT_TRUE(contains(error_of("If you are sensing fire do drop\n"), "expected 'then'"));
  EXPECT_TRUE(contains(error_of("drop is set on fire\n"), "expected 'and reset on"));
}

TEST(SeErrors, SentenceMatchingTwoForms) {
  const std::string e = error_of("If you are sensing fire then do drop unless you are sensing person\n");
  EXPECT_TRUE(contains(e, "house.spec:1:1: the sentence matches two forms, 'If … then …' and '… unless …'")) << e;
}

TEST(SeErrors, GeometricLocativesAreNotSupported) {
  const std::string e = error_of("Go to between kitchen and porch\n");
  EXPECT_TRUE(contains(e, "house.spec:1:7: the geometric locative 'between' is not supported")) << e;
  EXPECT_TRUE(contains(error_of("Visit within 40 of porch\n"), "'within' is not supported"));
}

TEST(SeErrors, EnvironmentAssumptionOnTheRobotsNextMove) {
  const std::string e = error_of("If you are activating drop then do fire\n");
  EXPECT_TRUE(contains(e, "depends on the robot's next move ('drop')")) << e;
}

TEST(SeErrors, MalformedSentences) {
  for (const char* text : {"If you are sensing then do drop\n", "Visit (kitchen\n", "Do drop and\n",
                           "Group G is\n", "Robot starts in fire\n", "fire is set on drop and reset on radio\n",
                           "Visit kitchen $\n", "If you are then visit porch\n", "Always any\n",
                           "add to group Nothing\n", "Visit fire or or porch\n", "Group G is fire\nVisit G\n"}) {
    const std::string e = error_of(text);
    EXPECT_TRUE(contains(e, "house.spec:1:") || contains(e, "house.spec:2:")) << text << " → " << e;
  }
}

// ------------------------------------------------------------------ files

std::string temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("gr1x-se-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(SeErrors, MissingRegionFile) {
  const std::string dir = temp_dir();
  write(dir + "/a.spec", "===== SETTINGS =====\n\nRegionFile: # relative\nnowhere.regions\n\n"
                         "===== SPECIFICATION =====\n\nSpec: # SE\nVisit r1\n");
  try {
    load_mission(dir + "/a.spec");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "a.spec:4:1: cannot read region file")) << e.what();
    EXPECT_TRUE(contains(e.what(), "nowhere.regions")) << e.what();
  }
}

TEST(SeErrors, UnreadableOrMalformedRegionFile) {
  const std::string dir = temp_dir();
  write(dir + "/bad.regions", "Regions: # JSON\n[ {\"name\": \"r1\" }, \n");
  EXPECT_THROW(read_regions_file(dir + "/bad.regions"), Error);
  write(dir + "/none.regions", "Transitions:\nr1\tr2\n");
  EXPECT_THROW(read_regions_file(dir + "/none.regions"), Error);
  write(dir + "/t.regions", "Regions:\nr1\trect\nTransitions:\nr1\tr9\n");
  try {
    read_regions_file(dir + "/t.regions");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "t.regions:4:1: transition names unknown region 'r9'")) << e.what();
  }
  EXPECT_THROW(read_regions_file(dir + "/absent.regions"), Error);
}

TEST(SeErrors, CompileExitsWithTwoAndTheLocation) {
  const std::string dir = temp_dir();
  write(dir + "/h.regions", "Regions:\nkitchen\trect\n");
  write(dir + "/h.spec", "===== SETTINGS =====\n\nRegionFile:\nh.regions\n\nSensors:\nfire, 1\n\n"
                         "===== SPECIFICATION =====\n\nSpec:\nIf you are sensing fir then visit kitchen\n");
  const auto r = test::run_gr1x("compile '" + dir + "/h.spec'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "h.spec:12:20: unknown proposition 'fir' (did you mean 'fire'?)")) << r.err;
  const auto usage = test::run_gr1x("compile '" + dir + "/h.spec' --region-encoding gray");
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_TRUE(contains(usage.err, "onehot or bits")) << usage.err;
}

}  // namespace
}  // namespace gr1x
