#!/usr/bin/env bash
# `edl batch` on Slurm (issue 12): a private single-node cluster (munged,
# slurmctld, slurmd from Debian's packages, started by tests/slurm_lib.sh in
# the test's folder and stopped at the end) runs a 20-case grid as one job
# array of 10 tasks (2 cases each, at most 2 at once). Every case is done
# exactly once, its attempt names the job and task, and results.csv equals
# that of the same campaign on local slots. Then kill -9 of edl batch while
# a second campaign's array runs, and --resume: the running array is
# followed again (no case submitted twice), and the results are complete.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/slurm_lib.sh"
[[ $(id -u) == 0 ]] || fail "needs root (slurmd)"
cd "$SRC"
cleanup() {
  local rc=$?
  slurm_stop || true
  ((rc == 0)) || slurm_logs || true
  lib_exit "$rc"
}
trap cleanup EXIT
slurm_start "$WORK/slurm" || fail "the Slurm cluster did not start"

write_campaign() {  # FILE RESOURCES
  cat > "$1" <<YAML
name: slurm_grid
scenario: $SRC/scenarios/pathfinder.yaml
seed: 3
set: {end.on: time, end.time_s: 5, run.publish: none}
vary:
  grid:
    - key: vehicle.bodies[0].initial_state.fpa_deg
      from: -14.2
      to: -13.9
      count: 4
    - key: vehicle.bodies[0].mass_kg
      values: [140, 143, 146, 149, 152]
outputs:
  - {name: alt_end_m, column: entry_vehicle.alt_m}
  - {name: v_end_mps, column: entry_vehicle.v_rel_mps}
$2
YAML
}
write_campaign "$WORK/slurm.yaml" "resources:
  slurm: {partition: edl, cases_per_task: 2, max_parallel: 2, time_limit: \"00:10:00\"}"
write_campaign "$WORK/local.yaml" "resources:
  local: {slots: 2}"
db() { sqlite3 -batch "$1/ledger.sqlite" "$2"; }

"$BIN/edl" batch "$WORK/slurm.yaml" --out "$WORK/s" > "$WORK/s.txt" 2>&1 || { cat "$WORK/s.txt"; fail "the Slurm campaign failed"; }
grep -q "submitted 20 cases as Slurm job array [0-9]* (10 tasks of up to 2 cases)" "$WORK/s.txt" || { cat "$WORK/s.txt"; fail "no job array submitted"; }
[[ $(db "$WORK/s" "SELECT count(*) FROM cases WHERE status='done'") == 20 ]] || { db "$WORK/s" "SELECT idx, status, error FROM cases"; fail "not every case done"; }
[[ $(db "$WORK/s" "SELECT count(*) FROM attempts WHERE status='done'") == 20 ]] || fail "a case done twice"
[[ $(db "$WORK/s" "SELECT count(DISTINCT host) FROM attempts WHERE host LIKE 'slurm job % task %'") == 10 ]] || { db "$WORK/s" "SELECT case_idx, host FROM attempts"; fail "the attempts do not name 10 array tasks"; }
job=$(db "$WORK/s" "SELECT host FROM attempts LIMIT 1" | awk '{print $3}')
# Slurm saw the array: 10 tasks completed.
n=$(squeue -h -t all --jobs="$job" -o '%K %T' | grep -c COMPLETED || true)
[[ $n == 10 ]] || { squeue -h -t all --jobs="$job" -o '%K %T'; fail "Slurm does not show 10 completed tasks of job $job"; }
"$BIN/edl" batch "$WORK/local.yaml" --out "$WORK/l" > "$WORK/l.txt" 2>&1 || { cat "$WORK/l.txt"; fail "local campaign failed"; }
cmp "$WORK/s/results.csv" "$WORK/l/results.csv" || { diff "$WORK/s/results.csv" "$WORK/l/results.csv" | head; fail "Slurm and local results differ"; }
pass "20 cases as a Slurm job array (job $job): done once each, results identical to local slots"

# kill -9 of the launcher while the array runs; the jobs go on; --resume follows them.
write_campaign "$WORK/slurm2.yaml" "resources:
  slurm: {partition: edl, cases_per_task: 2, max_parallel: 1}"
"$BIN/edl" batch "$WORK/slurm2.yaml" --out "$WORK/k" > "$WORK/k.txt" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  d=$(db "$WORK/k" "SELECT count(*) FROM cases WHERE status='done'" 2>/dev/null || echo 0)
  ((d >= 2)) && break
  sleep 0.1
done
((d >= 2)) || { cat "$WORK/k.txt"; fail "the second campaign got no case done"; }
kill -9 $pid
wait $pid 2>/dev/null || true
"$BIN/edl" batch --resume "$WORK/k" > "$WORK/k2.txt" 2>&1 || { cat "$WORK/k2.txt"; fail "--resume failed"; }
[[ $(db "$WORK/k" "SELECT count(*) FROM cases WHERE status='done'") == 20 ]] || fail "resume: not every case done"
[[ $(db "$WORK/k" "SELECT count(*) FROM attempts") == 20 ]] || { db "$WORK/k" "SELECT case_idx, attempt, host, status FROM attempts"; fail "resume submitted cases a second time"; }
grep -q "submitted" "$WORK/k2.txt" && { cat "$WORK/k2.txt"; fail "resume submitted a new array though the first was still running"; }
cmp "$WORK/k/results.csv" "$WORK/l/results.csv" || fail "resumed Slurm results differ"
pass "kill -9 of edl batch during a Slurm array, --resume: the array followed again, 20 cases done once, no resubmission"
