#!/usr/bin/env bash
# Pointing in body axes: the Pathfinder descent with the terrain server, the
# radar altimeter's boresight fixed in the lander's body axes 15 deg off its
# x axis (boresight_B), over a smooth sphere (the synthetic terrain with no
# relief: fractal, craters and rocks off), so the true slant range has a
# closed form. For every valid reading, the beam direction in local NED is
# rebuilt from the lander's telemetry attitude (3-2-1 yaw/pitch/roll), and the
# ray from the lander's altitude along it meets the sphere at
#   r = (Rs + h) cos(theta) - sqrt(Rs^2 - (Rs + h)^2 sin^2(theta)),
# theta the beam's angle from the local down, Rs the surface radius, h the
# height above it. The altimeter's true range must agree to 1 cm + 1e-5 r
# (the ray's bisection is 1 mm; the heights are stored as floats), and must
# differ clearly from what a nadir beam (h) would give: the attitude is used.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
mkdir -p "$WORK/s"
cp scenarios/pathfinder_sequence.yaml "$WORK/s/"
ln -s "$SRC/scenarios/data" "$WORK/s/data"
sed 's|^      boresight_L: \[0, 0, 1\].*$|      boresight_B: [0.96592582628907, 0, 0.25881904510252]  # 15 deg from x toward +z|' \
  scenarios/pathfinder_terrain.yaml > "$WORK/s/body.yaml"
grep -q "boresight_B" "$WORK/s/body.yaml" || fail "could not set boresight_B in the scenario copy"
"$BIN/edl" run "$WORK/s/body.yaml" --out "$WORK/b" \
  --set terrain.synthetic.fractal_sigma_m=0 --set terrain.synthetic.craters=false \
  --set terrain.synthetic.rocks=false > "$WORK/b.txt" 2>&1 || { cat "$WORK/b.txt"; fail "edl run exited non-zero"; }
S="$WORK/b/summary.json"
[[ $(json "$S" "j['status']") == ok ]] || fail "status not ok"
[[ $(json "$S" "j['end_reason']") == touchdown ]] || fail "did not end at touchdown"
[[ $(json "$WORK/b/terrain_report.json" "j['instruments'][0]['unanswered']") == 0 ]] || fail "unanswered queries"
python3 - "$WORK/b/telemetry/radar_altimeter.csv" "$WORK/b/telemetry/lander.csv" <<'PY' || fail "altimeter range disagrees with the body-axes beam"
import csv, math, sys
alt = list(csv.DictReader(open(sys.argv[1])))
veh = list(csv.DictReader(open(sys.argv[2])))
Rs = 3389.7e3                       # terrain.radius_km of the scenario
bB = (math.cos(math.radians(15)), 0.0, math.sin(math.radians(15)))
def rot(yaw, pitch, roll):          # R_LB = Rz(yaw) Ry(pitch) Rx(roll)
    cy, sy, cp, sp, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
    return [[cy*cp, cy*sp*sr - sy*cr, cy*sp*cr + sy*sr],
            [sy*cp, sy*sp*sr + cy*cr, sy*sp*cr - cy*sr],
            [-sp, cp*sr, cp*cr]]
n, worst, off_min, off_max, nadir_diff = 0, 0.0, 90.0, 0.0, 0.0
for a, v in zip(alt, veh):
    assert a['t_s'] == v['t_s'], (a['t_s'], v['t_s'])
    h = float(v['agl_m'])
    if a['valid'] != '1' or h <= 0.0:   # at touchdown the ray starts below the ground
        continue
    R = rot(*(math.radians(float(v[k])) for k in ('yaw_deg', 'pitch_deg', 'roll_deg')))
    down = sum(R[2][j] * bB[j] for j in range(3))
    th = math.acos(max(-1.0, min(1.0, down)))
    r = (Rs + h) * math.cos(th) - math.sqrt(Rs**2 - (Rs + h)**2 * math.sin(th)**2)
    tr = float(a['true_range_m'])
    n += 1
    e = abs(tr - r) / (0.01 + 1e-5 * r)
    worst = max(worst, e)
    off_min, off_max = min(off_min, math.degrees(th)), max(off_max, math.degrees(th))
    nadir_diff = max(nadir_diff, abs(tr - h))
print(f"{n} valid readings, beam {off_min:.2f}..{off_max:.2f} deg off nadir, worst error {worst:.3f} of the allowance, "
      f"largest departure from a nadir beam {nadir_diff:.1f} m")
sys.exit(0 if n > 1000 and worst < 1.0 and off_min > 5.0 and nadir_diff > 10.0 else 1)
PY
pass "body-axes boresight: the altimeter follows the lander's attitude"
