#!/usr/bin/env bash
# Two runs started at the same time on one host both complete, each with its
# own correct results: each concurrent run's telemetry equals the telemetry of
# the same scenario run alone. The two scenarios differ (entry flight-path
# angle), so a crossed sample would show.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
short=(--set end.on=time --set end.time_s=40)
"$BIN/edl" run scenarios/pathfinder.yaml "${short[@]}" --out "$WORK/x" > "$WORK/x.txt" 2>&1 &
px=$!
"$BIN/edl" run scenarios/pathfinder.yaml "${short[@]}" --set vehicle.bodies[0].initial_state.fpa_deg=-12.5 --out "$WORK/y" > "$WORK/y.txt" 2>&1 &
py=$!
wait $px || { cat "$WORK/x.txt"; fail "run x failed"; }
wait $py || { cat "$WORK/y.txt"; fail "run y failed"; }
dx=$(json "$WORK/x/summary.json" "j['domain_id']"); dy=$(json "$WORK/y/summary.json" "j['domain_id']")
[[ $dx != $dy ]] || fail "both runs used domain $dx"
"$BIN/edl" run scenarios/pathfinder.yaml "${short[@]}" --out "$WORK/x0" > /dev/null 2>&1 || fail "solo x failed"
"$BIN/edl" run scenarios/pathfinder.yaml "${short[@]}" --set vehicle.bodies[0].initial_state.fpa_deg=-12.5 --out "$WORK/y0" > /dev/null 2>&1 || fail "solo y failed"
cmp "$WORK/x/telemetry/entry_vehicle.csv" "$WORK/x0/telemetry/entry_vehicle.csv" || fail "concurrent run x differs from solo"
cmp "$WORK/y/telemetry/entry_vehicle.csv" "$WORK/y0/telemetry/entry_vehicle.csv" || fail "concurrent run y differs from solo"
cmp -s "$WORK/x/telemetry/entry_vehicle.csv" "$WORK/y/telemetry/entry_vehicle.csv" && fail "x and y identical: scenarios did not differ"
pass "isolation: concurrent runs on domains $dx and $dy match their solo runs"
