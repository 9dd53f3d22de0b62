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
# pipeline's queues) and every executor test that resynthesizes in the
# background.
threaded='OneAndTwoThreads|^ExecutorOpenWorld\.|BackgroundResynthesis|^ExecutorMailbot\.'
(cd build-tsan && ctest --output-on-failure -j"$(nproc)" -R "$threaded")
# Not gating yet: the parallel engine (Engines, Differential, SolveSpec).
# Debian's libtbb is not instrumented, so TSan does not see the join at the
# end of a parallel_for, and reports the next phase's reads of what the
# workers wrote (fixpoint.hpp's marks) with the writer's stack lost. Making
# this gating needs oneTBB built with -fsanitize=thread (docs/testing.md).
engines='^Engines\.|^Differential\.|^SolveSpec\.'
(cd build-tsan && ctest -j"$(nproc)" -R "$engines") || echo "tsan.sh: the parallel engine's tests report races under TSan (not gating; see above)"
