#!/usr/bin/env bash
# The threaded tests under ThreadSanitizer (GR1X_TSAN): the enumerator on two
# threads, the parallel engine, the executor's background resynthesis.
# Builds only the two test binaries (and the gr1x binary the CLI test runs)
# in build-tsan. tests/tsan.supp holds the suppressions (TBB internals only).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGR1X_TSAN=ON -DGR1X_NATIVE=OFF \
      -DGR1X_BUILD_BENCH=OFF >/dev/null
cmake --build build-tsan -j"$(nproc)" --target test_solver test_exec gr1x
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
# Test names: the two-thread enumerator, the engines (parallel among them) and
# the differential tests that run them on random specs, the solve pipeline,
# and every executor test that resynthesizes in the background.
threaded='OneAndTwoThreads|^Engines\.|^Differential\.|^SolveSpec\.|^ExecutorOpenWorld\.|BackgroundResynthesis|^ExecutorMailbot\.'
(cd build-tsan && ctest --output-on-failure -j"$(nproc)" -R "$threaded")
