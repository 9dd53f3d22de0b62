// Engines built as plugins: shared objects that the registry loads with
// dlopen the first time their engine is asked for (engine_plugin.cpp).
//
// Why: the `graphblas` engine links SuiteSparse:GraphBLAS (179 MB, with
// libgomp), whose relocation alone took 4 of the 5.4 ms that every gr1x
// process spent starting up when it was linked into gr1x_solver; a process
// that never solves with it should not pay for it.
//
// A plugin is linked against nothing of gr1x: its references to gr1x
// (Error, resolve_threads, fixpoint::...) bind at dlopen to the copies in the
// executable, which exports gr1x's symbols for that (solver/plugin_exports.list).
// It exports two C functions:
//   const char* gr1x_engine_plugin_abi(void)     must equal engine_plugin_abi()
//   gr1x::Engine* gr1x_engine_plugin_make(void)  a new engine, owned by the caller
// The ABI string holds the sizes of the types that cross the boundary, so
// that a plugin left over from another build is refused, not run.
#pragma once

#include <memory>
#include <string>

#include "gr1x/solver.hpp"

namespace gr1x {

// Version 1; the sizes change with the layouts that the engine reads.
// static, not inline: each side must compute its own string (an inline
// function's calls from the plugin would bind to the executable's exported copy).
[[maybe_unused]] static const char* engine_plugin_abi() {
  static const std::string abi = "gr1x engine plugin ABI 1; GameGraph " + std::to_string(sizeof(GameGraph)) +
                                 ", SolveOptions " + std::to_string(sizeof(SolveOptions)) + ", Solution " +
                                 std::to_string(sizeof(Solution)) + ", Goal " + std::to_string(sizeof(Goal));
  return abi.c_str();
}

// The engine of the plugin file `file_name` (e.g. "gr1x_engine_graphblas.so"),
// loading it on first use (once per process; it stays loaded). Searched in
// $GR1X_PLUGIN_DIR alone when that is set, otherwise in the directory of the
// executable (or of the library holding gr1x_solver), in the install layout's
// plugin directory relative to it, and in the build tree's output directory.
// Throws gr1x::Error (Resource) naming the file and the directories tried
// when it is not found, or naming the file and the loader's message when it
// cannot be loaded (not a shared object, missing symbols, other ABI).
std::unique_ptr<Engine> make_plugin_engine(const char* file_name);

}  // namespace gr1x
