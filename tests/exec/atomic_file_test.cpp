// write_file_atomically: a failure leaves no half file and no temporary file.
#include "gr1x/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "gr1x/error.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

class AtomicFile : public testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/gr1x-atomic-XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir_), {}));
  }
  std::string dir_;
};

TEST_F(AtomicFile, WritesTheWholeFile) {
  write_file_atomically(path("out.json"), [](std::ostream& out) { out << "{\"a\": 1}\n"; });
  EXPECT_EQ(test::read_file(path("out.json")), "{\"a\": 1}\n");
  EXPECT_EQ(entries(), 1u);  // no temporary file left
  struct stat info {};
  ASSERT_EQ(::stat(path("out.json").c_str(), &info), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(info.st_mode & 0777, 0666 & ~mask);  // as an ordinary new file, not mkstemp's 0600
}

TEST_F(AtomicFile, AFailingWriterLeavesTheOldFileAndNoTemporary) {
  std::ofstream(path("out.json")) << "old";
  ::chmod(path("out.json").c_str(), 0640);
  EXPECT_THROW(write_file_atomically(path("out.json"),
                                     [](std::ostream& out) {
                                       out << std::string(100000, 'x');  // half written...
                                       throw std::runtime_error("writer failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(test::read_file(path("out.json")), "old");
  EXPECT_EQ(entries(), 1u);
  // Nor is a new file created when there was none.
  EXPECT_THROW(write_file_atomically(path("new.json"), [](std::ostream&) { throw Error(ErrorKind::Input, "no"); }),
               Error);
  EXPECT_FALSE(std::filesystem::exists(path("new.json")));
  EXPECT_EQ(entries(), 1u);
  // A replaced file keeps its mode.
  write_file_atomically(path("out.json"), [](std::ostream& out) { out << "new"; });
  EXPECT_EQ(test::read_file(path("out.json")), "new");
  struct stat info {};
  ASSERT_EQ(::stat(path("out.json").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0640u);
}

TEST_F(AtomicFile, WritesThroughASymbolicLinkAndToDevices) {
  std::ofstream(path("target")) << "old";
  std::filesystem::create_symlink(path("target"), path("link"));
  write_file_atomically(path("link"), [](std::ostream& out) { out << "new"; });
  EXPECT_TRUE(std::filesystem::is_symlink(path("link")));
  EXPECT_EQ(test::read_file(path("target")), "new");
  EXPECT_EQ(entries(), 2u);
  // /dev/null is no regular file: written directly, not replaced.
  write_file_atomically("/dev/null", [](std::ostream& out) { out << "gone"; });
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST_F(AtomicFile, AnUnwritablePlaceIsAnInputErrorNamingThePath) {
  try {
    write_file_atomically(path("no/such/dir/out.json"), [](std::ostream& out) { out << "x"; });
    ADD_FAILURE() << "written";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("cannot write '" + path("no/such/dir/out.json") + "'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gr1x
