// Pure LTL (`parser: ltl`) as LTLMoP writes it: one conjunct per line, a
// line of dashes between the assumptions and the guarantees, the `e.` / `s.`
// prefixes, and the macros LTLMoP expands (STAY_THERE, TARGET_IS_STATIONARY,
// FOLLOW_SENSOR_CONSTRAINTS). Translations are compared by evaluation.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "gr1x/structured_english.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

using test::equivalent;

// r1 - r2 - r3 in a line.
RegionMap line_map() {
  return parse_regions("Regions:\nr1\trect\nr2\trect\nr3\trect\nTransitions:\nr1\tr2\nr2\tr3\n", "line.regions");
}

// Sensors s, t; action a; the spec text starts on line 10.
Mission ltl_mission(const std::string& text, const std::vector<DeclaredProp>& sensors = {{"s"}, {"t"}}) {
  SpecSettings settings;
  settings.sensors = sensors;
  settings.actions = {{"a"}};
  settings.compile_options["parser"] = "ltl";
  settings.spec_first_line = 10;
  std::string line;
  for (char c : text) {
    if (c == '\n') settings.spec_lines.push_back(line), line.clear();
    else line += c;
  }
  settings.spec_lines.push_back(line);
  return parse_mission(settings, line_map(), "ltl.spec");
}

std::string error_of(const std::string& text) {
  try {
    const Mission m = ltl_mission(text);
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

class LtlLayout : public ::testing::Test {
 protected:
  void load(const std::string& text) {
    mission_ = ltl_mission(text);
    spec_ = translate(mission_, mission_.initial_groups());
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
  FormulaId all(std::vector<FormulaId> fs) { return spec_.formulas.conj(fs); }
  FormulaId any(std::vector<FormulaId> fs) { return spec_.formulas.disj(fs); }
  // The formulas of one part that came from the spec (region constraints
  // left out: they come from the region file).
  std::vector<FormulaId> from_spec(SpecPart part) {
    std::vector<FormulaId> out;
    for (std::size_t i = 0; i < spec_.part(part).size(); ++i)
      if (spec_.origins(part)[i].where.file == "ltl.spec") out.push_back(spec_.part(part)[i]);
    return out;
  }
  void expect(SpecPart part, const std::vector<FormulaId>& expected) {
    const auto got = from_spec(part);
    ASSERT_EQ(got.size(), expected.size()) << to_string(part);
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_TRUE(equivalent(spec_, got[i], expected[i]))
          << to_string(part) << " " << i << ": got " << to_infix(spec_, got[i]) << ", expected "
          << to_infix(spec_, expected[i]);
  }

  Mission mission_;
  Spec spec_;
};

TEST_F(LtlLayout, AssumptionsAboveTheSeparatorGuaranteesBelow) {
  // As in LTLMoP's examples: prefixes, one conjunct per line, no `&` between.
  load("e.s & [] (next (e.s))\n"
       "! e.t\n"
       "[](! e.t -> ! next (e.t))\n"
       "[]<>(e.t)\n"
       "--\n"
       "s.r1\n"
       "! s.a\n"
       "[](next (e.s) <-> next (s.a))\n"
       "\n"
       "[]<>(s.a -> r1)\n"
       "[]<>(e.s)\n");  // only a sensor, but below the line: the robot's goal
  expect(SpecPart::EnvInit, {v("s"), no(v("t"))});
  expect(SpecPart::EnvSafety, {n("s"), imp(no(v("t")), no(n("t")))});
  expect(SpecPart::EnvLiveness, {v("t")});
  expect(SpecPart::SysInit, {v("r1"), no(v("a"))});
  expect(SpecPart::SysSafety, {iff(n("s"), n("a"))});
  expect(SpecPart::SysLiveness, {imp(v("a"), v("r1")), v("s")});
  // Each conjunct keeps its own line.
  EXPECT_EQ(spec_.origins(SpecPart::EnvSafety)[0].where.line, 10);
  EXPECT_EQ(spec_.origins(SpecPart::EnvSafety)[1].where.line, 12);
  EXPECT_EQ(spec_.origins(SpecPart::SysSafety).back().where.line, 17);
  EXPECT_EQ(spec_.origins(SpecPart::SysSafety).back().text, "[](next (e.s) <-> next (s.a))");
}

TEST_F(LtlLayout, SeparatorVariants) {
  // Only guarantees; a longer line of dashes with a comment; blanks around.
  load("--\n[]<>(r2)\n");
  expect(SpecPart::SysLiveness, {v("r2")});
  load("[](next(s) -> next(t))\n  ------   # guarantees follow\n[](a -> next(a))\n");
  expect(SpecPart::EnvSafety, {imp(n("s"), n("t"))});
  expect(SpecPart::SysSafety, {imp(v("a"), n("a"))});
  // Without a separator the propositions decide, as before, and lines still
  // separate conjuncts.
  load("[]<>(s)\n[](a -> next(a))\n");
  expect(SpecPart::EnvLiveness, {v("s")});
  expect(SpecPart::SysSafety, {imp(v("a"), n("a"))});
  // `->` at the start of a line continues the formula; `&` at the end too.
  load("--\n[](a\n-> next(a)) &\n[]<>(r3)\n");
  expect(SpecPart::SysSafety, {imp(v("a"), n("a"))});
  expect(SpecPart::SysLiveness, {v("r3")});
}

TEST_F(LtlLayout, ResynthesizeIsTheRobotsActionHereToo) {
  load("--\n[](next(s) -> next(s.resynthesize))\n");
  const auto id = spec_.find_var("resynthesize");
  ASSERT_GE(id, 0);
  EXPECT_FALSE(spec_.is_input(static_cast<VarId>(id)));
  expect(SpecPart::SysSafety, {imp(n("s"), n("resynthesize"))});
}

TEST(LtlLayoutErrors, SeparatorAndSides) {
  EXPECT_TRUE(contains(error_of("s\n--\n[]<>(a)\n--\n[]<>(r1)\n"), "ltl.spec:13:1: a second separator line"));
  EXPECT_TRUE(contains(error_of("s &\n--\na\n"), "ltl.spec:11:1: expected a formula before the separator line"));
  EXPECT_TRUE(contains(error_of("[](s) [](t)\n"), "ltl.spec:10:7: unexpected '[]'"));
  EXPECT_TRUE(contains(error_of("a\n--\n"),
                       "ltl.spec:10:1: the environment's initial condition (above the '--' line) names robot "
                       "proposition 'a'"));
  EXPECT_TRUE(contains(error_of("[](s -> next(a))\n--\n"),
                       "ltl.spec:10:1: an assumption (above the '--' line) cannot constrain the robot's next move "
                       "('a')"));
  EXPECT_TRUE(contains(error_of("--\n[]<>(s.bit0)\n"), "ltl.spec:11:6: 'bit0' is one of LTLMoP's region bits"));
}

TEST_F(LtlLayout, StayThere) {
  load("--\n[](next(a) -> STAY_THERE)\n");
  std::vector<FormulaId> same;
  for (const char* r : {"r1", "r2", "r3"}) same.push_back(iff(n(r), v(r)));
  expect(SpecPart::SysSafety, {imp(n("a"), all(same))});
  EXPECT_TRUE(contains(error_of("--\n[]<>(STAY_THERE)\n"), "ltl.spec:11:6: STAY_THERE speaks of the next step"));
  EXPECT_TRUE(contains(error_of("--\nSTAY_THERE\n"), "an initial condition cannot use next()"));
}

TEST_F(LtlLayout, FollowTheTarget) {
  // Three regions: two bits, codes 00 (r1), 01 (r2), 10 (r3).
  load("FOLLOW_SENSOR_CONSTRAINTS\n[](TARGET_IS_STATIONARY | next(s))\n--\n[]<>(e.sbit0 -> r3)\n");
  for (const char* bit : {"sbit0", "sbit1"}) {
    ASSERT_GE(spec_.find_var(bit), 0) << bit;
    EXPECT_TRUE(spec_.is_input(static_cast<VarId>(spec_.find_var(bit)))) << bit;
  }
  const auto code = [&](int k, bool primed) {
    const FormulaId b0 = v("sbit0", primed), b1 = v("sbit1", primed);
    return all({k & 2 ? b0 : no(b0), k & 1 ? b1 : no(b1)});
  };
  expect(SpecPart::EnvInit, {any({code(0, false), code(1, false), code(2, false)})});
  const FormulaId stays = all({iff(n("sbit0"), v("sbit0")), iff(n("sbit1"), v("sbit1"))});
  expect(SpecPart::EnvSafety, {imp(code(0, false), any({code(0, true), code(1, true)})),
                               imp(code(1, false), any({code(0, true), code(1, true), code(2, true)})),
                               imp(code(2, false), any({code(1, true), code(2, true)})),
                               any({stays, n("s")})});
  expect(SpecPart::SysLiveness, {imp(v("sbit0"), v("r3"))});
  // Declared sensors are used as they are.
  const Mission m = ltl_mission("FOLLOW_SENSOR_CONSTRAINTS\n", {{"s"}, {"sbit0"}, {"sbit1"}});
  EXPECT_EQ(m.propositions.size(), 3u + 1u + 3u);  // s, sbit0, sbit1; a; r1..r3
}

TEST(LtlLayoutErrors, FollowTheTarget) {
  EXPECT_TRUE(contains(error_of("--\nFOLLOW_SENSOR_CONSTRAINTS\n"),
                       "ltl.spec:11:1: FOLLOW_SENSOR_CONSTRAINTS constrains the environment"));
  EXPECT_TRUE(contains(error_of("[](s | FOLLOW_SENSOR_CONSTRAINTS)\n"),
                       "ltl.spec:10:8: FOLLOW_SENSOR_CONSTRAINTS stands for whole conjuncts"));
  EXPECT_TRUE(contains(error_of("[]<>(TARGET_IS_STATIONARY)\n"), "speaks of the next step"));
  try {
    SpecSettings settings;
    settings.actions = {{"sbit1", true, 4, 1}};
    settings.compile_options["parser"] = "ltl";
    settings.spec_lines = {"[](TARGET_IS_STATIONARY)"};
    settings.spec_first_line = 10;
    parse_mission(settings, line_map(), "ltl.spec");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "ltl.spec:10:4: 'TARGET_IS_STATIONARY' reads the target's region from sensor "
                                   "'sbit1', but 'sbit1' is an action")) << e.what();
  }
}

TEST(LtlLayoutFiles, LtlmopExampleLoadsAndSolvesThroughTheCli) {
  // A whole .spec in LTLMoP's LTL layout, through gr1x compile.
  const auto dir = std::filesystem::temp_directory_path() / ("gr1x-ltl-layout-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "l.regions") << "Regions:\nr1\trect\nr2\trect\nTransitions:\nr1\tr2\n";
  std::ofstream(dir / "l.spec") << "===== SETTINGS =====\n\nCompileOptions:\nparser: ltl\n\nRegionFile:\nl.regions\n\n"
                                   "Sensors:\ng, 1\n\nActions:\nc, 1\n\n===== SPECIFICATION =====\n\nSpec:\n"
                                   "! e.g\n[](! e.g -> ! next (e.g))\n--\ns.r1\n! s.c\n"
                                   "[](next (e.g) <-> next (s.c))\n[]<>(s.r2)\n[]<>(s.r1)\n";
  const auto r = test::run_gr1x("compile '" + (dir / "l.spec").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "inputs:  g")) << r.out;
  const auto solved = test::run_gr1x("solve '" + (dir / "l.spec").string() + "'");
  EXPECT_EQ(solved.exit_code, 10) << solved.err;  // realizable
  EXPECT_TRUE(contains(solved.out, "realizable")) << solved.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gr1x
