#!/usr/bin/env bash
# Builds gr1x_bench (Release), runs the whole suite with 5 repetitions and
# plots it:  out/bench.json, out/*.png, out/summary.md (Markdown medians).
#
#   bench/run.sh                               everything (several minutes)
#   bench/run.sh --benchmark_filter=end_to_end  extra arguments go to gr1x_bench
#
# Environment: BUILD_DIR (default build-bench), OUT_DIR (default out),
# JOBS (default 2), GR1X_BENCH_LARGE=enc,N,M (the throughput instance).
# The machine is shared: figures are medians, and ratios (speedup) are taken
# side by side within one run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build-bench}
out=${OUT_DIR:-$root/out}

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target gr1x_bench
mkdir -p "$out"
"$build/gr1x_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/bench.json" --benchmark_out_format=json "$@"

# matplotlib comes from Debian (python3-matplotlib): prefer a python3 that has it.
py=python3
for p in python3 /usr/bin/python3; do
  if "$p" -c 'import matplotlib' 2>/dev/null; then py=$p; break; fi
done
"$py" "$root/bench/plot.py" "$out/bench.json" "$out" | tee "$out/summary.md"
