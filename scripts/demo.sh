#!/usr/bin/env bash
# The main job: builds gr1x and solves the paper's mailbot mission from the shipped data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
set +e
./build/gr1x solve data/ltlmop/mailbot/dynamicletters_simple.spec --stats
code=$?
set -e
# 10 = realizable, 20 = unrealizable: both are answers; anything else is a failure.
[ "$code" -eq 10 ] || [ "$code" -eq 20 ]
