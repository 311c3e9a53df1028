#!/usr/bin/env bash
# Lockstep speed of the full six-process loop against the DDS floor, measured
# in the same run, and a paced 50 Hz real-time run's overrun count.
#   bash bench/lockstep.sh [SIM_SECONDS]     (from the repository root, after building)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin
SIM=${1:-100}
OUT=$(mktemp -d /tmp/edl-bench.XXXXXX)
HOPS=3   # tick -> environment -> (atmosphere) dynamics -> (state, ack) orchestrator
echo "floor: bare DDS round trip between two processes (5000 samples)"
FLOOR=$($BIN/edl_bench_dds_roundtrip 201 5000)
echo "  $FLOOR"
STEPS=$(python3 -c "print(int($SIM / 0.01) + 1)")
echo "idealised floor: the step protocol's six bare processes (no model work), $STEPS steps"
PROTO=$($BIN/edl_bench_protocol 202 "$STEPS")
echo "  $PROTO"
echo "full loop: six processes, Pathfinder entry, ${SIM} s simulated at dt 0.01 s"
$BIN/edl run scenarios/pathfinder.yaml --set end.on=time --set end.time_s=$SIM --out $OUT/loop > /dev/null
echo "single process: the same"
$BIN/edl run scenarios/pathfinder.yaml --set end.on=time --set end.time_s=$SIM --single-process --out $OUT/single > /dev/null
echo "paced: 50 Hz (dt 0.02 s) at real time for 60 s"
$BIN/edl run scenarios/pathfinder.yaml --set time.dt_s=0.02 --set end.on=time --set end.time_s=60 --rate 1 --out $OUT/paced > /dev/null
python3 - "$OUT" "$FLOOR" "$HOPS" "$PROTO" <<'PY'
import json, sys
out, floor, hops, proto = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3]), json.loads(sys.argv[4])
loop = json.load(open(out + "/loop/summary.json"))
single = json.load(open(out + "/single/summary.json"))
paced = json.load(open(out + "/paced/summary.json"))
step_us = 1e6 / loop["steps_per_s"]
hop_us = floor["median_us"] / 2
print(f"six-process loop:   {loop['steps_per_s']:.0f} steps/s ({step_us:.0f} us/step, {loop['steps']} steps)")
print(f"single process:     {single['steps_per_s']:.0f} steps/s")
print(f"floor:              {floor['median_us']:.0f} us round trip = {hop_us:.0f} us per hop; {hops} hops/step -> {hops*hop_us:.0f} us")
print(f"ratio step/(hops x hop): {step_us/(hops*hop_us):.2f} (target <= 3)")
print(f"round trips per step:   {step_us/floor['median_us']:.2f} (issue 11 target <= 2.0)")
print(f"idealised floor:        {proto['steps_per_s']:.0f} steps/s ({proto['us_per_step']:.0f} us/step, "
      f"{proto['us_per_step']/floor['median_us']:.2f} round trips); real loop at "
      f"{100*loop['steps_per_s']/proto['steps_per_s']:.0f} % of it (issue 11 target >= 90 %)")
print(f"paced 50 Hz x 60 s: {paced['overruns']} overruns of {paced['steps']} steps, max lateness {paced['max_lateness_s']*1e3:.2f} ms")
PY
rm -rf "$OUT"
