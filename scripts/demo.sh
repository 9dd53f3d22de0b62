#!/usr/bin/env bash
# The main job: the paper's mailbot scenario (ICRA 2014, Section VI) on the
# shipped data. The robot patrols, letters arrive one by one (some while it
# carries one), the groups grow, gr1x resynthesizes from the robot's current
# state and delivers every letter. Writes the full log, the JSON Lines trace
# and the SVG map into out/.
#   scripts/demo.sh          16 letters (data/ltlmop/mailbot/mailbot16.events)
#   scripts/demo.sh --quick  8 letters  (data/ltlmop/mailbot/mailbot8.events)
set -euo pipefail
cd "$(dirname "$0")/.."
letters=16
[ "${1:-}" = "--quick" ] && letters=8
bash scripts/build.sh
mkdir -p out
spec=data/ltlmop/mailbot/dynamicletters_simple.spec
events=data/ltlmop/mailbot/mailbot${letters}.events
log=out/mailbot${letters}.log
./build/gr1x run "$spec" --events "$events" --trace "out/mailbot${letters}.trace.jsonl" \
    --svg "out/mailbot${letters}.svg" > "$log"
# The headline: what arrived, each resynthesis, each delivery, the summary.
grep -E "^(gr1x run|mission|running)|arrives|resynthesis #|delivered|^summary|^steps|^map|^trace" "$log" | sed 's/^ *//'
echo "full log: $log"
# Every letter of the scenario must have been delivered.
grep -q "^summary: .*; $letters letters, $letters delivered" "$log" || { echo "demo: not every letter was delivered" >&2; exit 1; }
