#!/usr/bin/env python3
"""Thin a run's telemetry of one body into a nominal trajectory file for the
terrain server's Oracle (terrain.server.nominal; services/terrain/README.md).

    python3 tools/nominal_trajectory.py RUN_DIR BODY [--every S] [--out FILE]

Keeps the columns the Oracle reads (t_s, x/y/z, vx/vy/vz inertial, lat/lon,
yaw/pitch/roll) at one row every S seconds of simulated time (default 0.5),
plus the last row, and writes them with a header saying where they came from.
"""
import argparse
import csv
import os
import sys

COLUMNS = ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps",
           "lat_deg", "lon_deg", "yaw_deg", "pitch_deg", "roll_deg"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("body")
    ap.add_argument("--every", type=float, default=0.5)
    ap.add_argument("--out")
    a = ap.parse_args()
    if not a.every > 0:
        sys.exit("nominal_trajectory: --every must be > 0")
    path = os.path.join(a.run, "telemetry", a.body + ".csv")
    try:
        rows = list(csv.DictReader(open(path)))
    except OSError as e:
        sys.exit(f"nominal_trajectory: {path}: {e.strerror}")
    if not rows:
        sys.exit(f"nominal_trajectory: {path}: no rows")
    missing = [c for c in COLUMNS if c not in rows[0]]
    if missing:
        sys.exit(f"nominal_trajectory: {path}: no column(s) {', '.join(missing)}")
    keep, next_t = [], None
    for r in rows:
        t = float(r["t_s"])
        if next_t is None or t >= next_t - 1e-9:
            keep.append(r)
            next_t = t + a.every
    if keep[-1] is not rows[-1]:
        keep.append(rows[-1])
    out = open(a.out, "w") if a.out else sys.stdout
    scenario = os.path.join(a.run, "scenario.yaml")
    origin = open(scenario).readline().strip().replace("# resolved from ", "a run of ") if os.path.exists(scenario) else a.run
    out.write(f"# nominal trajectory of body '{a.body}', every {a.every:g} s, from {origin}\n")
    out.write(f"# (tools/nominal_trajectory.py {a.run} {a.body} --every {a.every:g})\n")
    out.write(",".join(COLUMNS) + "\n")
    for r in keep:
        out.write(",".join(r[c] for c in COLUMNS) + "\n")


if __name__ == "__main__":
    main()
