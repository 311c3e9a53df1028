#!/usr/bin/env bash
# `edl batch` on this host (issue 12). One part per argument:
#   slots   the same campaign with 1 and 2 local slots: identical results.csv;
#           the ledger has every case done exactly once.
#   resume  kill -9 of `edl batch` mid-campaign, then --resume: no finished
#           case runs again, none missing, results identical to an
#           uninterrupted campaign of the same file; no case process outlives
#           the killed launcher.
#   retry   a case whose run fails (a non-finite state) and one that hangs
#           (paced far below real time, past execution.timeout_s) are retried
#           up to max_attempts, then failed with their error; the others done.
#   bad     bad campaign files and command lines are refused with one error
#           naming file:line: key, exit 2, and nothing written.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
part="${1:?usage: batch.sh slots|resume|retry|bad}"

db() { sqlite3 -batch "$1/ledger.sqlite" "$2"; }

# A Pathfinder entry cut at 4 s of flight (400 steps): cases of about 0.3 s.
write_grid() {
  cat > "$WORK/grid.yaml" <<YAML
name: grid_test
scenario: $SRC/scenarios/pathfinder.yaml
seed: 7
set: {end.on: time, end.time_s: 4, run.publish: none}
vary:
  grid:
    - key: vehicle.bodies[0].initial_state.fpa_deg
      values: [-14.2, -14.06, -13.9]
    - key: vehicle.bodies[0].mass_kg
      from: 140
      to: 152
      count: 3
outputs:
  - {name: alt_end_m, column: entry_vehicle.alt_m}
  - {name: lat_end_deg, column: entry_vehicle.lat_deg}
  - {name: max_qbar_pa, column: entry_vehicle.qbar_pa, at: max}
  - {name: t_start_s, event: run_start}
  - {name: alt_drop_km, expr: "(130000 - alt_end_m) / 1000"}
YAML
}

write_mc() {
  cat > "$WORK/mc.yaml" <<YAML
name: mc_test
scenario: $SRC/scenarios/pathfinder.yaml
seed: 2026
cases: $1
set: {end.on: time, end.time_s: 6, run.publish: none}
vary:
  montecarlo:
    - key: vehicle.bodies[0].initial_state.fpa_deg
      normal: {mean: -14.06, sigma: 0.05}
    - key: vehicle.bodies[0].mass_kg
      uniform: {min: 140, max: 152}
outputs:
  - {name: alt_end_m, column: entry_vehicle.alt_m}
  - {name: v_end_mps, column: entry_vehicle.v_rel_mps}
YAML
}

case "$part" in
  slots)
    write_grid
    "$BIN/edl" batch "$WORK/grid.yaml" --out "$WORK/one" --slots 1 > "$WORK/one.txt" 2>&1 || { cat "$WORK/one.txt"; fail "1 slot: edl batch failed"; }
    "$BIN/edl" batch "$WORK/grid.yaml" --out "$WORK/two" --slots 2 > "$WORK/two.txt" 2>&1 || { cat "$WORK/two.txt"; fail "2 slots: edl batch failed"; }
    cmp "$WORK/one/results.csv" "$WORK/two/results.csv" || { diff "$WORK/one/results.csv" "$WORK/two/results.csv" | head; fail "results.csv differs between 1 and 2 slots"; }
    [[ $(wc -l < "$WORK/one/results.csv") == 10 ]] || fail "results.csv should have a header and 9 cases"
    [[ $(db "$WORK/two" "SELECT count(*) FROM cases WHERE status='done'") == 9 ]] || fail "not every case done"
    [[ $(db "$WORK/two" "SELECT count(*) FROM attempts WHERE status='done'") == 9 ]] || fail "a case was done more than once"
    # The two slots were used at once: some attempt started before another ended.
    overlap=$(db "$WORK/two" "SELECT count(*) FROM attempts a, attempts b WHERE a.case_idx < b.case_idx AND b.started_utc < a.ended_utc AND a.started_utc < b.ended_utc")
    ((overlap > 0)) || fail "with 2 slots no two cases ran at the same time"
    # Every output has a value, and they vary as they should: a steeper entry is lower at 4 s.
    python3 - "$WORK/one/results.csv" <<'PY' || fail "results.csv values"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert all(r[k] != "" for r in rows for k in r), "an empty value"
alt = {float(r["vehicle.bodies[0].initial_state.fpa_deg"]): float(r["alt_end_m"]) for r in rows if r["vehicle.bodies[0].mass_kg"] == "146"}
assert alt[-14.2] < alt[-14.06] < alt[-13.9], alt
for r in rows:
    assert abs(float(r["alt_drop_km"]) - (130000 - float(r["alt_end_m"])) / 1000) < 1e-9
    assert float(r["t_start_s"]) == 0.0
PY
    grep -q "9 done, 0 failed" "$WORK/two.txt" || { cat "$WORK/two.txt"; fail "the summary line"; }
    "$BIN/edl" batch --status "$WORK/two" > "$WORK/status.txt" || fail "--status"
    grep -q "9 cases: 9 done, 0 running, 0 pending, 0 failed" "$WORK/status.txt" || { cat "$WORK/status.txt"; fail "--status text"; }
    pass "1 and 2 slots: identical results.csv, 9 cases done once each"
    ;;
  resume)
    write_mc 16
    "$BIN/edl" batch "$WORK/mc.yaml" --out "$WORK/whole" --slots 2 > "$WORK/whole.txt" 2>&1 || { cat "$WORK/whole.txt"; fail "uninterrupted campaign failed"; }
    "$BIN/edl" batch "$WORK/mc.yaml" --out "$WORK/cut" --slots 2 > "$WORK/cut.txt" 2>&1 &
    pid=$!
    for _ in $(seq 1 600); do
      n=$(db "$WORK/cut" "SELECT count(*) FROM cases WHERE status='done'" 2>/dev/null || echo 0)
      ((n >= 5)) && break
      sleep 0.1
    done
    ((n >= 5)) || fail "the campaign did not get 5 cases done"
    kill -9 "$pid"
    wait "$pid" 2>/dev/null || true
    sleep 0.5
    # Its case processes died with it (PR_SET_PDEATHSIG).
    if pgrep -f -- "--out $WORK/cut/cases" > /dev/null; then pgrep -af -- "--out $WORK/cut/cases"; fail "a case process outlived the killed edl batch"; fi
    db "$WORK/cut" "SELECT idx FROM cases WHERE status='done' ORDER BY idx" > "$WORK/done_before.txt"
    db "$WORK/cut" "SELECT case_idx, attempt FROM attempts WHERE status='done' ORDER BY case_idx" > "$WORK/done_attempts_before.txt"
    before=$(wc -l < "$WORK/done_before.txt")
    ((before < 16)) || fail "the campaign finished before it was killed"
    "$BIN/edl" batch --resume "$WORK/cut" > "$WORK/resume.txt" 2>&1 || { cat "$WORK/resume.txt"; fail "--resume failed"; }
    cmp "$WORK/whole/results.csv" "$WORK/cut/results.csv" || { diff "$WORK/whole/results.csv" "$WORK/cut/results.csv" | head; fail "resumed results differ from the uninterrupted campaign"; }
    [[ $(db "$WORK/cut" "SELECT count(*) FROM attempts WHERE status='done'") == 16 ]] || fail "a case was done twice or is missing"
    # The cases done before the kill kept their one attempt: none ran again.
    db "$WORK/cut" "SELECT case_idx, attempt FROM attempts WHERE status='done' AND case_idx IN ($(paste -sd, "$WORK/done_before.txt")) ORDER BY case_idx" > "$WORK/done_attempts_after.txt"
    cmp "$WORK/done_attempts_before.txt" "$WORK/done_attempts_after.txt" || fail "a case finished before the kill ran again"
    n_runs=$(db "$WORK/cut" "SELECT count(*) FROM attempts WHERE case_idx IN ($(paste -sd, "$WORK/done_before.txt"))")
    [[ $n_runs == "$before" ]] || fail "finished cases have extra attempts after --resume"
    lost=$(db "$WORK/cut" "SELECT count(*) FROM attempts WHERE status='lost'")
    # SIGINT (Ctrl-C): the running cases end, are recorded lost, exit 130; --resume completes it.
    "$BIN/edl" batch "$WORK/mc.yaml" --out "$WORK/int" --slots 2 > "$WORK/int.txt" 2>&1 &
    pid=$!
    for _ in $(seq 1 600); do
      n=$(db "$WORK/int" "SELECT count(*) FROM cases WHERE status='done'" 2>/dev/null || echo 0)
      ((n >= 3)) && break
      sleep 0.1
    done
    kill -INT "$pid"
    rc=0
    wait "$pid" || rc=$?
    [[ $rc == 130 ]] || { cat "$WORK/int.txt"; fail "SIGINT: exit $rc, expected 130"; }
    grep -q "interrupted" "$WORK/int.txt" || { cat "$WORK/int.txt"; fail "SIGINT: not said"; }
    [[ $(db "$WORK/int" "SELECT count(*) FROM attempts WHERE status='running'") == 0 ]] || fail "SIGINT left attempts running in the ledger"
    [[ $(db "$WORK/int" "SELECT count(*) FROM attempts WHERE status='lost' AND counts=0 AND error LIKE 'interrupted%'") -ge 1 ]] || { db "$WORK/int" "SELECT * FROM attempts"; fail "SIGINT: the interrupted attempts are not recorded lost"; }
    "$BIN/edl" batch --resume "$WORK/int" > "$WORK/int2.txt" 2>&1 || { cat "$WORK/int2.txt"; fail "--resume after SIGINT failed"; }
    cmp "$WORK/whole/results.csv" "$WORK/int/results.csv" || fail "results after SIGINT and --resume differ"
    pass "kill -9 after $before of 16 cases, --resume: identical results.csv, none run twice ($lost running attempts lost and rerun); SIGINT: exit 130, attempts recorded lost, --resume identical"
    ;;
  retry)
    absurd_thruster_scenario rk4 "$WORK/absurd.yaml"
    cat > "$WORK/retry.yaml" <<YAML
scenario: $WORK/absurd.yaml
seed: 1
set: {run.publish: none}
vary:
  list:
    - {"vehicle.bodies[0].thrusters[0].max_thrust_n": 1}
    - {"vehicle.bodies[0].thrusters[0].max_thrust_n": 1e300}
    - {"vehicle.bodies[0].thrusters[0].max_thrust_n": 2, run.rate: 0.01}
    - {"vehicle.bodies[0].thrusters[0].max_thrust_n": 3}
outputs:
  - {name: alt_end_m, column: sphere.alt_m}
execution: {timeout_s: 4, max_attempts: 2}
YAML
    grep -q "name: sphere" "$WORK/absurd.yaml" || { grep -n "name:" "$WORK/absurd.yaml" | head; fail "the check case body is not named sphere"; }
    rc=0
    "$BIN/edl" batch "$WORK/retry.yaml" --out "$WORK/r" --slots 2 > "$WORK/r.txt" 2>&1 || rc=$?
    [[ $rc == 1 ]] || { cat "$WORK/r.txt"; fail "a campaign with failed cases should exit 1, got $rc"; }
    [[ $(db "$WORK/r" "SELECT group_concat(status) FROM (SELECT status FROM cases ORDER BY idx)") == "done,failed,failed,done" ]] || { db "$WORK/r" "SELECT * FROM cases"; fail "case states"; }
    [[ $(db "$WORK/r" "SELECT attempts FROM cases WHERE idx=1") == 2 && $(db "$WORK/r" "SELECT attempts FROM cases WHERE idx=2") == 2 ]] || fail "failed cases should have 2 attempts"
    db "$WORK/r" "SELECT error FROM cases WHERE idx=1" | grep -q "non-finite state" || { db "$WORK/r" "SELECT error FROM cases WHERE idx=1"; fail "the non-finite case's error"; }
    db "$WORK/r" "SELECT error FROM cases WHERE idx=2" | grep -q "timed out after 4 s" || { db "$WORK/r" "SELECT error FROM cases WHERE idx=2"; fail "the hung case's error"; }
    [[ $(db "$WORK/r" "SELECT group_concat(status) FROM (SELECT status FROM attempts WHERE case_idx=2 ORDER BY attempt)") == "timeout,timeout" ]] || fail "attempt states of the hung case"
    grep -q "2 done, 2 failed" "$WORK/r.txt" || { cat "$WORK/r.txt"; fail "summary line"; }
    # The hung run was ended by SIGTERM: it wrote its own summary (status error).
    python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['status']=='error', j['status']" "$WORK/r/cases/000002/attempt-1/summary.json" || fail "the ended run has no summary"
    awk -F, 'NR>1 {print $1","$2}' "$WORK/r/results.csv" | paste -sd' ' | grep -qx "0,done 1,failed 2,failed 3,done" || { cat "$WORK/r/results.csv"; fail "results.csv statuses"; }
    pass "a failing and a hanging case: 2 attempts each, then failed with their errors; the others done"
    ;;
  bad)
    write_grid
    expect_refused() {  # NAME EXPECTED-TEXT FILE-CONTENT
      printf '%s\n' "$3" > "$WORK/$1.yaml"
      rc=0
      "$BIN/edl" batch "$WORK/$1.yaml" --out "$WORK/out_$1" > "$WORK/$1.txt" 2>&1 || rc=$?
      [[ $rc == 2 ]] || { cat "$WORK/$1.txt"; fail "$1: exit $rc, expected 2"; }
      grep -qF -- "$2" "$WORK/$1.txt" || { cat "$WORK/$1.txt"; fail "$1: the error does not say '$2'"; }
      grep -q "$WORK/$1.yaml:[0-9]" "$WORK/$1.txt" || { cat "$WORK/$1.txt"; fail "$1: the error does not name file:line"; }
      [[ ! -e "$WORK/out_$1/ledger.sqlite" ]] || fail "$1: a ledger was written for a refused campaign"
    }
    expect_refused typo_key "mas_kg" "$(sed 's/bodies\[0\]\.mass_kg$/bodies[0].mas_kg/' "$WORK/grid.yaml")"
    expect_refused bad_value "heavy" "$(sed 's/values: \[-14.2, -14.06, -13.9\]/values: [-14.2, heavy]/' "$WORK/grid.yaml")"
    expect_refused no_outputs "outputs: missing required key" "$(sed '/^outputs:/,$d' "$WORK/grid.yaml")"
    expect_refused bad_expr "unknown name 'alt_end'" "$(sed 's|(130000 - alt_end_m)|(130000 - alt_end)|' "$WORK/grid.yaml")"
    expect_refused syntax "YAML syntax error" "$(printf 'scenario: x\nvary: [\n')"
    rc=0
    "$BIN/edl" batch "$WORK/grid.yaml" > "$WORK/noout.txt" 2>&1 || rc=$?
    [[ $rc == 2 ]] && grep -q -- "--out DIR" "$WORK/noout.txt" || { cat "$WORK/noout.txt"; fail "no --out: exit $rc"; }
    rc=0
    "$BIN/edl" batch --resume "$WORK/nowhere" > "$WORK/nores.txt" 2>&1 || rc=$?
    [[ $rc == 2 ]] && grep -q "no ledger.sqlite" "$WORK/nores.txt" || { cat "$WORK/nores.txt"; fail "--resume of no campaign: exit $rc"; }
    # A folder that holds a campaign is not overwritten.
    mkdir -p "$WORK/held" && echo x > "$WORK/held/ledger.sqlite"
    rc=0
    "$BIN/edl" batch "$WORK/grid.yaml" --out "$WORK/held" > "$WORK/held.txt" 2>&1 || rc=$?
    [[ $rc == 2 ]] && grep -q "holds a campaign already" "$WORK/held.txt" && [[ $(cat "$WORK/held/ledger.sqlite") == x ]] || { cat "$WORK/held.txt"; fail "an existing campaign folder"; }
    pass "bad campaign files and command lines refused (exit 2, file:line: key), nothing written"
    ;;
  *) fail "unknown part $part" ;;
esac
