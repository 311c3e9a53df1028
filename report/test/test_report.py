#!/usr/bin/python3
"""Unit tests of the campaign report (report/edl_report.py) on synthetic ledgers.

    python3 report/test/test_report.py [--script build/bin/edl-report.py]
                                       [--terrain-sampler build/bin/edl-terrain-sample] [--keep DIR]

Builds ledgers with the batch schema (/work/logs/batch_spec.md, `edl batch`):
a Monte Carlo of 50 touchdowns drawn from a known 2-D normal (4 failed), a
5 x 4 grid study with a failed case and an infeasible one (output null), a
one-input grid and a list campaign; runs the script on them and checks the
pictures and the geometry functions. With --keep DIR the campaign folders
stay in DIR (to look at the pictures).
"""

import argparse
import importlib.util
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ARGS = argparse.Namespace(script=os.path.join(HERE, "..", "edl_report.py"), terrain_sampler=None, keep=None)

SCHEMA = """
CREATE TABLE campaign(id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL, file_path TEXT NOT NULL, file_text TEXT NOT NULL,
  scenario_path TEXT NOT NULL, seed INTEGER NOT NULL, mode TEXT NOT NULL, n_cases INTEGER NOT NULL,
  created_utc TEXT NOT NULL, max_attempts INTEGER NOT NULL, case_timeout_s REAL NOT NULL);
CREATE TABLE inputs(idx INTEGER PRIMARY KEY, key TEXT NOT NULL, kind TEXT NOT NULL, spec_json TEXT NOT NULL);
CREATE TABLE outputs(idx INTEGER PRIMARY KEY, name TEXT NOT NULL, spec_json TEXT NOT NULL);
CREATE TABLE cases(idx INTEGER PRIMARY KEY, seed INTEGER NOT NULL, params_json TEXT NOT NULL, grid_json TEXT,
  status TEXT NOT NULL, attempts INTEGER NOT NULL DEFAULT 0, host TEXT, started_utc TEXT, ended_utc TEXT,
  wall_s REAL, exit_code INTEGER, error TEXT, run_status TEXT, outputs_json TEXT);
CREATE TABLE attempts(case_idx INTEGER NOT NULL, attempt INTEGER NOT NULL, host TEXT NOT NULL, pid INTEGER,
  started_utc TEXT NOT NULL, ended_utc TEXT, status TEXT NOT NULL, exit_code INTEGER, error TEXT,
  PRIMARY KEY(case_idx, attempt));
CREATE TABLE hosts(name TEXT PRIMARY KEY, prefix TEXT NOT NULL, slots INTEGER NOT NULL, status TEXT NOT NULL,
  lost_utc TEXT, lost_reason TEXT);
"""

R_MARS = 3389.5e3
# The Monte Carlo's touchdown dispersion: a 2-D normal in east/north [m] about
# a site, major axis 30 deg north of east, sigmas 2000 m and 700 m.
SITE = (19.13, 326.78)
THETA = math.radians(30.0)
SIG = (2000.0, 700.0)
_ROT = np.array([[math.cos(THETA), -math.sin(THETA)], [math.sin(THETA), math.cos(THETA)]])
COV = _ROT @ np.diag([SIG[0] ** 2, SIG[1] ** 2]) @ _ROT.T

SCENARIO_SYNTHETIC = """\
name: report_test
seed: 7
planet: {preset: mars}
time: {dt_s: 0.01, max_time_s: 100}
vehicle:
  bodies:
    - name: lander
terrain:
  model: synthetic
  radius_km: 3389.7
  synthetic:
    fractal_sigma_m: 12
    fractal_coarsest_level: -4
    crater_density_per_km2: 0.01
    crater_d_max_m: 3000
"""


def load_module(path):
    spec = importlib.util.spec_from_file_location("edl_report", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def make_ledger(folder, mode, name, inputs, outputs, cases, scenario_path="/nonexistent/base.yaml"):
    """cases: list of dicts (seed, params, grid, status, outputs, error)."""
    os.makedirs(folder, exist_ok=True)
    db = sqlite3.connect(os.path.join(folder, "ledger.sqlite"))
    db.execute("PRAGMA journal_mode=WAL")
    db.executescript(SCHEMA)
    db.execute("INSERT INTO campaign VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
               (name, "/tmp/c.yaml", "# campaign\n", scenario_path, 42, mode, len(cases), "2024-01-01T00:00:00Z",
                3, 600.0))
    for i, (key, kind, spec) in enumerate(inputs):
        db.execute("INSERT INTO inputs VALUES (?, ?, ?, ?)", (i, key, kind, json.dumps(spec)))
    for i, o in enumerate(outputs):
        db.execute("INSERT INTO outputs VALUES (?, ?, ?)", (i, o, json.dumps({"expr": o})))
    for i, c in enumerate(cases):
        db.execute("INSERT INTO cases(idx, seed, params_json, grid_json, status, attempts, error, run_status, "
                   "outputs_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                   (i, c.get("seed", 1000 + i), json.dumps(c["params"]),
                    json.dumps(c["grid"]) if c.get("grid") is not None else None, c["status"],
                    1, c.get("error"), "ok" if c["status"] == "done" else "error",
                    json.dumps(c["outputs"]) if c.get("outputs") is not None else None))
    db.commit()
    return db


def montecarlo_cases(n=50, failed=(7, 19, 33, 41), seed=12345):
    rng = np.random.default_rng(seed)
    en = rng.multivariate_normal([0.0, 0.0], COV, size=n)
    cases = []
    for i in range(n):
        fpa = float(rng.normal(-14.06, 0.1))
        mass = float(rng.normal(585.3, 3.0))
        wind = float(rng.uniform(0.5, 1.5))
        e, nn = en[i]
        lat = SITE[0] + math.degrees(nn / R_MARS)
        lon = SITE[1] + math.degrees(e / (R_MARS * math.cos(math.radians(SITE[0]))))
        params = {"vehicle.bodies[0].initial_state.fpa_deg": fpa, "vehicle.bodies[0].mass_kg": mass,
                  "wind.scale": wind}
        if i in failed:
            cases.append({"params": params, "status": "failed", "error": "time.max_time_s reached"})
        else:
            cases.append({"params": params, "status": "done",
                          "outputs": {"touchdown_lat_deg": lat, "touchdown_lon_deg": lon,
                                      "peak_g": 16.0 + 8.0 * (fpa + 14.06) + rng.normal(0, 0.2),
                                      "touchdown_speed_mps": float(rng.normal(12.0, 1.5))}})
    return en, cases


def grid_cases(nx=5, ny=4, failed=(6,), infeasible=(13,)):
    xs = [-14.5 + 0.25 * i for i in range(nx)]
    ys = [570.0 + 10.0 * j for j in range(ny)]
    cases = []
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            idx = len(cases)
            params = {"vehicle.bodies[0].initial_state.fpa_deg": x, "vehicle.bodies[0].mass_kg": y}
            grid = {"vehicle.bodies[0].initial_state.fpa_deg": i, "vehicle.bodies[0].mass_kg": j}
            if idx in failed:
                cases.append({"params": params, "grid": grid, "status": "failed", "error": "service crashed"})
                continue
            lat = SITE[0] + 0.02 * i
            lon = SITE[1] + 0.03 * j
            peak = 12.0 + 3.0 * (x + 14.5) ** 2 + 0.05 * (y - 570.0)
            cases.append({"params": params, "grid": grid, "status": "done",
                          "outputs": {"peak_g": None if idx in infeasible else peak,
                                      "touchdown_lat_deg": lat, "touchdown_lon_deg": lon}})
    return xs, ys, cases


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.mod = load_module(ARGS.script)
        cls.tmp = ARGS.keep or tempfile.mkdtemp(prefix="edl_report_test_")
        os.makedirs(cls.tmp, exist_ok=True)

    @classmethod
    def tearDownClass(cls):
        if not ARGS.keep:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_script(self, *args):
        return subprocess.run([sys.executable, ARGS.script, *args], capture_output=True, text=True, timeout=120)

    def assert_pictures(self, folder, stems):
        rep = os.path.join(folder, "report")
        for stem in stems:
            for ext, magic in (("png", b"\x89PNG\r\n\x1a\n"), ("svg", b"<svg")):
                p = os.path.join(rep, f"{stem}.{ext}")
                self.assertTrue(os.path.isfile(p), p)
                self.assertGreater(os.path.getsize(p), 1000, p)
                with open(p, "rb") as f:
                    head = f.read(4096)
                if ext == "png":
                    self.assertTrue(head.startswith(magic), p)
                else:
                    self.assertIn(magic, head, p)
        with open(os.path.join(rep, "index.md"), encoding="utf-8") as f:
            index = f.read()
        for stem in stems:
            self.assertIn(f"({stem}.png)", index)
        return index

    # --- geometry, against analytic values

    def test_east_north_known_offset(self):
        m = self.mod
        e, n = m.east_north(SITE[0] + 1e-3, SITE[1], SITE[0], SITE[1], R_MARS)
        self.assertAlmostEqual(float(n), R_MARS * math.pi / 180 * 1e-3, delta=1e-9)
        self.assertAlmostEqual(float(e), 0.0, delta=1e-9)
        e, n = m.east_north(SITE[0], SITE[1] + 1e-3, SITE[0], SITE[1], R_MARS)
        self.assertAlmostEqual(float(e), R_MARS * math.cos(math.radians(SITE[0])) * math.pi / 180 * 1e-3, delta=1e-6)  # lon difference rounding: ~1e-14 deg
        self.assertAlmostEqual(float(n), 0.0, delta=1e-9)
        # Across the 0/360 seam: 359.999 to 0.001 deg is 0.002 deg east.
        e, _ = m.east_north(0.0, 0.001, 0.0, 359.999, R_MARS)
        self.assertAlmostEqual(float(e), R_MARS * math.pi / 180 * 2e-3, delta=1e-6)
        lat, lon = m.mean_lat_lon([0.0, 0.0], [359.999, 0.001])
        self.assertAlmostEqual(m.wrap180(lon - 0.0), 0.0, delta=1e-9)
        # The inverse.
        la, lo = m.lat_lon_of(1234.0, -567.0, SITE[0], SITE[1], R_MARS)
        e, n = m.east_north(la, lo, SITE[0], SITE[1], R_MARS)
        self.assertAlmostEqual(float(e), 1234.0, delta=1e-6)
        self.assertAlmostEqual(float(n), -567.0, delta=1e-6)

    def test_sigma_ellipse_analytic(self):
        m = self.mod
        for k in (1, 2, 3):
            a, b, ang = m.sigma_ellipse(COV, k)
            self.assertAlmostEqual(a, k * SIG[0], delta=1e-6 * k * SIG[0])
            self.assertAlmostEqual(b, k * SIG[1], delta=1e-6 * k * SIG[1])
            self.assertAlmostEqual(((ang - 30.0) + 90.0) % 180.0 - 90.0, 0.0, delta=1e-6)
        # The eigenvalues of the covariance, not the diagonal: a rotated diagonal.
        w = np.linalg.eigvalsh(COV)
        a, b, _ = m.sigma_ellipse(COV, 1)
        self.assertAlmostEqual(a * a, w[1], delta=1e-6 * w[1])
        self.assertAlmostEqual(b * b, w[0], delta=1e-6 * w[0])
        self.assertAlmostEqual(m.sigma_mass(1), 1 - math.exp(-0.5), delta=1e-12)
        self.assertAlmostEqual(m.sigma_mass(3), 0.988891003, delta=1e-8)

    def test_sample_covariance_of_the_montecarlo(self):
        # The points the Monte Carlo ledger holds, converted back: their sample
        # covariance is the one the script's ellipses use, close to COV (50 draws).
        m = self.mod
        en, cases = montecarlo_cases()
        done = [c for c in cases if c["status"] == "done"]
        lat = [c["outputs"]["touchdown_lat_deg"] for c in done]
        lon = [c["outputs"]["touchdown_lon_deg"] for c in done]
        lat0, lon0 = m.mean_lat_lon(lat, lon)
        e, n = m.east_north(lat, lon, lat0, lon0, R_MARS)
        keep = [i for i, c in enumerate(cases) if c["status"] == "done"]
        ref = np.cov(en[keep].T, ddof=1)
        np.testing.assert_allclose(m.sample_covariance(e, n), ref, rtol=2e-3, atol=50.0)
        # Within 35 % of the true sigmas (chi-square with 45 dof: about 3 sd).
        a, b, _ = m.sigma_ellipse(m.sample_covariance(e, n), 1)
        self.assertLess(abs(a / SIG[0] - 1), 0.35)
        self.assertLess(abs(b / SIG[1] - 1), 0.35)

    # --- whole runs

    def test_montecarlo_report(self):
        folder = os.path.join(self.tmp, "montecarlo")
        shutil.rmtree(folder, ignore_errors=True)
        _, cases = montecarlo_cases()
        inputs = [("vehicle.bodies[0].initial_state.fpa_deg", "normal", {"mean": -14.06, "sd": 0.1}),
                  ("vehicle.bodies[0].mass_kg", "normal", {"mean": 585.3, "sd": 3}),
                  ("wind.scale", "uniform", {"min": 0.5, "max": 1.5})]
        outputs = ["touchdown_lat_deg", "touchdown_lon_deg", "peak_g", "touchdown_speed_mps"]
        db = make_ledger(folder, "montecarlo", "pathfinder_mc_test", inputs, outputs, cases)
        if ARGS.terrain_sampler:
            case0 = os.path.join(folder, "cases", "000000")
            os.makedirs(case0)
            with open(os.path.join(case0, "scenario.yaml"), "w") as f:
                f.write(SCENARIO_SYNTHETIC)
        # The writer keeps its connection open (a campaign still running, WAL).
        db.execute("UPDATE cases SET status = 'running' WHERE idx = 49")
        db.commit()
        args = [folder] + (["--terrain-sampler", ARGS.terrain_sampler] if ARGS.terrain_sampler else [])
        p = self.run_script(*args)
        db.close()
        self.assertEqual(p.returncode, 0, p.stderr)
        stems = ["dispersion"] + [f"hist_{o}" for o in outputs] + [f"scatter_{o}" for o in outputs]
        index = self.assert_pictures(folder, stems)
        self.assertIn("45 done, 4 failed, 1 running", index)
        self.assertIn("Mahalanobis", index)
        if ARGS.terrain_sampler:
            self.assertIn("shaded relief", index)
            self.assertIn("terrain (synthetic", index)

    def test_montecarlo_without_landing_outputs(self):
        folder = os.path.join(self.tmp, "montecarlo_no_site")
        shutil.rmtree(folder, ignore_errors=True)
        _, cases = montecarlo_cases(n=12, failed=(3,))
        for c in cases:
            if c.get("outputs"):
                c["outputs"] = {"peak_g": c["outputs"]["peak_g"]}
        make_ledger(folder, "montecarlo", "mc_no_site", [("wind.scale", "uniform", {})], ["peak_g"], cases).close()
        p = self.run_script(folder)
        self.assertEqual(p.returncode, 0, p.stderr)
        index = self.assert_pictures(folder, ["hist_peak_g", "scatter_peak_g"])
        self.assertIn("landing dispersion skipped", index)
        self.assertFalse(os.path.exists(os.path.join(folder, "report", "dispersion.png")))

    def test_grid_report(self):
        folder = os.path.join(self.tmp, "grid")
        shutil.rmtree(folder, ignore_errors=True)
        xs, ys, cases = grid_cases()
        inputs = [("vehicle.bodies[0].initial_state.fpa_deg", "grid", {"values": xs}),
                  ("vehicle.bodies[0].mass_kg", "grid", {"values": ys})]
        make_ledger(folder, "grid", "grid_test", inputs, ["peak_g", "touchdown_lat_deg", "touchdown_lon_deg"],
                    cases).close()
        p = self.run_script(folder)
        self.assertEqual(p.returncode, 0, p.stderr)
        index = self.assert_pictures(folder, ["grid_peak_g", "sites"])
        self.assertIn("2 failed or infeasible", index)
        self.assertIn("service crashed", index)
        # Another output; a wrong name is refused naming the outputs.
        p = self.run_script(folder, "--output", "touchdown_lat_deg")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assert_pictures(folder, ["grid_touchdown_lat_deg"])
        self.assertFalse(os.path.exists(os.path.join(folder, "report", "grid_peak_g.png")))
        p = self.run_script(folder, "--output", "nope")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no such output", p.stderr)
        self.assertIn("peak_g", p.stderr)

    def test_grid_one_input_and_list(self):
        folder = os.path.join(self.tmp, "grid1")
        shutil.rmtree(folder, ignore_errors=True)
        cases = []
        for i, v in enumerate([0.8, 0.9, 1.0, 1.1, 1.2]):
            st = "failed" if i == 3 else "done"
            cases.append({"params": {"atmosphere.density_factor": v}, "grid": {"atmosphere.density_factor": i},
                          "status": st, "outputs": {"peak_g": 15 + 4 * v} if st == "done" else None})
        make_ledger(folder, "grid", "grid1_test", [("atmosphere.density_factor", "grid", {})], ["peak_g"],
                    cases).close()
        p = self.run_script(folder)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assert_pictures(folder, ["grid_peak_g"])

        folder = os.path.join(self.tmp, "list")
        shutil.rmtree(folder, ignore_errors=True)
        cases = []
        for i, name in enumerate(["nominal", "heavy", "light", "steep", "shallow", "windy"]):
            st = "failed" if i == 4 else "done"
            cases.append({"params": {"case": name}, "status": st,
                          "outputs": {"peak_g": 14 + i, "touchdown_speed_mps": 10 + 0.5 * i} if st == "done" else None})
        make_ledger(folder, "list", "list_test", [("case", "list", {})], ["peak_g", "touchdown_speed_mps"],
                    cases).close()
        p = self.run_script(folder)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assert_pictures(folder, ["list_outputs"])

    def test_no_ledger_is_a_clear_error(self):
        folder = os.path.join(self.tmp, "empty")
        os.makedirs(folder, exist_ok=True)
        p = self.run_script(folder)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no ledger.sqlite", p.stderr)
        self.assertIn(folder, p.stderr)
        self.assertNotIn("Traceback", p.stderr)
        p = self.run_script(os.path.join(self.tmp, "does_not_exist"))
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no such folder", p.stderr)
        # A file that is not a ledger.
        with open(os.path.join(folder, "ledger.sqlite"), "w") as f:
            f.write("not a database")
        p = self.run_script(folder)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("edl-report:", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--script", default=ARGS.script)
    ap.add_argument("--terrain-sampler", default=None)
    ap.add_argument("--keep", default=None, help="keep the campaign folders here")
    ARGS, rest = ap.parse_known_args()
    ARGS.script = os.path.abspath(ARGS.script)
    if ARGS.keep:
        ARGS.keep = os.path.abspath(ARGS.keep)
    if ARGS.terrain_sampler:
        ARGS.terrain_sampler = os.path.abspath(ARGS.terrain_sampler)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
