#!/usr/bin/python3
"""edl report: the pictures of a batch campaign, read from its ledger.

    edl-report.py DIR [--output NAME] [--terrain-sampler PATH]

DIR is a campaign folder written by `edl batch` (DIR/ledger.sqlite). The
ledger is opened read-only, so the report can be made while the campaign is
still running; it shows the cases ended so far. Writes DIR/report/*.png,
*.svg and DIR/report/index.md (one line per picture). See report/README.md.

Monte Carlo: the landing dispersion (outputs touchdown_lat_deg and
touchdown_lon_deg) in a local east/north frame about the mean with the 1, 2
and 3-sigma ellipses of the sample covariance, over the terrain's shaded
relief and contours (DEM or synthetic terrain, evaluated by
edl-terrain-sample); a histogram per output; each output against each
varied input. Grid study: filled contours of one output over the grid
(two varied inputs) or a line (one), failed or infeasible cases marked with
an x. List: each output against the case index.

Sigma ellipses: the k-sigma ellipse is the contour at Mahalanobis distance k
of the 2-D normal with the sample mean and covariance (ddof = 1): semi-axes
k * sqrt(eigenvalues of the covariance), along its eigenvectors. For a 2-D
normal it holds 1 - exp(-k^2 / 2) of the probability: 39.3 % (1 sigma),
86.5 % (2 sigma), 98.9 % (3 sigma).
"""

import argparse
import datetime
import json
import math
import os
import re
import sqlite3
import subprocess
import sys
import tempfile
import urllib.parse

try:
    import numpy as np
    import matplotlib
except ImportError as _e:  # not Debian's python3, or the packages are missing
    sys.exit(f"edl-report: {_e.name} is missing for {sys.executable}: the report needs Debian's python3-numpy and "
             f"python3-matplotlib (deploy/install-deps.sh) and /usr/bin/python3")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LightSource  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

MARS_RADIUS_M = 3389.5e3
LAT_OUTPUT = "touchdown_lat_deg"
LON_OUTPUT = "touchdown_lon_deg"
SIGMAS = (1, 2, 3)
RELIEF_MAX_SIDE = 220          # samples on the long side of the relief grid
SAMPLER_TIMEOUT_S = 120
PNG_DPI = 150
RELIEF_CONTOUR_COLOR = "#6b4f2a"
CONTOUR_MAX_LINES = 12          # relief contours crossed by a grid row, on average, at most
# Files this script writes into DIR/report (older ones not rewritten are removed).
OWN_PREFIXES = ("dispersion", "hist_", "scatter_", "grid_", "list_", "sites")


_UMASK = os.umask(0o022)
os.umask(_UMASK)


class ReportError(Exception):
    """A clear, user-facing error: printed as 'edl-report: ...', exit 1."""


# ----------------------------------------------------------------- geometry


def wrap180(x):
    """Angles [deg] into [-180, 180)."""
    return (np.asarray(x, dtype=float) + 180.0) % 360.0 - 180.0


def mean_lat_lon(lat_deg, lon_deg):
    """Mean latitude and longitude [deg]; longitudes unwrapped about the first
    point, so a dispersion across the 0/360 seam has a sensible mean; the mean
    is returned in the convention (branch) of the first point."""
    lat = np.asarray(lat_deg, dtype=float)
    lon = np.asarray(lon_deg, dtype=float)
    ref = lon[0]
    return float(lat.mean()), float(ref + wrap180(lon - ref).mean())


def east_north(lat_deg, lon_deg, lat0_deg, lon0_deg, radius_m):
    """Local east/north [m] about (lat0, lon0) on a sphere of radius_m:
    the equirectangular projection at lat0, north = R dlat,
    east = R cos(lat0) dlon (dlon wrapped into [-180, 180) deg). Over a
    landing ellipse (tens of km) it differs from the tangent plane by well
    under 0.1 %."""
    lat = np.asarray(lat_deg, dtype=float)
    lon = np.asarray(lon_deg, dtype=float)
    n = radius_m * np.radians(lat - lat0_deg)
    e = radius_m * math.cos(math.radians(lat0_deg)) * np.radians(wrap180(lon - lon0_deg))
    return e, n


def lat_lon_of(e_m, n_m, lat0_deg, lon0_deg, radius_m):
    """Inverse of east_north."""
    lat = lat0_deg + np.degrees(np.asarray(n_m, dtype=float) / radius_m)
    lon = lon0_deg + np.degrees(np.asarray(e_m, dtype=float) / (radius_m * math.cos(math.radians(lat0_deg))))
    return lat, lon


def sample_covariance(x, y):
    """2x2 sample covariance (ddof = 1) of the points (x, y)."""
    return np.cov(np.vstack([np.asarray(x, float), np.asarray(y, float)]), ddof=1)


def sigma_ellipse(cov, k):
    """The k-sigma ellipse of a 2-D normal of covariance cov: the contour at
    Mahalanobis distance k. Returns (semi_major, semi_minor, angle_deg), the
    angle of the major axis counter-clockwise from the first (x, east) axis.
    Semi-axes are k * sqrt(eigenvalues); angle in [-90, 90)."""
    cov = np.asarray(cov, dtype=float)
    w, v = np.linalg.eigh(cov)  # ascending eigenvalues
    w = np.clip(w, 0.0, None)
    major = v[:, 1]
    angle = math.degrees(math.atan2(major[1], major[0]))
    angle = angle - 180.0 * math.floor((angle + 90.0) / 180.0)  # the axis, not a direction: [-90, 90)
    return k * math.sqrt(w[1]), k * math.sqrt(w[0]), angle


def sigma_mass(k):
    """Probability inside the k-sigma ellipse of a 2-D normal: 1 - exp(-k^2/2)."""
    return 1.0 - math.exp(-0.5 * k * k)


def fraction_inside(x, y, cov, k):
    """Fraction of the points (about their mean) inside the k-sigma ellipse."""
    d = np.vstack([np.asarray(x, float), np.asarray(y, float)])
    d = d - d.mean(axis=1, keepdims=True)
    m2 = np.einsum("in,ij,jn->n", d, np.linalg.pinv(cov), d)
    return float(np.mean(m2 <= k * k))


# ------------------------------------------------------------------- ledger


class Case:
    __slots__ = ("idx", "seed", "params", "grid", "status", "error", "run_status", "outputs", "run_dir")

    def value(self, name):
        """The output's value if the case is done and it is a finite number, else None."""
        if self.status != "done" or not self.outputs:
            return None
        v = self.outputs.get(name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return None
        return float(v)


class Campaign:
    pass


def _json(text, what):
    if text is None or text == "":
        return None
    try:
        return json.loads(text)
    except ValueError as e:
        raise ReportError(f"ledger: {what}: not JSON ({e})")


def open_ledger(folder):
    """A read-only connection to DIR/ledger.sqlite. The writer (edl batch) may
    hold it open in WAL mode; a read-only connection still sees every
    committed case. Without write access to the folder's -shm file (a
    read-only copy of a finished campaign), falls back to immutable mode."""
    path = os.path.join(folder, "ledger.sqlite")
    if not os.path.isdir(folder):
        raise ReportError(f"{folder}: no such folder")
    if not os.path.isfile(path):
        raise ReportError(f"{folder}: no ledger.sqlite here: not a campaign folder "
                          f"(`edl batch CAMPAIGN.yaml --out DIR` makes one)")
    base = "file:" + urllib.parse.quote(os.path.abspath(path))
    notes = []
    try:
        conn = sqlite3.connect(base + "?mode=ro", uri=True, timeout=30, isolation_level=None)
        conn.execute("SELECT count(*) FROM sqlite_master").fetchone()
    except sqlite3.Error as e:
        try:
            conn = sqlite3.connect(base + "?mode=ro&immutable=1", uri=True, isolation_level=None)
            conn.execute("SELECT count(*) FROM sqlite_master").fetchone()
            notes.append(f"the ledger could not be opened normally ({e}); read as immutable: "
                         f"writes not yet checkpointed into it may be missing")
        except sqlite3.Error as e2:
            raise ReportError(f"{path}: cannot read the ledger: {e2}")
    return conn, notes


def load_campaign(folder):
    conn, notes = open_ledger(folder)
    try:
        # One read transaction: a consistent snapshot while edl batch writes.
        conn.execute("BEGIN")
        try:
            row = conn.execute("SELECT name, mode, n_cases, seed, scenario_path, created_utc FROM campaign "
                               "WHERE id = 1").fetchone()
        except sqlite3.Error as e:
            raise ReportError(f"{folder}/ledger.sqlite: not a campaign ledger ({e})")
        if row is None:
            raise ReportError(f"{folder}/ledger.sqlite: the campaign row is missing (campaign not started yet?)")
        c = Campaign()
        c.folder = folder
        c.notes = notes
        c.name, c.mode, c.n_cases, c.seed, c.scenario_path, c.created_utc = row
        c.inputs = [{"key": k, "kind": kind, "spec": _json(spec, f"inputs.{k}")}
                    for k, kind, spec in conn.execute("SELECT key, kind, spec_json FROM inputs ORDER BY idx")]
        c.outputs = [n for (n,) in conn.execute("SELECT name FROM outputs ORDER BY idx")]
        c.cases = []
        cols = [row[1] for row in conn.execute("PRAGMA table_info(cases)")]
        run_dir = "run_dir" if "run_dir" in cols else "NULL"
        for r in conn.execute("SELECT idx, seed, params_json, grid_json, status, error, run_status, outputs_json, "
                              f"{run_dir} FROM cases ORDER BY idx"):
            k = Case()
            k.idx, k.seed = r[0], r[1]
            k.params = _json(r[2], f"case {r[0]} params_json") or {}
            k.grid = _json(r[3], f"case {r[0]} grid_json")
            k.status, k.error, k.run_status = r[4], r[5], r[6]
            k.outputs = _json(r[7], f"case {r[0]} outputs_json")
            k.run_dir = r[8]  # the folder of the case's last attempt (edl run --out)
            c.cases.append(k)
        conn.execute("COMMIT")
    finally:
        conn.close()
    c.counts = {s: sum(1 for k in c.cases if k.status == s) for s in ("done", "failed", "running", "pending")}
    return c


# -------------------------------------------------------------------- units

_UNITS = [("_deg", "deg"), ("_rad", "rad"), ("_km", "km"), ("_mps2", "m/s²"), ("_mps", "m/s"), ("_kgpm3", "kg/m³"),
          ("_kg", "kg"), ("_pa", "Pa"), ("_kpa", "kPa"), ("_s", "s"), ("_m", "m"), ("_n", "N"), ("_k", "K"),
          ("_g", "g"), ("_wpm2", "W/m²"), ("_j", "J")]


def unit_of(name):
    """Unit from a name's suffix (fpa_deg -> deg, peak_g -> g), '' if none."""
    low = name.lower()
    for suffix, unit in _UNITS:
        if low.endswith(suffix):
            return unit
    return ""


def label_of(name):
    u = unit_of(name)
    return f"{name} [{u}]" if u else name


def short_key(key):
    """vehicle.bodies[0].initial_state.fpa_deg -> initial_state.fpa_deg"""
    parts = key.split(".")
    return ".".join(parts[-2:]) if len(parts) > 2 else key


def safe_name(name):
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)[:80]


def fmt(v):
    if v is None or not math.isfinite(v):
        return "–"
    return f"{v:.4g}"


def stats_text(vals):
    """mean, sigma (ddof 1), min, max: values to the decimal of sigma's third
    significant digit (a latitude of 19.12873 with sigma 0.0181 reads
    19.1287, not 19.13)."""
    m = float(np.mean(vals))
    sd = float(np.std(vals, ddof=1)) if len(vals) > 1 else float("nan")
    if math.isfinite(sd) and sd > 0:
        d = int(min(12, max(0, 2 - math.floor(math.log10(sd)))))
        f = lambda v: f"{v:.{d}f}"  # noqa: E731
        sd_txt = f"{sd:.3g}"
    else:
        f, sd_txt = fmt, fmt(sd)
    return f"mean {f(m)}, σ {sd_txt}, min {f(float(np.min(vals)))}, max {f(float(np.max(vals)))}", m, sd


# ------------------------------------------------------------------ terrain


def case_scenario(c):
    """(scenario path, run seed, case index or None) of the scenario whose
    terrain to draw: the first done case's resolved scenario.yaml, else any
    case's, else the campaign's base scenario with the first case's seed."""
    ordered = [k for k in c.cases if k.status == "done"] + [k for k in c.cases if k.status != "done"]
    for k in ordered:
        for d in ([k.run_dir] if getattr(k, "run_dir", None) else []) + [os.path.join(c.folder, "cases", f"{k.idx:06d}")]:
            p = os.path.join(d, "scenario.yaml")
            if os.path.isfile(p):
                return p, k.seed, k.idx
    if c.scenario_path and os.path.isfile(c.scenario_path):
        return c.scenario_path, (c.cases[0].seed if c.cases else c.seed), None
    return None, None, None


def _parse_sampler_output(text):
    info, rows = {}, []
    for line in text.splitlines():
        if line.startswith("#"):
            if "=" in line:
                k, _, v = line[1:].strip().partition("=")
                info[k.strip()] = v.strip()
        elif line and not line.startswith("lat_deg"):
            rows.append(line)
    return info, rows


def run_sampler(sampler, scenario, seed, args, timeout=SAMPLER_TIMEOUT_S):
    cmd = [sampler, scenario] + (["--seed", str(int(seed))] if seed is not None else []) + args
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except FileNotFoundError:
        raise ReportError(f"terrain sampler {sampler}: not found")
    except subprocess.TimeoutExpired:
        raise ReportError(f"terrain sampler timed out after {timeout} s: {' '.join(cmd)}")
    if p.returncode != 0:
        msg = (p.stderr.strip() or p.stdout.strip() or f"exit status {p.returncode}").splitlines()[-1]
        raise ReportError(msg)
    return _parse_sampler_output(p.stdout)


class Terrain:
    """What the report knows of the scenario's terrain and planet."""

    def __init__(self):
        self.radius = MARS_RADIUS_M
        self.model = None
        self.relief = False
        self.scenario = None
        self.seed = None
        self.case_idx = None
        self.note = None
        self.sampler = None


def terrain_info(c, sampler):
    t = Terrain()
    t.sampler = sampler
    t.scenario, t.seed, t.case_idx = case_scenario(c)
    if t.scenario is None:
        t.note = "no scenario found (no case folder has scenario.yaml, the base scenario is missing): Mars radius assumed"
        return t
    if not sampler:
        t.radius = radius_from_text(t.scenario)
        t.note = "no terrain sampler given (--terrain-sampler): relief not drawn, planet radius read from the scenario text"
        return t
    try:
        info, _ = run_sampler(sampler, t.scenario, t.seed, ["--info"])
        t.radius = float(info.get("reference_radius_m", MARS_RADIUS_M))
        t.model = info.get("model")
        t.relief = info.get("relief") == "1"
    except ReportError as e:
        t.radius = radius_from_text(t.scenario)
        t.note = f"terrain not available ({e}): relief not drawn"
    return t


def radius_from_text(path):
    """Planet reference radius without the C++ parser: planet.sphere_radius_m
    if written, Earth's for `preset: earth`, else Mars (3389.5 km)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError:
        return MARS_RADIUS_M
    m = re.search(r"^\s*sphere_radius_m:\s*([0-9.eE+-]+)", text, re.M)
    if m:
        try:
            return float(m.group(1))
        except ValueError:
            pass
    if re.search(r"^\s*preset:\s*earth\b", text, re.M):
        return 6371007.1809
    return MARS_RADIUS_M


def terrain_whose(t):
    if t.case_idx is not None:
        return f"case {t.case_idx} (seed {t.seed})"
    return f"the base scenario {t.scenario} (seed {t.seed}; no case folder has its scenario.yaml yet)"


def sample_relief(t, lat0, lon0, e_range, n_range):
    """Heights on a regular lat/lon grid covering the east/north box about
    (lat0, lon0): returns (e_axis, n_axis, z[n, e]) or None; sets t.note on
    failure. The grid is regular in east/north too (east_north is linear in
    lat and lon)."""
    if not (t.sampler and t.relief):
        return None
    (e0, e1), (n0, n1) = e_range, n_range
    span_e, span_n = e1 - e0, n1 - n0
    if span_e <= 0 or span_n <= 0:
        return None
    if span_e >= span_n:
        ne = RELIEF_MAX_SIDE
        nn = max(2, int(round(RELIEF_MAX_SIDE * span_n / span_e)))
    else:
        nn = RELIEF_MAX_SIDE
        ne = max(2, int(round(RELIEF_MAX_SIDE * span_e / span_n)))
    lat_a, lon_a = lat_lon_of(np.array([e0, e1]), np.array([n0, n1]), lat0, lon0, t.radius)
    args = ["--lat", f"{lat_a[0]:.10f}", f"{lat_a[1]:.10f}", "--lon", f"{lon_a[0]:.10f}", f"{lon_a[1]:.10f}",
            "--size", str(nn), str(ne)]
    try:
        info, rows = run_sampler(t.sampler, t.scenario, t.seed, args)
    except ReportError as e:
        t.note = f"relief not drawn: {e}"
        return None
    try:
        z = np.array([float(r.split(",")[2]) for r in rows], dtype=float).reshape(nn, ne)
    except (ValueError, IndexError):
        t.note = "relief not drawn: the terrain sampler's output is malformed"
        return None
    t.level = info.get("level")
    t.spacing = info.get("spacing_m")
    t.source = info.get("source")
    return np.linspace(e0, e1, ne), np.linspace(n0, n1, nn), z


def smooth(z, sigma_px):
    """Gaussian blur of a 2-D field (separable, edges extended), sigma in samples."""
    if sigma_px <= 0:
        return z
    r = int(math.ceil(3 * sigma_px))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma_px) ** 2)
    k /= k.sum()
    zp = np.pad(z, ((r, r), (0, 0)), mode="edge")
    z1 = np.apply_along_axis(lambda col: np.convolve(col, k, mode="valid"), 0, zp)
    zp = np.pad(z1, ((0, 0), (r, r)), mode="edge")
    return np.apply_along_axis(lambda row: np.convolve(row, k, mode="valid"), 1, zp)


def contour_density(z, levels):
    """Mean number of contour lines crossed along a grid row or column."""
    n = 0
    for lv in levels:
        above = z > lv
        n += np.count_nonzero(above[:, 1:] != above[:, :-1]) + np.count_nonzero(above[1:, :] != above[:-1, :])
    return n / float(z.shape[0] + z.shape[1])


def relief_contours(z, max_lines=CONTOUR_MAX_LINES):
    """Contour levels and the field to contour, legible at the picture's scale:
    where the terrain is rough at the grid scale (a fractal over a 100 km box)
    the lines would fill the picture, so the field is smoothed (Gaussian,
    2 to 8 samples) until a grid row crosses at most max_lines lines on
    average; None if even that is too dense. Returns (field, levels,
    smoothing in samples) or None."""
    for sigma in (0, 2, 4, 8):
        zs = smooth(z, sigma)
        lo, hi = float(np.min(zs)), float(np.max(zs))
        if not hi > lo:
            return None
        levels = MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
        levels = levels[(levels > lo) & (levels < hi)]
        if len(levels) == 0:
            return None
        if contour_density(zs, levels) <= max_lines:
            return zs, levels, sigma
    return None


def draw_relief(ax, e_axis, n_axis, z, scale):
    """Shaded relief (grey hillshade, light from the north-west) and labelled
    contour lines under the data; returns the vertical exaggeration used."""
    if not np.isfinite(z).any():
        return None
    zf = np.where(np.isfinite(z), z, np.nanmean(z))
    de = (e_axis[-1] - e_axis[0]) / (len(e_axis) - 1)
    dn = (n_axis[-1] - n_axis[0]) / (len(n_axis) - 1)
    gy, gx = np.gradient(zf, dn, de)
    slope = np.hypot(gx, gy)
    p95 = float(np.percentile(slope, 95)) if slope.size else 0.0
    # Exaggerate gentle relief until the steeper slopes shade visibly (tan 0.35 ~ 19 deg).
    ve = 1.0 if p95 <= 0 else float(np.clip(0.35 / p95, 1.0, 1000.0))
    ls = LightSource(azdeg=315, altdeg=45)
    # hillshade takes row 0 as the north edge: flip (our row 0 is the south edge).
    shade = ls.hillshade(zf[::-1, :], vert_exag=ve, dx=de, dy=dn)
    extent = [e_axis[0] / scale, e_axis[-1] / scale, n_axis[0] / scale, n_axis[-1] / scale]
    ax.imshow(shade, cmap="gray", origin="upper", extent=extent, vmin=0, vmax=1, alpha=0.55,
              interpolation="bilinear", zorder=0)
    label = f"terrain: shaded relief (×{ve:.0f} vertical)"
    cont = relief_contours(zf)
    if cont is not None:
        zs, levels, sigma = cont
        cs = ax.contour(e_axis / scale, n_axis / scale, np.ma.masked_where(~np.isfinite(z), zs), levels=levels,
                        colors=RELIEF_CONTOUR_COLOR, linewidths=0.6, alpha=0.8, zorder=1)
        ax.clabel(cs, inline=True, fontsize=7, fmt=lambda v: f"{v:g} m")
        step = levels[1] - levels[0] if len(levels) > 1 else None
        label += (f", contours every {step:g} m" if step else ", contour") + " of height above R"
        if sigma:
            w = sigma * max(de, dn)
            label += f" (smoothed over {w / 1000:.2g} km)" if w >= 1000 else f" (smoothed over {w:.0f} m)"
    elif np.ptp(zf) > 0:
        label += "; no contours: the relief is grid-scale roughness here"
    ax.plot([], [], color=RELIEF_CONTOUR_COLOR, lw=0.8, label=label)
    return ve


def azimuth_of(angle_deg):
    """An axis at angle_deg counter-clockwise from east as an azimuth in
    [0, 180) deg, clockwise from north."""
    return (90.0 - angle_deg) % 180.0


def legend_below(fig, ax, **kw):
    """The legend under the axes, clear of the tick labels and the x label
    (an equal-aspect map's height is known only once its aspect is applied)."""
    ax.apply_aspect()
    h_in = ax.get_position().height * fig.get_figheight()
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.52 / h_in), fontsize=8, frameon=False, **kw)


def map_figure(half_e, half_n):
    """A figure for an equal-aspect east/north map of the box +-half_e x
    +-half_n, sized so the map fills it, room below for the legend."""
    aspect = half_n / half_e
    w = 8.0
    h = min(10.0, max(3.5, 7.0 * aspect))
    fig = plt.figure(figsize=(w, h))
    ax = fig.add_subplot()
    return fig, ax


# ------------------------------------------------------------------ writing


class Report:
    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.entries = []   # (stem, description)
        self.notes = []

    def save(self, fig, stem, description):
        stem = safe_name(stem)
        # The tight box once (a draw), for both formats.
        fig.set_dpi(PNG_DPI)
        bbox = fig.get_tightbbox(fig.canvas.get_renderer()).padded(0.15)
        for ext in ("png", "svg"):
            final = os.path.join(self.out_dir, f"{stem}.{ext}")
            fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".{ext}", dir=self.out_dir)
            os.close(fd)
            try:
                fig.savefig(tmp, format=ext, dpi=PNG_DPI, bbox_inches=bbox)
                os.chmod(tmp, 0o666 & ~_UMASK)
                os.replace(tmp, final)
            finally:
                if os.path.exists(tmp):
                    os.unlink(tmp)
        plt.close(fig)
        self.entries.append((stem, description))

    def note(self, text):
        if text not in self.notes:
            self.notes.append(text)

    def finish(self, c, header_lines):
        made = {f"{s}.{e}" for s, _ in self.entries for e in ("png", "svg")}
        for f in os.listdir(self.out_dir):
            if f.endswith((".png", ".svg")) and f.startswith(OWN_PREFIXES) and f not in made:
                os.unlink(os.path.join(self.out_dir, f))
        lines = [f"# Campaign report: {c.name}", ""] + header_lines + [""]
        lines += ["## Pictures", ""]
        for stem, desc in self.entries:
            lines.append(f"- [{stem}.png]({stem}.png) ([svg]({stem}.svg)): {desc}")
        if not self.entries:
            lines.append("- none (no case has ended with outputs yet)")
        if self.notes:
            lines += ["", "## Notes", ""] + [f"- {n}" for n in self.notes]
        text = "\n".join(lines) + "\n"
        tmp = os.path.join(self.out_dir, ".index.md.tmp")
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, os.path.join(self.out_dir, "index.md"))


def status_line(c):
    n = c.counts
    ended = n["done"] + n["failed"]
    s = (f"{len(c.cases)} cases: {n['done']} done, {n['failed']} failed, {n['running']} running, "
         f"{n['pending']} pending")
    if ended < len(c.cases):
        s += f" (campaign still running or interrupted: {ended} of {len(c.cases)} ended; run the report again later)"
    return s


def counts_title(c):
    n = c.counts
    s = f"{n['done']} done, {n['failed']} failed"
    rest = n["running"] + n["pending"]
    if rest:
        s += f", {rest} not ended"
    return s


def failed_cases(c, name=None):
    """Cases that ended without a value: failed, or done with the output null."""
    out = []
    for k in c.cases:
        if k.status == "failed" or (k.status == "done" and name is not None and k.value(name) is None):
            out.append(k)
    return out


def param_value(k, key):
    v = k.params.get(key)
    if isinstance(v, bool):
        return float(v)
    return v


class Axis:
    """Values of one input over the cases: numeric, or categories by position."""

    def __init__(self, key, cases):
        self.key = key
        vals = [param_value(k, key) for k in cases]
        self.numeric = all(isinstance(v, (int, float)) for v in vals if v is not None)
        if self.numeric:
            self.categories = None
        else:
            self.categories = []
            for v in vals:
                if v is not None and str(v) not in self.categories:
                    self.categories.append(str(v))

    def x(self, k):
        v = param_value(k, self.key)
        if v is None:
            return None
        if self.numeric:
            return float(v)
        return float(self.categories.index(str(v)))

    def decorate(self, ax, which="x"):
        if self.categories is not None:
            ticks = range(len(self.categories))
            if which == "x":
                ax.set_xticks(list(ticks))
                ax.set_xticklabels(self.categories, rotation=30, ha="right", fontsize=8)
            else:
                ax.set_yticks(list(ticks))
                ax.set_yticklabels(self.categories, fontsize=8)


# --------------------------------------------------------------- Monte Carlo


def plot_dispersion(rep, c, terrain):
    if LAT_OUTPUT not in c.outputs or LON_OUTPUT not in c.outputs:
        rep.note(f"landing dispersion skipped: the campaign has no outputs named `{LAT_OUTPUT}` and "
                 f"`{LON_OUTPUT}` (the landing-site convention)")
        return
    pts = [(k.value(LAT_OUTPUT), k.value(LON_OUTPUT)) for k in c.cases]
    pts = [(a, b) for a, b in pts if a is not None and b is not None]
    if len(pts) < 1:
        rep.note("landing dispersion skipped: no case has landed yet")
        return
    lat = np.array([p[0] for p in pts])
    lon = np.array([p[1] for p in pts])
    lat0, lon0 = mean_lat_lon(lat, lon)
    e, n = east_north(lat, lon, lat0, lon0, terrain.radius)
    cov = sample_covariance(e, n) if len(pts) >= 3 else None
    ell = [sigma_ellipse(cov, k) for k in SIGMAS] if cov is not None else []
    # Plot box: the points and the 3-sigma ellipse, 12 % margin, at least 200 m.
    half = 0.0
    xs, ys = [np.abs(e).max(), 0.0], [np.abs(n).max(), 0.0]
    if ell:
        a3, b3, ang = ell[-1]
        t = np.linspace(0, 2 * np.pi, 181)
        ca, sa = math.cos(math.radians(ang)), math.sin(math.radians(ang))
        ex = a3 * np.cos(t) * ca - b3 * np.sin(t) * sa
        ey = a3 * np.cos(t) * sa + b3 * np.sin(t) * ca
        xs.append(np.abs(ex).max())
        ys.append(np.abs(ey).max())
    half_e = max(max(xs) * 1.12, 100.0)
    half_n = max(max(ys) * 1.12, 100.0)
    half = max(half_e, half_n)
    # Keep the picture readable: not thinner than 1:2.5.
    half_e, half_n = max(half_e, half / 2.5), max(half_n, half / 2.5)
    scale, unit = (1000.0, "km") if half >= 5000.0 else (1.0, "m")

    fig, ax = map_figure(half_e, half_n)
    relief = sample_relief(terrain, lat0, lon0, (-half_e, half_e), (-half_n, half_n))
    relief_desc = ""
    if relief is not None:
        ve = draw_relief(ax, *relief, scale)
        if ve is not None:
            lvl = f", level {terrain.level}" if getattr(terrain, "level", "-1") not in (None, "-1") else ""
            relief_desc = (f"; terrain ({terrain.model}{lvl}) of {terrain_whose(terrain)}: "
                           f"shaded relief x{ve:.0f} vertical exaggeration, contours [m above R]")
    elif terrain.model in ("sphere", "plane", "reference"):
        relief_desc = f"; terrain.model {terrain.model}: no relief to draw"

    ax.scatter(e / scale, n / scale, s=12, c="#1f3b73", edgecolors="white", linewidths=0.3, zorder=3,
               label=f"touchdown ({len(pts)} cases)")
    ax.plot([0], [0], marker="+", color="black", markersize=14, mew=1.8, zorder=5, ls="none",
            label=f"mean {lat0:.4f}°N {lon0 % 360.0:.4f}°E")
    styles = {1: "-", 2: "--", 3: ":"}
    colors = {1: "#d62728", 2: "#e6550d", 3: "#a63603"}
    ell_desc = []
    for k, (a, b, ang) in zip(SIGMAS, ell):
        inside = fraction_inside(e, n, cov, k)
        ax.add_patch(Ellipse((0, 0), 2 * a / scale, 2 * b / scale, angle=ang, fill=False, lw=1.8,
                             ls=styles[k], ec=colors[k], zorder=4))
        lab = (f"{k}σ ({100 * sigma_mass(k):.1f} % of a normal): {a / scale:.3g} × {b / scale:.3g} {unit}, "
               f"{100 * inside:.0f} % of points inside")
        ax.plot([], [], ls=styles[k], color=colors[k], lw=1.8, label=lab)
        ell_desc.append(f"{k}σ {a:.0f} × {b:.0f} m")
    if ell:
        ell_desc.append(f"major axis azimuth {azimuth_of(ell[0][2]):.1f}°")
    if not ell:
        ax.plot([], [], ls="none", label="σ ellipses need at least 3 landed cases")
    if ell:
        ax.text(0.01, 0.01, f"major axis azimuth {azimuth_of(ell[0][2]):.1f}° (from north, clockwise)",
                transform=ax.transAxes, fontsize=7.5, color="#333", ha="left", va="bottom",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.75), zorder=6)
    ax.set_xlim(-half_e / scale, half_e / scale)
    ax.set_ylim(-half_n / scale, half_n / scale)
    ax.set_aspect("equal")
    ax.set_xlabel(f"east of mean [{unit}]")
    ax.set_ylabel(f"north of mean [{unit}]")
    ax.grid(True, lw=0.3, alpha=0.5, zorder=2)
    ax.set_title(f"{c.name}: landing dispersion, {len(pts)} landed ({counts_title(c)})\n"
                 f"σ ellipses of the sample covariance, R = {terrain.radius / 1e3:.1f} km", fontsize=10)
    legend_below(fig, ax)
    desc = (f"landing dispersion, {len(pts)} touchdowns in east/north about the mean; "
            + (", ".join(ell_desc) if ell_desc else "too few points for ellipses") + relief_desc)
    rep.save(fig, "dispersion", desc)
    if terrain.note:
        rep.note(terrain.note)
    seeds = {k.seed for k in c.cases}
    if terrain.model == "synthetic" and len(seeds) > 1 and relief is not None:
        rep.note(f"terrain.model synthetic is seeded by each case's run seed (+ seed_offset): the cases flew "
                 f"different terrain realisations; the relief drawn is that of {terrain_whose(terrain)}")


def plot_histograms(rep, c):
    nfail = c.counts["failed"]
    for name in c.outputs:
        vals = np.array([v for v in (k.value(name) for k in c.cases) if v is not None])
        nnull = sum(1 for k in c.cases if k.status == "done" and k.value(name) is None)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        if vals.size:
            bins = min(40, max(5, int(math.ceil(math.sqrt(vals.size)))))
            if np.ptp(vals) == 0:
                bins = 1
            ax.hist(vals, bins=bins, color="#4c72b0", edgecolor="white", lw=0.5)
            stats, m, s = stats_text(vals)
            ax.axvline(m, color="black", lw=1.4, label="mean")
            if math.isfinite(s) and s > 0:
                for sgn in (-1, 1):
                    ax.axvline(m + sgn * s, color="black", lw=1, ls="--", label="mean ± σ" if sgn > 0 else None)
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, "no values yet", transform=ax.transAxes, ha="center", va="center")
            stats = "no values"
            m = s = float("nan")
        extra = f", {nnull} done without a value" if nnull else ""
        ax.set_title(f"{name}: {stats}\n{vals.size} values; {c.counts['done']} done, {nfail} failed{extra}",
                     fontsize=9.5)
        ax.set_xlabel(label_of(name))
        ax.set_ylabel("cases")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(True, axis="y", lw=0.3, alpha=0.6)
        fig.tight_layout()
        rep.save(fig, f"hist_{name}", f"histogram of {name}: {stats} ({vals.size} values)")


def plot_scatters(rep, c):
    if not c.inputs:
        rep.note("no varied inputs: no output-vs-input scatter plots")
        return
    axes_of = [Axis(i["key"], c.cases) for i in c.inputs]
    for name in c.outputs:
        ni = len(axes_of)
        ncols = min(3, ni)
        nrows = int(math.ceil(ni / ncols))
        fig, axs = plt.subplots(nrows, ncols, figsize=(4.3 * ncols, 3.5 * nrows + 0.6), squeeze=False)
        fails = failed_cases(c, name)
        for i, axis in enumerate(axes_of):
            ax = axs[i // ncols][i % ncols]
            xy = [(axis.x(k), k.value(name)) for k in c.cases]
            xy = [(x, y) for x, y in xy if x is not None and y is not None]
            r_txt = ""
            if xy:
                x = np.array([p[0] for p in xy])
                y = np.array([p[1] for p in xy])
                ax.scatter(x, y, s=9, color="#1f3b73", alpha=0.75, lw=0)
                if len(xy) > 2 and np.ptp(x) > 0 and np.ptp(y) > 0:
                    r_txt = f", r = {np.corrcoef(x, y)[0, 1]:+.2f}"
            fx = [axis.x(k) for k in fails if axis.x(k) is not None]
            if fx:
                # Failed cases at the input value they had, on the bottom edge.
                ax.scatter(fx, np.full(len(fx), 0.03), marker="x", color="#d62728", s=28, lw=1.3,
                           transform=ax.get_xaxis_transform(), clip_on=False, zorder=5,
                           label=f"failed / no value ({len(fx)}), at its input value")
                if i == 0:
                    ax.legend(fontsize=7, loc="best")
            axis.decorate(ax)
            ax.set_xlabel(label_of(short_key(axis.key)), fontsize=8.5)
            ax.set_ylabel(label_of(name), fontsize=8.5)
            ax.set_title(f"vs {short_key(axis.key)}{r_txt}", fontsize=9)
            ax.tick_params(labelsize=8)
            ax.grid(True, lw=0.3, alpha=0.6)
        for j in range(ni, nrows * ncols):
            axs[j // ncols][j % ncols].axis("off")
        fig.suptitle(f"{c.name}: {name} against each varied input ({counts_title(c)}; r: Pearson correlation)",
                     fontsize=10)
        fig.tight_layout()
        rep.save(fig, f"scatter_{name}", f"{name} against each of the {ni} varied inputs, with correlation r")


# -------------------------------------------------------------------- grid


def grid_axis_values(c, key):
    """The grid values of one input in axis order: (values by grid index, index of each case)."""
    by_index = {}
    idx_of = {}
    for k in c.cases:
        v = param_value(k, key)
        gi = k.grid.get(key) if isinstance(k.grid, dict) else None
        if isinstance(gi, int) and v is not None:
            by_index.setdefault(gi, v)
            idx_of[k.idx] = gi
    if by_index:
        order = sorted(by_index)
        pos = {gi: p for p, gi in enumerate(order)}
        return [by_index[gi] for gi in order], {i: pos[g] for i, g in idx_of.items()}
    # No grid_json: the sorted distinct values.
    vals = []
    for k in c.cases:
        v = param_value(k, key)
        if v is not None and v not in vals:
            vals.append(v)
    try:
        vals.sort()
    except TypeError:
        pass
    return vals, {k.idx: vals.index(param_value(k, key)) for k in c.cases if param_value(k, key) in vals}


def _coords(vals):
    numeric = all(isinstance(v, (int, float)) for v in vals)
    return (np.array(vals, dtype=float) if numeric else np.arange(len(vals), dtype=float)), numeric


def plot_grid(rep, c, output, terrain):
    keys = [i["key"] for i in c.inputs if i["kind"] in ("grid", "list")] or [i["key"] for i in c.inputs]
    if not keys:
        rep.note("grid study with no varied inputs: nothing to contour")
        return
    unit_lab = label_of(output)
    n = c.counts
    if len(keys) == 1:
        key = keys[0]
        vals, pos = grid_axis_values(c, key)
        xs, numeric = _coords(vals)
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
        pts = sorted((xs[pos[k.idx]], k.value(output)) for k in c.cases if k.idx in pos and k.value(output) is not None)
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-o", color="#1f3b73", ms=4, lw=1.2, label=output)
        fx = [xs[pos[k.idx]] for k in failed_cases(c, output) if k.idx in pos]
        if fx:
            ax.scatter(fx, np.full(len(fx), 0.03), marker="x", color="#d62728", s=40, lw=1.5,
                       transform=ax.get_xaxis_transform(), clip_on=False, zorder=5,
                       label=f"failed / infeasible ({len(fx)})")
        if not numeric:
            ax.set_xticks(xs)
            ax.set_xticklabels([str(v) for v in vals], rotation=30, ha="right", fontsize=8)
        ax.set_xlabel(label_of(short_key(key)))
        ax.set_ylabel(unit_lab)
        ax.grid(True, lw=0.3, alpha=0.6)
        ax.legend(fontsize=8)
        ax.set_title(f"{c.name}: {output} over {short_key(key)} ({counts_title(c)})", fontsize=10)
        fig.tight_layout()
        rep.save(fig, f"grid_{output}", f"{output} against {key} ({len(pts)} values, {len(fx)} failed or infeasible)")
    else:
        kx, ky = keys[0], keys[1]
        if re.search(r"lat(_deg)?$", kx) and re.search(r"lon(_deg)?$", ky):
            kx, ky = ky, kx  # a map-like grid: longitude across, latitude up
        if len(keys) > 2:
            rep.note(f"grid study over {len(keys)} inputs: contours over the first two ({kx}, {ky}) with the "
                     f"others at their first grid value")
        vx, px = grid_axis_values(c, kx)
        vy, py = grid_axis_values(c, ky)
        X, nx_ok = _coords(vx)
        Y, ny_ok = _coords(vy)
        others = keys[2:]
        first = {}
        for k2 in others:
            vals, pos2 = grid_axis_values(c, k2)
            first[k2] = pos2
        sel = [k for k in c.cases if k.idx in px and k.idx in py and all(first[o].get(k.idx) == 0 for o in others)]
        Z = np.full((len(Y), len(X)), np.nan)
        for k in sel:
            v = k.value(output)
            if v is not None:
                Z[py[k.idx], px[k.idx]] = v
        fig, ax = plt.subplots(figsize=(8.5, 6.5))
        finite = np.isfinite(Z)
        if finite.sum() >= 1 and len(X) >= 2 and len(Y) >= 2:
            Zm = np.ma.masked_invalid(Z)
            lo, hi = float(np.nanmin(Z)), float(np.nanmax(Z))
            if hi > lo:
                levels = MaxNLocator(nbins=12).tick_values(lo, hi)
                cf = ax.contourf(X, Y, Zm, levels=levels, cmap="viridis", zorder=0)
                cl = ax.contour(X, Y, Zm, levels=levels[::2], colors="black", linewidths=0.5, alpha=0.7, zorder=1)
                ax.clabel(cl, inline=True, fontsize=7.5, fmt=lambda v: f"{v:.4g}")
            else:
                cf = ax.pcolormesh(X, Y, Zm, cmap="viridis", shading="nearest", zorder=0)
            cb = fig.colorbar(cf, ax=ax)
            cb.set_label(unit_lab)
        gx, gy = np.meshgrid(X, Y)
        ax.scatter(gx[finite], gy[finite], s=10, color="black", zorder=3, label="case with a value")
        bad = [(X[px[k.idx]], Y[py[k.idx]]) for k in sel if k.status == "failed" or
               (k.status == "done" and k.value(output) is None)]
        if bad:
            ax.scatter([b[0] for b in bad], [b[1] for b in bad], marker="x", s=70, lw=2.2, color="#d62728", zorder=4,
                       label=f"failed / infeasible ({len(bad)})")
        todo = [(X[px[k.idx]], Y[py[k.idx]]) for k in sel if k.status in ("pending", "running")]
        if todo:
            ax.scatter([b[0] for b in todo], [b[1] for b in todo], marker="o", s=30, facecolors="none",
                       edgecolors="#888", zorder=3, label=f"not ended ({len(todo)})")
        if (~finite).any():
            ax.add_patch(plt.Rectangle((np.nan, np.nan), 0, 0, fc="white", ec="#999", lw=0.6,
                                       label="white: not contoured (no value there)"))
        if not nx_ok:
            ax.set_xticks(X)
            ax.set_xticklabels([str(v) for v in vx], rotation=30, ha="right", fontsize=8)
        if not ny_ok:
            ax.set_yticks(Y)
            ax.set_yticklabels([str(v) for v in vy], fontsize=8)
        dx = (X.max() - X.min()) * 0.04 if len(X) > 1 else 1.0
        dy = (Y.max() - Y.min()) * 0.04 if len(Y) > 1 else 1.0
        ax.set_xlim(X.min() - dx, X.max() + dx)
        ax.set_ylim(Y.min() - dy, Y.max() + dy)
        ax.set_xlabel(label_of(short_key(kx)))
        ax.set_ylabel(label_of(short_key(ky)))
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=3, frameon=False)
        ax.set_title(f"{c.name}: {output} over the {len(X)} × {len(Y)} grid ({counts_title(c)})", fontsize=10)
        fig.tight_layout()
        rep.save(fig, f"grid_{output}", f"filled contours of {output} over {kx} × {ky}, "
                                        f"{len(bad)} failed or infeasible cases marked x")
    if n["done"] and LAT_OUTPUT in c.outputs and LON_OUTPUT in c.outputs:
        plot_sites(rep, c, output, terrain, keys)


def site_contours(ax, c, ks, x, y, v, keys):
    """Contours of the output over the landing sites. A grid study's sites
    form a curvilinear grid (the site of grid cell i, j): contoured on it, the
    cells next to a case without a value left out; else (or if the grid
    indices are missing) over a Delaunay triangulation of the sites, its
    thin border triangles masked."""
    levels = MaxNLocator(nbins=8).tick_values(np.nanmin(v), np.nanmax(v))
    kw = dict(levels=levels, cmap="viridis", linewidths=1.1, zorder=3)
    cs = None
    if len(keys) >= 2 and all(isinstance(k.grid, dict) and all(isinstance(k.grid.get(q), int) for q in keys[:2])
                              for k in ks):
        gi = np.array([k.grid[keys[0]] for k in ks])
        gj = np.array([k.grid[keys[1]] for k in ks])
        ni, nj = gi.max() + 1, gj.max() + 1
        if ni >= 2 and nj >= 2:
            # Cells without a site (failed cases) get a placeholder position
            # from a plane fit of the sites over (i, j); their value is masked.
            A = np.column_stack([np.ones(len(ks)), gi, gj])
            cx = np.linalg.lstsq(A, x, rcond=None)[0]
            cy = np.linalg.lstsq(A, y, rcond=None)[0]
            ii, jj = np.meshgrid(np.arange(ni), np.arange(nj), indexing="ij")
            X = cx[0] + cx[1] * ii + cx[2] * jj
            Y = cy[0] + cy[1] * ii + cy[2] * jj
            Z = np.full((ni, nj), np.nan)
            X[gi, gj], Y[gi, gj], Z[gi, gj] = x, y, v
            cs = ax.contour(X, Y, np.ma.masked_invalid(Z), **kw)
    if cs is None:
        import matplotlib.tri as mtri
        ok = np.isfinite(v)
        try:
            tri = mtri.Triangulation(x[ok], y[ok])
            tri.set_mask(mtri.TriAnalyzer(tri).get_flat_tri_mask(0.1))
            cs = ax.tricontour(tri, v[ok], **kw)
        except (ValueError, RuntimeError):
            return
    ax.clabel(cs, inline=True, fontsize=7.5, fmt=lambda q: f"{q:.4g}")


def plot_sites(rep, c, output, terrain, keys=()):
    """Grid study with touchdown outputs: the landing sites over the terrain's
    relief, coloured by the chosen output (the seed's Figure 13)."""
    ks = [k for k in c.cases if k.value(LAT_OUTPUT) is not None and k.value(LON_OUTPUT) is not None]
    if not ks:
        return
    lat = np.array([k.value(LAT_OUTPUT) for k in ks])
    lon = np.array([k.value(LON_OUTPUT) for k in ks])
    lat0, lon0 = mean_lat_lon(lat, lon)
    e, n = east_north(lat, lon, lat0, lon0, terrain.radius)
    half_e = max(np.abs(e).max() * 1.15, 100.0)
    half_n = max(np.abs(n).max() * 1.15, 100.0)
    half = max(half_e, half_n)
    half_e, half_n = max(half_e, half / 2.5), max(half_n, half / 2.5)
    scale, unit = (1000.0, "km") if half >= 5000.0 else (1.0, "m")
    fig, ax = map_figure(half_e, half_n)
    relief = sample_relief(terrain, lat0, lon0, (-half_e, half_e), (-half_n, half_n))
    rdesc = ""
    if relief is not None and draw_relief(ax, *relief, scale) is not None:
        rdesc = f" over the {terrain.model} terrain of {terrain_whose(terrain)}"
    v = np.array([k.value(output) if k.value(output) is not None else np.nan for k in ks])
    ok = np.isfinite(v)
    if ok.any():
        sc = ax.scatter(e[ok] / scale, n[ok] / scale, c=v[ok], cmap="viridis", s=40, edgecolors="black",
                        linewidths=0.5, zorder=4)
        cb = fig.colorbar(sc, ax=ax, shrink=0.85)
        cb.set_label(label_of(output))
        if ok.sum() >= 4 and np.ptp(v[ok]) > 0:
            site_contours(ax, c, ks, e / scale, n / scale, v, keys)
    if (~ok).any():
        ax.scatter(e[~ok] / scale, n[~ok] / scale, marker="x", color="#d62728", s=60, lw=2, zorder=5,
                   label=f"landed, no value ({int((~ok).sum())})")
    nfail = c.counts["failed"]
    if nfail:
        ax.plot([], [], ls="none", label=f"{nfail} failed case(s): no landing site")
    ax.set_xlim(-half_e / scale, half_e / scale)
    ax.set_ylim(-half_n / scale, half_n / scale)
    ax.set_aspect("equal")
    ax.set_xlabel(f"east of mean site [{unit}]")
    ax.set_ylabel(f"north of mean site [{unit}]")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.set_title(f"{c.name}: landing sites coloured by {output}, contours of {output}\n"
                 f"mean site {lat0:.4f}°N {lon0 % 360.0:.4f}°E, R = {terrain.radius / 1e3:.1f} km", fontsize=10)
    legend_below(fig, ax)
    if terrain.note:
        rep.note(terrain.note)
    rep.save(fig, "sites", f"the {len(ks)} landing sites coloured by {output}{rdesc}")


# -------------------------------------------------------------------- list


def plot_list(rep, c):
    if not c.outputs:
        rep.note("no outputs defined")
        return
    m = len(c.outputs)
    fig, axs = plt.subplots(m, 1, figsize=(8, 2.3 * m + 1.0), sharex=True, squeeze=False)
    idx = np.array([k.idx for k in c.cases])
    for i, name in enumerate(c.outputs):
        ax = axs[i][0]
        vals = np.array([k.value(name) if k.value(name) is not None else np.nan for k in c.cases])
        ok = np.isfinite(vals)
        if len(c.cases) <= 60:
            ax.bar(idx[ok], vals[ok], color="#4c72b0", width=0.8)
        else:
            ax.plot(idx, vals, "-o", ms=2.5, lw=0.8, color="#4c72b0")  # NaN breaks the line at a failure
        fails = [k.idx for k in failed_cases(c, name)]
        if fails:
            ax.scatter(fails, np.full(len(fails), 0.03), marker="x", s=40, lw=1.5, color="#d62728",
                       transform=ax.get_xaxis_transform(), clip_on=False, zorder=5, label=f"failed / no value ({len(fails)})")
            ax.legend(fontsize=7)
        ax.set_ylabel(label_of(name), fontsize=8.5)
        ax.grid(True, axis="y", lw=0.3, alpha=0.6)
    axs[-1][0].set_xlabel("case index" + (": varied input values" if len(c.cases) <= 30 and c.inputs else ""))
    if len(c.cases) <= 30 and c.inputs:
        # Few cases: say what each is under its index.
        def what(k):
            vals = [param_value(k, i["key"]) for i in c.inputs]
            txt = ", ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in vals if v is not None)
            return txt if len(txt) <= 22 else txt[:21] + "…"
        axs[-1][0].set_xticks(list(idx))
        axs[-1][0].set_xticklabels([f"{k.idx}\n{what(k)}" for k in c.cases], fontsize=7.5,
                                   rotation=30 if len(c.cases) > 8 else 0, ha="right" if len(c.cases) > 8 else "center")
    else:
        axs[-1][0].xaxis.set_major_locator(MaxNLocator(integer=True))
    fig.suptitle(f"{c.name}: outputs by case ({counts_title(c)})", fontsize=10)
    fig.tight_layout()
    rep.save(fig, "list_outputs", f"each of the {m} outputs against the case index")


# -------------------------------------------------------------------- main


def make_report(folder, output=None, sampler=None):
    c = load_campaign(folder)
    if output is not None and output not in c.outputs:
        raise ReportError(f"--output {output}: the campaign has no such output (its outputs: "
                          f"{', '.join(c.outputs) or 'none'})")
    out_dir = os.path.join(folder, "report")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise ReportError(f"cannot create {out_dir}: {e.strerror}")
    rep = Report(out_dir)
    for note in c.notes:
        rep.note(note)
    terrain = terrain_info(c, sampler)
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    header = [f"Ledger `{os.path.abspath(os.path.join(folder, 'ledger.sqlite'))}` read {now}: mode **{c.mode}**, {status_line(c)}.",
              "",
              f"Inputs varied: {', '.join('`%s` (%s)' % (i['key'], i['kind']) for i in c.inputs) or 'none'}. "
              f"Outputs: {', '.join('`%s`' % o for o in c.outputs) or 'none'}."]
    if c.mode == "montecarlo":
        header += ["", "Sigma ellipses: the k-sigma ellipse is the contour at Mahalanobis distance k of the 2-D "
                   "normal with the sample mean and covariance of the touchdown points (east/north about their mean); "
                   "semi-axes k·sqrt(eigenvalues); a 2-D normal puts 1 − exp(−k²/2) inside: 39.3 % (1σ), 86.5 % (2σ), "
                   "98.9 % (3σ)."]
        plot_dispersion(rep, c, terrain)
        plot_histograms(rep, c)
        plot_scatters(rep, c)
    elif c.mode == "grid":
        chosen = output or (c.outputs[0] if c.outputs else None)
        if chosen is None:
            rep.note("no outputs defined: nothing to contour")
        else:
            header += ["", f"Contoured output: `{chosen}` (choose another with `--output NAME`)."]
            plot_grid(rep, c, chosen, terrain)
    elif c.mode == "list":
        plot_list(rep, c)
    else:
        raise ReportError(f"ledger: unknown campaign mode '{c.mode}' (expected montecarlo, grid or list)")
    failed = [k for k in c.cases if k.status == "failed"]
    if failed:
        rep.note(f"{len(failed)} failed case(s): " + "; ".join(
            f"{k.idx}: {(k.error or k.run_status or 'no error text').strip().splitlines()[0][:160]}" for k in failed[:10])
            + (" …" if len(failed) > 10 else ""))
    rep.finish(c, header)
    return rep


def main(argv=None):
    ap = argparse.ArgumentParser(prog="edl report", description="Pictures of a batch campaign from its ledger "
                                 "(DIR/report/*.png, *.svg, index.md).")
    ap.add_argument("dir", metavar="DIR", help="campaign folder (edl batch --out DIR)")
    ap.add_argument("--output", metavar="NAME", help="grid study: the output to contour (default: the first)")
    ap.add_argument("--terrain-sampler", metavar="PATH", help="edl-terrain-sample, to draw the terrain's relief")
    a = ap.parse_args(argv)
    try:
        rep = make_report(a.dir, a.output, a.terrain_sampler)
    except ReportError as e:
        print(f"edl-report: {e}", file=sys.stderr)
        return 1
    print(f"edl-report: {len(rep.entries)} pictures in {rep.out_dir} (index.md)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
