// Structured English open-world abstractions: groups, any/all/each,
// correspondence, `the corresponding G`, group mutation, and the paper's
// mailbot acceptance example.
#include <gtest/gtest.h>

#include <algorithm>

#include "gr1x/structured_english.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

using test::equivalent;

// Regions r1..r4 around a hall; everything adjacent to the hall.
RegionMap star_map() {
  return parse_regions(
      "Regions: # Name, Type, …\nhall\trect\nr1\trect\nr2\trect\nr3\trect\nr4\trect\n"
      "Transitions: # …\nhall\tr1\nhall\tr2\nhall\tr3\nhall\tr4\n",
      "star.regions");
}

class Groups : public ::testing::Test {
 protected:
  // Sensors l1, l2, l3, s; actions a, b, c; custom p1, p2.
  void load(const std::string& text, const GroupOverrides& overrides = {}) {
    mission_ = mission_from_text(text, {"l1", "l2", "l3", "s"}, {"a", "b", "c"}, {"p1", "p2"}, star_map(), "g.spec");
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
  FormulaId any(std::vector<FormulaId> fs) { return spec_.formulas.disj(fs); }
  FormulaId all(std::vector<FormulaId> fs) { return spec_.formulas.conj(fs); }
  std::vector<FormulaId> line(const std::vector<FormulaId>& part, const std::vector<Origin>& origins, int l) {
    std::vector<FormulaId> out;
    for (std::size_t i = 0; i < part.size(); ++i)
      if (origins[i].where.line == l) out.push_back(part[i]);
    return out;
  }
  void expect(const std::vector<FormulaId>& got, const std::vector<FormulaId>& expected) {
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_TRUE(equivalent(spec_, got[i], expected[i]))
          << "got " << to_infix(spec_, got[i]) << ", expected " << to_infix(spec_, expected[i]);
  }
  std::vector<FormulaId> safety(int l) { return line(spec_.sys_safety, spec_.sys_safety_origin, l); }
  std::vector<FormulaId> goals(int l) { return line(spec_.sys_liveness, spec_.sys_liveness_origin, l); }

  Mission mission_;
  Spec spec_;
};

TEST_F(Groups, AnyIsDisjunction) {
  load("Group Letters is l1, l2\nIf you are sensing any Letters then do a\n");
  expect(safety(2), {imp(any({n("l1"), n("l2")}), n("a"))});
}

TEST_F(Groups, AllIsConjunction) {
  load("Group Letters is l1, l2, l3\nDo a if and only if you are sensing all Letters\n");
  expect(safety(2), {spec_.formulas.iff(all({n("l1"), n("l2"), n("l3")}), n("a"))});
}

TEST_F(Groups, NoneIsNotAny) {
  load("Group Letters is l1, l2\nIf you are not sensing any Letters then visit hall\n");
  expect(goals(2), {imp(no(any({v("l1"), v("l2")})), v("hall"))});
}

TEST_F(Groups, EachRepeatsTheSentence) {
  load("Group Rooms is r1, r2, r3\nIf you are sensing s then visit each Room\n");
  expect(goals(2), {imp(v("s"), v("r1")), imp(v("s"), v("r2")), imp(v("s"), v("r3"))});
}

TEST_F(Groups, VisitAllMeansEveryMemberAsItsOwnGoal) {
  load("Group rooms is r1, r2\nIf you are not activating a then visit all rooms\n");
  expect(goals(2), {imp(no(v("a")), v("r1")), imp(no(v("a")), v("r2"))});
}

TEST_F(Groups, EmptyGroups) {
  load("Group G is empty\nGroup Rooms is empty\n"
       "If you are sensing any G then do a\nDo b if and only if you are sensing all G\nVisit each Room\n");
  EXPECT_TRUE(safety(3).empty());  // any of nothing is false: the rule holds trivially
  expect(safety(4), {n("b")});      // all of nothing is true
  EXPECT_TRUE(goals(5).empty());    // each of nothing: no formula
}

TEST_F(Groups, PluralAndSingularNamesAreOneGroup) {
  load("Group PatrolRooms is r1, r2\nVisit each PatrolRoom\nIf you are sensing s then visit all patrolrooms\n");
  expect(goals(2), {v("r1"), v("r2")});
  expect(goals(3), {imp(v("s"), v("r1")), imp(v("s"), v("r2"))});
}

TEST_F(Groups, CorrespondingPartnerWithAny) {
  load("Group Letters is l1, l2\nGroup Offices is r1, r4\nLetters correspond to Offices\n"
       "If you are sensing any Letters then go to the corresponding Offices\n");
  expect(goals(4), {imp(v("l1"), v("r1")), imp(v("l2"), v("r4"))});
}

TEST_F(Groups, CorrespondingPartnerWithEach) {
  load("Group Rooms is r1, r2\nGroup Busy is l1, l2\nRooms correspond to Busy\n"
       "If you are sensing the corresponding Busy then always not each Room\n");
  expect(safety(4), {imp(n("l1"), no(n("r1"))), imp(n("l2"), no(n("r2")))});
}

TEST_F(Groups, OneGroupCorrespondingToSeveral) {
  load("Group Letters is l1, l2\nGroup Offices is r1, r2\nGroup Lights is a, b\n"
       "Letters correspond to Offices\nLetters correspond to Lights\n"
       "If you are sensing any Letter then go to the corresponding Office\n"
       "If you are sensing any Letter then do the corresponding Light\n");
  expect(goals(6), {imp(v("l1"), v("r1")), imp(v("l2"), v("r2"))});
  expect(safety(7), {imp(n("l1"), n("a")), imp(n("l2"), n("b"))});
}

TEST_F(Groups, ChainsThroughMemoryGroups) {
  load("Group Calls is l1, l2\nGroup Pending is p1, p2\nGroup Tables is r1, r2\n"
       "Calls correspond to Pending\nPending correspond to Tables\n"
       "each Pending is set on the corresponding Call and reset on the corresponding Table and a\n"
       "If you are sensing any Calls then go to the corresponding Tables\n");
  const FormulaId set1 = v("l1"), reset1 = spec_.formulas.conj(v("r1"), v("a"));
  const auto mem = safety(6);
  ASSERT_EQ(mem.size(), 8u);
  EXPECT_TRUE(equivalent(spec_, mem[0], imp(spec_.formulas.conj(set1, no(reset1)), n("p1"))));
  EXPECT_TRUE(equivalent(spec_, mem[2], imp(reset1, no(n("p1")))));
  EXPECT_TRUE(equivalent(spec_, mem[6], imp(spec_.formulas.conj(v("r2"), v("a")), no(n("p2")))));
  expect(goals(7), {imp(v("l1"), v("r1")), imp(v("l2"), v("r2"))});
}

TEST_F(Groups, DirectPropositionCorrespondence) {
  load("Group Alarms is l1, l2\nGroup Exits is r1, r2\nl1, l2 correspond to r2, r1\n"
       "If you are sensing any Alarms then go to the corresponding Exit\n");
  expect(goals(4), {imp(v("l1"), v("r2")), imp(v("l2"), v("r1"))});
}

TEST_F(Groups, EachOverAfterEachTimeGivesOneMemoryPerMember) {
  load("Group Letters is l1, l2\nGroup Offices is r1, r2\nLetters correspond to Offices\n"
       "After each time you are sensing each Letter, visit the corresponding Office\n");
  EXPECT_GE(spec_.find_var("_after_each_1_l1"), 0);
  EXPECT_GE(spec_.find_var("_after_each_1_l2"), 0);
  EXPECT_EQ(spec_.find_var("_after_each_1"), -1);
  expect(goals(4), {no(v("_after_each_1_l1")), no(v("_after_each_1_l2"))});
}

TEST_F(Groups, AddAndRemoveFromGroupAreActions) {
  load("Group Letters is empty\nIf you are sensing s then add to group Letters and resynthesize\n"
       "If you are sensing l1 then remove from group Letters\n");
  ASSERT_EQ(mission_.group_actions.size(), 2u);
  EXPECT_EQ(mission_.group_actions[0].output, "_add_to_letters");
  EXPECT_TRUE(mission_.group_actions[0].add);
  EXPECT_EQ(mission_.group_actions[1].output, "_remove_from_letters");
  EXPECT_EQ(mission_.group_actions[1].group, "Letters");
  expect(safety(2), {imp(n("s"), n("_add_to_letters")), imp(n("s"), n("resynthesize"))});
  expect(safety(3), {imp(n("l1"), n("_remove_from_letters"))});
}

TEST_F(Groups, UserDecidesWhenToResynthesize) {
  load("resynthesize if and only if you are not activating a and you are activating b\n");
  expect(safety(1), {spec_.formulas.iff(spec_.formulas.conj(no(n("a")), n("b")), n("resynthesize"))});
}

TEST_F(Groups, DefaultMemberNames) {
  GroupContents g;
  g.add_to_group("Letters", "letter1");
  EXPECT_EQ(default_member_name("Letters", g), "letter2");
  EXPECT_EQ(default_member_name("Parcel", g), "parcel1");
}

TEST_F(Groups, NewMembersTakeTheGroupsKind) {
  GroupOverrides o;
  o.groups["Letters"] = {"letter1"};
  o.groups["Offices"] = {"desk7"};
  load("Group Letters is empty\nGroup Offices is empty\nLetters correspond to Offices\n"
       "If you are sensing any Letters then go to the corresponding Offices\n", o);
  const auto l = spec_.find_var("letter1"), d = spec_.find_var("desk7");
  ASSERT_GE(l, 0);
  ASSERT_GE(d, 0);
  EXPECT_TRUE(spec_.is_input(static_cast<VarId>(l)));   // sensed: a new sensor
  EXPECT_FALSE(spec_.is_input(static_cast<VarId>(d)));  // a partner naming nothing: an action
  expect(goals(4), {imp(v("letter1"), v("desk7"))});
}

TEST_F(Groups, RetranslationFollowsGroupContents) {
  load("Group Letters is empty\nGroup Offices is empty\nLetters correspond to Offices\n"
       "If you are sensing any Letters then go to the corresponding Offices\n");
  GroupContents g = mission_.initial_groups();
  EXPECT_TRUE(translate(mission_, g).sys_liveness.empty());
  g.add_to_group("Letters", "l1");
  g.add_to_group("Offices", "r1");
  g.set_partner("Letters", "l2", "Offices", "r3");
  EXPECT_EQ(g.of("Letters"), (std::vector<std::string>{"l1", "l2"}));
  EXPECT_EQ(g.of("Offices"), (std::vector<std::string>{"r1", "r3"}));
  spec_ = translate(mission_, g);
  expect(goals(4), {imp(v("l1"), v("r1")), imp(v("l2"), v("r3"))});
  // Removing a member removes its partner too, so the groups stay aligned.
  EXPECT_TRUE(g.remove_from_group("Letters", "l1"));
  EXPECT_FALSE(g.remove_from_group("Letters", "l1"));
  EXPECT_EQ(g.of("Offices"), (std::vector<std::string>{"r3"}));
  spec_ = translate(mission_, g);
  expect(goals(4), {imp(v("l2"), v("r3"))});
  // A member added without a partner leaves later pairings nowhere to go.
  g.add_to_group("Letters", "l3");
  EXPECT_THROW(g.set_partner("Letters", "l1", "Offices", "r1"), Error);
}

TEST_F(Groups, OverridesNameGroupsAnyWayAndCorrespondDirectly) {
  GroupOverrides o;
  o.correspondences["letter"]["l1"] = "r2";
  load("Group Letters is empty\nGroup Offices is empty\nLetters correspond to Offices\n"
       "If you are sensing any Letters then go to the corresponding Offices\n", o);
  expect(goals(4), {imp(v("l1"), v("r2"))});
  GroupOverrides bad;
  bad.groups["Parcels"] = {"l1"};
  EXPECT_THROW(apply_overrides(mission_, bad), Error);
}

// ------------------------------------------------------------------ the paper's mailbot

class Mailbot : public ::testing::TestWithParam<std::string> {};

TEST_P(Mailbot, GainsExactlyTheDeliveryGoal) {
  const Mission mission = load_mission(test::data_path("ltlmop/mailbot/" + GetParam()));
  const auto l = [](Spec& s, const char* name) {
    return s.formulas.var(static_cast<VarId>(s.find_var(name)));
  };
  {  // Both groups empty: only the three patrol goals.
    Spec spec = translate(mission, mission.initial_groups());
    ASSERT_EQ(spec.sys_liveness.size(), 3u);
    EXPECT_TRUE(spec.env_liveness.empty());
    EXPECT_EQ(spec.sys_liveness[0], l(spec, "mailRoom"));
    EXPECT_EQ(spec.sys_liveness[1], l(spec, "hallW"));
    EXPECT_EQ(spec.sys_liveness[2], l(spec, "hallN"));
  }
  GroupOverrides o;
  o.groups["Letters"] = {"l1"};
  o.groups["Offices"] = {"r1"};
  Spec spec = translate(mission, apply_overrides(mission, o));
  ASSERT_GE(spec.find_var("l1"), 0);
  EXPECT_TRUE(spec.is_input(static_cast<VarId>(spec.find_var("l1"))));
  auto& f = spec.formulas;
  const FormulaId l1 = l(spec, "l1");
  const std::vector<FormulaId> expected = {
      f.implies(l1, l(spec, "r1")), f.implies(f.negate(l1), l(spec, "mailRoom")),
      f.implies(f.negate(l1), l(spec, "hallW")), f.implies(f.negate(l1), l(spec, "hallN"))};
  EXPECT_EQ(spec.sys_liveness, expected);  // hash-consing: equal formulas, equal ids
  EXPECT_NE(spec.sys_liveness_origin[0].text.find("the corresponding Office"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(BothLayouts, Mailbot, ::testing::Values("dynamicletters_simple.spec", "mailbot.spec"));

}  // namespace
}  // namespace gr1x
