// `gr1x compile` command line: the shared option parser and compile's own
// value checks (the translation itself is tested under tests/frontend/).
#include <gtest/gtest.h>

#include <cctype>
#include <ostream>
#include <string>

#include "test_support.hpp"

namespace gr1x {
namespace {

using test::run_gr1x;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

struct CompileUsage {
  const char* args;
  const char* message;
};

// ctest shows the parameter: the arguments, readable.
void PrintTo(const CompileUsage& u, std::ostream* os) {
  std::string label;
  for (const char* c = u.args; *c; ++c) label += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  *os << (label.empty() ? "no_arguments" : label);
}

class CompileUsageErrors : public testing::TestWithParam<CompileUsage> {};

TEST_P(CompileUsageErrors, ExitTwoWithTheMessage) {
  const auto r = run_gr1x(std::string("compile ") + GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, GetParam().message)) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CompileUsageErrors,
    testing::Values(
        CompileUsage{"", "compile needs a .spec file (see gr1x compile --help)"},
        CompileUsage{"a.spec b.spec", "compile takes one spec file (got 'a.spec' and 'b.spec')"},
        CompileUsage{"a.spec --frobnicate",
                     "unknown option '--frobnicate'; known options: --group, --correspond, -o, --output, "
                     "--region-encoding (see 'gr1x compile --help')"},
        CompileUsage{"a.spec --group", "option --group needs a value (see 'gr1x compile --help')"},
        CompileUsage{"a.spec -o", "option -o needs a value"},
        CompileUsage{"a.spec --group Letters", "--group expects G=a,b (got 'Letters')"},
        CompileUsage{"a.spec --group==x", "--group expects G=a,b (got '=x')"},
        CompileUsage{"a.spec --correspond G:a", "--correspond expects G:a=x (got 'G:a')"},
        CompileUsage{"a.spec --region-encoding gray", "--region-encoding expects onehot or bits (got 'gray')"},
        CompileUsage{"a.spec --region-encoding=", "option --region-encoding needs a non-empty value"}));

TEST(CompileCli, OptionsTakeEitherFormAndTheLastGroupWins) {
  const std::string spec = "'" + test::data_path("ltlmop/mailbot/mailbot.spec") + "'";
  const auto r = run_gr1x("compile " + spec + " --group=Letters=l9 --group Letters=l1 --group Offices=r1 --region-encoding=onehot");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "group Letters = {l1}\n")) << r.out;
  // Options may come before the file, and `--` ends them.
  EXPECT_EQ(run_gr1x("compile --group Letters=l1 --group=Offices=r1 -- " + spec).exit_code, 0);
}

}  // namespace
}  // namespace gr1x
