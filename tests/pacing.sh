#!/usr/bin/env bash
# Paced runs (issue 11, "Pacing that holds"): the summary reports every paced
# step's lateness (p50, p99, max), the overruns, the slips and what real-time
# scheduling the process got; overrun_policy skip defers the recording of late
# steps without losing or changing a row; abort ends the run at the first
# overrun. Correctness only: the lateness figures themselves are measured by
# bench/pacing.sh, not checked here.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
P=(scenarios/pathfinder.yaml --set end.on=time --set end.time_s=2)
# 1. Six processes, paced at 50 Hz: the summary's pacing record.
run_ok six "${P[@]}" --set time.dt_s=0.02 --rate 1
python3 - "$WORK/six/summary.json" <<'PY' || fail "six processes: the pacing record of the summary is wrong"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["status"] == "ok", j["error"]
l = j["lateness_s"]
assert l["steps"] == j["steps"], (l, j["steps"])
assert l["p50"] <= l["p99"] <= l["max"], l
assert j["overruns"] == sum(1 for _ in j["late_steps"]) or j["overruns"] > 100
assert (l["max"] > 0) == (j["overruns"] > 0), (l, j["overruns"])
rt = j["realtime"]
assert rt["sched_fifo"] or "not permitted" in rt["detail"], rt
assert j["slips"] <= j["overruns"], (j["slips"], j["overruns"])
print(j["realtime"]["detail"], l)
PY
# Every service of the paced run applied the same (it logs what it got).
for s in dynamics environment terrain instruments statemachine; do
  grep -q "paced run: SCHED_FIFO" "$WORK/six/logs/$s.log" || fail "$s did not log its real-time scheduling"
done
# An unpaced run asks for nothing.
run_ok fast "${P[@]}" --set time.dt_s=0.02 --single-process
[[ $(json "$WORK/fast/summary.json" "j['realtime'] is None and j['lateness_s'] is None") == True ]] || fail "unpaced run reports pacing"
pass "paced six-process run: lateness, overruns, slips and real-time scheduling in the summary"

# 2. overrun_policy skip at an impossible rate (every step overruns): the
# recording is deferred, and the rows are those of the unpaced run.
run_ok skip "${P[@]}" --single-process --rate 20000 --set run.overrun_policy=skip --set run.publish=none
run_ok ref "${P[@]}" --single-process --set run.publish=none
S="$WORK/skip/summary.json"
[[ $(json "$S" "j['status']") == ok ]] || fail "skip: status not ok"
[[ $(json "$S" "j['overruns'] > 0.9 * j['steps'] and j['deferred_steps'] > 0") == True ]] ||
  fail "skip: overruns $(json "$S" "j['overruns']"), deferred $(json "$S" "j['deferred_steps']") of $(json "$S" "j['steps']") steps"
for f in $(cd "$WORK/ref" && ls telemetry/*.csv); do
  cmp "$WORK/ref/$f" "$WORK/skip/$f" || fail "skip: $f differs from the unpaced run"
done
cmp <(grep -v ',orchestrator,run_start,' "$WORK/ref/events.csv") <(grep -v ',orchestrator,run_start,' "$WORK/skip/events.csv") ||
  fail "skip: events.csv differs from the unpaced run"
pass "overrun_policy skip: $(json "$S" "j['deferred_steps']") steps recorded late, telemetry identical"

# 3. abort: the first overrun ends the run, with every step before it on disk.
rc=0
"$BIN/edl" run "${P[@]}" --single-process --rate 20000 --set run.overrun_policy=abort --out "$WORK/abort" > "$WORK/abort.txt" 2>&1 || rc=$?
[[ $rc == 1 ]] || { cat "$WORK/abort.txt"; fail "abort: exit code $rc"; }
err=$(json "$WORK/abort/summary.json" "j['error']")
grep -q "overran its real-time deadline (overrun_policy: abort)" <<< "$err" || fail "abort: error '$err'"
pass "overrun_policy abort: $err"

# 4. A paced run that cannot keep up gives its real-time priority up after
# 1 s behind its schedule (at SCHED_FIFO it would hold a CPU from the host).
run_ok hog scenarios/pathfinder.yaml --single-process --rate 20000 --set run.publish=none
python3 - "$WORK/hog/summary.json" <<'PY' || fail "a run behind its schedule kept real-time priority: $(json "$WORK/hog/summary.json" "j['realtime']")"
import json, sys
j = json.load(open(sys.argv[1]))
rt = j["realtime"]
assert j["status"] == "ok" and j["slips"] > 0.9 * j["steps"], (j["status"], j["slips"], j["steps"])
if rt["sched_fifo"]:
    assert rt["dropped"] and "behind its schedule" in rt["dropped"], rt
    assert j["loop_wall_s"] > 1.0, j["loop_wall_s"]
PY
pass "a run behind its schedule for 1 s gives real-time scheduling up: $(json "$WORK/hog/summary.json" "j['realtime']['dropped']")"

