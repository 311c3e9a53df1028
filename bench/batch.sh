#!/usr/bin/env bash
# The batch launcher's costs (issue 12), each against a baseline measured in
# the same run:
#   1. per-case overhead: N cases that do nothing (the dragless-sphere check
#      case cut at one step) through `edl batch` on one slot, against the
#      same N `edl run` command lines run one after the other from this
#      script; overhead = (batch wall - direct wall) / N.
#   2. throughput: M Pathfinder cases cut at 30 s of flight (3,000 steps) on
#      1 and on 2 local slots; efficiency = T(1 slot) / (2 T(2 slots)).
#   bash bench/batch.sh [N] [M]   (from the repository root, after building)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=$PWD/build/bin
N=${1:-100}
M=${2:-20}
OUT=$(mktemp -d /tmp/edl-bench-batch.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
now() { date +%s.%N; }
cat > "$OUT/nothing.yaml" <<YAML
name: nothing
scenario: $PWD/scenarios/checkcases/case01_dragless_sphere.yaml
seed: 1
set: {run.publish: none, end.time_s: 0.01}
vary:
  grid:
    - {key: seed_placeholder_unused, values: [0]}
outputs:
  - {name: steps, summary: steps}
YAML
# A grid over a harmless key: the initial altitude, N values.
python3 - "$OUT/nothing.yaml" "$N" <<'PY'
import sys
p, n = sys.argv[1], int(sys.argv[2])
s = open(p).read().replace("    - {key: seed_placeholder_unused, values: [0]}",
    "    - key: vehicle.bodies[0].initial_state.alt_m\n      from: 9000\n      to: 9100\n      count: %d" % n)
open(p, "w").write(s)
PY
"$BIN/edl" batch --check "$OUT/nothing.yaml" > /dev/null
t0=$(now)
"$BIN/edl" batch "$OUT/nothing.yaml" --out "$OUT/b" --slots 1 > /dev/null
t1=$(now)
# The same command lines, direct (the varied value read from the ledger
# first, so the loop runs nothing but edl run).
sqlite3 -batch "$OUT/b/ledger.sqlite" \
  "SELECT json_extract(params_json, '\$.\"vehicle.bodies[0].initial_state.alt_m\"') FROM cases ORDER BY idx" > "$OUT/alts.txt"
mapfile -t alts < "$OUT/alts.txt"
t2=$(now)
for i in "${!alts[@]}"; do
  "$BIN/edl" run "$PWD/scenarios/checkcases/case01_dragless_sphere.yaml" --out "$OUT/d/$i" --single-process \
    --set run.publish=none --set end.time_s=0.01 --set "vehicle.bodies[0].initial_state.alt_m=${alts[$i]}" --set seed=1 > /dev/null
done
t3=$(now)
[[ ${#alts[@]} == "$N" ]] || { echo "expected $N cases, read ${#alts[@]}"; exit 1; }
python3 - "$t0" "$t1" "$t2" "$t3" "$N" <<'PY'
import sys
t0, t1, t2, t3, n = map(float, sys.argv[1:6])
batch, direct = t1 - t0, t3 - t2
print(f"1. {int(n)} cases that do nothing: edl batch {batch:.2f} s ({batch / n * 1000:.1f} ms a case), "
      f"the same edl run commands direct {direct:.2f} s ({direct / n * 1000:.1f} ms a case); "
      f"launcher overhead {(batch - direct) / n * 1000:.1f} ms a case (target <= 50)")
PY
cat > "$OUT/pf.yaml" <<YAML
name: throughput
scenario: $PWD/scenarios/pathfinder.yaml
seed: 9
cases: $M
set: {run.publish: none, end.on: time, end.time_s: 30}
vary:
  montecarlo:
    - key: vehicle.bodies[0].initial_state.fpa_deg
      normal: {mean: -14.061, sigma: 0.03}
outputs:
  - {name: alt_m, column: entry_vehicle.alt_m}
YAML
t0=$(now)
"$BIN/edl" batch "$OUT/pf.yaml" --out "$OUT/p1" --slots 1 > /dev/null
t1=$(now)
"$BIN/edl" batch "$OUT/pf.yaml" --out "$OUT/p2" --slots 2 > /dev/null
t2=$(now)
cmp -s "$OUT/p1/results.csv" "$OUT/p2/results.csv" || echo "WARNING: results differ between 1 and 2 slots"
python3 - "$t0" "$t1" "$t2" "$M" "$(nproc)" <<'PY'
import sys
t0, t1, t2, m, cores = map(float, sys.argv[1:6])
a, b = t1 - t0, t2 - t1
print(f"2. {int(m)} Pathfinder cases of 3,000 steps: 1 slot {a:.2f} s ({m / a * 3600:.0f} cases/h), "
      f"2 slots {b:.2f} s ({m / b * 3600:.0f} cases/h); speed-up {a / b:.2f}, efficiency {a / (2 * b):.2f} ({int(cores)} cores)")
PY
