#!/usr/bin/env bash
# The global-vs-local re-solve suite (issue 12): builds gr1x_resolve_bench,
# runs it, fits and plots.
#
#   scripts/bench_resolve.sh           the full suite (tens of minutes)
#   scripts/bench_resolve.sh --quick   under two minutes on 2 cores; the grid steps pass 10^6 states
#   scripts/bench_resolve.sh --family grid --repeat 5   (other arguments go to gr1x_resolve_bench)
#
# Writes out/local_vs_global.csv, out/local_vs_global_fits.txt (growth
# exponents, and the machine load before and after), and
# out/local_vs_global_time.png, out/local_vs_global_ratio.png.
# Environment: BUILD_DIR (default build), OUT_DIR (default out), JOBS (default 2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
out=${OUT_DIR:-$root/out}

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target gr1x_resolve_bench >/dev/null
mkdir -p "$out"
before=$(uptime)
start=$(date +%s.%N)
"$build/gr1x_resolve_bench" --out "$out" "$@"
end=$(date +%s.%N)
after=$(uptime)
{
  echo "suite wall time: $(python3 -c "print(f'{$end - $start:.1f}')") s ($*)"
  echo "load before: $before"
  echo "load after:  $after"
} | tee -a "$out/local_vs_global_fits.txt"

# matplotlib comes from Debian (python3-matplotlib): prefer a python3 that has it.
py=python3
for p in python3 /usr/bin/python3; do
  if "$p" -c 'import matplotlib' 2>/dev/null; then py=$p; break; fi
done
"$py" "$root/scripts/plot_local_vs_global.py" "$out/local_vs_global.csv" "$out"
