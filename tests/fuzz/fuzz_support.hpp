// What every fuzz harness shares (tests/fuzz/README.md).
//
// A harness feeds one input to a reader and, where it is cheap, to what comes
// after it (building the game under a small budget, verifying a strategy).
// The only acceptable failures are gr1x::Error of kind Input, Usage or
// Resource; an Input error must name the file the harness gave. Anything
// else — an Internal error, another exception, bad_alloc (the readers must
// refuse past the budget before allocating) — is a bug: the harness aborts,
// so that libFuzzer keeps the input and the replay test fails.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <string_view>

#include "gr1x/error.hpp"
#include "gr1x/pipeline.hpp"
#include "gr1x/spec.hpp"

namespace gr1x::fuzz {

// Small enough that every accepted input is solved in milliseconds.
inline constexpr std::size_t kBudget = std::size_t{4} << 20;  // 4 MiB

[[noreturn]] inline void bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

// Runs `body`; an Input error must mention `file_tag` (every file name the
// harness hands out contains it).
template <class Body>
void expect_clean(std::string_view file_tag, Body&& body) {
  try {
    body();
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Internal) bug("internal error", e.what());
    if (e.kind() == ErrorKind::Input && std::string_view(e.what()).find(file_tag) == std::string_view::npos)
      bug("input error that names no file", e.what());
  } catch (const std::bad_alloc&) {
    bug("bad_alloc escaped", "an allocation past the budget");
  } catch (const std::exception& e) {
    bug("library exception escaped", e.what());
  }
}

// Builds and solves `spec` on one thread under kBudget.
inline void solve_small(const Spec& spec, Semantics semantics) {
  SolveRequest request;
  request.semantics = semantics;
  request.threads = 1;
  request.max_memory = kBudget;
  (void)solve_spec(spec, request);
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The spec the strategy and interactive harnesses run against: one input,
// two outputs, an assumption and two guarantees; realizable.
inline constexpr const char* kSmallSpec =
    "[INPUT]\nreq\n[OUTPUT]\ngrant\nbusy\n"
    "[ENV_INIT]\n! req\n[SYS_INIT]\n! grant\n"
    "[ENV_TRANS]\n| ! & req ! grant req'\n"
    "[SYS_TRANS]\n| ! grant' req'\n"
    "[ENV_LIVENESS]\n! req\n"
    "[SYS_LIVENESS]\n| ! req grant\nbusy\n";

}  // namespace gr1x::fuzz
