// The open-world sentences as people write them (LTLMoP's grammar and the
// paper's branch): `add to [group] G` and `remove from [group] G` after
// `if`, `if and only if`, `do … if and only if` and `unless`; `resynthesize`
// as an action in every sentence form; `Robot starts in any G` and a region
// formula in parentheses after `starts in`. Each with its translation, the
// group actions the executor reads, and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <tuple>

#include "gr1x/structured_english.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

using test::equivalent;

// hall in the middle, r1..r4 around it.
RegionMap star_map() {
  return parse_regions("Regions:\nhall\trect\nr1\trect\nr2\trect\nr3\trect\nr4\trect\n"
                       "Transitions:\nhall\tr1\nhall\tr2\nhall\tr3\nhall\tr4\n",
                       "star.regions");
}

// The message of the error that loading and translating `text` raises.
std::string error_of(const std::string& text, const std::vector<std::string>& actions = {"a"}) {
  try {
    const Mission m = mission_from_text(text, {"newLetter", "s"}, actions, {"m"}, star_map(), "ow.spec");
    translate(m, m.initial_groups());
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
    return e.what();
  }
  return "";
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

class OpenWorld : public ::testing::Test {
 protected:
  // Sensors newLetter, s; action a; custom m; Letters and Offices empty,
  // Letters correspond to Offices; Rooms = r1, r2.
  void load(const std::string& sentences, const GroupOverrides& overrides = {}) {
    const std::string text = "Group Letters is empty\nGroup Offices is empty\nLetters correspond to Offices\n"
                             "Group Rooms is r1, r2\n" + sentences;
    mission_ = mission_from_text(text, {"newLetter", "s"}, {"a"}, {"m"}, star_map(), "ow.spec");
    spec_ = translate(mission_, apply_overrides(mission_, overrides));
  }
  FormulaId v(const std::string& name, bool primed = false) {
    const auto id = spec_.find_var(name);
    EXPECT_GE(id, 0) << name;
    return spec_.formulas.var(static_cast<VarId>(id < 0 ? 0 : id), primed);
  }
  FormulaId n(const std::string& name) { return v(name, true); }
  FormulaId no(FormulaId f) { return spec_.formulas.negate(f); }
  FormulaId imp(FormulaId a, FormulaId b) { return spec_.formulas.implies(a, b); }
  FormulaId iff(FormulaId a, FormulaId b) { return spec_.formulas.iff(a, b); }
  FormulaId any(std::vector<FormulaId> fs) { return spec_.formulas.disj(fs); }
  FormulaId all(std::vector<FormulaId> fs) { return spec_.formulas.conj(fs); }
  // The formulas of one part that came from sentence line `l` (the four
  // group lines come first: the first sentence is line 5).
  std::vector<FormulaId> at(SpecPart part, int l) {
    std::vector<FormulaId> out;
    for (std::size_t i = 0; i < spec_.part(part).size(); ++i)
      if (spec_.origins(part)[i].where.line == l) out.push_back(spec_.part(part)[i]);
    return out;
  }
  void expect(SpecPart part, int l, const std::vector<FormulaId>& expected) {
    const auto got = at(part, l);
    ASSERT_EQ(got.size(), expected.size()) << to_string(part) << " of line " << l;
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_TRUE(equivalent(spec_, got[i], expected[i]))
          << "line " << l << ": got " << to_infix(spec_, got[i]) << ", expected " << to_infix(spec_, expected[i]);
  }
  bool is_action(const std::string& name) {
    const auto id = spec_.find_var(name);
    return id >= 0 && !spec_.is_input(static_cast<VarId>(id));
  }

  Mission mission_;
  Spec spec_;
};

// ------------------------------------------------------------------ add to / remove from

// Identical formulas from two sentences are kept once, so each sentence is
// loaded on its own (line 5).
TEST_F(OpenWorld, AddToGroupAfterEveryLink) {
  enum Link { If, Iff, Unless, None };
  const std::vector<std::pair<const char*, Link>> sentences = {
      {"If you are sensing newLetter then add to group Letters", If},
      {"If you are sensing newLetter then add to Letters", If},
      {"add to group Letters if and only if you are sensing newLetter", Iff},
      {"add to Letters iff you are sensing newLetter", Iff},
      {"Do add to group Letters if and only if you are sensing newLetter", Iff},
      {"Do add to Letters if and only if you are sensing newLetter", Iff},
      {"add to Letters unless you are sensing newLetter", Unless},
      {"add to Letter", None},  // singular: the same group
  };
  for (const auto& [sentence, link] : sentences) {
    SCOPED_TRACE(sentence);
    load(std::string(sentence) + "\n");
    ASSERT_EQ(mission_.group_actions.size(), 1u);
    EXPECT_EQ(mission_.group_actions[0].output, "_add_to_letters");
    EXPECT_EQ(mission_.group_actions[0].group, "Letters");
    EXPECT_TRUE(mission_.group_actions[0].add);
    EXPECT_TRUE(is_action("_add_to_letters"));
    const FormulaId add = n("_add_to_letters"), letter = n("newLetter");
    const FormulaId expected = link == If ? imp(letter, add) : link == Iff ? iff(letter, add)
                             : link == Unless ? imp(no(letter), add) : add;
    expect(SpecPart::SysSafety, 5, {expected});
  }
}

TEST_F(OpenWorld, AddToGroupAndResynthesizeUnderOneCondition) {
  load("add to Letters and resynthesize if and only if you are sensing newLetter\n"
       "If you are sensing newLetter then do add to group Letters and resynthesize\n");
  const FormulaId add = n("_add_to_letters"), re = n("resynthesize"), letter = n("newLetter");
  expect(SpecPart::SysSafety, 5, {iff(letter, add), iff(letter, re)});
  expect(SpecPart::SysSafety, 6, {imp(letter, add), imp(letter, re)});
  EXPECT_TRUE(is_action("resynthesize"));
}

TEST_F(OpenWorld, RemoveFromGroupAfterEveryLink) {
  const std::vector<std::pair<const char*, bool>> sentences = {
      {"If you are sensing s then remove from group Letters", false},
      {"If you are sensing s then remove from Letters", false},
      {"remove from Letters if and only if you are sensing s", true},
      {"Do remove from group Letters iff you are sensing s", true},
  };
  for (const auto& [sentence, is_iff] : sentences) {
    SCOPED_TRACE(sentence);
    load(std::string(sentence) + "\n");
    ASSERT_EQ(mission_.group_actions.size(), 1u);
    EXPECT_EQ(mission_.group_actions[0].output, "_remove_from_letters");
    EXPECT_FALSE(mission_.group_actions[0].add);
    const FormulaId remove = n("_remove_from_letters"), sensed = n("s");
    expect(SpecPart::SysSafety, 5, {is_iff ? iff(sensed, remove) : imp(sensed, remove)});
  }
}

TEST_F(OpenWorld, GroupActionsListEveryGroupAndDirectionOnce) {
  load("add to Offices iff you are sensing s\n"
       "If you are sensing newLetter then add to group Letters\n"
       "Do remove from Offices if and only if you are sensing newLetter\n"
       "remove from group Letters unless you are sensing s\n"
       "If you are sensing s then add to Offices and add to Letters\n");
  std::vector<std::tuple<std::string, std::string, bool>> got;
  for (const auto& a : mission_.group_actions) got.emplace_back(a.output, a.group, a.add);
  EXPECT_EQ(got, (std::vector<std::tuple<std::string, std::string, bool>>{
                     {"_add_to_offices", "Offices", true},
                     {"_add_to_letters", "Letters", true},
                     {"_remove_from_offices", "Offices", false},
                     {"_remove_from_letters", "Letters", false}}));
  for (const auto& [output, group, add] : got) EXPECT_TRUE(is_action(output)) << output;
  expect(SpecPart::SysSafety, 9, {imp(n("s"), n("_add_to_offices")), imp(n("s"), n("_add_to_letters"))});
}

TEST(OpenWorldActions, ADeclaredActionOfThatNameIsUsedAsItIs) {
  const Mission m = mission_from_text("Group Letters is empty\nadd to Letters iff you are sensing s\n", {"s"},
                                      {"_Add_To_Letters"}, {}, star_map(), "ow.spec");
  ASSERT_EQ(m.group_actions.size(), 1u);
  EXPECT_EQ(m.group_actions[0].output, "_Add_To_Letters");
  const Spec spec = translate(m, m.initial_groups());
  EXPECT_GE(spec.find_var("_Add_To_Letters"), 0);
  EXPECT_EQ(spec.find_var("_add_to_letters"), -1);
}

TEST(OpenWorldActions, Errors) {
  const std::string groups = "Group Letters is empty\n";
  // Where the name is missing, unknown, or followed by more words.
  EXPECT_TRUE(contains(error_of(groups + "If you are sensing s then add to\n"),
                       "ow.spec:2:33: expected a group name after 'add to'"));
  EXPECT_TRUE(contains(error_of(groups + "add to group iff you are sensing s\n"),
                       "ow.spec:2:14: expected a group name after 'add to group'"));
  EXPECT_TRUE(contains(error_of(groups + "add to Lettres iff you are sensing s\n"),
                       "ow.spec:2:8: unknown group 'Lettres' (did you mean 'Letters'?)"));
  EXPECT_TRUE(contains(error_of(groups + "Do remove from group Letters now iff you are sensing s\n"),
                       "ow.spec:2:30: expected the end of the requirement after 'remove from Letters'"));
  // The action must be the robot's.
  const std::string e = [&] {
    try {
      mission_from_text(groups + "add to Letters iff you are sensing s\n", {"s", "_add_to_letters"}, {}, {},
                        star_map(), "ow.spec");
    } catch (const Error& x) {
      return std::string(x.what());
    }
    return std::string();
  }();
  EXPECT_TRUE(contains(e, "ow.spec:2:1: '_add_to_letters' is a sensor, but 'add to Letters' needs it to be a robot "
                          "action")) << e;
}

// ------------------------------------------------------------------ resynthesize

TEST_F(OpenWorld, ResynthesizeInEveryForm) {
  struct Case {
    const char* sentence;
    SpecPart part;
    std::function<std::vector<FormulaId>()> expected;
  };
  auto re = [&] { return n("resynthesize"); };
  auto s = [&] { return n("s"); };
  const std::vector<Case> cases = {
      {"Do resynthesize", SpecPart::SysSafety, [&] { return std::vector{re()}; }},
      {"If you are sensing s then resynthesize", SpecPart::SysSafety, [&] { return std::vector{imp(s(), re())}; }},
      {"resynthesize if and only if you are sensing s", SpecPart::SysSafety,
       [&] { return std::vector{iff(s(), re())}; }},
      {"Do resynthesize iff you are sensing s", SpecPart::SysSafety, [&] { return std::vector{iff(s(), re())}; }},
      {"resynthesize unless you are sensing s", SpecPart::SysSafety,
       [&] { return std::vector{imp(no(s()), re())}; }},
      {"Always not resynthesize", SpecPart::SysSafety, [&] { return std::vector{no(re())}; }},
      {"Infinitely often resynthesize", SpecPart::SysLiveness, [&] { return std::vector{v("resynthesize")}; }},
      {"If you activated resynthesize then do a", SpecPart::SysSafety,
       [&] { return std::vector{imp(v("resynthesize"), n("a"))}; }},
      {"Robot starts with not resynthesize", SpecPart::SysInit, [&] { return std::vector{no(v("resynthesize"))}; }},
      {"Visit r1 and resynthesize", SpecPart::SysSafety, [&] { return std::vector{re()}; }},
      {"If you are sensing s then add to Letters and resynthesize", SpecPart::SysSafety,
       [&] { return std::vector{imp(s(), n("_add_to_letters")), imp(s(), re())}; }},
      {"resynthesize is toggled on s", SpecPart::SysSafety,
       [&] {
         return std::vector{imp(v("s"), iff(re(), no(v("resynthesize")))), imp(no(v("s")), iff(re(), v("resynthesize")))};
       }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sentence);
    load(std::string(c.sentence) + "\n");
    EXPECT_TRUE(is_action("resynthesize"));
    expect(c.part, 5, c.expected());
  }
  load("m is set on resynthesize and reset on s\n");
  ASSERT_EQ(at(SpecPart::SysSafety, 5).size(), 4u);
  EXPECT_TRUE(equivalent(spec_, at(SpecPart::SysSafety, 5)[0], imp(all({v("resynthesize"), no(v("s"))}), n("m"))));
}

TEST_F(OpenWorld, ResynthesizeIsSetAndResetAndStartsFalse) {
  load("resynthesize is set on s and reset on a\n"
       "Robot starts with false\n");
  const auto memory = at(SpecPart::SysSafety, 5);
  ASSERT_EQ(memory.size(), 4u);
  EXPECT_TRUE(equivalent(spec_, memory[2], imp(v("a"), no(n("resynthesize")))));
  // `with false` covers it like every robot proposition.
  const auto init = at(SpecPart::SysInit, 6);
  EXPECT_NE(std::find(init.begin(), init.end(), no(v("resynthesize"))), init.end());
}

TEST(OpenWorldResynthesize, DeclaredOnlyAsTheRobots) {
  // A declared action is used as it is; a disabled one stays disabled; a
  // sensor of that name is refused.
  EXPECT_EQ(error_of("Do resynthesize\n", {"a", "resynthesize"}), "");
  try {
    SpecSettings s;
    s.actions = {{"resynthesize", false, 3, 1}};
    s.spec_lines = {"Do resynthesize"};
    s.spec_first_line = 9;
    parse_mission(s, star_map(), "x.spec");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "x.spec:9:4: proposition 'resynthesize' is disabled")) << e.what();
  }
  try {
    mission_from_text("Do resynthesize\n", {"resynthesize"}, {}, {}, star_map(), "x.spec");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "'resynthesize' is the robot's action")) << e.what();
  }
}

// ------------------------------------------------------------------ starts in

TEST_F(OpenWorld, StartsInAnyGroupOfRegions) {
  load("Robot starts in any Rooms\n");
  expect(SpecPart::SysInit, 5, {any({v("r1"), v("r2")})});
  load("Robot starts in any Rooms with false\n");
  const auto init = at(SpecPart::SysInit, 5);
  ASSERT_EQ(init.size(), 1u + 2u);  // the region, then !a and !m (the regions are left alone)
  EXPECT_TRUE(equivalent(spec_, init[0], any({v("r1"), v("r2")})));
  load("You start in all Rooms with a\n");
  expect(SpecPart::SysInit, 5, {all({v("r1"), v("r2")}), v("a")});
}

TEST_F(OpenWorld, StartsInARegionFormulaInParentheses) {
  load("Robot starts in (hall)\n");
  expect(SpecPart::SysInit, 5, {v("hall")});
  load("Robot starts in (r1 or r3) with a and not m\n");
  expect(SpecPart::SysInit, 5, {any({v("r1"), v("r3")}), all({v("a"), no(v("m"))})});
  load("The robot starts in not (hall or r4) with true\n");
  const auto init = at(SpecPart::SysInit, 5);
  ASSERT_FALSE(init.empty());
  EXPECT_TRUE(equivalent(spec_, init[0], no(any({v("hall"), v("r4")}))));
  load("Robot starts in the hall\n");
  expect(SpecPart::SysInit, 5, {v("hall")});
}

TEST_F(OpenWorld, StartsInAGroupThatGrows) {
  // An empty group that the start sentence uses holds regions.
  GroupOverrides o;
  o.groups["Spots"] = {"r3", "r4"};
  load("Group Spots is empty\nRobot starts in any Spots\n", o);
  expect(SpecPart::SysInit, 6, {any({v("r3"), v("r4")})});
  GroupOverrides wrong;
  wrong.groups["Spots"] = {"garage"};
  try {
    load("Group Spots is empty\nRobot starts in any Spots\n", wrong);
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "ow.spec:5:1: 'garage' is not a region of the map, but group 'Spots' holds "
                                   "regions")) << e.what();
  }
}

TEST(OpenWorldStartsIn, Errors) {
  const std::string groups = "Group Letters is newLetter, s\nGroup Rooms is r1, r2\n";
  EXPECT_TRUE(contains(error_of(groups + "Robot starts in any Letters\n"),
                       "ow.spec:3:17: group 'Letters' holds sensors, not regions")) << error_of(groups + "Robot starts in any Letters\n");
  EXPECT_TRUE(contains(error_of("Robot starts in (r1 or s)\n"), "ow.spec:1:24: 's' is a sensor, not a region"));
  EXPECT_TRUE(contains(error_of("Robot starts in (r1 or garage)\n"),
                       "ow.spec:1:24: region 'garage' is not in the map star.regions"));
  EXPECT_TRUE(contains(error_of("Robot starts in (r1\n"), "ow.spec:1:17: unbalanced '('"));
  EXPECT_TRUE(contains(error_of("Robot starts in start of r1\n"), "ow.spec:1:17: 'start of' and 'end of' speak of"));
  EXPECT_TRUE(contains(error_of("Robot starts in r1 r2\n"),
                       "ow.spec:1:20: unexpected 'r2': expected 'with …' or the end of the sentence"));
  EXPECT_TRUE(contains(error_of("Robot starts in\n"), "ow.spec:1:"));
  EXPECT_TRUE(contains(error_of("Robot starts in any Nowhere\n"), "ow.spec:1:21: unknown group 'Nowhere'"));
}

}  // namespace
}  // namespace gr1x
