#!/usr/bin/env bash
# The cost of one case in process (`edl run --single-process`, run.publish
# none): the Pathfinder scenario to touchdown with every service (dynamics,
# environment, terrain, instruments, state machine) and the recording, against
# the physics alone measured in the same run (BM_PathfinderEntry with the
# scenario's integrator, rk4 10 ms x 10 sub-steps, full BodyState: the
# dynamics and the atmosphere only, no services, no recording).
#   bash bench/in_process.sh [CASES] [SCENARIO]   (from the repository root, after building)
# Prints, per case, the wall time of the whole `edl run` command (start-up,
# validation, outputs and summary included) and its CPU time, then the
# median, the ratio to the physics, and cases per hour per core (one case
# uses one core: 3600 / CPU seconds of a case).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin
N=${1:-20}
SCEN=${2:-scenarios/pathfinder.yaml}
OUT=$(mktemp -d /tmp/edl-bench-inproc.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
echo "physics alone: BM_PathfinderEntry/0/10000/10/1 (3 repetitions)"
$BIN/edl_bench_pathfinder --benchmark_filter='BM_PathfinderEntry/0/10000/10/1/' --benchmark_repetitions=3 \
  --benchmark_format=json > "$OUT/bm.json" 2> /dev/null
echo "$N cases in process: $SCEN --single-process --set run.publish=none"
for i in $(seq 1 "$N"); do
  /usr/bin/time -f "%e %U %S" -o "$OUT/time.$i" \
    $BIN/edl run "$SCEN" --single-process --set run.publish=none --set seed="$i" --out "$OUT/case$i" > /dev/null
done
python3 - "$OUT" "$N" <<'PY'
import json, statistics, sys
out, n = sys.argv[1], int(sys.argv[2])
bm = json.load(open(out + "/bm.json"))
runs = [b for b in bm["benchmarks"] if b.get("run_type") == "iteration"]
phys = statistics.median(b["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]] for b in runs)
walls, cpus, loops = [], [], []
for i in range(1, n + 1):
    e, u, s = (float(x) for x in open(f"{out}/time.{i}").read().split())
    j = json.load(open(f"{out}/case{i}/summary.json"))
    assert j["status"] == "ok", j["error"]
    walls.append(e); cpus.append(u + s); loops.append(j["loop_wall_s"])
    print(f"  case {i:2d}: wall {e:.3f} s, cpu {u + s:.3f} s, stepping loop {j['loop_wall_s']:.3f} s, {j['steps']} steps, {j['end_reason']}")
w = statistics.median(walls)
print(f"physics alone (median of 3): {phys:.3f} s")
print(f"case wall: median {w:.3f} s, min {min(walls):.3f}, max {max(walls):.3f}; stepping loop median {statistics.median(loops):.3f} s")
print(f"case / physics: {w / phys:.2f} (target <= 1.5); case wall target <= 1.0 s")
print(f"cases per hour per core: {3600 / statistics.mean(cpus):.0f} (mean cpu {statistics.mean(cpus):.3f} s per case)")
PY
