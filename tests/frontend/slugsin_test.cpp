// The slugsin reader and writer: shipped specs, round trips, `$`/`?`
// semantics, and one test per reader error (with its line:column).
#include "gr1x/slugsin.hpp"

#include <gtest/gtest.h>
#include <pthread.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace gr1x {
namespace {

// ---------------------------------------------------------------------------
// Helpers

struct Valuations {
  std::vector<std::uint64_t> current, next;
};

Valuations random_valuations(std::size_t num_vars, std::mt19937_64& rng) {
  const std::size_t words = num_vars / 64 + 1;
  Valuations v{std::vector<std::uint64_t>(words), std::vector<std::uint64_t>(words)};
  for (std::size_t i = 0; i < words; ++i) {
    v.current[i] = rng();
    v.next[i] = rng();
  }
  return v;
}

using Part = std::vector<FormulaId> Spec::*;
const Part kParts[] = {&Spec::env_init,   &Spec::sys_init,     &Spec::env_safety,
                       &Spec::sys_safety, &Spec::env_liveness, &Spec::sys_liveness};

// Same variables in the same order, and every formula of every part agrees
// with its counterpart on `samples` random valuations.
void expect_equivalent(const Spec& a, const Spec& b, int samples = 100) {
  ASSERT_EQ(a.inputs, b.inputs);
  ASSERT_EQ(a.outputs, b.outputs);
  std::mt19937_64 rng(42);
  for (Part part : kParts) {
    ASSERT_EQ((a.*part).size(), (b.*part).size());
    for (std::size_t i = 0; i < (a.*part).size(); ++i) {
      for (int k = 0; k < samples; ++k) {
        const Valuations v = random_valuations(a.num_vars(), rng);
        ASSERT_EQ(evaluate(a.formulas, (a.*part)[i], v.current, v.next),
                  evaluate(b.formulas, (b.*part)[i], v.current, v.next))
            << "formula " << i << ": " << to_prefix(a, (a.*part)[i]);
      }
    }
  }
}

// Truth table over the first `num_vars` variables (current values only).
std::vector<bool> truth_table(const Spec& spec, FormulaId f) {
  std::vector<bool> table;
  const std::size_t n = spec.num_vars();
  for (std::uint64_t bits = 0; bits < (std::uint64_t{1} << n); ++bits) {
    const std::uint64_t cur[1] = {bits}, nxt[1] = {0};
    table.push_back(evaluate(spec.formulas, f, cur, nxt));
  }
  return table;
}

// Parses `text` expecting an Input error at line:column whose message
// contains `needle`.
void expect_error(const std::string& text, int line, int column, const std::string& needle) {
  try {
    parse_slugsin(text, "t.slugsin");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(e.where().file, "t.slugsin");
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, column) << e.what();
    EXPECT_NE(e.message().find(needle), std::string::npos) << "message: " << e.message();
    EXPECT_NE(std::string(e.what()).find("t.slugsin:" + std::to_string(line) + ":" + std::to_string(column) + ": "),
              std::string::npos)
        << e.what();
  }
}

const char* const kTwoVars = "[INPUT]\nx\n[OUTPUT]\ny\n";

// ---------------------------------------------------------------------------
// Shipped specs

struct Shipped {
  const char* name;
  std::size_t inputs, outputs;
};

// Bit counts per file, as listed in docs/semantics.md §7.
const Shipped kShipped[] = {
    {"firefighting", 2, 7},
    {"networks", 3, 16},
    {"optimisticRecoveryTest", 1, 2},
    {"semantics_diference", 1, 1},
    {"simple_safety_example", 2, 1},
    {"unrealizable1", 2, 2},
    {"example_outermost_fixed_point_unrealizability", 6, 6},
    {"unrealizable_waiter", 1, 1},
    {"unrealizable_waiter2", 1, 1},
    {"fastslow_orig", 7, 12},
    {"twoDimensionalCost_simple1", 1, 3},
    {"twoDimensionalCost_simple2", 1, 3},
    {"twoDimensionalCost_simple3", 1, 3},
    {"twoDimensionalCost_simple4", 1, 2},
    {"sysInitRoboticsSemanticsTwoDimensionalCostExample", 2, 2},
    {"maximallyPermissiveTest", 0, 4},
    {"maximallyPermissiveTestPre", 0, 2},
    {"water_reservoir", 2, 8},
    {"error_resilience_exampleA", 8, 6},
    {"section_3_2_errorneous_spec", 2, 2},
    {"single_robot_scenario", 2, 6},
};

TEST(SlugsinShipped, EveryFileParsesWithItsBitCounts) {
  for (const auto& s : kShipped) {
    SCOPED_TRACE(s.name);
    const std::string path = test::data_path(std::string("slugs/") + s.name + ".slugsin");
    const Spec spec = read_slugsin_file(path);
    EXPECT_EQ(spec.num_inputs(), s.inputs);
    EXPECT_EQ(spec.num_outputs(), s.outputs);
    EXPECT_EQ(spec.name, path);
    EXPECT_FALSE(spec.sys_safety.empty() && spec.sys_liveness.empty() && spec.sys_init.empty());
  }
}

TEST(SlugsinShipped, SemanticsDiferenceHasTheExpectedParts) {
  Spec spec = read_slugsin_file(test::data_path("slugs/semantics_diference.slugsin"));
  EXPECT_EQ(spec.inputs, std::vector<std::string>{"person"});
  EXPECT_EQ(spec.outputs, std::vector<std::string>{"bit0"});
  EXPECT_TRUE(spec.env_init.empty());
  EXPECT_TRUE(spec.sys_init.empty());
  EXPECT_TRUE(spec.env_safety.empty());
  ASSERT_EQ(spec.sys_safety.size(), 1u);
  EXPECT_EQ(spec.sys_safety[0], spec.formulas.var(1));
  ASSERT_EQ(spec.env_liveness.size(), 2u);
  EXPECT_EQ(spec.env_liveness[1], spec.formulas.negate(spec.formulas.var(0)));
  EXPECT_TRUE(spec.sys_liveness.empty());
  // Origins point at the source lines.
  ASSERT_EQ(spec.env_liveness_origin.size(), 2u);
  EXPECT_EQ(spec.env_liveness_origin[1].where.line, 12);
  EXPECT_EQ(spec.env_liveness_origin[1].text, "! person");
}

TEST(SlugsinShipped, EveryFileRoundTrips) {
  for (const auto& s : kShipped) {
    SCOPED_TRACE(s.name);
    const Spec spec = read_slugsin_file(test::data_path(std::string("slugs/") + s.name + ".slugsin"));
    const std::string text = to_slugsin(spec);
    const Spec again = parse_slugsin(text, "again.slugsin");
    expect_equivalent(spec, again, 30);
  }
}

// ---------------------------------------------------------------------------
// Round trips of generated specs

// A random formula over the variable occurrences a part may read, built
// bottom-up from a pool so that subformulas are shared (a DAG, not a tree).
FormulaId random_formula(Spec& spec, Part part, std::mt19937_64& rng, int size) {
  auto& s = spec.formulas;
  const bool env_init = part == &Spec::env_init, init = env_init || part == &Spec::sys_init;
  std::vector<FormulaId> pool{s.constant(true)};
  for (VarId v = 0; v < spec.num_vars(); ++v) {
    const bool input = spec.is_input(v);
    if (input || !env_init) pool.push_back(s.var(v));
    if (!init && (input || part != &Spec::env_safety)) pool.push_back(s.var(v, true));
  }
  auto pick = [&] { return pool[rng() % pool.size()]; };
  for (int i = 0; i < size; ++i) {
    switch (rng() % 4) {
      case 0: pool.push_back(s.negate(pick())); break;
      case 1: pool.push_back(s.conj(pick(), pick())); break;
      case 2: pool.push_back(s.disj(pick(), pick())); break;
      default: pool.push_back(s.exclusive_or(pick(), pick())); break;
    }
  }
  return pool.back();
}

TEST(SlugsinRoundTrip, RandomSharedFormulasSurviveWriteThenParse) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 40; ++round) {
    Spec spec;
    spec.name = "random";
    const int inputs = 1 + static_cast<int>(rng() % 4), outputs = 1 + static_cast<int>(rng() % 4);
    for (int i = 0; i < inputs; ++i) spec.add_input("x" + std::to_string(i));
    for (int i = 0; i < outputs; ++i) spec.add_output("y@" + std::to_string(i) + ".0");
    for (Part part : kParts)
      for (int k = static_cast<int>(rng() % 3); k > 0; --k)
        (spec.*part).push_back(random_formula(spec, part, rng, 1 + static_cast<int>(rng() % 40)));
    const std::string text = to_slugsin(spec);
    expect_equivalent(spec, parse_slugsin(text, "random.slugsin"));
  }
}

TEST(SlugsinRoundTrip, SharingIsWrittenWithDollarAndTreesAsToPrefix) {
  Spec spec;
  spec.add_input("a");
  spec.add_output("b");
  auto& s = spec.formulas;
  const FormulaId tree = s.conj(s.var(0), s.disj(s.var(1, true), s.negate(s.var(0))));
  const FormulaId shared_part = s.exclusive_or(s.var(0), s.var(1));
  const FormulaId dag = s.disj(s.conj(shared_part, s.var(1, true)), s.negate(shared_part));
  spec.sys_safety = {tree, dag};
  const std::string text = to_slugsin(spec);
  EXPECT_NE(text.find("\n" + to_prefix(spec, tree) + "\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n$ 2 ^ a b "), std::string::npos) << text;
  EXPECT_NE(text.find("? 0"), std::string::npos) << text;
  expect_equivalent(spec, parse_slugsin(text));
}

TEST(SlugsinRoundTrip, ExponentialTreeStaysLinear) {
  // f_{k+1} = f_k ^ (f_k & a): the tree has 2^k leaves, the DAG 2k nodes.
  Spec spec;
  spec.add_input("a");
  spec.add_output("b");
  auto& s = spec.formulas;
  FormulaId f = s.var(1);
  for (int k = 0; k < 60; ++k) f = s.exclusive_or(f, s.conj(f, k % 2 ? s.var(0) : s.var(1, true)));
  spec.sys_liveness = {f};
  const std::string text = to_slugsin(spec);
  EXPECT_LT(text.size(), 10000u);
  expect_equivalent(spec, parse_slugsin(text));
}

TEST(SlugsinRoundTrip, WriterRefusesNamesThatAreNotTokens) {
  Spec spec;
  spec.add_input("two words");
  EXPECT_THROW(to_slugsin(spec), Error);
  EXPECT_TRUE(is_slugsin_variable_name("level@0.3.107"));
  EXPECT_FALSE(is_slugsin_variable_name("a'"));
  EXPECT_FALSE(is_slugsin_variable_name("&"));
  EXPECT_FALSE(is_slugsin_variable_name("1"));
  EXPECT_FALSE(is_slugsin_variable_name("#x"));
  EXPECT_FALSE(is_slugsin_variable_name(""));
}

// ---------------------------------------------------------------------------
// Format details

TEST(SlugsinFormat, DollarAndQuestionMarkShareSubformulas) {
  // f0 = a & b, f1 = f0 | c, value = f1 ^ f0.
  const Spec spec = parse_slugsin("[INPUT]\na\nb\nc\n[SYS_INIT]\n$ 3 & a b | ? 0 c ^ ? 1 ? 0\n");
  ASSERT_EQ(spec.sys_init.size(), 1u);
  Spec expected = parse_slugsin("[INPUT]\na\nb\nc\n[SYS_INIT]\n^ | & a b c & a b\n");
  EXPECT_EQ(truth_table(spec, spec.sys_init[0]), truth_table(expected, expected.sys_init[0]));
  // Hash-consing: the same formula written both ways is the same node.
  Spec both = parse_slugsin("[INPUT]\na\nb\nc\n[SYS_INIT]\n$ 3 & a b | ? 0 c ^ ? 1 ? 0\n^ | & a b c & a b\n");
  EXPECT_EQ(both.sys_init[0], both.sys_init[1]);
}

TEST(SlugsinFormat, NestedDollarOpensItsOwnScope) {
  // Inside the inner block, `? 0` is b (the inner f0), not a.
  const Spec spec = parse_slugsin("[INPUT]\na\nb\n[SYS_INIT]\n$ 2 a & ? 0 $ 2 b ! ? 0\n");
  const Spec expected = parse_slugsin("[INPUT]\na\nb\n[SYS_INIT]\n& a ! b\n");
  EXPECT_EQ(truth_table(spec, spec.sys_init[0]), truth_table(expected, expected.sys_init[0]));
}

TEST(SlugsinFormat, DollarMayBeAnOperand) {
  const Spec spec = parse_slugsin("[INPUT]\na\nb\n[SYS_INIT]\n| $ 1 & a b $ 2 a ! ? 0\n");
  const Spec expected = parse_slugsin("[INPUT]\na\nb\n[SYS_INIT]\n| & a b ! a\n");
  EXPECT_EQ(truth_table(spec, spec.sys_init[0]), truth_table(expected, expected.sys_init[0]));
}

TEST(SlugsinFormat, CommentsBlankLinesAnyOrderAndRepeatedSections) {
  const std::string text =
      "# a comment line\r\n"
      "[SYS_TRANS]   # the system's safety, before the variables are declared\r\n"
      "| x' y'  # trailing comment\r\n"
      "\r\n"
      "   \t\r\n"
      "[INPUT]\n"
      "x\n"
      "[OUTPUT]\n"
      "y # the only output\n"
      "[SYS_TRANS]\n"
      "  ! y\n"
      "[ENV_LIVENESS]\n"
      "1\n"
      "0\n";
  Spec spec = parse_slugsin(text);
  EXPECT_EQ(spec.inputs, std::vector<std::string>{"x"});
  EXPECT_EQ(spec.outputs, std::vector<std::string>{"y"});
  ASSERT_EQ(spec.sys_safety.size(), 2u);  // the repeated section appended
  auto& s = spec.formulas;  // hash-consed: building a formula again finds its node
  EXPECT_EQ(spec.sys_safety[0], s.disj(s.var(0, true), s.var(1, true)));
  EXPECT_EQ(spec.sys_safety[1], s.negate(s.var(1)));
  EXPECT_EQ(spec.sys_safety_origin[1].where.line, 11);
  EXPECT_EQ(spec.sys_safety_origin[1].where.column, 3);
  EXPECT_EQ(spec.env_liveness, (std::vector<FormulaId>{FormulaStore::kTrue, FormulaStore::kFalse}));
}

TEST(SlugsinFormat, EmptySectionsAreAllowed) {
  const Spec spec = parse_slugsin("[INPUT]\n[OUTPUT]\n[ENV_INIT]\n[SYS_INIT]\n[ENV_TRANS]\n[SYS_TRANS]\n");
  EXPECT_EQ(spec.num_vars(), 0u);
  EXPECT_TRUE(spec.sys_safety.empty());
}

// Runs `body` on a thread with a small stack, so that any recursion whose
// depth follows the input's nesting would overflow it.
void run_with_small_stack(void (*body)()) {
  pthread_attr_t attr;
  ASSERT_EQ(pthread_attr_init(&attr), 0);
  ASSERT_EQ(pthread_attr_setstacksize(&attr, std::size_t{512} << 10), 0);
  pthread_t thread;
  auto trampoline = [](void* f) -> void* {
    reinterpret_cast<void (*)()>(f)();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attr, trampoline, reinterpret_cast<void*>(body)), 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
}

TEST(SlugsinFormat, DeepNestingDoesNotOverflowTheStack) {
  // 512 KiB of stack against 20,000 levels: the reader, evaluate() and the
  // writer are iterative (the reader then refuses formulas deeper than
  // FormulaStore::kMaxDepth, for the walkers that are not).
  run_with_small_stack([] {
    constexpr int kDepth = static_cast<int>(FormulaStore::kMaxDepth) - 1;  // operators, then a leaf
    std::string line;
    for (int i = 0; i < kDepth; ++i) line += i % 2 ? "| y " : "& x ";
    line += "y'";
    const Spec spec = parse_slugsin(std::string(kTwoVars) + "[SYS_TRANS]\n" + line + "\n");
    ASSERT_EQ(spec.sys_safety.size(), 1u);
    EXPECT_EQ(spec.formulas.depth(spec.sys_safety[0]), FormulaStore::kMaxDepth);
    const std::uint64_t cur[1] = {0b11}, nxt[1] = {0};
    EXPECT_TRUE(evaluate(spec.formulas, spec.sys_safety[0], cur, nxt));
    // The writer is iterative too.
    const Spec again = parse_slugsin(to_slugsin(spec));
    EXPECT_TRUE(evaluate(again.formulas, again.sys_safety[0], cur, nxt));

    // 20,000 levels are read, and then refused, on the small stack.
    std::string deep;
    for (int i = 0; i < 20000; ++i) deep += i % 2 ? "| y " : "& x ";
    EXPECT_THROW(parse_slugsin(std::string(kTwoVars) + "[SYS_TRANS]\n" + deep + "y'\n"), Error);

    // 20,000 negations cancel out as they are read: depth 1.
    std::string nots;
    for (int i = 0; i < 20000; ++i) nots += "! ";
    Spec negated = parse_slugsin(std::string(kTwoVars) + "[SYS_INIT]\n" + nots + "x\n");
    EXPECT_EQ(negated.sys_init[0], negated.formulas.var(0));  // an even number of negations
  });
}

// `& & & … x0 x1 … xN` (how writers put long conjunctions) and its mirror
// `& x0 & x1 … xN` are one n-ary node each, built once: building every
// binary step would leave N intermediate nodes in the store (and take time
// quadratic in N to flatten them).
TEST(SlugsinFormat, LongChainsAreOneNodeWithoutIntermediateSteps) {
  constexpr int kVars = 2000;
  std::string decl = "[OUTPUT]\n", left, right, mixed;
  for (int i = 0; i < kVars; ++i) decl += "v" + std::to_string(i) + "\n";
  for (int i = 1; i < kVars; ++i) left += "& ";
  for (int i = 0; i < kVars; ++i) left += "v" + std::to_string(i) + " ";
  for (int i = 0; i + 1 < kVars; ++i) right += "| v" + std::to_string(i) + " ";
  right += "v" + std::to_string(kVars - 1);
  // A disjunction inside a conjunction chain stays its own operand.
  mixed = "& & | v0 v1 v2 ! & v3 v4";
  const Spec spec = parse_slugsin(decl + "[SYS_INIT]\n" + left + "\n" + right + "\n" + mixed + "\n");
  ASSERT_EQ(spec.sys_init.size(), 3u);
  const std::size_t nodes = spec.formulas.size();
  // Variables, two chain nodes and the few nodes of the mixed line; building
  // each binary step would have added some 4,000 more.
  EXPECT_LT(nodes, std::size_t{kVars} + 20);
  // The same formulas built directly, in a copy of the store (hash-consing
  // gives the same ids).
  Spec copy = spec;
  FormulaStore& f = copy.formulas;
  std::vector<FormulaId> vars;
  for (int i = 0; i < kVars; ++i) vars.push_back(f.var(VarId(i)));
  EXPECT_EQ(spec.sys_init[0], f.conj(vars));
  EXPECT_EQ(spec.sys_init[1], f.disj(vars));
  const FormulaId parts[] = {f.disj(vars[0], vars[1]), vars[2], f.negate(f.conj(vars[3], vars[4]))};
  EXPECT_EQ(spec.sys_init[2], f.conj(parts));
  EXPECT_EQ(f.size(), nodes);
}

// One level deeper is refused where the formula starts, before anything
// that recurses on formulas (the enumerator, the verifier) sees it.
TEST(SlugsinErrors, FormulaNestedTooDeep) {
  std::string line = "# deep\n  ";
  for (std::uint32_t i = 0; i < FormulaStore::kMaxDepth; ++i) line += i % 2 ? "| y " : "& x ";
  line += "y'";
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n" + line + "\n", 7, 3,
               "formula nested 2001 levels deep; gr1x accepts at most 2000");
}

TEST(SlugsinFormat, RandomTokenSoupNeverCrashes) {
  // Every outcome is a spec or a gr1x::Error; never a crash or a hang.
  const char* const alphabet[] = {"!", "&", "|", "^", "$", "?", "0", "1", "2", "x", "y'", "x'", "z", "#", "$ 2", "? 0"};
  std::mt19937_64 rng(3);
  int parsed = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string line;
    for (int k = 1 + static_cast<int>(rng() % 12); k > 0; --k)
      line += std::string(alphabet[rng() % std::size(alphabet)]) + " ";
    try {
      parse_slugsin(std::string(kTwoVars) + "[SYS_TRANS]\n" + line + "\n");
      ++parsed;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
      EXPECT_EQ(e.where().line, 6) << e.what();
      EXPECT_GE(e.where().column, 1) << e.what();
    }
  }
  EXPECT_GT(parsed, 0);
}

// ---------------------------------------------------------------------------
// Errors: one test each, with the location and what was expected.

TEST(SlugsinErrors, UnknownSection) {
  expect_error("[INPUT]\nx\n  [SYS_GOALS]\n", 3, 3, "unknown section '[SYS_GOALS]': expected one of [INPUT]");
}

TEST(SlugsinErrors, SectionHeaderWithTrailingText) {
  expect_error("[INPUT] x\n", 1, 9, "unexpected 'x' after the section header");
}

TEST(SlugsinErrors, UndeclaredVariable) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n& x zz'\n", 6, 5, "undeclared variable 'zz'");
}

TEST(SlugsinErrors, DuplicateVariable) {
  expect_error("[INPUT]\nx\n[OUTPUT]\ny\nx\n", 5, 1, "duplicate variable 'x': already declared on line 2");
}

TEST(SlugsinErrors, InvalidVariableName) {
  expect_error("[OUTPUT]\ny'\n", 2, 1, "expected a variable name, found 'y''");
}

TEST(SlugsinErrors, TwoNamesOnOneDeclarationLine) { expect_error("[INPUT]\nx y\n", 2, 3, "one variable per line"); }

TEST(SlugsinErrors, PrimedOutputInEnvTrans) {
  expect_error(std::string(kTwoVars) + "[ENV_TRANS]\n| x' y'\n", 6, 6,
               "ENV_TRANS may not mention the next value of an output, found the next value of output 'y'");
}

TEST(SlugsinErrors, PrimeInEnvInit) {
  expect_error(std::string(kTwoVars) + "[ENV_INIT]\n! x'\n", 6, 3, "ENV_INIT may only mention current inputs");
}

TEST(SlugsinErrors, PrimeInSysInit) {
  expect_error(std::string(kTwoVars) + "[SYS_INIT]\n& x y'\n", 6, 5,
               "SYS_INIT may not mention next values (primed variables), found the next value of output 'y'");
}

TEST(SlugsinErrors, OutputInEnvInit) {
  expect_error(std::string(kTwoVars) + "[ENV_INIT]\n| x y\n", 6, 5,
               "ENV_INIT may only mention current inputs, found output 'y'");
}

TEST(SlugsinErrors, MissingOperand) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n| x & y   # comment\n", 6, 8,
               "expected the second operand of '&' (column 5), found the end of the line");
}

TEST(SlugsinErrors, MissingDollarElement) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n$ 3 & x y y\n", 6, 12, "expected element f2 of '$ 3'");
}

TEST(SlugsinErrors, QuestionMarkOutOfRange) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n$ 2 x & ? 0 ? 1\n", 6, 15,
               "expected the index of a completed shared subformula (0..0) of the '$' block at column 1, found '1'");
}

TEST(SlugsinErrors, QuestionMarkOutsideDollar) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n& x ? 0\n", 6, 5, "'?' outside a '$' block");
}

TEST(SlugsinErrors, QuestionMarkWithoutIndex) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n$ 2 x ?\n", 6, 8,
               "expected the index of a shared subformula after '?', found the end of the line");
}

TEST(SlugsinErrors, BadDollarCount) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n$ 0 x\n", 6, 3, "expected the number of shared subformulas");
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n$ two x y\n", 6, 3, "found 'two'");
  // More elements than tokens left: refused before reading (no huge allocation).
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n$ 999999999 x\n", 6, 3, "at most the 1 tokens left");
}

TEST(SlugsinErrors, TrailingTokens) {
  expect_error(std::string(kTwoVars) + "[SYS_TRANS]\n& x y y\n", 6, 7,
               "unexpected 'y' after the end of the formula: expected the end of the line");
}

TEST(SlugsinErrors, FormulaBeforeAnySection) {
  expect_error("# header\n& x y\n[INPUT]\nx\n", 2, 1, "expected a section header");
}

TEST(SlugsinErrors, EmptyFile) {
  expect_error("", 1, 1, "empty specification: expected a section header");
  expect_error("# only a comment\n\n", 1, 1, "empty specification");
}

TEST(SlugsinErrors, UnreadableFile) {
  try {
    read_slugsin_file("/nonexistent/x.slugsin");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.slugsin"), std::string::npos);
  }
  EXPECT_THROW(read_slugsin_file(test::data_path("slugs")), Error);  // a directory
}

}  // namespace
}  // namespace gr1x
