#!/usr/bin/python3
"""Unit tests of edl-terrain-sample against analytic terrain.

    python3 report/test/test_terrain_sample.py --terrain-sampler build/bin/edl-terrain-sample

Sphere: every height is terrain.height_m. Tangent plane at a site: the height
where the radial line meets the plane, (R + h) / cos(angle from site) - R
(services/terrain/README.md). Also: the planet radius in the header, the
synthetic terrain is the same for the same seed and differs for another,
and bad inputs are clear errors with a non-zero exit status.
"""

import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ARGS = argparse.Namespace(terrain_sampler=None)

BASE = """\
name: sample_test
{seed}
planet: {planet}
time: {{dt_s: 0.01, max_time_s: 100}}
vehicle:
  bodies:
    - name: lander
terrain: {terrain}
"""


def scenario(folder, name, terrain, planet="{preset: mars}", seed="seed: 3"):
    p = os.path.join(folder, name)
    with open(p, "w") as f:
        f.write(BASE.format(terrain=terrain, planet=planet, seed=seed))
    return p


def parse(text):
    info, rows = {}, []
    for line in text.splitlines():
        if line.startswith("#"):
            k, _, v = line[1:].strip().partition("=")
            info[k] = v
        elif line and not line.startswith("lat_deg"):
            la, lo, h = line.split(",")
            rows.append((float(la), float(lo), float(h)))
    return info, rows


def central_angle(lat1, lon1, lat2, lon2):
    p1, p2 = math.radians(lat1), math.radians(lat2)
    dl = math.radians(lon2 - lon1)
    c = math.sin(p1) * math.sin(p2) + math.cos(p1) * math.cos(p2) * math.cos(dl)
    return math.acos(max(-1.0, min(1.0, c)))


class TerrainSampleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="edl_terrain_sample_test_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_sampler(self, *args):
        return subprocess.run([ARGS.terrain_sampler, *args], capture_output=True, text=True, timeout=60)

    def sample(self, path, *args):
        p = self.run_sampler(path, *args)
        self.assertEqual(p.returncode, 0, p.stderr)
        return parse(p.stdout)

    def test_sphere(self):
        path = scenario(self.tmp, "sphere.yaml", "{model: sphere, height_m: -1234.5}")
        info, rows = self.sample(path, "--lat", "-10", "10", "--lon", "100", "120", "--size", "5", "7")
        self.assertEqual(info["model"], "sphere")
        self.assertEqual(info["relief"], "0")
        self.assertAlmostEqual(float(info["reference_radius_m"]), 3389.5e3, delta=1e-3)
        self.assertEqual(len(rows), 35)
        # Latitude-major, longitude fastest, both inclusive of the ends.
        self.assertEqual((rows[0][0], rows[0][1]), (-10.0, 100.0))
        self.assertEqual(rows[1][0], -10.0)
        self.assertAlmostEqual(rows[1][1], 100.0 + 20.0 / 6, delta=1e-9)  # printed to 1e-9 deg
        self.assertEqual((rows[-1][0], rows[-1][1]), (10.0, 120.0))
        for _, _, h in rows:
            self.assertAlmostEqual(h, -1234.5, delta=1e-4)

    def test_plane(self):
        R = 3396.0e3
        h0 = 250.0
        site = (-4.5, 137.4)
        path = scenario(self.tmp, "plane.yaml",
                        f"{{model: plane, site_lat_deg: {site[0]}, site_lon_deg: {site[1]}, height_m: {h0}}}",
                        planet=f"{{preset: mars, sphere_radius_m: {R}}}")
        info, rows = self.sample(path, "--lat", "-9.5", "0.5", "--lon", "132.4", "142.4", "--size", "11", "11")
        self.assertAlmostEqual(float(info["reference_radius_m"]), R, delta=1e-3)
        self.assertEqual(len(rows), 121)
        seen_site = False
        for la, lo, h in rows:
            ang = central_angle(site[0], site[1], la, lo)
            expect = (R + h0) / math.cos(ang) - R
            self.assertAlmostEqual(h, expect, delta=1e-3 + 1e-9 * abs(expect), msg=f"at {la}, {lo}")
            if abs(la - site[0]) < 1e-9 and abs(lo - site[1]) < 1e-9:
                seen_site = True
                self.assertAlmostEqual(h, h0, delta=1e-4)
        self.assertTrue(seen_site)
        # 5 deg off the site the plane is (R + h) (1 / cos 5deg - 1) above it: ~13 km.
        corner = [r for r in rows if abs(r[0] - 0.5) < 1e-9 and abs(r[1] - 137.4) < 1e-9][0]
        self.assertAlmostEqual(corner[2], (R + h0) / math.cos(math.radians(5.0)) - R, delta=1e-3)

    def test_synthetic_seeded(self):
        terrain = "{model: synthetic, radius_km: 3389.7, synthetic: {fractal_coarsest_level: -4}}"
        path = scenario(self.tmp, "synthetic.yaml", terrain)
        box = ["--lat", "19.0", "19.05", "--lon", "326.7", "326.75", "--size", "24", "24"]
        info, a = self.sample(path, *box)
        self.assertEqual(info["model"], "synthetic")
        self.assertEqual(info["relief"], "1")
        self.assertEqual(info["seed"], "3")  # the scenario's seed
        # Grid spacing 128.6 m north, 121.6 m east: the coarsest level whose
        # spacing (1024 m / 2^L) is at most 121.6 m is level 4 (64 m).
        self.assertEqual(info["level"], "4")
        self.assertAlmostEqual(float(info["spacing_m"]), 121.6, delta=0.5)
        hs = [h for _, _, h in a]
        self.assertTrue(all(math.isfinite(h) for h in hs))
        self.assertGreater(max(hs) - min(hs), 1.0)  # relief
        self.assertLess(abs(sum(hs) / len(hs) - 200.0), 2000.0)  # about the 200 m plains
        _, b = self.sample(path, *box, "--seed", "3")
        self.assertEqual(a, b)
        _, c = self.sample(path, *box, "--seed", "4")
        self.assertNotEqual([h for _, _, h in a], [h for _, _, h in c])
        info, _ = self.sample(path, *box, "--level", "run")
        self.assertEqual(info["level"], "14")
        info, _ = self.sample(path, "--info")
        self.assertAlmostEqual(float(info["nominal_height_m"]), 200.0, delta=1e-6)

    def test_errors(self):
        sphere = scenario(self.tmp, "sphere2.yaml", "{model: sphere}")
        p = self.run_sampler(os.path.join(self.tmp, "missing.yaml"), "--info")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("edl-terrain-sample:", p.stderr)
        self.assertIn("missing.yaml", p.stderr)
        bad = scenario(self.tmp, "bad.yaml", "{model: moon_cheese}")
        p = self.run_sampler(bad, "--info")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("terrain.model", p.stderr)
        p = self.run_sampler(sphere, "--lat", "10", "0", "--lon", "0", "1", "--size", "3", "3")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("MIN < MAX", p.stderr)
        p = self.run_sampler(sphere, "--lat", "0", "1")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--size", p.stderr)
        p = self.run_sampler(sphere, "--lat", "0", "1", "--lon", "0", "1", "--size", "1", "99999")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--size", p.stderr)
        p = self.run_sampler(sphere, "--lat", "0", "1", "--lon", "0", "1", "--size", "3", "3", "--level", "5")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("synthetic", p.stderr)
        for p in (self.run_sampler(bad, "--info"), self.run_sampler(sphere, "--lat", "10", "0")):
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--terrain-sampler", required=True)
    ARGS, rest = ap.parse_known_args()
    ARGS.terrain_sampler = os.path.abspath(ARGS.terrain_sampler)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
