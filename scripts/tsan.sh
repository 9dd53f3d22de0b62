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
# Gating: the enumerator on one and two threads (std::thread and the
# pipeline's queues).
(cd build-tsan && ctest --output-on-failure -j"$(nproc)" -R 'OneAndTwoThreads')
# Not gating yet: everything that runs the parallel engine: its own tests
# (Engines, Differential, SolveSpec) and the executor's background
# resynthesis, which solves with it. Debian's libtbb is not instrumented, so
# TSan does not see a task's spawn or a parallel_for's join; it reports the
# workers' reads of what the spawning thread wrote (the engine's marks
# array) with the other stack lost. No report so far has its accessing frame
# in executor code. Gating on these needs oneTBB built with
# -fsanitize=thread (docs/testing.md).
engine_users='^Engines\.|^Differential\.|^SolveSpec\.|^ExecutorOpenWorld\.|BackgroundResynthesis|^ExecutorMailbot\.'
(cd build-tsan && ctest -j"$(nproc)" -R "$engine_users") ||
  echo "tsan.sh: tests that run the parallel engine report races under TSan (not gating; see above)"
