#!/usr/bin/env bash
# Runs every libFuzzer harness of tests/fuzz for SECONDS each (default 60),
# one at a time under `nice -n 19`, on a copy of its seed corpus. Builds
# build-fuzz (clang-14 with libFuzzer, ASan + UBSan) first. A crash, leak,
# timeout or out-of-memory input is written to build-fuzz/findings/<harness>/;
# copy it into tests/fuzz/<harness>/ as a regression file once it is fixed.
# Prints one line per harness: executions, exec/s, coverage, features, findings.
#
#   scripts/fuzz.sh [SECONDS] [HARNESS...]
# Needs: clang-14 and libclang-rt-14-dev (libFuzzer's runtime).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
all=(slugsin structured_english ltl regions strategy_gr1x_json strategy_slugs_json strategy_aut interactive events)
harnesses=("${@:-${all[@]}}")
[ $# -gt 0 ] || harnesses=("${all[@]}")
command -v clang++-14 >/dev/null || { echo "fuzz.sh: needs clang++-14 (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DGR1X_FUZZ=ON \
      -DGR1X_NATIVE=OFF -DGR1X_BUILD_TESTS=OFF -DGR1X_BUILD_BENCH=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
nice -n 19 cmake --build build-fuzz -j2 --target "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for h in "${harnesses[@]}"; do
  work=build-fuzz/corpus/$h findings=build-fuzz/findings/$h
  mkdir -p "$work" "$findings"
  cp -n tests/fuzz/"$h"/* "$work"/ 2>/dev/null || true
  log=build-fuzz/fuzz-$h.log
  # -timeout: an input slower than 60 s is a finding (a hang; generous, as a
  # nice 19 fuzzer on a busy machine gets little CPU); -rss_limit_mb
  # bounds the process, well above the harness's 4 MiB solve budget.
  nice -n 19 build-fuzz/fuzz/fuzz_"$h" "$work" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings"/ >"$log" 2>&1 || true
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  found=$(find "$findings" -type f | wc -l)
  printf '%-22s execs %10s  exec/s %6s  cov %6s  ft %6s  findings %s\n' "$h" "$execs" "$rate" "$cov" "$ft" "$found"
done
