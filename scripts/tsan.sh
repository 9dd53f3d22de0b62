#!/usr/bin/env bash
# The threaded tests under ThreadSanitizer (GR1X_TSAN): the enumerator on two
# threads, the parallel engine, the executor's background resynthesis.
# Debian's libtbb is not instrumented, so TSan could not see a task's spawn
# or a parallel_for's join; scripts/tsan-tbb.sh first builds Debian's own
# oneTBB source (the installed version) with -fsanitize=thread, once, into
# build-tsan-tbb, and build-tsan links against it. Builds only the two test
# binaries (and the gr1x binary the CLI test runs). Every test here gates.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/tsan-tbb.sh build-tsan-tbb
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGR1X_TSAN=ON -DGR1X_NATIVE=OFF \
      -DGR1X_BUILD_BENCH=OFF -DTBB_DIR="$PWD/build-tsan-tbb/install/lib/cmake/TBB" >/dev/null
cmake --build build-tsan -j"$(nproc)" --target test_solver test_exec gr1x
# The tests must run the instrumented libtbb, not /lib's.
libs=$(ldd build-tsan/tests/test_solver)
if [[ $libs != *build-tsan-tbb/install/lib/libtbb* ]]; then
  echo "tsan.sh: test_solver does not load the instrumented libtbb:" >&2
  grep tbb <<<"$libs" >&2
  exit 1
fi
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
# The enumerator on one and two threads (std::thread and the pipeline's
# queues) and on several (the predecessor index in parts), everything that runs the parallel engine (its own tests and the
# CLI's), the memory product's parallel reachability sweep (its claims and
# lock) and its lifted sets (not their mutation test, whose plain stores at
# a range's ends race by design), and the executor's background
# resynthesis, which solves with it.
threaded='OneAndTwoThreads|OnSeveralThreads|^Resolve\.ProductIsTheSameOnAnyThreads|^LiftStates\.EqualsTheLiftPairByPair|^Engines\.|^Differential\.|^SolveSpec\.|^ExecutorOpenWorld\.|BackgroundResynthesis|^ExecutorMailbot\.'
(cd build-tsan && ctest --output-on-failure -j"$(nproc)" -R "$threaded")
