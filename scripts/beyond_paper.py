#!/usr/bin/python3
"""Beyond the paper: `scripts/cosim paper --beyond`.

Runs the underwater collapses through the real services (scripts/cosim run,
not --in-process), at a reduced resolution (5 cells per mean diameter, kappa
0.5), one run at a time, and writes DOCS/paper/beyond/ (charts, CSV files) and
the section DOCS/paper/beyond.md. The groups, in the order they run:

  amplitude  the five samples with the DEM in a tank --short-length h0 long to
             --short-end-T: leading-wave amplitude against hc/h0 and against the
             Froude number of the granular front;
  engines    the same with Box2D (--grain-engine box2d), charted beside the DEM;
  aspect     spl07 and two columns of its 316 grains at aspect ratio 1 and 4;
  gsd        spl07 and two columns of its height with beta a = b = 8 (narrow)
             and a = b = 0.5 (wide) instead of 2;
  kappa      spl09 at three hydraulic-radius factors, at --kappa-resolution (at 5
             cells per diameter the kappa floor 0.5 and the two-cell gap leave
             kappa in [0.5, 0.504]);
  viscosity  spl05 and spl09 at the scenes' resolution under the two viscosity
             policies: the scenes' (water's viscosity, TRT with Smagorinsky) and a
             raised viscosity (--raised-tau at the scenes' lattice, BGK, no
             subgrid model), in a --short-length tank to --short-end-T;
  gauges     --gauge-samples in a tank --gauge-length h0 long to --gauge-end-T, with
             gauges at 1, 2, 4 and 8 h0 (the 1 and 8 h0 gauges are appended to the
             scenes' probes with --set outputs.probes[4]...: one past the end appends).

Definitions (also in the report):
  leading-wave amplitude A(x) = max over T of h/h0 - 1 at the gauge at x;
  Froude number of the front: the peak over the run of the local least-squares
  slope of grains_front/h0 against T over a window of FRONT_WINDOW_T (T = t
  sqrt(g/h0), so d(x/h0)/dT = U/sqrt(g h0)); and, as a cross-check no single
  jump of the front can set, its mean speed over T < 2.

Options:
  --out DIR            run folders (default runs/beyond)
  --docs DIR           where paper/beyond/ and paper/beyond.md go (default docs/)
  --reuse              keep runs whose stamp (scene and --set lines) matches
  --report-only        run nothing: charts and report from the runs in --out
  --only LIST          groups, e.g. amplitude,engines (default all)
  --resolution N       cells per mean diameter (default 5)
  --short-length L, --short-end-T T   the short tank (default 5 h0, T = 3.5)
  --gauge-samples LIST, --gauge-length L, --gauge-end-T T   (default all five; 10 h0; 10)
  --kappa LIST, --kappa-resolution N, --kappa-length L, --kappa-end-T T
                       (default 0.5,0.6,0.69; 8 cells; 4 h0; T = 1.5)
  --raised-tau TAU, --viscosity-resolution N, --viscosity-samples LIST
                       (default 0.55; 8 cells; 05,09)
  --make-samples       regenerate the four further samples with grain_make_samples first
"""

import argparse
import csv
import json
import math
import os
import resource
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Run folders are read with the repository's Python package (client/python).
sys.path.insert(0, os.path.join(ROOT, "client", "python"))
import cosim  # noqa: E402
LAUNCHER = os.path.join(ROOT, "scripts", "cosim")
H0 = 0.0412  # m, every collapse scene's fluid.h0
GRAVITY = 9.81
SAMPLES = ["05", "06", "07", "08", "09"]
# In the order they run: the short runs first, the long gauge runs last.
GROUPS = ["amplitude", "engines", "aspect", "gsd", "kappa", "viscosity", "gauges"]
GAUGE_MEDIAN_POINTS = 5  # probes every 0.01 in T: a window of 0.05
FRONT_WINDOW_T = 0.5  # the front jumps by a grain now and then: a window of several jumps
COARSE_KAPPA = 0.5
# The scenes' profile and snapshot lists have seven entries each (T = 0 ... 4);
# these runs move them to times that suit a longer run.
PROFILE_TIMES = [0, 0.5, 1, 2, 4, 7, 10]
# The further samples (scenes/samples/, scenes/collapse/): name -> how it was
# made (grain_make_samples arguments) and what it varies.
FURTHER = {
    "spl07_a1": {"args": ["--count", "316", "--aspect", "1"], "group": "aspect"},
    "spl07_a4": {"args": ["--count", "316", "--aspect", "4"], "group": "aspect"},
    "spl07_gsd_narrow": {"args": ["--count", "311", "--beta-a", "8", "--beta-b", "8", "--height", "0.02937"],
                         "group": "gsd"},
    "spl07_gsd_wide": {"args": ["--count", "328", "--beta-a", "0.5", "--beta-b", "0.5", "--height", "0.02937"],
                       "group": "gsd"},
}
SPL07_SEED = "20070103"  # spl07's own seed: the aspect-ratio columns hold its very diameters


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(ROOT, "runs", "beyond"))
    p.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    p.add_argument("--reuse", action="store_true")
    p.add_argument("--only", default=",".join(GROUPS))
    p.add_argument("--resolution", type=float, default=5)
    p.add_argument("--gauge-end-T", type=float, default=10)
    p.add_argument("--gauge-length", type=float, default=10)
    p.add_argument("--gauge-samples", default="09,08,07,06,05")
    p.add_argument("--short-end-T", type=float, default=3.5)
    p.add_argument("--short-length", type=float, default=5)
    p.add_argument("--kappa-end-T", type=float, default=1.5)
    p.add_argument("--kappa-length", type=float, default=4)
    p.add_argument("--kappa", default="0.5,0.6,0.69")
    p.add_argument("--kappa-resolution", type=float, default=8)
    p.add_argument("--raised-tau", type=float, default=0.55)
    p.add_argument("--viscosity-resolution", type=float, default=8)
    p.add_argument("--viscosity-samples", default="05,09")
    p.add_argument("--make-samples", action="store_true")
    p.add_argument("--report-only", action="store_true",
                   help="run nothing: charts and report from the runs already in --out")
    a = p.parse_args()
    a.only = [g.strip() for g in a.only.split(",") if g.strip()]
    for g in a.only:
        if g not in GROUPS:
            sys.exit(f"beyond: --only: unknown group {g} (choose among {','.join(GROUPS)})")
    a.kappa = [float(k) for k in a.kappa.split(",")]
    a.gauge_samples = [x.strip().replace("spl", "") for x in a.gauge_samples.split(",")]
    a.viscosity_samples = [x.strip().replace("spl", "") for x in a.viscosity_samples.split(",")]
    if not a.raised_tau > 0.5:
        sys.exit(f"beyond: --raised-tau: {a.raised_tau:g} must exceed 1/2")
    return a


# ---- running ---------------------------------------------------------------


def run_scene(scene, out, sets, reuse):
    """Runs SCENE through the services into OUT. Returns a dict with the
    summary, the wall and CPU seconds (the launcher and every service it
    started), and the exit code (0, or 3 for a run failure)."""
    summary_path = os.path.join(out, "summary.json")
    stamp = os.path.join(out, "beyond_run.json")
    if reuse and os.path.exists(summary_path) and os.path.exists(stamp):
        info = json.load(open(stamp))
        if info.get("sets") == sets and info.get("scene") == os.path.relpath(scene, ROOT):
            print(f"beyond: reusing {os.path.relpath(out, ROOT)}", flush=True)
            info["summary"] = json.load(open(summary_path))
            return info
    cmd = [LAUNCHER, "run", scene, "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    print("beyond: " + " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd), flush=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    code = subprocess.call(cmd, env=dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1")))
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if code != 0 and (code != 3 or not os.path.exists(summary_path)):
        sys.exit(f"beyond: {scene} failed (exit {code}); see {out}")
    summary = json.load(open(summary_path))
    info = {"scene": os.path.relpath(scene, ROOT), "sets": sets, "wall_s": wall, "cpu_s": cpu, "exit": code}
    json.dump(info, open(stamp, "w"), indent=1)
    info["summary"] = summary
    state = "done" if code == 0 else f"FAILED (exit 3): {summary.get('failure', '?')}"
    print(f"beyond: {os.path.basename(out)} {state}; T = {summary.get('T_end', 0):.3f}, "
          f"{wall:.0f} s wall, {cpu:.0f} s CPU", flush=True)
    return info


def output_times(end_T):
    """--set lines that put the seven profiles and snapshots at PROFILE_TIMES, the
    ones past the end onto the end."""
    sets = []
    for i, T in enumerate(PROFILE_TIMES):
        T = min(T, end_T)
        sets += [f"outputs.profiles[{i}].T={T:g}", f"outputs.snapshots[{i}].T={T:g}"]
    return sets


def tank_sets(resolution, length_h0, end_T):
    """A tank LENGTH_H0 long (the water box follows the domain), the end, fields
    and checkpoints only at the end, and the gauges: the scenes' x = 2 h0 one
    (probe 0), the x = 4 h0 one (probe 1) when the tank holds it, and further
    gauges at 1 h0 and (in a tank longer than 8 h0) 8 h0 appended as probes 4
    and 5."""
    length = length_h0 * H0
    sets = [f"fluid.resolution.cells_per_reference={resolution:g}", f"run.end.T={end_T:g}",
            f"domain.length={length:.6g}", f"fluid.water[0].x1={length:.6g}",
            f"outputs.field_interval.T={end_T:g}", f"run.checkpoint_interval.T={end_T:g}"]
    sets += output_times(end_T)
    sets += ["outputs.probes[4].name=gauge1", "outputs.probes[4].kind=WATER_DEPTH", f"outputs.probes[4].x={H0:.6g}"]
    if length_h0 > 8:
        sets += ["outputs.probes[5].name=gauge8", "outputs.probes[5].kind=WATER_DEPTH",
                 f"outputs.probes[5].x={8 * H0:.6g}"]
    if length_h0 <= 4:
        sets.append(f"outputs.probes[1].x={(length_h0 - 0.5) * H0:.6g}")
    return sets


# ---- reading ---------------------------------------------------------------


def read_csv(path):
    """The columns of a run's CSV file as lists of floats ({} without rows)."""
    table = cosim.read_csv(path)
    return table.as_lists() if len(table) else {}


def sample_header(name):
    """The key=value words of a sample file's comment lines."""
    values = {}
    with open(os.path.join(ROOT, "scenes", "samples", f"{name}.csv")) as f:
        for line in f:
            if not line.startswith("#"):
                break
            for word in line.split():
                if "=" in word:
                    k, v = word.split("=", 1)
                    try:
                        values[k] = float(v)
                    except ValueError:
                        values[k] = v
    return values


def sample_diameters(name):
    with open(os.path.join(ROOT, "scenes", "samples", f"{name}.csv")) as f:
        rows = [line for line in f if not line.startswith("#")]
    data = list(csv.DictReader(rows))
    return [2 * float(r["r"]) for r in data]


def front_speed(T, front):
    """Peak of the local least-squares slope of front/h0 against T over a window of
    FRONT_WINDOW_T (a moving linear fit: the probe's front jumps by a grain when a
    grain joins or leaves the pile's edge). Returns (Fr, T at the peak)."""
    if len(T) < 3:
        return float("nan"), float("nan")
    dT = (T[-1] - T[0]) / (len(T) - 1)
    half = max(1, int(round(FRONT_WINDOW_T / dT / 2)))
    best, best_T = -float("inf"), float("nan")
    for i in range(half, len(T) - half):
        ts = T[i - half:i + half + 1]
        xs = [f / H0 for f in front[i - half:i + half + 1]]
        tm, xm = sum(ts) / len(ts), sum(xs) / len(xs)
        den = sum((t - tm) ** 2 for t in ts)
        slope = sum((t - tm) * (x - xm) for t, x in zip(ts, xs)) / den
        if slope > best:
            best, best_T = slope, T[i]
    return best, best_T


def running_median(values, points):
    """Centred running median (shorter windows at the ends): a gauge reads the
    water column's surface cell by cell, and a splash or an interface cell's
    conversion makes it jump for a probe interval or two (by up to 3 cells)."""
    half = points // 2
    out = []
    for i in range(len(values)):
        window = sorted(values[max(0, i - half):i + half + 1])
        out.append(window[len(window) // 2])
    return out


def metrics(info):
    """The numbers each chart needs, from a run folder."""
    out = os.path.dirname(info["summary_path"]) if "summary_path" in info else info["out"]
    p = read_csv(os.path.join(out, "probes.csv"))
    s = info["summary"]
    m = {"status": s.get("status", "?"), "T_end": s.get("T_end", float("nan")),
         "wall_s": info["wall_s"], "cpu_s": info["cpu_s"],
         "mass_drift": s.get("conservation", {}).get("relative_mass_drift", float("nan")),
         "kappa": float(s.get("fluid", {}).get("hydraulic_radius_factor", "nan")),
         "nx": s["lattice"]["nx"], "ny": s["lattice"]["ny"], "steps": s.get("steps", 0)}
    for g in ("gauge1", "gauge2", "gauge4", "gauge8"):
        col = f"{g}_H"
        if col in p:
            h = running_median(p[col], GAUGE_MEDIAN_POINTS)
            i = max(range(len(h)), key=lambda k: h[k])
            j = min(range(len(h)), key=lambda k: h[k])
            m[f"{g}_crest"] = h[i] - 1
            m[f"{g}_crest_T"] = p["T"][i]
            m[f"{g}_trough"] = h[j] - 1
            m[f"{g}_trough_T"] = p["T"][j]
    m["froude"], m["froude_T"] = front_speed(p["T"], p["grains_front"])
    # A cross-check that no single jump of the front can set: its mean speed
    # over the first two units of T (the wave's crest passes 1 h0 near T = 1 to 1.6).
    k2 = min(range(len(p["T"])), key=lambda k: abs(p["T"][k] - 2.0))
    m["froude_mean"] = (p["grains_front"][k2] - p["grains_front"][0]) / H0 / p["T"][k2] if p["T"][k2] > 0 else float("nan")
    m["front_end_h0"] = p["grains_front"][-1] / H0
    m["probes"] = p
    return m


# ---- the groups ------------------------------------------------------------


def scene_path(name):
    return os.path.join(ROOT, "scenes", "collapse", f"{name}.pbtxt")


def run_group(a, group):
    """Runs one group; returns {label: (info + metrics)}."""
    results = {}

    def one(label, scene_name, sets):
        out = os.path.join(a.out, group, label)
        if a.report_only:
            stamp = os.path.join(out, "beyond_run.json")
            if not os.path.exists(stamp) or json.load(open(stamp)).get("sets") != sets:
                print(f"beyond: --report-only: no run {os.path.relpath(out, ROOT)} with these settings", flush=True)
                return
        info = run_scene(scene_path(scene_name), out, sets, a.reuse or a.report_only)
        info["out"] = out
        info.update(metrics(info))
        info["scene_name"] = scene_name
        results[label] = info

    # One kappa for every run at the reduced resolution: the floor 0.5, which the
    # wide distribution's smallest grains (r = 0.400 mm, 2 cells) need and every
    # other sample accepts, so that the samples differ in their grains only.
    coarse = [f"coupling.hydraulic_radius_factor={COARSE_KAPPA:g}"]
    short = tank_sets(a.resolution, a.short_length, a.short_end_T) + coarse
    if group == "gauges":
        sets = tank_sets(a.resolution, a.gauge_length, a.gauge_end_T) + coarse
        for s in a.gauge_samples:
            one(f"spl{s}", f"spl{s}", sets)
    elif group == "amplitude":
        for s in SAMPLES:
            one(f"spl{s}_dem", f"spl{s}", short + ["grains.engine=dem"])
    elif group == "engines":
        for s in SAMPLES:
            one(f"spl{s}_box2d", f"spl{s}", short + ["grains.engine=box2d"])
    elif group == "kappa":
        sets = tank_sets(a.kappa_resolution, a.kappa_length, a.kappa_end_T)
        for k in a.kappa:
            one(f"spl09_kappa{k:g}", "spl09", sets + [f"coupling.hydraulic_radius_factor={k:g}"])
    elif group == "viscosity":
        sets = tank_sets(a.viscosity_resolution, a.short_length, a.short_end_T)
        for s in a.viscosity_samples:
            one(f"spl{s}_water", f"spl{s}", sets)
            if f"spl{s}_water" not in results:
                continue
            nu = raised_viscosity(results[f"spl{s}_water"], a.raised_tau)
            one(f"spl{s}_raised", f"spl{s}", sets + [f"fluid.kinematic_viscosity={nu:.6g}", "fluid.collision.op=BGK",
                                                     "fluid.collision.smagorinsky=false"])
    elif group in ("aspect", "gsd"):
        sets = short
        for name, spec in FURTHER.items():
            if spec["group"] == group:
                one(name, name, sets)
    return results


def raised_viscosity(water_run, tau):
    """Kinematic viscosity (m^2/s) that puts WATER_RUN's lattice (the same dx and dt,
    from its summary.json) at relaxation time TAU: nu = (tau - 1/2) dx^2 / (3 dt)."""
    lattice = water_run["summary"]["lattice"]
    return (tau - 0.5) / 3.0 * lattice["dx_m"] ** 2 / lattice["dt_s"]


def make_samples():
    tool = os.path.join(os.environ.get("COSIM_BUILD_DIR", os.path.join(ROOT, "build")), "grain_service",
                        "grain_make_samples")
    log = []
    for name, spec in FURTHER.items():
        cmd = [tool, "--name", name, "--seed", SPL07_SEED, "--out-dir", os.path.join(ROOT, "scenes", "samples")]
        cmd += spec["args"]
        print("beyond: " + " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd), flush=True)
        text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        print(text, end="", flush=True)
        log.append(f"# {' '.join(cmd[1:])}\n{text}")
    with open(os.path.join(ROOT, "scenes", "samples", "further_samples_report.txt"), "w") as f:
        f.write("".join(log).replace(ROOT + "/", ""))


# ---- charts and tables -----------------------------------------------------


def spearman(xs, ys):
    """Rank correlation of two short lists (no ties expected)."""
    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0] * len(v)
        for k, i in enumerate(order):
            r[i] = k
        return r
    rx, ry = ranks(xs), ranks(ys)
    n = len(xs)
    return 1 - 6 * sum((a - b) ** 2 for a, b in zip(rx, ry)) / (n * (n * n - 1)) if n > 1 else float("nan")


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_csv(path, fields, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fields)
        for r in rows:
            w.writerow([(f"{v:.6g}" if isinstance(v, float) else v) for v in r])


def hc_of(name):
    return sample_header(name)["hc_over_h0"]


def f4(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.4f}"


def f2(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.2f}"


def profile_extremes(r, T, window_h0=2.0):
    """(max, min) of h/h0 - 1 over x <= WINDOW_H0 h0 in the run's profile at T (nan, nan without one)."""
    path = os.path.join(r["out"], "profiles", f"surface_T{T:g}.csv")
    if not os.path.exists(path):
        return float("nan"), float("nan")
    q = read_csv(path)
    hs = [h / H0 - 1 for x, h in zip(q["x"], q["h"]) if x <= window_h0 * H0]
    return max(hs), min(hs)


def chart_gauges(res, folder):
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7), sharex=True)
    rows = []
    for k, (label, r) in enumerate(sorted(res.items())):
        p = r["probes"]
        for ax, g in zip(axes, ("gauge2", "gauge4", "gauge8")):
            if f"{g}_H" in p:
                ax.plot(p["T"], [h - 1 for h in p[f"{g}_H"]], color=f"C{k}", lw=0.9,
                        label=f"{label} (hc/h0 = {hc_of(r['scene_name']):.3f})")
        for i, T in enumerate(p["T"]):
            rows.append([label, T] + [p.get(f"{g}_H", [float("nan")] * len(p["T"]))[i]
                                      for g in ("gauge1", "gauge2", "gauge4", "gauge8")])
    for ax, x in zip(axes, (2, 4, 8)):
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_ylabel(f"h/h0 - 1 at x = {x} h0")
    axes[0].legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel("T = t sqrt(g/h0)")
    axes[0].set_title("Wave gauges (DEM, 5 cells per mean diameter)")
    save(fig, os.path.join(folder, "gauges.png"))
    write_csv(os.path.join(folder, "gauges.csv"), ["run", "T", "gauge1_H", "gauge2_H", "gauge4_H", "gauge8_H"], rows)


def chart_amplitude(res, folder):
    runs = sorted(res.items(), key=lambda kv: hc_of(kv[1]["scene_name"]))
    hc = [hc_of(r["scene_name"]) for _, r in runs]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    # The short tank's 4 h0 gauge is one h0 from the wall and sees the wave only
    # after the run's end: the charts use the gauges at 1 and 2 h0.
    for g, style, color in (("gauge2", "o", "C0"), ("gauge1", "s", "C1")):
        ys = [r.get(f"{g}_crest", float("nan")) for _, r in runs]
        axes[0].plot(hc, ys, style + "-", color=color, label=f"crest at x = {g[5:]} h0")
        axes[1].plot([r["froude"] for _, r in runs], ys, style, color=color, label=f"crest at x = {g[5:]} h0 (peak Fr)")
        axes[1].plot([r["froude_mean"] for _, r in runs], ys, style, color=color, mfc="none",
                     label=f"crest at x = {g[5:]} h0 (mean Fr over T < 2)")
    axes[0].set_xlabel("hc/h0")
    axes[1].set_xlabel("Fr = front speed / sqrt(g h0) (filled: peak; open: mean over T < 2)")
    for ax in axes:
        ax.set_ylabel("leading-wave amplitude (h/h0 - 1)")
        ax.legend(fontsize=8)
    for label, r in runs:
        axes[1].annotate(label.split("_")[0], (r["froude"], r.get("gauge2_crest")), fontsize=7, xytext=(3, 3),
                         textcoords="offset points")
    axes[0].set_title("Against the column height")
    axes[1].set_title("Against the granular front's Froude number")
    save(fig, os.path.join(folder, "amplitude.png"))
    write_csv(os.path.join(folder, "amplitude.csv"),
              ["run", "hc_over_h0", "froude", "froude_T", "froude_mean_T0_2", "crest_1h0", "crest_1h0_T", "crest_2h0", "crest_2h0_T", "crest_4h0", "crest_4h0_T",
               "crest_8h0", "crest_8h0_T", "trough_2h0", "front_end_h0", "T_end", "status"],
              [[label, hc_of(r["scene_name"]), r["froude"], r["froude_T"], r["froude_mean"], r.get("gauge1_crest"),
                r.get("gauge1_crest_T"), r.get("gauge2_crest"),
                r.get("gauge2_crest_T"), r.get("gauge4_crest"), r.get("gauge4_crest_T"), r.get("gauge8_crest"),
                r.get("gauge8_crest_T"), r.get("gauge2_trough"), r["front_end_h0"], r["T_end"], r["status"]]
               for label, r in runs])


def chart_engines(res, dem_runs, folder):
    """Box2D (RES) beside the DEM (DEM_RUNS, the amplitude group: same tank, same end)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    dem = {r["scene_name"]: r for r in dem_runs.values()}
    box = {r["scene_name"]: r for r in res.values()}
    for name, series, style, c in (("DEM", dem, "o", "C0"), ("Box2D", box, "s", "C3")):
        names = sorted(series, key=hc_of)
        if not names:
            continue
        axes[0].plot([hc_of(n) for n in names], [series[n].get("gauge2_crest") for n in names], style + "-",
                     color=c, label=f"{name}, crest at 2 h0")
        axes[0].plot([hc_of(n) for n in names], [series[n].get("gauge1_crest") for n in names], style + ":",
                     color=c, mfc="none", label=f"{name}, crest at 1 h0")
        axes[1].plot([hc_of(n) for n in names], [series[n]["froude"] for n in names], style + "-", color=c,
                     label=f"{name}, peak")
        axes[1].plot([hc_of(n) for n in names], [series[n]["froude_mean"] for n in names], style + ":", color=c,
                     mfc="none", label=f"{name}, mean over T < 2")
        for n in names:
            r = series[n]
            rows.append([name, n, hc_of(n), r.get("gauge2_crest"), r.get("gauge2_crest_T"), r.get("gauge1_crest"),
                         r["froude"], r["froude_T"], r["froude_mean"], r["front_end_h0"], r["T_end"], r["status"]])
    axes[0].set_ylabel("leading-wave amplitude (h/h0 - 1)")
    axes[1].set_ylabel("Fr of the granular front")
    for ax in axes:
        ax.set_xlabel("hc/h0")
        ax.legend(fontsize=8)
    axes[0].set_title("Both grain engines: wave")
    axes[1].set_title("Both grain engines: granular front")
    save(fig, os.path.join(folder, "engines.png"))
    write_csv(os.path.join(folder, "engines.csv"),
              ["engine", "sample", "hc_over_h0", "crest_2h0", "crest_2h0_T", "crest_1h0", "froude", "froude_T",
               "froude_mean_T0_2", "front_end_h0", "T_end", "status"], rows)
    return rows


def chart_kappa(res, folder):
    runs = sorted(res.values(), key=lambda r: r["kappa"])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for r in runs:
        p = r["probes"]
        axes[0].plot(p["T"], [h - 1 for h in p["gauge1_H"]], lw=0.9, label=f"kappa = {r['kappa']:.4g}")
    axes[0].set_xlabel("T")
    axes[0].set_ylabel("h/h0 - 1 at x = 1 h0")
    axes[0].legend(fontsize=8)
    axes[0].set_title("spl09: gauge at x = 1 h0")
    ks = [r["kappa"] for r in runs]
    for g, style in (("gauge1", "o-"), ("gauge2", "s--")):
        axes[1].plot(ks, [r.get(f"{g}_crest") for r in runs], style, label=f"crest at x = {g[5:]} h0 (by T end)")
    for T, style in ((1, "v:"), (1.5, "^:")):
        axes[1].plot(ks, [(lambda e: e[0] - e[1])(profile_extremes(r, T)) for r in runs], style,
                     label=f"max - min of h/h0 over x <= 2 h0, T = {T:g}")
    axes[1].set_xlabel("hydraulic-radius factor kappa (8 cells per diameter)")
    axes[1].set_ylabel("h/h0 - 1, or max - min of h/h0")
    axes[1].legend(fontsize=8)
    axes[1].set_title("spl09: amplitude against kappa")
    save(fig, os.path.join(folder, "kappa.png"))
    write_csv(os.path.join(folder, "kappa.csv"),
              ["run", "kappa", "crest_1h0", "crest_1h0_T", "crest_2h0", "crest_2h0_T", "trough_1h0", "froude",
               "front_end_h0", "T_end", "status"],
              [[os.path.basename(r["out"]), r["kappa"], r.get("gauge1_crest"), r.get("gauge1_crest_T"),
                r.get("gauge2_crest"), r.get("gauge2_crest_T"), r.get("gauge1_trough"), r["froude"],
                r["front_end_h0"], r["T_end"], r["status"]] for r in runs])
    return runs


def chart_viscosity(res, folder):
    """Profiles, the 2 h0 gauge and the pile's front under both viscosity policies."""
    pairs = sorted({r["scene_name"] for r in res.values()})
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for k, name in enumerate(pairs):
        for policy, style in (("water", "-"), ("raised", "--")):
            r = res.get(f"{name}_{policy}")
            if r is None:
                continue
            tag = f"{name}, {policy} (tau = {r['summary']['lattice']['tau']:.4f})"
            for T, shade in ((1, 0), (2, 1)):
                path = os.path.join(r["out"], "profiles", f"surface_T{T:g}.csv")
                if os.path.exists(path):
                    q = read_csv(path)
                    axes[0].plot([x / H0 for x in q["x"]], [h / H0 - 1 for h in q["h"]], style,
                                 color=f"C{2 * k + shade}", lw=0.9, label=f"{tag}, T = {T:g}")
            pr = r["probes"]
            axes[1].plot(pr["T"], [h - 1 for h in running_median(pr["gauge2_H"], GAUGE_MEDIAN_POINTS)], style,
                         color=f"C{2 * k}", lw=0.9, label=tag)
            axes[2].plot(pr["T"], [x / H0 for x in pr["grains_front"]], style, color=f"C{2 * k}", lw=0.9, label=tag)
    axes[0].set_xlim(0, 3)
    axes[0].set_xlabel("x/h0")
    axes[0].set_ylabel("h/h0 - 1")
    axes[0].set_title("Free surface at T = 1 and 2")
    axes[0].legend(fontsize=6)
    axes[1].set_xlabel("T")
    axes[1].set_ylabel("h/h0 - 1 at x = 2 h0")
    axes[1].set_title("Gauge at 2 h0")
    axes[1].legend(fontsize=7)
    axes[2].set_xlabel("T")
    axes[2].set_ylabel("pile front x/h0")
    axes[2].set_title("Granular front")
    axes[2].legend(fontsize=7)
    save(fig, os.path.join(folder, "viscosity.png"))
    rows = []
    for label, r in sorted(res.items()):
        e1, e2 = profile_extremes(r, 1), profile_extremes(r, 2)
        lat = r["summary"]["lattice"]
        rows.append([label, lat["tau"], (lat["tau"] - 0.5) / 3.0 * lat["dx_m"] ** 2 / lat["dt_s"],
                     r.get("gauge1_crest"), r.get("gauge1_crest_T"), r.get("gauge2_crest"), r.get("gauge2_crest_T"),
                     r.get("gauge1_trough"), e1[0] - e1[1], e2[0] - e2[1], r["froude"], r["froude_mean"],
                     r["front_end_h0"], r["T_end"], r["status"]])
    write_csv(os.path.join(folder, "viscosity.csv"),
              ["run", "tau", "nu_m2_s", "crest_1h0", "crest_1h0_T", "crest_2h0", "crest_2h0_T", "trough_1h0",
               "range_T1", "range_T2", "froude", "froude_mean", "front_end_h0", "T_end", "status"], rows)
    return rows


def chart_further(res, reference, folder, group):
    """aspect or gsd: spl07 (reference) beside its two variants."""
    runs = dict(res)
    if reference is not None:
        runs["spl07"] = reference
    if group == "aspect":
        key = {n: sample_header(r["scene_name"])["height_m"] / sample_header(r["scene_name"])["width_m"]
               for n, r in runs.items()}
        xlabel = "aspect ratio a = hc/L (316 grains each)"
        title = "Column aspect ratio"
    else:
        def cv(name):
            d = sample_diameters(name)
            area = [x * x for x in d]
            mean = sum(x * w for x, w in zip(d, area)) / sum(area)
            return math.sqrt(sum(w * (x - mean) ** 2 for x, w in zip(d, area)) / sum(area)) / mean
        key = {n: cv(r["scene_name"]) for n, r in runs.items()}
        xlabel = "spread of the diameters by area, sd(d)/mean(d)"
        title = "Grain-size distribution (beta a = b, hc = 29.4 mm)"
    order = sorted(runs, key=lambda n: key[n])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for n in order:
        p = runs[n]["probes"]
        axes[0].plot(p["T"], [h - 1 for h in p["gauge2_H"]], lw=0.9, label=f"{n} ({key[n]:.3g})")
    axes[0].set_xlabel("T")
    axes[0].set_ylabel("h/h0 - 1 at x = 2 h0")
    axes[0].legend(fontsize=8)
    axes[0].set_title("Gauge at x = 2 h0")
    axes[1].plot([key[n] for n in order], [runs[n].get("gauge2_crest") for n in order], "o-", label="crest at 2 h0")
    axes[1].plot([key[n] for n in order], [-runs[n].get("gauge1_trough", float("nan")) for n in order], "v:",
                 label="trough depth at 1 h0")
    ax2 = axes[1].twinx()
    ax2.plot([key[n] for n in order], [runs[n]["froude"] for n in order], "s--", color="C3", label="front Fr")
    ax2.set_ylabel("Fr of the granular front", color="C3")
    axes[1].set_xlabel(xlabel)
    axes[1].set_ylabel("|h/h0 - 1|")
    axes[1].legend(fontsize=8, loc="upper left")
    axes[1].set_title(title)
    save(fig, os.path.join(folder, f"{group}.png"))
    rows = []
    for n in order:
        r = runs[n]
        h = sample_header(r["scene_name"])
        rows.append([n, key[n], int(h.get("count", 0)) if "count" in h else len(sample_diameters(r["scene_name"])),
                     h["width_m"], h["height_m"], h["hc_over_h0"], h.get("packing_fraction"), r.get("gauge2_crest"),
                     r.get("gauge2_crest_T"), r.get("gauge1_trough"), r["froude"], r["froude_T"], r["front_end_h0"],
                     r["T_end"], r["status"], r["out"]])
    write_csv(os.path.join(folder, f"{group}.csv"),
              ["run", "x_value", "grains", "width_m", "hc_m", "hc_over_h0", "packing_fraction", "crest_2h0",
               "crest_2h0_T", "trough_1h0", "froude", "froude_T", "front_end_h0", "T_end", "status"],
              [r[:-1] for r in rows])
    return rows, xlabel


# ---- the report ------------------------------------------------------------


def write_report(a, path, results, cmd, total_cpu, total_wall):
    L = []
    w = L.append
    gauges = results.get("gauges", {})
    w("# Beyond the paper\n")
    how = "; this copy was written with --report-only from the runs already made" if a.report_only else ""
    w(f"Written by `{cmd}` (scripts/beyond_paper.py{how}) from runs through the real services "
      f"(`scripts/cosim run`, not `--in-process`), in `{os.path.relpath(a.out, ROOT)}`. Charts and the CSV files "
      "behind them: `docs/paper/beyond/`.\n")
    w(f"**Resolution: {a.resolution:g} cells per mean grain diameter** (the scenes use 8; the hydraulic-radius and viscosity "
      f"runs use {a.kappa_resolution:g}, see below). At 5 cells the default kappa is the floor, 0.5, against "
      "0.69 at 8 cells. These are not converged numbers: *Resolution* below compares spl09 at 5 and 8 cells "
      "per diameter. Trends between runs at one resolution are what these charts show.\n")
    w("Definitions:\n")
    w("- **Leading-wave amplitude** A(x) = max over the run of h/h0 - 1 at the gauge at x (the probes are written "
      f"every 0.01 in T), after a running median over {GAUGE_MEDIAN_POINTS} probe rows: a gauge reads the surface "
      "of its water column cell by cell, and a splash or an interface cell's conversion makes it jump for a row or "
      "two, by up to 3 cells. The crest is the first wave's as long as it passes the gauge before the run ends "
      "(at 2 h0 it passes at T = 2.5 to 3.5); the T of the maximum is in the tables. One lattice cell is "
      f"h0/{H0 / 0.2e-3:.0f} = {0.2e-3 / H0:.4f} h0 at 5 cells per diameter: the amplitudes below are 1.5 to 5 cells.")
    w(f"- **Granular front speed**: the pile front (`grains_front` in probes.csv: the right-most extent of the "
      f"grains connected to the left wall through contacts) over h0, against T; its slope by a moving linear "
      f"least-squares fit over a window of {FRONT_WINDOW_T:g} in T; the peak of that slope over the run. As "
      "T = t sqrt(g/h0), d(x/h0)/dT = U/sqrt(g h0): the peak slope is the front's **Froude number** Fr.")
    w("- hc/h0: from the sample file (grain area over width and packing fraction, docs/grains.md).\n")

    def at_end_note(res):
        late = [label for label, r in sorted(res.items())
                if r.get("gauge2_crest_T", 0) >= r["T_end"] - 0.05]
        if late:
            w(f"A(2 h0) of {', '.join(late)} is at the end of the run: the crest had not passed 2 h0 yet, so it "
              "is a lower bound.\n")

    def run_table(res, title):
        w(f"Runs ({title}):\n")
        w("| run | nx x ny | steps | T end | status | wall (s) | CPU (s) | mass drift |")
        w("|---|---|---|---|---|---|---|---|")
        for label, r in sorted(res.items()):
            w(f"| {label} | {r['nx']} x {r['ny']} | {r['steps']} | {r['T_end']:.3f} | {r['status']} | "
              f"{r['wall_s']:.0f} | {r['cpu_s']:.0f} | {r['mass_drift']:.2e} |")
        for label, r in sorted(res.items()):
            if r["status"] != "completed":
                w(f"\n**{label} did not complete**: {r['summary'].get('failure', '?')}")
        w("")

    if gauges:
        w("## 1. Wave gauges at x = 2, 4 and 8 h0\n")
        w(f"spl{' and spl'.join(a.gauge_samples)} with the DEM in a tank {a.gauge_length:g} h0 long (the scenes' is "
          f"8 h0; `--set domain.length`, `fluid.water[0].x1`), to T = {a.gauge_end_T:g}, gauges at 1, 2, 4 and 8 h0 "
          "(1 and 8 appended to the scene's probe list with `--set outputs.probes[4].name=...`: an index one past "
          "the end appends an entry).\n")
        w(NOTES.get("gauges_setup", ""))
        w("![gauges](beyond/gauges.png)\n")
        run_table(gauges, "gauges")
        w("Crest and trough at each gauge (h/h0 - 1, and the T it occurs at); series in `gauges.csv`:\n")
        w("| run | hc/h0 | crest 1 h0 (T) | crest 2 h0 (T) | crest 4 h0 (T) | crest 8 h0 (T) | trough 1 h0 (T) | "
          "trough 8 h0 (T) | Fr (T) |")
        w("|---|---|---|---|---|---|---|---|---|")
        for label, r in sorted(gauges.items()):
            def ct(g, kind):
                v = r.get(f"{g}_{kind}")
                if v is None:
                    return "-"
                at_end = " at the end" if r[f"{g}_{kind}_T"] >= r["T_end"] - 0.05 else ""
                return f"{v:+.4f} ({r[f'{g}_{kind}_T']:.2f}{at_end})"
            w(f"| {label} | {hc_of(r['scene_name']):.4f} | {ct('gauge1', 'crest')} | {ct('gauge2', 'crest')} | "
              f"{ct('gauge4', 'crest')} | {ct('gauge8', 'crest')} | {ct('gauge1', 'trough')} | "
              f"{ct('gauge8', 'trough')} | {r['froude']:.3f} ({r['froude_T']:.2f}) |")
        w("")
        short = results.get("amplitude", {})
        both = [(label, r, short[f"{label}_dem"]) for label, r in sorted(gauges.items()) if f"{label}_dem" in short]
        if both:
            w(f"The same samples in the short tank ({a.short_length:g} h0, section 2) against the long one, over the "
              "short run's time span:\n")
            w("| sample | A(1 h0) long | A(1 h0) short | A(2 h0) long | A(2 h0) short | Fr (peak) long | "
              "Fr (peak) short | Fr (mean, T < 2) long | Fr (mean) short |")
            w("|---|---|---|---|---|---|---|---|---|")
            for label, r, q in both:
                p = r["probes"]
                n = len([T for T in p["T"] if T <= q["T_end"] + 1e-9])
                crest = {g: max(running_median(p[f"{g}_H"][:n], GAUGE_MEDIAN_POINTS)) - 1 for g in ("gauge1", "gauge2")}
                fr, _ = front_speed(p["T"][:n], p["grains_front"][:n])
                w(f"| {label} | {crest['gauge1']:.4f} | {f4(q.get('gauge1_crest'))} | {crest['gauge2']:.4f} | "
                  f"{f4(q.get('gauge2_crest'))} | {fr:.3f} | {q['froude']:.3f} | {r['froude_mean']:.3f} | "
                  f"{q['froude_mean']:.3f} |")
            w("")
        w(NOTES.get("gauges", ""))

    amp = results.get("amplitude", {})
    if amp:
        w("## 2. Leading-wave amplitude against hc/h0 and against the front's Froude number\n")
        w(f"The five samples with the DEM in a tank {a.short_length:g} h0 long to T = {a.short_end_T:g} "
          "(these runs are also the DEM side of section 3 and the spl07 reference of section 5).\n")
        w("![amplitude](beyond/amplitude.png)\n")
        run_table(amp, "DEM, short tank")
        w("| run | hc/h0 | Fr: peak (at T) | Fr: mean over T < 2 | A(1 h0) (T) | A(2 h0) (T) | trough at 1 h0 | "
          "front at the end (x/h0) |")
        w("|---|---|---|---|---|---|---|---|")
        for label, r in sorted(amp.items(), key=lambda kv: hc_of(kv[1]["scene_name"])):
            w(f"| {label} | {hc_of(r['scene_name']):.4f} | {r['froude']:.4f} ({r['froude_T']:.2f}) | "
              f"{r['froude_mean']:.4f} | {f4(r.get('gauge1_crest'))} ({f2(r.get('gauge1_crest_T'))}) | "
              f"{f4(r.get('gauge2_crest'))} ({f2(r.get('gauge2_crest_T'))}) | {f4(r.get('gauge1_trough'))} | "
              f"{r['front_end_h0']:.3f} |")
        w("")
        order = sorted(amp.values(), key=lambda r: hc_of(r["scene_name"]))
        for g, x in (("gauge2", "2 h0"), ("gauge1", "1 h0")):
            vals = [r.get(f"{g}_crest") for r in order]
            mono = all(vals[i + 1] > vals[i] for i in range(len(vals) - 1))
            w(f"- A({x}) {'grows' if mono else 'does not grow'} monotonically with hc/h0 "
              f"({', '.join(f'{v:.4f}' for v in vals)}); from the lowest column to the highest it changes by a "
              f"factor {vals[-1] / vals[0]:.2f}.")
        for key, name in (("froude", "peak"), ("froude_mean", "mean over T < 2")):
            rho = spearman([r[key] for r in order], [r["gauge2_crest"] for r in order])
            fr = [r[key] for r in order]
            w(f"- Fr ({name}) spans {min(fr):.3f} to {max(fr):.3f} (a factor {max(fr) / min(fr):.2f}); its rank "
              f"correlation with A(2 h0) over the five samples is {rho:+.2f} (Spearman; +1 would be a monotonic "
              f"relation), and with hc/h0 {spearman([hc_of(r['scene_name']) for r in order], fr):+.2f}.")
        w("")
        at_end_note(amp)
        w(NOTES.get("amplitude", ""))

    if "engines" in results:
        res = results["engines"]
        w("## 3. Both grain engines\n")
        w(f"Box2D (`--grain-engine box2d`) for the five samples, in the same {a.short_length:g} h0 tank to T = "
          f"{a.short_end_T:g} as the DEM runs of section 2, with the same scene otherwise (Box2D has no "
          "spring-dashpot: k_n, beta have no counterpart, see docs/grains.md).\n")
        w("![engines](beyond/engines.png)\n")
        run_table(res, "Box2D")
        w("| engine | sample | hc/h0 | A(2 h0) (T) | A(1 h0) | Fr: peak (T) | Fr: mean over T < 2 | "
          "front at the end (x/h0) | T end |")
        w("|---|---|---|---|---|---|---|---|---|")
        for row in results["engines_rows"]:
            w(f"| {row[0]} | {row[1]} | {row[2]:.4f} | {f4(row[3])} ({f2(row[4])}) | {f4(row[5])} | "
              f"{f4(row[6])} ({f2(row[7])}) | {f4(row[8])} | {row[9]:.3f} | {row[10]:.2f} |")
        w("")
        dem = {r["scene_name"]: r for r in results.get("amplitude", {}).values()}
        box = {r["scene_name"]: r for r in res.values()}
        common = sorted(set(dem) & set(box), key=hc_of)
        if common:
            w("Box2D over the DEM, sample by sample (" + ", ".join(common) + "):\n")
            for key, name in (("gauge2_crest", "A(2 h0)"), ("gauge1_crest", "A(1 h0)"),
                              ("froude_mean", "Fr, mean over T < 2"), ("front_end_h0", "front at T end")):
                ratios = [box[n][key] / dem[n][key] for n in common]
                w(f"- {name}: {', '.join(f'{q:.2f}' for q in ratios)}")
            vals = [box[n]["gauge2_crest"] for n in common]
            mono = all(vals[i + 1] > vals[i] for i in range(len(vals) - 1))
            w(f"- Box2D's A(2 h0) {'grows' if mono else 'does not grow'} monotonically with hc/h0.\n")
        at_end_note(res)
        w(NOTES.get("engines", ""))

    if "kappa" in results:
        runs = results["kappa_runs"]
        w("## 4. The hydraulic-radius factor kappa\n")
        kappas = ", ".join(f"{r['kappa']:.4g}" for r in runs)
        w(f"spl09 at kappa = {kappas} "
          f"(`--set coupling.hydraulic_radius_factor=K`), at **{a.kappa_resolution:g} cells per diameter**, in a "
          f"{a.kappa_length:g} h0 tank to T = {a.kappa_end_T:g} (the x = 4 h0 gauge moved to 3.5 h0).\n")
        w(NOTES.get("kappa_choice", ""))
        w("![kappa](beyond/kappa.png)\n")
        run_table(results["kappa"], "kappa")
        w("Gauges, and the profile's extremes over x <= 2 h0 (as in docs/paper.md's Figure 6, window 2 h0):\n")
        w("| kappa | crest at 1 h0 (T) | crest at 2 h0 (T) | T = 1: max, min of h/h0 - 1 | T = 1: max - min | "
          "T = 1.5: max, min | T = 1.5: max - min | Fr: peak, mean over the run | front at the end (x/h0) |")
        w("|---|---|---|---|---|---|---|---|---|")
        for r in runs:
            e1, e15 = profile_extremes(r, 1), profile_extremes(r, 1.5)
            w(f"| {r['kappa']:.4g} | {f4(r.get('gauge1_crest'))} ({f2(r.get('gauge1_crest_T'))}) | "
              f"{f4(r.get('gauge2_crest'))} ({f2(r.get('gauge2_crest_T'))}) | {e1[0]:+.4f}, {e1[1]:+.4f} | "
              f"{e1[0] - e1[1]:.4f} | {e15[0]:+.4f}, {e15[1]:+.4f} | {e15[0] - e15[1]:.4f} | "
              f"{r['froude']:.3f}, {r['froude_mean']:.3f} | {r['front_end_h0']:.3f} |")
        base = [r for r in runs if abs(r["kappa"] - 0.69) < 1e-9]
        if base:
            b1 = profile_extremes(base[0], 1)
            b15 = profile_extremes(base[0], 1.5)
            w("\nChange against the default kappa = 0.69: " + "; ".join(
                f"kappa {r['kappa']:.4g}: crest at 1 h0 {100 * (r['gauge1_crest'] / base[0]['gauge1_crest'] - 1):+.1f} %, "
                f"max - min at T = 1 {100 * ((lambda e: e[0] - e[1])(profile_extremes(r, 1)) / (b1[0] - b1[1]) - 1):+.1f} %, "
                f"at T = 1.5 {100 * ((lambda e: e[0] - e[1])(profile_extremes(r, 1.5)) / (b15[0] - b15[1]) - 1):+.1f} %"
                for r in runs if r is not base[0]) + ".")
        w("")
        w(NOTES.get("kappa", ""))

    for group, heading in (("aspect", "5a. Further work: the column aspect ratio"),
                           ("gsd", "5b. Further work: the grain-size distribution")):
        if group not in results:
            continue
        rows, xlabel = results[f"{group}_rows"]
        w(f"## {heading}\n")
        w(NOTES.get(group + "_setup", ""))
        w(f"![{group}](beyond/{group}.png)\n")
        run_table(results[group], group)
        w(f"| run | {xlabel} | grains | width (mm) | hc (mm) | hc/h0 | packing fraction | A(2 h0) (T) | "
          "trough at 1 h0 | Fr (T) | front at the end (x/h0) |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            w(f"| {r[0]} | {r[1]:.4f} | {r[2]} | {r[3] * 1e3:.2f} | {r[4] * 1e3:.2f} | {r[5]:.4f} | "
              f"{f4(r[6])} | {f4(r[7])} ({f2(r[8])}) | {f4(r[9])} | {f4(r[10])} ({f2(r[11])}) | {r[12]:.3f} |")
        w("")
        at_end_note(results[group])
        w(NOTES.get(group, ""))

    if "viscosity" in results:
        rows = results["viscosity_rows"]
        w("## 6. The viscosity policy: water's viscosity with TRT and Smagorinsky, or a raised viscosity\n")
        w(f"spl{' and spl'.join(a.viscosity_samples)} at the scenes' own **{a.viscosity_resolution:g} cells per "
          f"diameter** (kappa at its default), in a {a.short_length:g} h0 tank to T = {a.short_end_T:g}, under "
          "the two policies a lattice Boltzmann study of lab-scale water can take: *water*, the scenes' policy "
          "(nu = 1e-6 m^2/s, tau a few thousandths above 1/2, TRT with the Smagorinsky model, constant 0.2), and "
          f"*raised*, the same lattice and time step at tau = {a.raised_tau:g} (`--set fluid.kinematic_viscosity=NU "
          "fluid.collision.op=BGK fluid.collision.smagorinsky=false`), the classic way to keep BGK stable, which "
          "makes the fluid about 18 times as viscous as water.\n")
        w(NOTES.get("viscosity_setup", ""))
        w("![viscosity](beyond/viscosity.png)\n")
        run_table(results["viscosity"], "viscosity")
        w("| run | tau | nu (m^2/s) | crest 1 h0 (T) | crest 2 h0 (T) | trough 1 h0 | max - min of h/h0, "
          "x <= 2 h0, T = 1 | the same, T = 2 | Fr: peak, mean (T < 2) | front at the end (x/h0) |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            w(f"| {r[0]} | {r[1]:.4f} | {r[2]:.3g} | {f4(r[3])} ({f2(r[4])}) | {f4(r[5])} ({f2(r[6])}) | "
              f"{f4(r[7])} | {r[8]:.4f} | {r[9]:.4f} | {r[10]:.3f}, {r[11]:.3f} | {r[12]:.3f} |")
        by = {r[0]: r for r in rows}
        changes = []
        for s in a.viscosity_samples:
            wr, rr = by.get(f"spl{s}_water"), by.get(f"spl{s}_raised")
            if wr and rr:
                def pct(i):
                    return f"{100 * (rr[i] / wr[i] - 1):+.0f} %" if wr[i] else "-"
                changes.append(f"spl{s}: crest at 1 h0 {pct(3)}, at 2 h0 {pct(5)}, max - min at T = 1 {pct(8)} "
                               f"and T = 2 {pct(9)}, mean front speed {pct(11)}, front at the end {pct(12)}")
        if changes:
            w("\nRaised against water: " + "; ".join(changes) + ".\n")
        w(NOTES.get("viscosity", ""))

    w("## Resolution\n")
    w(f"Everything above except sections 4 and 6 is at {a.resolution:g} cells per mean diameter with kappa = "
      f"{COARSE_KAPPA:g}. An earlier main report (docs/paper.md at commit a0ba789, Smagorinsky constant 0.1) "
      "found the wave amplitude max - min of h/h0 at T = 0.5 and 1 to differ by 1 to 16 % between 6 and 8 "
      "cells per diameter; 5 cells is coarser still, and its kappa is lower (0.5 against 0.69 at 8 cells), "
      "which section 4 shows to matter by itself.\n")
    coarse = results.get("amplitude", {}).get("spl09_dem")
    fine = [r for r in results.get("kappa_runs", []) if abs(r["kappa"] - 0.69) < 1e-9]
    if coarse and fine:
        fine = fine[0]
        w(f"spl09 at both resolutions, each at its default kappa ({a.resolution:g} cells: section 2's run, "
          f"{a.short_length:g} h0 tank; {a.kappa_resolution:g} cells: section 4's kappa = 0.69 run, "
          f"{a.kappa_length:g} h0 tank), over T <= {fine['T_end']:.2f}:\n")
        w(f"| quantity | {a.resolution:g} cells/d, kappa {COARSE_KAPPA:g} | {a.kappa_resolution:g} cells/d, "
          "kappa 0.69 | difference |")
        w("|---|---|---|---|")

        def upto(r, col, fn):
            p = r["probes"]
            return fn(v for T, v in zip(p["T"], p[col]) if T <= fine["T_end"] + 1e-9)

        def amp_at(r, T):
            path = os.path.join(r["out"], "profiles", f"surface_T{T:g}.csv")
            if not os.path.exists(path):
                return float("nan")
            q = read_csv(path)
            hs = [h / H0 for x, h in zip(q["x"], q["h"]) if x <= 2 * H0]
            return max(hs) - min(hs)
        pairs = [("crest at 1 h0, max h/h0 - 1", upto(coarse, "gauge1_H", max) - 1, upto(fine, "gauge1_H", max) - 1),
                 ("max - min of h/h0 over x <= 2 h0 at T = 1", amp_at(coarse, 1), amp_at(fine, 1)),
                 ("front x/h0 at the end of the fine run",
                  upto(coarse, "grains_front", max) / H0, upto(fine, "grains_front", max) / H0)]
        for name, c, f in pairs:
            diff = f"{100 * (c / f - 1):+.0f} %" if f != 0 else "-"
            w(f"| {name} | {c:.4f} | {f:.4f} | {diff} |")
        w("")
    w(NOTES.get("resolution", ""))
    w("## Cost\n")
    all_runs = [r for g in GROUPS for r in results.get(g, {}).values()]
    w(f"All the runs above: {sum(r['cpu_s'] for r in all_runs) / 60:.1f} CPU-minutes and "
      f"{sum(r['wall_s'] for r in all_runs) / 60:.1f} minutes of wall time ({len(all_runs)} runs, "
      "on the shared 2-core machine, up to three at a time; the CPU time is the launcher's and its services'). "
      + ("" if a.report_only else f"This invocation ran {total_cpu / 60:.1f} CPU-minutes in "
         f"{total_wall / 60:.1f} minutes. ")
      + "Every run's own figures are in its run table.\n")
    w(NOTES.get("provenance", ""))
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


# Text that reads the numbers (filled in once the runs were seen; the tables
# above it are regenerated from the runs every time).
NOTES = {
    "kappa_choice": (
        "Which values the validation accepts: kappa must leave 2 fluid cells between the smallest touching grains, "
        "2 r_min (1 - kappa)/dx >= 2, and the guard refuses kappa below 0.5 ('the grains are resolved too "
        "coarsely'). spl09's smallest grain has r_min = 0.403 mm. At 5 cells per diameter (dx = 0.2 mm) that leaves "
        "kappa in [0.5, 0.504]: no room for a study (`--set coupling.hydraulic_radius_factor=0.6` is refused: "
        "'kappa = 0.6 leaves 1.6 fluid cells between the smallest touching grains; at least 2 are needed'). At 8 "
        "cells (dx = 0.125 mm) the range is [0.5, 0.690]: the runs take **0.5, 0.6 and 0.69** (0.69 is the "
        "default there, 2.0 cells). **0.8 is refused** at 8 cells too ('kappa = 0.8 leaves 1.3 fluid cells'); it "
        "would need 12.5 cells per diameter, about 4 times the cost of 8 cells per unit of T, over this budget. "
        "So the brief's 0.6 / 0.69 / 0.8 became 0.5 / 0.6 / 0.69.\n"),
    "amplitude": (
        "Reading: the leading wave grows steadily with the column height at both gauges, as the paper's "
        "Figure 6 says of the extremes: at 2 h0 by a factor 2.7 from spl05 to spl09 (0.0080 to 0.0212 h0), at "
        "1 h0 by a factor 5.2 (0.0045 to 0.0235), where the crest is set while the column is still collapsing "
        "(T = 1 to 2). The front's Froude number is small (0.20 to 0.24 on the mean over T < 2, 0.31 to 0.50 at "
        "the peak) and varies much less than the wave (a factor 1.2 on the mean against 2.7 to 5.2): in this "
        "range of hc/h0 the wave follows the height and volume of the column that slumps more than the speed of "
        "its front. The mean Fr orders the samples exactly as hc/h0 does; the peak Fr, set by the moments when "
        "a grain joins the pile's front (its steps), does not (spl08 peaks highest).\n"),
    "engines": (
        "Reading: both engines give a wave that grows with hc/h0 at 2 h0, and agree there within 12 % sample by "
        "sample (Box2D over DEM 0.89 to 1.12, no sign that one engine is higher). Near the column (1 h0) they "
        "differ more for the short columns (Box2D 1.4 to 1.6 times the DEM's 0.0045 and 0.0070, one to two "
        "cells of difference) and agree within 10 % for the three tall ones. Box2D's front runs 8 to 27 % "
        "slower (mean Fr) and ends 4 to 12 % shorter. A likely reason, not tested here: Box2D's contacts are "
        "rigid, with Coulomb friction from the first contact (no spring-dashpot, no regularised creep at about "
        "force/beta), so its column keeps more of its shape; the wave at 2 h0 hardly notices. At 5 cells per "
        "diameter the engine choice moves A(2 h0) by about as much as the resolution does (see *Resolution*).\n"),
    "aspect_setup": (
        "The same 316 grains as spl07 (the same diameters), compacted in columns 17.03 mm and 8.57 mm wide "
        "(`grain_make_samples --name spl07_a1 --count 316 --aspect 1 --seed 20070103`, and `--aspect 4`): aspect "
        "ratios a = hc/L of 1.00, 2.94 (spl07) and 4.01. The grain volume is the same, so hc/h0 changes with a "
        "(0.41, 0.71, 0.83): this series is at a fixed volume, not at a fixed height.\n"),
    "aspect": (
        "Reading: at a fixed grain volume the squat column (a = 1) makes half spl07's wave at 2 h0 (0.0078 "
        "against 0.0155) and half its trough above the column (-0.011 against -0.023). From a = 2.9 to 4 the "
        "trough keeps deepening (-0.023 to -0.025) but the crest at 2 h0 falls by 17 % (0.0155 to 0.0128) and "
        "arrives later (T = 2.65 against 2.03): the taller, narrower column falls from higher and empties more "
        "water above itself, but its front runs no faster (peak Fr 0.39 against 0.43) and the wave it sends is "
        "lower. So the wave peaks at an intermediate aspect ratio near spl07's, not at the tallest column. The "
        "paper's own five samples change height at a fixed width, so they change volume and aspect ratio "
        "together; this series separates the two partly.\n"),
    "gsd_setup": (
        "Two columns of spl07's width and height (hc = 29.30 and 29.31 mm against 29.37) with diameters on the same "
        "[0.8, 1.2] mm, from beta(a = b = 8) (narrow, nearly one size; sd/mean by area 0.048) and beta(a = b = 0.5) "
        "(wide, U-shaped; 0.141) against spl07's beta(2, 2) (0.090). `grain_make_samples --name spl07_gsd_narrow "
        "--beta-a 8 --beta-b 8 --height 0.02937` adjusts the count (319 and 328 grains against 316). Keeping the "
        "bounds keeps the smallest grain, and so the kappa every sample accepts, the same: all three run at "
        "kappa = 0.5.\n"),
    "gsd": (
        "Reading: the nearly single-sized column packs denser (0.849 against 0.825: in 2D, equal discs order "
        "into a lattice) and collapses more slowly (peak Fr 0.33 against 0.43; front 1.05 h0 against 1.09 at "
        "the end), yet its wave at 2 h0 and its trough are spl07's within 4 % (0.0158 against 0.0155; -0.024 "
        "against -0.023). The wide distribution's crest is 12 % lower (0.0136) and comes later (T = 2.8 against "
        "2.0). Both differences are at the level this section can resolve (about 10 %, see *Resolution*): over "
        "this range of spreads the grain-size distribution changes how fast the column spreads more than the "
        "wave it makes.\n"),
    "viscosity": (
        "Reading: the raised viscosity makes a different flow, not a smoother copy of the same one. The pile's "
        "front runs a third to a half slower (mean Fr over T < 2: 0.11 against 0.16 for spl05, 0.12 against "
        "0.24 for spl09) and ends 27 to 33 % shorter at T = 3.5, since every grain settles and every pore "
        "drains against 18 times the viscosity (the grains' Reynolds number falls by more than an order of "
        "magnitude). The wave it makes at 2 h0 is 35 % (spl09) and 51 % (spl05) lower, and the trough above the column "
        "a quarter to a half shallower; the shapes of the profiles and of the gauge's record stay alike "
        "(chart). The growth of the wave with the column's height survives the raised viscosity. The "
        "raised runs cost a third of the CPU (BGK without the subgrid model, and a slower, smaller "
        "disturbance). The scenes keep water's viscosity: a raised one would shift every amplitude in this "
        "report by a third or more.\n"),
    "kappa": (
        "Reading: kappa changes the water depth near the column (max - min over x <= 2 h0, made mostly of the "
        "trough above the column) steadily, by 14 % from 0.5 to 0.69 at both T = 1 and T = 1.5 (8 % from 0.6), "
        "but the crest at 1 h0 by under 7 % and not in order (0.0206, 0.0201, 0.0215: within half a cell). "
        "With a larger kappa each grain displaces more water (pi (kappa r)^2 of its pi r^2) and the pores "
        "narrow, and the trough above the collapsing column deepens; the leading wave hardly notices. At 5 "
        "cells per diameter the runs of sections 1 to 3 and 5 are at kappa = 0.5, so near the column their "
        "troughs are probably about 14 % shallower than the 8-cell default would give, for kappa alone.\n"),
    "resolution": (
        "So at 5 against 8 cells per diameter (each at its default kappa) spl09's crest at 1 h0 differs by "
        "11 %, the depth range near the column by 4 % and the pile's front by 3 %: less than the kappa effect "
        "at one resolution (14 %); how much of it is the coarser discs and how much the lower kappa is not "
        "separated here. "
        "Differences between runs of under about 10 % (or under half a cell, 0.0025 h0) in this section are "
        "within what the resolution, kappa and the gauge's reading can move.\n"),
    "gauges": (
        "Reading. All five runs reach T = 10 (with the Smagorinsky constant 0.1, spl09 went unstable at "
        "T = 7.88 here). The leading crest passes 2 h0 at T = 2.5 to 3.5 and grows with the column height, from "
        "about 0.007 h0 (spl05) to 0.022 h0 (spl09); spl07's first crest there (about 0.012) is beaten in the "
        "table by a later one (T = 7.9). It passes 4 h0 at T = 4.2 to 5.7, lower by a fifth to a half, and "
        "8 h0 at T = 8 to 9.7 (0.006 to 0.0135 h0; spl05's maximum there, at T = 6, is a spike of the gauge: its "
        "wave is within the tank's own signals of about 0.005 h0 at 8 h0). From 2 to 8 h0 the crest "
        "travels at 0.9 to 1.2 sqrt(g h0), as a long wave should, and flattens as it goes; at 4 h0 the record "
        "is broad and its maximum is not always the same crest's. A trough follows at every gauge (-0.012 to -0.035 h0 at 2 h0 near T = 5 to 5.5), the water drawn "
        "back towards the deposit, and a second crest at 2 h0 near T = 8. The tank's own signals: the "
        "lattice's sound wave (weakly compressible LBM; at Mach 0.1 on 0.5 m/s, c_s = 7.8 sqrt(g h0)) reaches "
        "each gauge at T = x/7.8 h0 and steps it by about +0.002 h0 (the first steps in every series). The peak "
        "Fr of the long runs (up to 0.87) is a jump of the pile's front when a grain reconnects it, not a "
        "speed; the mean over T < 2 agrees with the short runs within 7 %. Against the 5 h0 tank over the same "
        "span, A(2 h0) agrees within 2 % for spl08 and spl09 and is 14 to 21 % lower for the three others "
        "(0.001 to 0.003 h0, under a cell). The 1 h0 gauge stands over the deposit once the pile's front "
        "passes it (T of about 3.5): its later readings (spl09: -0.060 at T = 4.1, +0.076 at T = 5.9) are of "
        "water over moving grains, not of a free wave.\n"),
    "provenance": (
        "Provenance of this copy: the runs of sections 1 to 3, 5 and 6 were made with the fluid engine of "
        "commit 5035e2b, those of section 4 with that of commit 8a927e0 (the pair-form collision, and water "
        "boxes that reach a domain edge filled to the lattice's edge: only section 4's 4 h0 tank at 8 cells "
        "per diameter is not a whole number of cells). The two collisions agree to round-off, and every fluid "
        "test passes with both.\n"),
    "gauges_setup": (
        "The tank is 10 h0 long rather than 16 (a run of 10 h0 to T = 10 at 5 cells per diameter takes about "
        "10 CPU-minutes; 16 h0 would take about 16): the 8 h0 gauge stands 2 h0 from the right wall. The wave "
        "travels at about 1 h0 per unit of T, so its reflection from the wall is back at 8 h0 only after T of "
        "about 12, past the end of the runs. At 5 cells per diameter the 10 h0 tank is a whole number of cells "
        "(2060), so the water reaches the wall with no sliver of air (docs/paper.md, *Right wall*).\n"),
}


def main():
    a = parse_args()
    folder = os.path.join(a.docs, "paper", "beyond")
    os.makedirs(folder, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    start = time.monotonic()
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if a.make_samples:
        make_samples()
    results = {}
    for group in GROUPS:
        if group in a.only:
            results[group] = run_group(a, group)
            if not results[group]:
                del results[group]
    # The charts that need another group's runs read them from the run folders
    # when that group was not run now (--reuse keeps them).
    if "gauges" in results:
        chart_gauges(results["gauges"], folder)
    if "amplitude" in results:
        chart_amplitude(results["amplitude"], folder)
    if "engines" in results:
        results["engines_rows"] = chart_engines(results["engines"], results.get("amplitude", {}), folder)
    if "kappa" in results:
        results["kappa_runs"] = chart_kappa(results["kappa"], folder)
    if "viscosity" in results:
        results["viscosity_rows"] = chart_viscosity(results["viscosity"], folder)
    reference = results.get("amplitude", {}).get("spl07_dem")
    for group in ("aspect", "gsd"):
        if group in results:
            results[f"{group}_rows"] = chart_further(results[group], reference, folder, group)
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    total_cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    # The command that regenerates the runs: this invocation's options less the
    # ones that only choose what to reuse or where to write.
    kept, skip = [], False
    for x in sys.argv[1:]:
        if skip:
            skip = False
        elif x in ("--reuse", "--report-only"):
            continue
        elif x in ("--docs", "--out"):
            skip = True
        else:
            kept.append(x)
    cmd = "scripts/cosim paper --beyond" + "".join(f" {x}" for x in kept)
    write_report(a, os.path.join(a.docs, "paper", "beyond.md"), results, cmd, total_cpu, time.monotonic() - start)
    print(f"beyond: wrote {os.path.relpath(folder, ROOT)}/ and docs/paper/beyond.md", flush=True)


if __name__ == "__main__":
    main()
