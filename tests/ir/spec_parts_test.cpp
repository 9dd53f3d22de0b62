// The IR's names for the six spec parts and the semantics: SpecPart with its
// accessors, and Semantics with its names.
#include <gtest/gtest.h>

#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "gr1x/semantics.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {
namespace {

// The named field that `part` stands for, written out once, by hand.
std::vector<FormulaId>& field(Spec& s, SpecPart part) {
  switch (part) {
    case SpecPart::EnvInit: return s.env_init;
    case SpecPart::SysInit: return s.sys_init;
    case SpecPart::EnvSafety: return s.env_safety;
    case SpecPart::SysSafety: return s.sys_safety;
    case SpecPart::EnvLiveness: return s.env_liveness;
    case SpecPart::SysLiveness: return s.sys_liveness;
  }
  throw std::logic_error("unknown part");
}
std::vector<Origin>& origin_field(Spec& s, SpecPart part) {
  switch (part) {
    case SpecPart::EnvInit: return s.env_init_origin;
    case SpecPart::SysInit: return s.sys_init_origin;
    case SpecPart::EnvSafety: return s.env_safety_origin;
    case SpecPart::SysSafety: return s.sys_safety_origin;
    case SpecPart::EnvLiveness: return s.env_liveness_origin;
    case SpecPart::SysLiveness: return s.sys_liveness_origin;
  }
  throw std::logic_error("unknown part");
}

TEST(SpecPart, ListsTheSixPartsInSlugsinOrder) {
  ASSERT_EQ(std::size(kSpecParts), 6u);
  const char* sections[] = {"[ENV_INIT]", "[SYS_INIT]", "[ENV_TRANS]", "[SYS_TRANS]", "[ENV_LIVENESS]", "[SYS_LIVENESS]"};
  const char* names[] = {"env init", "sys init", "env safety", "sys safety", "env liveness", "sys liveness"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_STREQ(slugsin_section(kSpecParts[i]), sections[i]);
    EXPECT_STREQ(to_string(kSpecParts[i]), names[i]);
  }
}

TEST(SpecPart, ClassifiesEachPart) {
  std::set<std::pair<bool, bool>> kinds;
  for (SpecPart p : kSpecParts) {
    const std::string name = to_string(p);
    EXPECT_EQ(is_liveness(p), name.find("liveness") != std::string::npos) << name;
    EXPECT_EQ(is_environment(p), name.rfind("env", 0) == 0) << name;
    kinds.insert({is_liveness(p), is_environment(p)});
  }
  EXPECT_EQ(kinds.size(), 4u);  // env/sys × liveness/not
}

// part() and origins() are the named fields themselves, each part its own.
TEST(SpecPart, AccessorsAreTheNamedFields) {
  Spec s;
  const VarId x = s.add_input("x");
  for (std::size_t i = 0; i < 6; ++i) {
    const SpecPart p = kSpecParts[i];
    EXPECT_EQ(&s.part(p), &field(s, p)) << to_string(p);
    EXPECT_EQ(&std::as_const(s).part(p), &field(s, p)) << to_string(p);
    EXPECT_EQ(&s.origins(p), &origin_field(s, p)) << to_string(p);
    EXPECT_EQ(&std::as_const(s).origins(p), &origin_field(s, p)) << to_string(p);
    // Filling part i through the accessor leaves i + 1 entries there, and
    // one in every other part filled so far.
    for (std::size_t k = 0; k <= i; ++k) s.part(p).push_back(s.formulas.var(x));
    s.origins(p).push_back({SourceLocation{}, to_string(p)});
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(field(s, kSpecParts[i]).size(), i + 1) << to_string(kSpecParts[i]);
    ASSERT_EQ(origin_field(s, kSpecParts[i]).size(), 1u);
    EXPECT_EQ(origin_field(s, kSpecParts[i])[0].text, to_string(kSpecParts[i]));
  }
}

TEST(Semantics, NamesRoundTrip) {
  for (Semantics s : {Semantics::Standard, Semantics::Robotics}) {
    const auto back = semantics_from_name(to_string(s));
    ASSERT_TRUE(back.has_value()) << to_string(s);
    EXPECT_EQ(*back, s);
  }
  EXPECT_STREQ(to_string(Semantics::Standard), "standard");
  EXPECT_STREQ(to_string(Semantics::Robotics), "robotics");
  for (const char* other : {"", "Standard", "ROBOTICS", "robotic", "standard ", "all"})
    EXPECT_FALSE(semantics_from_name(other).has_value()) << '"' << other << '"';
}

}  // namespace
}  // namespace gr1x
