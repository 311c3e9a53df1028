#!/usr/bin/env bash
# A scenario whose state overflows (a thruster of 1e300 N fired at t = 0.5 s
# on the dragless sphere of check case 1) ends the run with one clear error
# naming the body and the step, a non-zero exit, and every completed step on
# disk; likewise with the SUNDIALS integrators cvode_adams, cvode_bdf and
# arkode_erk (the solver failure or the non-finite state becomes the error).
# Args: [single] to run in one process.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
mode=()
[[ "${1:-}" == single ]] && mode=(--single-process)
for method in rk4 cvode_adams cvode_bdf arkode_erk; do
  s="$WORK/$method.yaml"
  absurd_thruster_scenario "$method" "$s"
  "$BIN/edl" validate "$s" > "$WORK/$method.validate" 2>&1 || { cat "$WORK/$method.validate"; fail "$method: scenario does not validate"; }
  rc=0
  timeout 120 "$BIN/edl" run "$s" "${mode[@]}" --out "$WORK/$method" > "$WORK/$method.txt" 2>&1 || rc=$?
  [[ $rc != 0 && $rc != 124 ]] || { cat "$WORK/$method.txt"; fail "$method: exit code $rc (0 = not detected, 124 = hang)"; }
  S="$WORK/$method/summary.json"
  [[ -f "$S" ]] || { cat "$WORK/$method.txt"; fail "$method: no summary"; }
  [[ $(json "$S" "j['status']") == error ]] || fail "$method: status is not error"
  err=$(json "$S" "j['error']")
  # One error, from the dynamics, naming the body and the step.
  grep -Eq "dynamics step [0-9]+ " <<< "$err" || fail "$method: error does not name the step: $err"
  grep -Eq "body 1 'sphere'|sphere" <<< "$err" || fail "$method: error does not name the body: $err"
  step=$(grep -Eo "dynamics step [0-9]+" <<< "$err" | grep -Eo "[0-9]+$")
  # The throttle is effective from the step after t = 0.5 s (dt 0.01 s).
  (( step >= 50 && step <= 52 )) || fail "$method: failing step $step, expected 50..52"
  rows=$(($(wc -l < "$WORK/$method/telemetry/sphere.csv") - 1))
  steps=$(json "$S" "j['steps']")
  [[ $rows == $steps ]] || fail "$method: telemetry rows $rows vs completed steps $steps"
  (( steps >= 50 )) || fail "$method: only $steps completed steps on disk"
  # Every value on disk is finite (nothing non-finite was recorded).
  python3 - "$WORK/$method/telemetry/sphere.csv" <<'PY' || fail "$method: non-finite values on disk"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
state = ('x_m', 'y_m', 'z_m', 'vx_mps', 'vy_mps', 'vz_mps', 'vn_mps', 've_mps', 'vd_mps', 'yaw_deg', 'pitch_deg',
         'roll_deg', 'p_degps', 'q_degps', 'r_degps', 'alt_m')
assert rows and all(k in rows[0] for k in state), "telemetry columns changed"
for r in rows:
    for k in state:
        if not math.isfinite(float(r[k])):
            sys.exit(1)
    for k, v in r.items():  # nothing infinite anywhere
        try:
            if math.isinf(float(v)):
                sys.exit(1)
        except ValueError:
            pass
PY
  pass "$method: exit $rc after $steps completed steps: $err"
done
