// Loading engine plugins (engine_plugin.hpp) and the registry's factory of
// the `graphblas` engine, which is one.
#include "engine_plugin.hpp"

#include <dlfcn.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "engines.hpp"

// Where CMake puts the plugins in the build tree, and where the install
// layout puts them relative to the executable (solver/CMakeLists.txt).
#ifndef GR1X_PLUGIN_BUILD_DIR
#define GR1X_PLUGIN_BUILD_DIR ""
#endif
#ifndef GR1X_PLUGIN_INSTALL_RELDIR
#define GR1X_PLUGIN_INSTALL_RELDIR "../lib/gr1x"
#endif

namespace gr1x {
namespace {

using MakeFn = Engine* (*)();
using AbiFn = const char* (*)();

std::string parent_dir(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash == 0 ? 1 : slash);
}

// The directory of the object that holds this code: the executable when
// gr1x_solver is linked statically (its link map has no name: ask
// /proc/self/exe), the shared library otherwise.
std::string own_dir() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&own_dir), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) && map &&
      map->l_name && map->l_name[0] == '/')
    return parent_dir(map->l_name);
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  return parent_dir(std::string(buf.data(), static_cast<std::size_t>(n)));
}

std::vector<std::string> search_dirs() {
  if (const char* dir = std::getenv("GR1X_PLUGIN_DIR"); dir && *dir) return {dir};
  std::vector<std::string> dirs;
  if (const std::string own = own_dir(); !own.empty()) {
    dirs.push_back(own);
    dirs.push_back(own + "/" GR1X_PLUGIN_INSTALL_RELDIR);
  }
  if (*GR1X_PLUGIN_BUILD_DIR && std::find(dirs.begin(), dirs.end(), GR1X_PLUGIN_BUILD_DIR) == dirs.end())
    dirs.emplace_back(GR1X_PLUGIN_BUILD_DIR);
  return dirs;
}

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

[[noreturn]] void fail(const std::string& what) { throw Error(ErrorKind::Resource, what); }

MakeFn load(const std::string& path) {
  // RTLD_NOW: a symbol the executable does not export fails here, with the
  // loader's message, not later in the middle of a solve.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    fail("cannot load the engine plugin " + path + ": " + (why ? why : "unknown dlopen error"));
  }
  auto abi = reinterpret_cast<AbiFn>(::dlsym(handle, "gr1x_engine_plugin_abi"));
  auto make = reinterpret_cast<MakeFn>(::dlsym(handle, "gr1x_engine_plugin_make"));
  if (!abi || !make) {
    ::dlclose(handle);
    fail("the engine plugin " + path + " is not a gr1x engine plugin (no gr1x_engine_plugin_abi/make)");
  }
  if (const std::string theirs = abi(), ours = engine_plugin_abi(); theirs != ours) {
    ::dlclose(handle);
    fail("the engine plugin " + path + " was built for another gr1x (" + theirs + "; this gr1x: " + ours + ")");
  }
  return make;  // never dlclose'd: its engines and its atexit handlers live to the end
}

}  // namespace

std::unique_ptr<Engine> make_plugin_engine(const char* file_name) {
  static std::mutex mutex;
  static std::map<std::string, MakeFn> loaded;
  MakeFn make = nullptr;
  {
    const std::lock_guard lock(mutex);
    if (auto it = loaded.find(file_name); it != loaded.end()) {
      make = it->second;
    } else {
      const std::vector<std::string> dirs = search_dirs();
      std::string tried;
      for (const std::string& dir : dirs) {
        const std::string path = dir + "/" + file_name;
        if (is_file(path)) {
          make = load(path);
          break;
        }
        tried += (tried.empty() ? "" : ", ") + dir;
      }
      if (!make)
        fail(std::string("the engine plugin ") + file_name + " is not installed (looked in " +
             (tried.empty() ? std::string("no directory") : tried) +
             "); build it, or set GR1X_PLUGIN_DIR to the directory that holds it");
      loaded.emplace(file_name, make);
    }
  }
  Engine* engine = make();
  if (!engine) fail(std::string("the engine plugin ") + file_name + " made no engine");
  return std::unique_ptr<Engine>(engine);
}

namespace engine_factories {
std::unique_ptr<Engine> make_graphblas() { return make_plugin_engine("gr1x_engine_graphblas.so"); }
}  // namespace engine_factories

}  // namespace gr1x
