// The graphblas engine is a plugin (solver/src/engine_plugin.hpp): gr1x
// does not map GraphBLAS unless asked for that engine, finds the plugin next
// to itself, and reports a missing or broken plugin as a resource error
// (exit 3) naming the file, not a crash.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.hpp"

namespace gr1x {
namespace {

using test::run_gr1x;

constexpr int kRealizable = 10, kResource = 3;
constexpr const char* kPlugin = "gr1x_engine_graphblas.so";

std::string spec() { return "'" + test::data_path("slugs/simple_safety_example.slugsin") + "'"; }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// GR1X_PLUGIN_DIR set to a fresh directory for one test (the gr1x children
// that run_gr1x starts inherit it), removed with the directory at the end.
class PluginDir {
 public:
  PluginDir() {
    char name[] = "/tmp/gr1x-plugin-XXXXXX";
    EXPECT_NE(mkdtemp(name), nullptr);
    dir_ = name;
    setenv("GR1X_PLUGIN_DIR", dir_.c_str(), 1);
  }
  ~PluginDir() {
    unsetenv("GR1X_PLUGIN_DIR");
    std::filesystem::remove_all(dir_);
  }
  PluginDir(const PluginDir&) = delete;
  PluginDir& operator=(const PluginDir&) = delete;
  std::string file() const { return dir_ + "/" + kPlugin; }

 private:
  std::string dir_;
};

TEST(EnginePlugin, TheBinaryDoesNotLinkGraphBlas) {
  // What ldd prints: the libraries the loader maps at start-up (the
  // variable is set for gr1x alone, not for the shell that starts it).
  FILE* pipe = popen((std::string("LD_TRACE_LOADED_OBJECTS=1 '") + GR1X_BINARY + "'").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string libs;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) libs.append(buf, n);
  EXPECT_EQ(pclose(pipe), 0);
  EXPECT_TRUE(contains(libs, "libc.so")) << libs;
  EXPECT_TRUE(contains(libs, "libtbb")) << libs;
  EXPECT_FALSE(contains(libs, "graphblas")) << libs;
  EXPECT_FALSE(contains(libs, "libgomp")) << libs;
}

TEST(EnginePlugin, SolvesWithThePluginNextToTheBinary) {
  const auto r = run_gr1x("solve " + spec() + " --engine graphblas --stats");
  EXPECT_EQ(r.exit_code, kRealizable) << r.err;
  EXPECT_TRUE(contains(r.out, "engine: graphblas")) << r.out;
}

TEST(EnginePlugin, MissingPluginIsAResourceErrorNamingTheFile) {
  PluginDir dir;
  const auto r = run_gr1x("solve " + spec() + " --engine graphblas");
  EXPECT_EQ(r.exit_code, kResource) << r.err;
  EXPECT_TRUE(contains(r.err, kPlugin)) << r.err;
  EXPECT_TRUE(contains(r.err, "GR1X_PLUGIN_DIR")) << r.err;
  // The other engines do not need it.
  EXPECT_EQ(run_gr1x("solve " + spec()).exit_code, kRealizable);
  EXPECT_EQ(run_gr1x("solve " + spec() + " --engine sequential").exit_code, kRealizable);
}

TEST(EnginePlugin, AFileThatIsNotASharedObjectIsAResourceError) {
  PluginDir dir;
  std::ofstream(dir.file()) << "not an ELF file\n";
  const auto r = run_gr1x("solve " + spec() + " --engine graphblas");
  EXPECT_EQ(r.exit_code, kResource) << r.err;
  EXPECT_TRUE(contains(r.err, "cannot load the engine plugin " + dir.file())) << r.err;
}

TEST(EnginePlugin, ASharedObjectWithoutTheEntryPointsIsAResourceError) {
  PluginDir dir;
  // Any shared object that is not a gr1x plugin: the C library's libm.
  std::string libm;
  for (const char* p : {"/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib/x86_64-linux-gnu/libm.so.6", "/lib64/libm.so.6"})
    if (access(p, R_OK) == 0) libm = p;
  if (libm.empty()) GTEST_SKIP() << "no libm.so.6 found to stand in for a foreign shared object";
  ASSERT_EQ(symlink(libm.c_str(), dir.file().c_str()), 0);
  const auto r = run_gr1x("solve " + spec() + " --engine graphblas");
  EXPECT_EQ(r.exit_code, kResource) << r.err;
  EXPECT_TRUE(contains(r.err, "is not a gr1x engine plugin")) << r.err;
}

}  // namespace
}  // namespace gr1x
