#!/usr/bin/env bash
# Smoke test of tests/slurm_lib.sh: a private single-node Slurm cluster runs a
# job array (0-9, two at a time) to completion, reports a task that exits 1 as
# FAILED, and cancels a running array. Prints the timings. Needs root and the
# Slurm packages of deploy/install-deps.sh; no EDL build. Exit 0 on success;
# on failure the reason, the daemons' logs and the kept work folder. KEEP=1
# keeps the work folder on success too.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=tests/slurm_lib.sh
source "$HERE/slurm_lib.sh"

WORK="$(mktemp -d /tmp/edl-slurm-smoke.XXXXXX)"
OUT="$WORK/out"
mkdir -p "$OUT"
LOGS_SHOWN=""
T_START=$(date +%s.%N)

on_exit() {
  local rc=$?
  slurm_stop || true
  if ((rc != 0)); then
    [[ -n "$LOGS_SHOWN" ]] || slurm_logs
    echo "slurm_smoke: FAILED (work folder kept: $WORK)" >&2
  elif [[ -n "${KEEP:-}" ]]; then
    echo "slurm_smoke: work folder kept: $WORK"
  else
    rm -rf "$WORK"
  fi
  exit "$rc"
}
trap on_exit EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "ok: $*"; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN{printf "%.1f", b-a}'; }

# wait_gone JOBID TIMEOUT_S: polls squeue (pending/running/completing by
# default) until the job has left it. --jobs=ID, not "-j ID": -j takes an
# optional argument, so "-j 12" would list every job.
wait_gone() {
  local job=$1 timeout=$2 t0 lines
  t0=$(date +%s)
  while :; do
    lines="$(squeue -h --jobs="$job" -o '%i %T' 2>/dev/null)" || lines="(squeue failed)"
    [[ -z "$lines" ]] && return 0
    (($(date +%s) - t0 < timeout)) || fail "job $job still in squeue after ${timeout}s: $(echo "$lines" | tr '\n' ' ')"
    sleep 0.25
  done
}

# task_states JOBID: "TASK STATE" per array task, from the controller's memory
# (finished jobs stay for MinJobAge). squeue -t all shows finished tasks;
# scontrol show job gives the same plus exit codes.
task_states() {
  squeue -h -t all --jobs="$1" -o '%K %T' | sort -n
}
# scontrol_states JOBID: "TASK STATE EXITCODE" from scontrol -o show job.
scontrol_states() {
  scontrol -o show job "$1" | sed -n 's/.* ArrayTaskId=\([^ ]*\) .* JobState=\([A-Z_]*\) .* ExitCode=\([0-9:]*\) .*/\1 \2 \3/p' | sort -n
}
# jobcomp_states JOBID: "TASK STATE EXITCODE" from jobcomp.txt (kept after
# the controller has forgotten the job).
jobcomp_states() {
  sed -n "s/.* JobState=\([A-Z_]*\) .* ArrayJobId=$1 ArrayTaskId=\([0-9]*\) .* ExitCode=\([0-9:]*\) .*/\2 \1 \3/p" \
    "$SLURM_DIR/log/jobcomp.txt" | sort -n
}

# --- the cluster -------------------------------------------------------------
# slurm_start prints the daemons' logs itself when it fails.
slurm_start "$WORK/slurm" || { LOGS_SHOWN=1; fail "the cluster did not start"; }
pass "cluster up in ${SLURM_START_SECONDS}s: $(sinfo -h -N -o '%N %t %c CPUs')"

# --- 1. a 10-task array, 2 at a time ---------------------------------------------
t1=$(now)
job="$(cd "$OUT" && sbatch --parsable --array=0-9%2 -o "$OUT/slurm-%A_%a.out" \
  --wrap "echo \$SLURM_ARRAY_TASK_ID > $OUT/task_\$SLURM_ARRAY_TASK_ID")"
[[ "$job" =~ ^[0-9]+$ ]] || fail "sbatch --parsable said '$job'"
wait_gone "$job" 45
for i in $(seq 0 9); do
  [[ -f "$OUT/task_$i" ]] || fail "array $job: $OUT/task_$i missing"
  [[ "$(cat "$OUT/task_$i")" == "$i" ]] || fail "array $job: task_$i holds '$(cat "$OUT/task_$i")'"
done
expected="$(for i in $(seq 0 9); do echo "$i COMPLETED"; done)"
got="$(task_states "$job")"
[[ "$got" == "$expected" ]] || fail "array $job: squeue -t all says: $(echo "$got" | tr '\n' ',')"
got="$(scontrol_states "$job" | awk '{print $1, $2}')"
[[ "$got" == "$expected" ]] || fail "array $job: scontrol says: $(echo "$got" | tr '\n' ',')"
got="$(jobcomp_states "$job" | awk '{print $1, $2}')"
[[ "$got" == "$expected" ]] || fail "array $job: jobcomp.txt says: $(echo "$got" | tr '\n' ',')"
T1="$(since "$t1")"
pass "array $job: 10 tasks COMPLETED, 10 files, in ${T1}s"

# --- 2. a task that exits 1 ------------------------------------------------------
t2=$(now)
# shellcheck disable=SC2016 # expanded by the task's shell
job="$(cd "$OUT" && sbatch --parsable --array=0-1 -o "$OUT/slurm-%A_%a.out" \
  --wrap 'exit $SLURM_ARRAY_TASK_ID')"
[[ "$job" =~ ^[0-9]+$ ]] || fail "sbatch --parsable said '$job'"
wait_gone "$job" 30
got="$(task_states "$job" | tr '\n' ',')"
[[ "$got" == "0 COMPLETED,1 FAILED," ]] || fail "array $job: squeue -t all says: $got"
got="$(scontrol_states "$job" | tr '\n' ',')"
[[ "$got" == "0 COMPLETED 0:0,1 FAILED 1:0," ]] || fail "array $job: scontrol says: $got"
got="$(jobcomp_states "$job" | tr '\n' ',')"
[[ "$got" == "0 COMPLETED 0:0,1 FAILED 1:0," ]] || fail "array $job: jobcomp.txt says: $got"
T2="$(since "$t2")"
pass "array $job: task 1 (exit 1) FAILED with ExitCode 1:0, task 0 COMPLETED, in ${T2}s"

# --- 3. scancel of a running array -----------------------------------------------
t3=$(now)
job="$(cd "$OUT" && sbatch --parsable --array=0-5%2 -o "$OUT/slurm-%A_%a.out" \
  --wrap "sleep 300 & echo \$! > $OUT/sleep_\$SLURM_ARRAY_TASK_ID.pid; wait")"
[[ "$job" =~ ^[0-9]+$ ]] || fail "sbatch --parsable said '$job'"
deadline=$(($(date +%s) + 30))
while :; do
  running="$(squeue -h --jobs="$job" -t running -o '%K' | wc -l)"
  ((running == 2)) && [[ -s "$OUT/sleep_0.pid" && -s "$OUT/sleep_1.pid" ]] && break
  (($(date +%s) < deadline)) || fail "array $job: 2 tasks not running after 30s: $(squeue -h --jobs="$job" -o '%i %T' | tr '\n' ' ')"
  sleep 0.25
done
pids=("$(cat "$OUT/sleep_0.pid")" "$(cat "$OUT/sleep_1.pid")")
for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || fail "array $job: sleep pid $p not running"; done
scancel "$job"
wait_gone "$job" 30
got="$(task_states "$job" | tr '\n' ',')"
# The two running tasks end CANCELLED; the four that never started are one
# pending record (%K "2-5%2") that becomes CANCELLED too.
[[ "$got" =~ ^0\ CANCELLED,1\ CANCELLED,2-5(%2)?\ CANCELLED,$ ]] || fail "array $job after scancel: squeue -t all says: $got"
for p in "${pids[@]}"; do
  for ((i = 0; i < 50; i++)); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$p" 2>/dev/null && fail "array $job: the task's sleep (pid $p) survived scancel"
done
for i in 2 3 4 5; do [[ ! -e "$OUT/sleep_$i.pid" ]] || fail "array $job: task $i ran after scancel"; done
T3="$(since "$t3")"
pass "array $job: scancel while 2 tasks ran: all 6 CANCELLED, their processes gone, in ${T3}s"

# --- timings -------------------------------------------------------------------------
t4=$(now)
slurm_stop
T4="$(since "$t4")"
echo "timings: start ${SLURM_START_SECONDS}s, array 0-9%2 ${T1}s, failing task ${T2}s, scancel ${T3}s, stop ${T4}s, total $(since "$T_START")s"
