// Output files written to a temporary file and renamed into place.
#include "gr1x/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <ostream>

#include "gr1x/error.hpp"

namespace gr1x {

namespace {

[[noreturn]] void cannot(const char* what, const std::string& path, int error) {
  throw Error(ErrorKind::Input, std::string("cannot ") + what + " '" + path + "': " + std::strerror(error));
}

void write_directly(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary);
  if (!out) cannot("write", path, errno);
  write(out);
  out.flush();
  if (!out) cannot("write", path, errno);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  struct stat existing {};
  const bool exists = ::stat(path.c_str(), &existing) == 0;
  if (exists && !S_ISREG(existing.st_mode)) return write_directly(path, write);
  // Through a symbolic link: replace the file it names, not the link.
  std::string target = path;
  if (exists) {
    char resolved[PATH_MAX];
    if (::realpath(path.c_str(), resolved)) target = resolved;
  }
  const std::size_t slash = target.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : target.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? target : target.substr(slash + 1);
  std::string temp = dir + "." + base + ".gr1x-XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) cannot("write", path, errno);
  bool renamed = false;
  struct Cleanup {  // on every way out but success
    const std::string& temp;
    const bool& renamed;
    ~Cleanup() {
      if (!renamed) std::remove(temp.c_str());
    }
  } cleanup{temp, renamed};
  mode_t mode = existing.st_mode & 07777;
  if (!exists) {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  const int chmod_error = ::fchmod(fd, mode) == 0 ? 0 : errno;
  ::close(fd);
  if (chmod_error) cannot("write", path, chmod_error);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) cannot("write", path, errno);
    write(out);
    out.close();
    if (!out) cannot("write", path, errno ? errno : EIO);
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) cannot("write", path, errno);
  renamed = true;
}

}  // namespace gr1x
