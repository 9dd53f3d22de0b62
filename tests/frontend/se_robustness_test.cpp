// Bad input never crashes the front end: random word salads over the
// language's vocabulary either translate or raise gr1x::Error (Input) with a
// location. (Run under ASan+UBSan in CI.)
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>

#include "gr1x/structured_english.hpp"

namespace gr1x {
namespace {

RegionMap map() {
  return parse_regions("Regions:\nr1\trect\nr2\trect\nTransitions:\nr1\tr2\n", "m.regions");
}

const std::vector<std::string> kWords = {
    "if", "then", "you", "are", "were", "not", "sensing", "activating", "in", "sensed", "activated", "did",
    "activate", "sense", "and", "or", "(", ")", ",", "visit", "go", "to", "do", "always", "infinitely",
    "often", "stay", "there", "unless", "iff", "if and only if", "is set on", "and reset on", "is toggled on",
    "after each time", "at least once", "group", "G", "H", "is", "empty", "correspond", "any", "all", "each",
    "the corresponding", "start of", "end of", "add to group", "remove from group", "resynthesize",
    "env starts with", "robot starts in", "robot starts with", "true", "false", "s", "t", "a", "b", "m",
    "r1", "r2", "Gs", "between", "x", ".", "#"};

TEST(SeRobustness, RandomSentencesTranslateOrFailCleanly) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> word(0, kWords.size() - 1), length(1, 8);
  int translated = 0;
  for (int round = 0; round < 400; ++round) {
    std::string text = "Group G is s, t\nGroup H is a, b\nG correspond to H\n";
    for (int line = 0; line < 1; ++line) {
      const std::size_t n = length(rng);
      for (std::size_t i = 0; i < n; ++i) text += (i ? " " : "") + kWords[word(rng)];
      text += "\n";
    }
    try {
      const Mission m = mission_from_text(text, {"s", "t"}, {"a", "b"}, {"m"}, map(), "fuzz.spec");
      const Spec spec = translate(m, m.initial_groups());
      EXPECT_EQ(spec.sys_safety.size(), spec.sys_safety_origin.size());
      ++translated;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << text;
      EXPECT_EQ(e.where().file, "fuzz.spec") << e.what();
      EXPECT_GT(e.where().line, 0) << e.what() << "\n" << text;
    }
  }
  EXPECT_GT(translated, 0);  // the vocabulary does produce valid missions
}

TEST(SeRobustness, RandomLtlTranslatesOrFailsCleanly) {
  const std::vector<std::string> tokens = {"[]", "<>", "[]<>", "!", "&", "|", "->", "<->", "(", ")", "next(",
                                           "s", "a", "r1", "true", "x", "#"};
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, tokens.size() - 1), length(1, 10);
  for (int round = 0; round < 800; ++round) {
    SpecSettings s;
    s.sensors = {{"s", true}};
    s.actions = {{"a", true}};
    s.compile_options["parser"] = "ltl";
    s.spec_first_line = 1;
    std::string line;
    const std::size_t n = length(rng);
    for (std::size_t i = 0; i < n; ++i) line += tokens[pick(rng)] + " ";
    s.spec_lines = {line};
    try {
      Mission m = parse_mission(s, map(), "fuzz.spec");
      translate(m, m.initial_groups());
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << line;
    }
  }
}

// Deep nesting is refused with a location, not a stack overflow; long
// `and`/`or`/`&`/`|` chains are n-ary and go through whole.
void expect_too_deep(const std::function<void()>& f, const char* what) {
  try {
    f();
    ADD_FAILURE() << what << ": no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << what;
    EXPECT_NE(std::string(e.what()).find("nested more than 200 levels deep"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, 4) << what;
    EXPECT_LT(std::string(e.what()).size(), 300u) << "the message quotes the whole sentence";
  }
}

TEST(SeRobustness, DeepNestingIsRefusedAndLongChainsPass) {
  auto se = [](const std::string& condition) {
    const std::string text = "Group G is s, t\nGroup H is a, b\nG correspond to H\nIf you are sensing " + condition +
                             " then do a\n";
    const Mission m = mission_from_text(text, {"s", "t"}, {"a", "b"}, {"m"}, map(), "deep.spec");
    return translate(m, m.initial_groups());
  };
  auto ltl = [](const std::string& formula) {
    SpecSettings s;
    s.sensors = {{"s", true}};
    s.actions = {{"a", true}};
    s.compile_options["parser"] = "ltl";
    s.spec_first_line = 4;
    s.spec_lines = {formula};
    Mission m = parse_mission(s, map(), "deep.spec");
    return translate(m, m.initial_groups());
  };
  auto repeat = [](const std::string& x, int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += x;
    return out;
  };
  constexpr int kDeep = 20000;
  expect_too_deep([&] { se(repeat("(", kDeep) + "s" + repeat(")", kDeep)); }, "SE parentheses");
  expect_too_deep([&] { se(repeat("not ", kDeep) + "s"); }, "SE not");
  expect_too_deep([&] { ltl("[](" + repeat("(", kDeep) + "s" + repeat(")", kDeep) + ")"); }, "LTL parentheses");
  expect_too_deep([&] { ltl("[](" + repeat("!", kDeep) + "s)"); }, "LTL !");
  expect_too_deep([&] { ltl("[](" + repeat("s -> ", kDeep) + "s)"); }, "LTL ->");
  expect_too_deep([&] { ltl("[](" + repeat("s <-> ", kDeep) + "s)"); }, "LTL <->");
  // Within the limit, and long chains.
  EXPECT_NO_THROW(se(repeat("(", 150) + "s" + repeat(")", 150)));
  EXPECT_NO_THROW(ltl("[](" + repeat("(", 150) + "s" + repeat(")", 150) + ")"));
  EXPECT_NO_THROW(se("s" + repeat(" and s", kDeep)));
  EXPECT_NO_THROW(ltl("[]<>(s" + repeat(" | a", kDeep) + ")"));
  EXPECT_NO_THROW(ltl("[](s" + repeat(" & s", kDeep) + ")"));
}

TEST(SeRobustness, GarbageFilesFailCleanly) {
  std::mt19937 rng(99);
  const std::string alphabet = "Regions:Transitions:Obstacles:\t\n[]{}\",:name#= abc,1SETTINGSSpec=====\n";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  for (int round = 0; round < 500; ++round) {
    std::string text;
    for (int i = 0; i < 200; ++i) text += alphabet[pick(rng)];
    try {
      parse_regions(text, "g.regions");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
    }
    try {
      parse_spec_settings(text, "g.spec");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
    }
  }
}

}  // namespace
}  // namespace gr1x
