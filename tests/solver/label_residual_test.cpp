// Goals over label-only inputs whose other kids read only values: the
// enumerator's residuals test those kids as literal masks (a literal, or a
// cube or clause of literals, possibly negated) and, once a goal's residual
// with every value kid at its unit is known, answer from it (issue 10's
// 1,000-region mailbot: `office_i | !l_i`, `p | l_1 | … | l_k`). Each case
// here has a verdict that flips when such a kid is read wrong, and is
// checked on the reduced game (which takes those paths) against the full one.
#include <gtest/gtest.h>

#include <string>

#include "gr1x/pipeline.hpp"
#include "gr1x/slugsin.hpp"

namespace gr1x {
namespace {

bool realizable(const std::string& text, bool reduced) {
  const Spec spec = parse_slugsin(text);
  SolveRequest r;
  r.engine = "reference";
  r.threads = 1;
  r.merge_unread_variables = r.reduce_choices = r.reduce_outputs = reduced;
  return solve_spec(spec, r).verdict.realizable;
}

// l is read by the goal alone (label-only); ρs holds r0 and r1 at the
// values `hold` (current, for SYS_INIT) and `hold_next` (the same, primed).
struct Case {
  const char* what;
  const char* hold;
  const char* hold_next;
  const char* goal;
  bool realizable;
};

std::string spec_text(const Case& c) {
  return std::string("[INPUT]\nl\n\n[OUTPUT]\nr0\nr1\n\n[SYS_INIT]\n") + c.hold + "\n\n[SYS_TRANS]\n" +
         c.hold_next + "\n\n[SYS_LIVENESS]\n" + c.goal + "\n";
}

TEST(LabelResiduals, ValueKidsAreTestedAsLiterals) {
  // A goal that comes down to !l: the environment sets l and wins. Had a
  // value kid been read wrong, the search over l would see a constant
  // where !l is (and fix l at 0, where !l holds), or !l where the goal is
  // true: either way the verdict would flip.
  const Case cases[] = {
      {"negated cube, false", "& r0 r1", "& r0' r1'", "| ! & r0 r1 ! l", false},
      {"negated cube, true", "& ! r0 r1", "& ! r0' r1'", "| ! & r0 r1 ! l", true},
      {"negated clause, true", "& ! r0 ! r1", "& ! r0' ! r1'", "| ! | r0 r1 ! l", true},
      {"negated clause, false", "& r0 ! r1", "& r0' ! r1'", "| ! | r0 r1 ! l", false},
      {"cube, true", "& r0 r1", "& r0' r1'", "| & r0 r1 ! l", true},
      {"cube, false", "& r0 ! r1", "& r0' ! r1'", "| & r0 r1 ! l", false},
      {"clause in an and, false", "& ! r0 ! r1", "& ! r0' ! r1'", "| & | r0 r1 r1 ! l", false},
      {"clause in an and, true", "& ! r0 r1", "& ! r0' r1'", "| & | r0 r1 r1 ! l", true},
      {"negated literal, true", "& ! r0 r1", "& ! r0' r1'", "| ! r0 ! l", true},
      {"literal, false", "& ! r0 r1", "& ! r0' r1'", "| r0 ! l", false},
      {"two value kids, one true", "& ! r0 r1", "& ! r0' r1'", "| | r0 r1 ! l", true},
      {"two value kids, none true", "& ! r0 ! r1", "& ! r0' ! r1'", "| | r0 r1 ! l", false},
      // Negative literals in a cube and in a clause, current and next.
      {"cube with a negative literal, false", "& r0 r1", "& r0' r1'", "| & r0 ! r1 ! l", false},
      {"cube with a negative literal, true", "& r0 ! r1", "& r0' ! r1'", "| & r0 ! r1 ! l", true},
      {"negated clause with a negative literal", "& ! r0 ! r1", "& ! r0' ! r1'", "| ! | ! r0 r1 ! l", false},
      {"negated primed clause with a negative literal", "& ! r0 ! r1", "& ! r0' ! r1'", "| ! | ! r0' r1' ! l'",
       false},
      {"primed cube with a negative literal", "& r0 r1", "& r0' r1'", "| & r0' ! r1' ! l'", false},
      // Next values only (l' too): the goal holds on the state entered.
      {"primed cube, true", "& r0 r1", "& r0' r1'", "| & r0' r1' ! l'", true},
      {"primed negated literal, false", "& r0 r1", "& r0' r1'", "| ! r1' ! l'", false},
      // Current and next values: an edge goal (l, current, keys the bundle).
      {"edge goal, true", "& r0 r1", "& r0' r1'", "| & r0' r1 ! l", true},
      // And goals: a value kid at the unit (true) leaves the rest.
      {"and, kid true", "& r0 r1", "& r0' r1'", "& r0 ! l", false},
      {"and, negated cube true", "& ! r0 r1", "& ! r0' r1'", "& ! & r0 r1 ! l", false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string text = spec_text(c);
    EXPECT_EQ(realizable(text, false), c.realizable) << text;
    EXPECT_EQ(realizable(text, true), c.realizable) << text;
  }
}

}  // namespace
}  // namespace gr1x
