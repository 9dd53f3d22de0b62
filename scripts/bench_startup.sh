#!/usr/bin/env bash
# Process wall time of gr1x, start-up included (issues 10 and 14): median and
# min of RUNS posix_spawn runs (build/gr1x_spawn_time) of `gr1x --help`, a
# trivial spec, the mailbot on 12 regions for K = 1, 8, 16, 32, 64 letters,
# and K = 64 on 1000 regions; and the median CPU time (user + system) of the
# child, which the machine's load inflates far less than the wall time.
#
#   bash scripts/bench_startup.sh [BUILD_DIR] [RUNS]    # defaults: build 30
#   GR1X=/path/to/other/gr1x bash scripts/bench_startup.sh   # time another binary
#   BEFORE=/path/to/old/gr1x bash scripts/bench_startup.sh   # old and new, row by row
#
# Targets: mailbot K <= 64 on 12 regions <= 5 ms; K = 64 on 1000 regions <= 50 ms.
# The figures depend on the machine's load: it is printed first.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-30}
gr1x=${GR1X:-$build/gr1x}
timer=$build/gr1x_spawn_time
gen=$build/gr1x_mailbotgen
for tool in "$gr1x" "$timer" "$gen"; do
  [[ -x $tool ]] || { echo "bench_startup.sh: $tool is not built (cmake --build $build)" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# trivial: one input, one output the system sets at will (realizable, 4 states).
printf '[INPUT]\na\n\n[OUTPUT]\nb\n\n[SYS_LIVENESS]\nb\n' > "$work/trivial.slugsin"
for k in 1 8 16 32 64; do "$gen" "$k" 12 > "$work/mb$k-12.slugsin"; done
"$gen" 64 1000 > "$work/mb64-1000.slugsin"

echo "gr1x: $gr1x${BEFORE:+ (before: $BEFORE)}; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); $runs runs each"
# row LABEL ARGS...: times "$gr1x ARGS" (and "$BEFORE ARGS" just before it).
row() {
  local label=$1; shift
  if [[ -n ${BEFORE:-} ]]; then
    printf '%-26s before: %s\n' "$label" "$("$timer" "$runs" "$BEFORE" "$@")"
    printf '%-26s now:    %s\n' "" "$("$timer" "$runs" "$gr1x" "$@")"
  else
    printf '%-26s %s\n' "$label" "$("$timer" "$runs" "$gr1x" "$@")"
  fi
}
printf '%-26s %s\n' "/bin/true (the floor)" "$("$timer" "$runs" /bin/true)"
row "gr1x --help" --help
row "gr1x solve trivial" solve "$work/trivial.slugsin"
for k in 1 8 16 32 64; do
  row "mailbot K=$k, 12 regions" solve "$work/mb$k-12.slugsin"
done
row "mailbot K=64, 1000 regions" solve "$work/mb64-1000.slugsin"
