#include "test_support.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gr1x::test {

std::string data_path(const std::string& relative) { return std::string(GR1X_DATA_DIR) + "/" + relative; }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {
std::string temp_path() {
  char buf[] = "/tmp/gr1x-test-XXXXXX";
  int fd = mkstemp(buf);
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  ::close(fd);
  return buf;
}
}  // namespace

CommandResult run_gr1x(const std::string& args, const std::string& stdin_text) {
  const std::string in = temp_path(), out = temp_path(), err = temp_path();
  { std::ofstream(in, std::ios::binary) << stdin_text; }
  const std::string cmd = std::string("'") + GR1X_BINARY + "' " + args + " <'" + in + "' >'" + out +
                          "' 2>'" + err + "'";
  int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

MeasuredRun run_gr1x_measured(const std::string& args) {
  const std::string out = temp_path(), err = temp_path();
  const std::string cmd = std::string("exec '") + GR1X_BINARY + "' " + args + " </dev/null >'" + out + "' 2>'" + err + "'";
  MeasuredRun run;
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (::wait4(pid, &status, 0, &usage) != pid) throw std::runtime_error("wait4 failed");
  run.result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.peak_rss_bytes = static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // ru_maxrss is in KiB on Linux
  run.result.out = read_file(out);
  run.result.err = read_file(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return run;
}

bool equivalent(const Spec& spec, FormulaId f, FormulaId g) {
  const FormulaId both[2] = {f, g};
  const Support sup = support(spec.formulas, both);
  const std::size_t k = sup.current.size() + sup.next.size();
  EXPECT_LE(k, 20u);
  const std::size_t words = (spec.num_vars() + 63) / 64;
  for (std::uint64_t bits = 0; bits < (std::uint64_t{1} << k); ++bits) {
    std::vector<std::uint64_t> cur(words), nxt(words);
    std::size_t i = 0;
    for (VarId v : sup.current) cur[v / 64] |= ((bits >> i++) & 1u) << (v % 64);
    for (VarId v : sup.next) nxt[v / 64] |= ((bits >> i++) & 1u) << (v % 64);
    if (evaluate(spec.formulas, f, cur, nxt) != evaluate(spec.formulas, g, cur, nxt)) return false;
  }
  return true;
}

}  // namespace gr1x::test
