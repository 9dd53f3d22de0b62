#!/usr/bin/env bash
# The executor's resynthesis after a new letter (issue 12: <= 1 ms for every
# k <= 64), BM_ExecutorResynthesis of build/gr1x_bench, k = 1..64: per k the
# median over ROUNDS rounds of each round's median of 7 fresh executors, with
# the phases (translate, enumerate, solve, ranks).
#
#   bash scripts/bench_resynthesis.sh [ROUNDS]                 # default 9
#   BEFORE=/path/to/old/gr1x_bench bash scripts/bench_resynthesis.sh
#       # the old binary and this one alternated round by round, side by side
#
# The figures depend on the machine's load: it is printed before and after.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-9}
now=${GR1X_BENCH:-build/gr1x_bench}
before=${BEFORE:-}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$rounds"); do
  for which in before now; do
    bin=$now
    if [ "$which" = before ]; then
      [ -n "$before" ] || continue
      bin=$before
    fi
    "$bin" --benchmark_filter=BM_ExecutorResynthesis --benchmark_format=csv 2>/dev/null |
      grep '^"BM_ExecutorResynthesis' | sed "s/^/$which,/" >> "$out"
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$out" <<'EOF'
import csv, statistics, sys, collections
rows = collections.defaultdict(list)
header = None
for r in csv.reader(open(sys.argv[1])):
    which, name = r[0], r[1]
    k = int(name.split('/')[1])
    # name,iterations,real_time,cpu_time,time_unit,bytes/s,items/s,label,error,message, then the counters
    enumerate_ms, median_ms, ranks_ms, solve_ms, states, translate_ms = map(float, r[11:17])
    rows[(which, k)].append((median_ms, translate_ms, enumerate_ms, solve_ms, ranks_ms))
ks = sorted({k for _, k in rows})
both = any(w == 'before' for w, _ in rows)
print("k   now ms (translate enumerate solve ranks)" + ("   before ms   now/before" if both else ""))
for k in ks:
    now = [statistics.median(x[i] for x in rows[('now', k)]) for i in range(5)]
    line = f"{k:<3} {now[0]:6.3f} ({now[1]:.3f} {now[2]:.3f} {now[3]:.3f} {now[4]:.3f})"
    if both:
        b = statistics.median(x[0] for x in rows[('before', k)])
        line += f"   {b:6.3f}      {now[0] / b:.2f}"
    print(line)
EOF
