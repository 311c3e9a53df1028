#!/usr/bin/env bash
# Pacing that holds (issue 11): paced runs at real time, each reporting its
# overruns, slips and lateness (p50, p99, max of every step's end minus its
# deadline) and what real-time scheduling it got (summary.json).
#   bash bench/pacing.sh [MODE] [SECONDS_50HZ] [SECONDS_1KHZ]   (after building)
# MODE: six (six processes, default) or in (--single-process, run.publish none).
# Defaults: 600 s at 50 Hz (dt 0.02 s) and 120 s at 1 kHz (dt 0.001 s), the
# issue's durations, one after the other on the Pathfinder scenario (its entry
# at these steps; end on time).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin
MODE=${1:-six}
S50=${2:-600}
S1K=${3:-120}
OUT=$(mktemp -d /tmp/edl-bench-pacing.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
args=()
[[ $MODE == in ]] && args=(--single-process --set run.publish=none)
run() {  # name dt seconds
  $BIN/edl run scenarios/pathfinder.yaml "${args[@]}" --set time.dt_s="$2" --set end.on=time --set end.time_s="$3" \
    --rate 1 --out "$OUT/$1" > "$OUT/$1.txt" 2>&1 || { cat "$OUT/$1.txt"; exit 1; }
}
echo "mode $MODE: 50 Hz for $S50 s, then 1 kHz for $S1K s"
run hz50 0.02 "$S50"
run khz1 0.001 "$S1K"
python3 - "$OUT" <<'PY'
import json, sys
for name in ("hz50", "khz1"):
    j = json.load(open(f"{sys.argv[1]}/{name}/summary.json"))
    l = j["lateness_s"]
    frac = 100.0 * j["overruns"] / j["steps"]
    print(f"{name}: {j['steps']} steps, {j['overruns']} overruns ({frac:.3f} %), {j['slips']} slips; "
          f"lateness p50 {l['p50']*1e3:.3f} ms, p99 {l['p99']*1e3:.3f} ms, max {l['max']*1e3:.3f} ms; "
          f"{j['realtime']['detail']}")
PY
