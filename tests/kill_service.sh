#!/usr/bin/env bash
# Killing one service mid-run ends the run within 2 s with status error naming
# the lost service, a non-zero exit, and the telemetry of every completed step
# kept on disk.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
victim="${1:-terrain}"
"$BIN/edl" run scenarios/pathfinder.yaml --rate 20 --out "$WORK/k" > "$WORK/k.txt" 2>&1 &
pe=$!
# Wait until the run is stepping (telemetry rows appear), then kill.
for i in $(seq 1 200); do
  [[ -f "$WORK/k/telemetry/entry_vehicle.csv" ]] && (( $(wc -l < "$WORK/k/telemetry/entry_vehicle.csv") > 100 )) && break
  sleep 0.1
done
victim_pid=$(pgrep -f "edl-$victim --domain .* --run-id pathfinder-.*-$pe" | head -1 || true)
[[ -n "$victim_pid" ]] || { kill $pe; fail "could not find edl-$victim of run $pe"; }
t0=$(date +%s.%N)
kill -9 "$victim_pid"
rc=0; wait $pe || rc=$?
t1=$(date +%s.%N)
[[ $rc != 0 ]] || fail "edl run exited 0 after a service was killed"
S="$WORK/k/summary.json"
[[ -f "$S" ]] || { cat "$WORK/k.txt"; fail "no summary"; }
[[ $(json "$S" "j['status']") == error ]] || fail "status is not error"
json "$S" "j['error']" | grep -q "$victim" || fail "error does not name $victim: $(json "$S" "j['error']")"
# The run must have ended within 2 s of the kill: the summary's mtime tells.
ts=$(stat -c %.9Y "$S")
python3 -c "import sys; d=float(sys.argv[2])-float(sys.argv[1]); print('ended %.3f s after the kill'%d); sys.exit(0 if d<=2.0 else 1)" "$t0" "$ts" || fail "run did not end within 2 s"
rows=$(($(wc -l < "$WORK/k/telemetry/entry_vehicle.csv") - 1))
steps=$(json "$S" "j['steps']")
[[ $rows == $steps && $rows -gt 100 ]] || fail "telemetry rows $rows vs completed steps $steps"
# No process of this run is left behind.
sleep 0.5
pgrep -f "run-id pathfinder-.*-$pe" && fail "processes of the run are still alive"
pass "killed $victim: error named it, $rows completed steps on disk, exit code $rc"
