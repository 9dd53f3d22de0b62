// Structured English: one test per sentence form, tense rule and memory
// sentence, comparing the translation with formulas built by hand (by
// evaluation on every valuation of their support).
#include <gtest/gtest.h>

#include "test_support.hpp"

#include "gr1x/structured_english.hpp"

namespace gr1x {
namespace {

using test::equivalent;

// r1 - r2 - r3 in a line; r3 also touches the boundary; `rock` is an obstacle.
RegionMap line_map() {
  return parse_regions(
      "Obstacles: # obstacles\nrock\n\n"
      "Regions: # Name, Type, …\n"
      "boundary\trect\t0\t0\t30\t10\nr1\trect\t0\t0\t10\t10\nr2\trect\t10\t0\t10\t10\n"
      "r3\trect\t20\t0\t10\t10\nrock\trect\t5\t5\t1\t1\n\n"
      "Transitions: # …\nr1\tr2\t10\t0\t10\t10\nr2\tr3\t20\t0\t20\t10\nr3\tboundary\t30\t0\t30\t10\n",
      "line.regions");
}

struct Translated {
  Mission mission;
  Spec spec;
};

// Sensors s, t; actions a, b; custom m; regions r1..r3.
Translated translate_text(const std::string& text, const GroupOverrides& groups = {}) {
  Translated out{mission_from_text(text, {"s", "t"}, {"a", "b"}, {"m"}, line_map(), "test.spec"), {}};
  out.spec = translate(out.mission, apply_overrides(out.mission, groups));
  return out;
}

// The formulas of one part that came from the sentence on `line`.
std::vector<FormulaId> from_line(const std::vector<FormulaId>& part, const std::vector<Origin>& origins,
                                 int line) {
  std::vector<FormulaId> out;
  for (std::size_t i = 0; i < part.size(); ++i)
    if (origins.at(i).where.line == line) out.push_back(part[i]);
  return out;
}

// Expects `part` (from `line`) to be exactly `expected`, in order, up to equivalence.
void expect_formulas(const Spec& spec, const std::vector<FormulaId>& part, const std::vector<Origin>& origins,
                     int line, const std::vector<FormulaId>& expected) {
  const auto got = from_line(part, origins, line);
  ASSERT_EQ(got.size(), expected.size()) << "line " << line;
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_TRUE(equivalent(spec, got[i], expected[i]))
        << "line " << line << ": got " << to_infix(spec, got[i]) << ", expected " << to_infix(spec, expected[i]);
}

class Sentences : public ::testing::Test {
 protected:
  void load(const std::string& text, const GroupOverrides& groups = {}) {
    t_ = translate_text(text, groups);
  }
  Spec& spec() { return t_.spec; }
  FormulaId v(const std::string& name, bool primed = false) {
    const auto id = spec().find_var(name);
    EXPECT_GE(id, 0) << name;
    return spec().formulas.var(static_cast<VarId>(id), primed);
  }
  FormulaId n(const std::string& name) { return v(name, true); }
  FormulaId no(FormulaId f) { return spec().formulas.negate(f); }
  FormulaId both(FormulaId a, FormulaId b) { return spec().formulas.conj(a, b); }
  FormulaId either(FormulaId a, FormulaId b) { return spec().formulas.disj(a, b); }
  FormulaId imp(FormulaId a, FormulaId b) { return spec().formulas.implies(a, b); }
  FormulaId iff(FormulaId a, FormulaId b) { return spec().formulas.iff(a, b); }
  FormulaId stay() {
    std::vector<FormulaId> same;
    for (const char* r : {"r1", "r2", "r3"}) same.push_back(iff(n(r), v(r)));
    return spec().formulas.conj(same);
  }
  void sys_safety(int line, const std::vector<FormulaId>& e) { expect_formulas(spec(), spec().sys_safety, spec().sys_safety_origin, line, e); }
  void env_safety(int line, const std::vector<FormulaId>& e) { expect_formulas(spec(), spec().env_safety, spec().env_safety_origin, line, e); }
  void sys_live(int line, const std::vector<FormulaId>& e) { expect_formulas(spec(), spec().sys_liveness, spec().sys_liveness_origin, line, e); }
  void env_live(int line, const std::vector<FormulaId>& e) { expect_formulas(spec(), spec().env_liveness, spec().env_liveness_origin, line, e); }
  void sys_init(int line, const std::vector<FormulaId>& e) { expect_formulas(spec(), spec().sys_init, spec().sys_init_origin, line, e); }
  void env_init(int line, const std::vector<FormulaId>& e) { expect_formulas(spec(), spec().env_init, spec().env_init_origin, line, e); }

  Translated t_;
};

TEST_F(Sentences, EquivalenceCheckSeesDifferences) {
  load("Visit r1\n");
  EXPECT_FALSE(equivalent(spec(), v("a"), n("a")));
  EXPECT_FALSE(equivalent(spec(), imp(v("a"), v("b")), imp(v("b"), v("a"))));
  EXPECT_TRUE(equivalent(spec(), imp(v("a"), v("b")), either(no(v("a")), v("b"))));
}

TEST_F(Sentences, VariablesAndRegionConstraints) {
  load("Visit r1\n");
  EXPECT_EQ(spec().inputs, (std::vector<std::string>{"s", "t"}));
  EXPECT_EQ(spec().outputs, (std::vector<std::string>{"r1", "r2", "r3", "a", "b", "m"}));
  // No start region: every region allowed initially, exactly one.
  ASSERT_EQ(spec().sys_init.size(), 1u);
  auto& f = spec().formulas;
  const FormulaId one_now = f.conj(std::vector<FormulaId>{
      either(either(v("r1"), v("r2")), v("r3")), no(both(v("r1"), v("r2"))), no(both(v("r1"), v("r3"))),
      no(both(v("r2"), v("r3")))});
  EXPECT_TRUE(equivalent(spec(), spec().sys_init[0], one_now));
  // Sys safety: exactly one next region; r1 reaches r2 but not r3; r3 ↔ r2 only.
  const auto regions = from_line(spec().sys_safety, spec().sys_safety_origin, 0);
  ASSERT_EQ(regions.size(), 4u);
  EXPECT_TRUE(equivalent(spec(), regions[1], imp(v("r1"), either(n("r1"), n("r2")))));
  EXPECT_TRUE(equivalent(spec(), regions[2], imp(v("r2"), f.disj(std::vector<FormulaId>{n("r1"), n("r2"), n("r3")}))));
  EXPECT_TRUE(equivalent(spec(), regions[3], imp(v("r3"), either(n("r2"), n("r3")))));
  EXPECT_EQ(spec().sys_safety_origin[0].where.file, "line.regions");
}

TEST_F(Sentences, EnvStartsWithFalseTrueAndFormula) {
  load("Env starts with false\nEnvironment starts with true\nEnvironment starts with s and not t\n");
  env_init(1, {no(v("s")), no(v("t"))});
  env_init(2, {v("s"), v("t")});
  env_init(3, {both(v("s"), no(v("t")))});
}

TEST_F(Sentences, RobotStartsInRegionWithFalse) {
  load("Robot starts in r2 with false\n");
  sys_init(1, {v("r2"), no(v("a")), no(v("b")), no(v("m"))});
}

TEST_F(Sentences, RobotStartsWithFormulaOrTrue) {
  load("Robot starts with a and not m\nrobot starts in r1\nRobot starts with true\n");
  sys_init(1, {both(v("a"), no(v("m")))});
  sys_init(2, {v("r1")});
  sys_init(3, {v("a"), v("b"), v("m")});
}

TEST_F(Sentences, RobotStartsWithFalseKeepsNamedPropositions) {
  load("Robot starts in r1 with a\n");
  sys_init(1, {v("r1"), v("a")});
}

TEST_F(Sentences, AlwaysAndDoOverNextValues) {
  load("Always a\nAlways do b\nDo not a\nAlways not r3\nAlways s and not t\n");
  sys_safety(1, {n("a")});
  sys_safety(2, {n("b")});
  sys_safety(3, {no(n("a"))});
  sys_safety(4, {no(n("r3"))});
  env_safety(5, {both(n("s"), no(n("t")))});
}

TEST_F(Sentences, VisitGoToInfinitelyOften) {
  load("Visit r1\nGo to r2\nInfinitely often do a\nInfinitely often s\ninfinitely often not m\n");
  sys_live(1, {v("r1")});
  sys_live(2, {v("r2")});
  sys_live(3, {v("a")});
  env_live(4, {v("s")});
  sys_live(5, {no(v("m"))});
}

TEST_F(Sentences, IfThenSafetyUsesPresentAsNextAndPastAsCurrent) {
  load("If you are sensing s then do a\n"
       "If you were in r1 then do b\n"
       "If you sensed s then do a\n"
       "If you did not activate a then do b\n"
       "If you are not in r1 then do not a\n"
       "If you were activating b and you did not sense t then do a\n");
  sys_safety(1, {imp(n("s"), n("a"))});
  sys_safety(2, {imp(v("r1"), n("b"))});
  sys_safety(3, {imp(v("s"), n("a"))});
  sys_safety(4, {imp(no(v("a")), n("b"))});
  sys_safety(5, {imp(no(n("r1")), no(n("a")))});
  sys_safety(6, {imp(both(v("b"), no(v("t"))), n("a"))});
}

TEST_F(Sentences, VerbPhraseTenseCarriesOverItsOperand) {
  load("If you are activating a and b then do not m\n"
       "If you are not activating a or b then do m\n"
       "If you are sensing (s and a) then do b\n");
  sys_safety(1, {imp(both(n("a"), n("b")), no(n("m")))});
  sys_safety(2, {imp(no(either(n("a"), n("b"))), n("m"))});
  sys_safety(3, {imp(both(n("s"), n("a")), n("b"))});
}

TEST_F(Sentences, LivenessDropsNext) {
  load("If you are sensing s then visit r1\nIf you were in r2 and you are activating a then go to r3\n");
  sys_live(1, {imp(v("s"), v("r1"))});
  sys_live(2, {imp(both(v("r2"), v("a")), v("r3"))});
}

TEST_F(Sentences, StartOfAndEndOf) {
  load("If you are activating start of a then do b\nIf you were activating end of m then do a\n");
  sys_safety(1, {imp(both(no(v("a")), n("a")), n("b"))});
  sys_safety(2, {imp(both(v("m"), no(n("m"))), n("a"))});
}

TEST_F(Sentences, Unless) {
  load("Do a unless you are sensing s\nVisit r3 unless you are activating b\n");
  sys_safety(1, {imp(no(n("s")), n("a"))});
  sys_live(2, {imp(no(v("b")), v("r3"))});
}

TEST_F(Sentences, IfAndOnlyIf) {
  load("Do a if and only if you are sensing s\nDo b iff you were in r1 and you are activating a\n");
  sys_safety(1, {iff(n("s"), n("a"))});
  sys_safety(2, {iff(both(v("r1"), n("a")), n("b"))});
}

TEST_F(Sentences, StayThere) {
  load("If you are activating a or you were activating a then stay there\nStay there\n");
  sys_safety(1, {imp(either(n("a"), v("a")), stay())});
  sys_safety(2, {stay()});
}

TEST_F(Sentences, GoToAndStayThere) {
  load("Go to r3 and stay there\n");
  sys_live(1, {v("r3")});
  sys_safety(1, {imp(v("r3"), stay())});
}

TEST_F(Sentences, ConjunctionsOfRequirementsSplit) {
  load("If you are sensing s then visit r1 and visit r3\nIf you are sensing t then do a and do not b\n");
  sys_live(1, {imp(v("s"), v("r1")), imp(v("s"), v("r3"))});
  sys_safety(2, {imp(n("t"), n("a")), imp(n("t"), no(n("b")))});
}

TEST_F(Sentences, EnvironmentAssumptionFromSensorOnlyRequirement) {
  load("If you were in r1 then do not s\nIf you activated a then always t\n");
  env_safety(1, {imp(v("r1"), no(n("s")))});
  env_safety(2, {imp(v("a"), n("t"))});
  EXPECT_TRUE(from_line(spec().sys_safety, spec().sys_safety_origin, 1).empty());
}

TEST_F(Sentences, SetOnResetOn) {
  load("m is set on a and not s and reset on b\n");
  const FormulaId set = both(v("a"), no(v("s"))), reset = v("b");
  sys_safety(1, {imp(both(set, no(reset)), n("m")), imp(both(v("m"), no(reset)), n("m")), imp(reset, no(n("m"))),
                 imp(both(no(v("m")), no(set)), no(n("m")))});
}

TEST_F(Sentences, ToggledOn) {
  load("m is toggled on a\n");
  sys_safety(1, {imp(v("a"), iff(n("m"), no(v("m")))), imp(no(v("a")), iff(n("m"), v("m")))});
}

TEST_F(Sentences, AfterEachTime) {
  load("After each time you are sensing s, visit r3\n");
  const FormulaId mem = v("_after_each_1"), next = n("_after_each_1");
  sys_init(1, {no(mem)});
  sys_safety(1, {iff(next, both(either(n("s"), mem), no(n("r3"))))});
  sys_live(1, {no(mem)});
}

TEST_F(Sentences, VisitAtLeastOnce) {
  load("Visit r3 at least once\n");
  const FormulaId mem = v("_at_least_once_1");
  sys_init(1, {no(mem)});
  sys_safety(1, {iff(n("_at_least_once_1"), either(mem, n("r3")))});
  sys_live(1, {mem});
}

TEST_F(Sentences, MatchingIsCaseInsensitiveAndKeepsDeclaredSpelling) {
  load("IF YOU ARE SENSING S THEN VISIT R1\n");
  sys_live(1, {imp(v("s"), v("r1"))});
  EXPECT_EQ(spec().find_var("S"), -1);
}

TEST_F(Sentences, CommentsBlankLinesAndOrigins) {
  load("# a comment\n\n   Visit r2   # trailing comment\n");
  ASSERT_EQ(spec().sys_liveness.size(), 1u);
  EXPECT_EQ(spec().sys_liveness_origin[0].where.line, 3);
  EXPECT_EQ(spec().sys_liveness_origin[0].where.column, 4);
  EXPECT_EQ(spec().sys_liveness_origin[0].where.file, "test.spec");
  EXPECT_EQ(spec().sys_liveness_origin[0].text, "Visit r2");
}

TEST_F(Sentences, ResynthesizeIsAnActionEvenUndeclared) {
  load("If you are sensing s then do resynthesize\n");
  sys_safety(1, {imp(n("s"), n("resynthesize"))});
  EXPECT_FALSE(spec().is_input(static_cast<VarId>(spec().find_var("resynthesize"))));
}

// ------------------------------------------------------------------ pure LTL

Spec ltl(const std::string& text) {
  SpecSettings s;
  s.sensors = {{"s", true}, {"t", true}};
  s.actions = {{"a", true}};
  s.compile_options["parser"] = "ltl";
  s.spec_first_line = 10;
  std::string line;
  for (char c : text) {
    if (c == '\n') s.spec_lines.push_back(line), line.clear();
    else line += c;
  }
  s.spec_lines.push_back(line);
  const Mission m = parse_mission(s, line_map(), "ltl.spec");
  EXPECT_TRUE(m.ltl);
  return translate(m, m.initial_groups());
}

TEST(PureLtl, SectionsFromOperatorsAndPropositions) {
  Spec spec = ltl("!s & a &\n[](next(s) -> !next(t)) & [](a -> next(a))\n& []<>(s) & []<>(!a | r1) & [](r1 <-> next(r2))");
  auto& f = spec.formulas;
  auto v = [&](const char* name, bool primed = false) {
    return f.var(static_cast<VarId>(spec.find_var(name)), primed);
  };
  ASSERT_EQ(spec.env_init.size(), 1u);
  EXPECT_TRUE(equivalent(spec, spec.env_init[0], f.negate(v("s"))));
  EXPECT_EQ(spec.env_init_origin[0].where.line, 10);
  ASSERT_EQ(spec.env_safety.size(), 1u);
  EXPECT_TRUE(equivalent(spec, spec.env_safety[0], f.implies(v("s", true), f.negate(v("t", true)))));
  EXPECT_EQ(spec.env_safety_origin[0].where.line, 11);
  EXPECT_EQ(spec.env_safety_origin[0].text, "[](next(s) -> !next(t))");
  ASSERT_EQ(spec.env_liveness.size(), 1u);
  EXPECT_TRUE(equivalent(spec, spec.env_liveness[0], v("s")));
  ASSERT_EQ(spec.sys_liveness.size(), 1u);
  EXPECT_TRUE(equivalent(spec, spec.sys_liveness[0], f.disj(f.negate(v("a")), v("r1"))));
  // sys init: region constraint + `a`; sys safety: regions + two formulas.
  EXPECT_TRUE(equivalent(spec, spec.sys_init.back(), v("a")));
  EXPECT_TRUE(equivalent(spec, spec.sys_safety.back(), f.iff(v("r1"), v("r2", true))));
  EXPECT_TRUE(equivalent(spec, spec.sys_safety[spec.sys_safety.size() - 2], f.implies(v("a"), v("a", true))));
}

TEST(PureLtl, RejectsNestedTemporalOperatorsAndUnknownNames) {
  try {
    ltl("[](s -> []<>(a))");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not GR(1)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ltl.spec:10:"), std::string::npos) << e.what();
  }
  try {
    ltl("[]<>(aa)");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown proposition 'aa' (did you mean 'a'?)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ltl("[](next(next(a)))"), Error);
  EXPECT_THROW(ltl("[](a & )"), Error);
  EXPECT_THROW(ltl("(a"), Error);
}

}  // namespace
}  // namespace gr1x
