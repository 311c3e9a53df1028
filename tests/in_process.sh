#!/usr/bin/env bash
# In-process execution (`edl run --single-process`, orchestrator/lib/in_process.hpp):
# the five services hosted on the orchestrator's thread, the step's messages
# handed over directly.
#  1. The terrain-server scenario gives byte-identical telemetry, events,
#     state-machine records and terrain-report query counts as six processes,
#     with run.publish none and with all, and with the patches on the local bus
#     (terrain.server.transport: dds) as well as in shared memory.
#  2. A paced in-process run is paced: its stepping loop takes the simulated
#     time at --rate 1, and the summary reports it.
#  3. A service failure in process ends the run with the same error as over
#     DDS (the dynamics' non-finite state of nonfinite_state.sh).
#  4. run.publish: states puts body states on the domain for a visualiser
#     (equal to the telemetry); none puts nothing there.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
T=scenarios/pathfinder_terrain.yaml
run_ok six "$T"
run_ok in_none "$T" --single-process --set run.publish=none
run_ok in_all "$T" --single-process --set run.publish=all
run_ok in_dds "$T" --single-process --set terrain.server.transport=dds --set run.publish=none
for r in in_none in_all in_dds; do
  [[ $(json "$WORK/$r/summary.json" "j['status']") == ok ]] || fail "$r: status not ok"
  for f in $(cd "$WORK/six" && ls telemetry/*.csv) statemachine_events.csv; do
    cmp "$WORK/six/$f" "$WORK/$r/$f" || fail "$r: $f differs from the six-process run"
  done
  # The events, but for run_start's detail (the DDS domain the run took).
  cmp <(grep -v ',orchestrator,run_start,' "$WORK/six/events.csv") <(grep -v ',orchestrator,run_start,' "$WORK/$r/events.csv") ||
    fail "$r: events.csv differs from the six-process run"
  q() { json "$1" "[(i['name'], i['queries'], i['requested'], i['coarser'], i['backup'], i['unanswered'], i['runs']) for i in j['instruments']]"; }
  [[ "$(q "$WORK/six/terrain_report.json")" == "$(q "$WORK/$r/terrain_report.json")" ]] || fail "$r: terrain report query counts differ"
  # One process: every service has the orchestrator's pid.
  [[ $(json "$WORK/$r/summary.json" "len(set(x['pid'] for x in j['services']))") == 1 ]] || fail "$r: not one process"
done
[[ $(json "$WORK/in_dds/terrain_report.json" "j['transport']") == dds ]] || fail "in_dds: the report does not say dds"
pass "terrain scenario: in process (publish none, all; patches in shared memory and on the local bus) = six processes, $(json "$WORK/six/summary.json" "j['steps']") steps"

# 2. Paced: 3 s of simulated time at real time.
run_ok paced scenarios/pathfinder.yaml --single-process --rate 1 --set end.on=time --set end.time_s=3 --set run.publish=none
S="$WORK/paced/summary.json"
python3 - "$S" <<'PY' || fail "in-process run not paced: $(json "$S" "(j['loop_wall_s'], j['simulated_s'], j['rate'])")"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["status"] == "ok" and j["rate"] == 1.0
# The last step's deadline is simulated_s; the loop may not end before it.
assert j["loop_wall_s"] >= j["simulated_s"] - 0.011, (j["loop_wall_s"], j["simulated_s"])
assert j["loop_wall_s"] < j["simulated_s"] + 2.0
PY
pass "paced in process: $(json "$S" "j['simulated_s']") s simulated in $(json "$S" "round(j['loop_wall_s'], 3)") s of loop"

# 3. The same failure, the same error.
absurd_thruster_scenario rk4 "$WORK/bad.yaml"
for m in six in; do
  args=()
  [[ $m == in ]] && args=(--single-process)
  rc=0
  timeout 120 "$BIN/edl" run "$WORK/bad.yaml" "${args[@]}" --out "$WORK/bad_$m" > "$WORK/bad_$m.txt" 2>&1 || rc=$?
  [[ $rc == 1 ]] || { cat "$WORK/bad_$m.txt"; fail "failing run ($m): exit code $rc, expected 1"; }
done
e6=$(json "$WORK/bad_six/summary.json" "j['error']")
e1=$(json "$WORK/bad_in/summary.json" "j['error']")
[[ -n "$e6" && "$e6" == "$e1" ]] || fail "errors differ: six processes '$e6', in process '$e1'"
cmp "$WORK/bad_six/telemetry/sphere.csv" "$WORK/bad_in/telemetry/sphere.csv" || fail "the failing runs' telemetry differs"
pass "a failing service: the same error in process and over DDS ($e1)"

# 4. What goes out on the domain. The probe listens before the run starts;
# the run is paced so discovery completes within its first steps.
"$BIN/edl_test_visualiser_probe" 229 2 30 > "$WORK/probe.csv" 2> "$WORK/probe.err" &
probe=$!
sleep 1
run_ok vis scenarios/pathfinder.yaml --single-process --domain 229 --rate 1 --set end.on=time --set end.time_s=4 --set run.publish=states
wait $probe || { cat "$WORK/probe.err"; fail "publish states: the probe received nothing"; }
python3 - "$WORK/probe.csv" "$WORK/vis/telemetry/entry_vehicle.csv" <<'PY' || fail "publish states: probe samples differ from telemetry"
import csv, sys
probe = {int(p[0]): p for p in (l.split(",") for l in open(sys.argv[1]).read().split()) if p[6] == "entry_vehicle"}
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(probe) >= 0.8 * len(rows), f"{len(probe)} samples for {len(rows)} steps"
for step, p in probe.items():
    assert float(p[2]) == float(rows[step]["alt_m"]), step
print(f"{len(probe)} of {len(rows)} steps seen")
PY
"$BIN/edl_test_visualiser_probe" 229 2 8 > "$WORK/probe2.csv" 2> "$WORK/probe2.err" &
probe=$!
sleep 1
run_ok novis scenarios/pathfinder.yaml --single-process --domain 229 --rate 1 --set end.on=time --set end.time_s=3 --set run.publish=none
rc=0
wait $probe || rc=$?
[[ $rc != 0 && ! -s "$WORK/probe2.csv" ]] || fail "publish none: the probe received $(wc -l < "$WORK/probe2.csv") samples"
pass "run.publish: states reaches a visualiser, none publishes nothing"
