#!/usr/bin/python3
"""Coupled stability map: density ratio x DEM sub-steps x force.

    scripts/coupled_stability_map.py [--build DIR] [--jobs 2] [--plot-only]

Runs scenes/settling/settling_grain.pbtxt made small and short (two discs of
1 mm, a 12 mm wide tank, 8 cells per diameter, kappa = 0.75, 0.03 s) through
build/orchestrator/orchestrator run ... --in-process, over the grain density
(grains.material.density, water 1000 kg/m^3), coupling.substeps and
coupling.force (HOLD, AVERAGE_TWO_STEPS). Writes
docs/figures/stability_coupled.csv and docs/figures/stability_coupled.png.

Each point is classified (docs/stability.md, "Coupled map"):
- refused: the guard refused the scene (exit 2);
- unstable: exit 3 (the runtime detector or a non-finite grain), or the
  peak fluid speed (vmax probe) above 5 times an upper bound of the largest
  grain speed, sqrt(2 E_k / m) with E_k the grains' total kinetic energy and
  m the mass of one disc (the probes give no per-grain speed), or the mean
  grain position (integrated from the mean velocity) leaving the tank;
- inaccurate: the last-row mean grain velocity differs by more than 10% from
  that of the reference point at the same density: the stable point with the
  most sub-steps, AVERAGE_TWO_STEPS preferred;
- stable: otherwise.
--plot-only redraws from the committed CSV.
"""
import argparse
import concurrent.futures
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Run folders are read with the repository's Python package (client/python).
sys.path.insert(0, os.path.join(ROOT, "client", "python"))
import cosim  # noqa: E402
FIGURES = os.path.join(ROOT, "docs", "figures")
SCENE = os.path.join(ROOT, "scenes", "settling", "settling_grain.pbtxt")
CSV = os.path.join(FIGURES, "stability_coupled.csv")
PNG = os.path.join(FIGURES, "stability_coupled.png")

RHO_F = 1000.0
RADIUS = 0.0005  # m, two_grains.csv
LENGTH = 0.012  # m, tank width
HEIGHT = 0.030  # m, the scene's tank height
DENSITIES = [300, 500, 800, 1010, 1050, 1200, 1500, 2500, 5000]
SUBSTEPS = [1, 2, 5, 10, 20, 50]
FORCES = ["HOLD", "AVERAGE_TWO_STEPS"]
BASE = [
    "grains.grain_file=two_grains.csv",
    "domain.length=%g" % LENGTH,
    "fluid.water[0].x1=%g" % LENGTH,
    "fluid.resolution.cells_per_reference=8",
    "coupling.hydraulic_radius_factor=0.75",
    "run.end.seconds=0.03",
]
COLOURS = {"stable": "#2e8b3d", "inaccurate": "#e69b00", "unstable": "#c8102e",
           "refused": "#7f7f7f"}
MARKERS = {"stable": "o", "inaccurate": "s", "unstable": "x", "refused": "D"}


def read_probes(path):
    """probes.csv as one dict per row."""
    table = cosim.read_csv(path)
    return [dict(zip(table.columns, values)) for values in zip(*(table[c] for c in table))]


def run_point(build, density, substeps, force):
    orchestrator = os.path.join(build, "orchestrator", "orchestrator")
    folder = tempfile.mkdtemp(prefix="cosim_coupled_map_")
    overrides = BASE + ["grains.material.density=%g" % density,
                        "coupling.substeps=%d" % substeps, "coupling.force=%s" % force]
    # The guard refuses HOLD where this map showed it unstable: the map itself
    # must still run those points to show where they fail.
    command = [orchestrator, "run", SCENE, "--in-process", "--quiet", "--allow-unstable",
               "--out", folder]
    for o in overrides:
        command += ["--set", o]
    result = subprocess.run(command, capture_output=True, text=True)
    point = {"density": density, "ratio": density / RHO_F, "substeps": substeps, "force": force,
             "exit": result.returncode, "rows": 0, "t_end": "", "vmax_peak": "",
             "grain_speed_bound_peak": "", "vy_end": "", "reason": ""}
    probes = os.path.join(folder, "probes.csv")
    mass = density * math.pi * RADIUS ** 2  # kg/m, one disc
    left = False
    if os.path.exists(probes):
        rows = read_probes(probes)
        vmax = bound = 0.0
        x = LENGTH / 2
        y = 0.5 * (0.0200 + 0.0235)  # mean of two_grains.csv
        t_prev = None
        for r in rows:
            t = float(r["t"])
            vmax = max(vmax, float(r["vmax"]))
            bound = max(bound, math.sqrt(2 * max(float(r["grains_kinetic_energy"]), 0.0) / mass))
            if t_prev is not None:
                x += float(r["grains_mean_vx"]) * (t - t_prev)
                y += float(r["grains_mean_vy"]) * (t - t_prev)
            t_prev = t
            if not (RADIUS <= x <= LENGTH - RADIUS and RADIUS <= y <= HEIGHT - RADIUS):
                left = True
        if rows:
            point.update(rows=len(rows), t_end=float(rows[-1]["t"]), vmax_peak=vmax,
                         grain_speed_bound_peak=bound, vy_end=float(rows[-1]["grains_mean_vy"]))
    if result.returncode == 2:
        point["class"] = "refused"
        point["reason"] = "guard: " + result.stderr.strip().splitlines()[-1][:200]
    elif result.returncode != 0:
        point["class"] = "unstable"
        point["reason"] = "exit %d: %s" % (result.returncode,
                                           (result.stderr.strip().splitlines() or [""])[-1][:200])
    elif point["rows"] == 0:
        point["class"] = "unstable"
        point["reason"] = "no probe rows"
    elif point["vmax_peak"] > 5 * point["grain_speed_bound_peak"]:
        point["class"] = "unstable"
        point["reason"] = "vmax %.3g m/s > 5 x grain speed bound %.3g m/s" % (
            point["vmax_peak"], point["grain_speed_bound_peak"])
    elif left:
        point["class"] = "unstable"
        point["reason"] = "grains left the tank"
    else:
        point["class"] = "stable"  # until compared with the reference
    shutil.rmtree(folder, ignore_errors=True)
    print("rho_s=%-5g substeps=%-3d %-17s exit=%d %s %s" % (
        density, substeps, force, result.returncode, point["class"], point["reason"]), flush=True)
    return point


def classify_accuracy(points):
    for density in sorted({p["density"] for p in points}):
        same = [p for p in points if p["density"] == density and p["class"] == "stable"]
        if not same:
            continue
        ref = max(same, key=lambda p: (p["substeps"], p["force"] == "AVERAGE_TWO_STEPS"))
        for p in points:
            if p["density"] != density:
                continue
            p["vy_ref"] = ref["vy_end"]
            p["ref"] = "%d/%s" % (ref["substeps"], ref["force"])
            if p["class"] != "stable":
                continue
            error = abs(p["vy_end"] / ref["vy_end"] - 1) if ref["vy_end"] != 0 else 0.0
            p["vy_error"] = error
            if error > 0.10:
                p["class"] = "inaccurate"
                p["reason"] = "last-row velocity %.4g vs %.4g m/s (%.1f%%)" % (
                    p["vy_end"], ref["vy_end"], 100 * error)


FIELDS = ["density", "ratio", "substeps", "force", "exit", "class", "rows", "t_end", "vmax_peak",
          "grain_speed_bound_peak", "vy_end", "vy_ref", "vy_error", "ref", "reason"]


def write_csv(points):
    with open(CSV, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for p in points:
            w.writerow({k: p.get(k, "") for k in FIELDS})


def plot(points):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, force in zip(axes, FORCES):
        for p in points:
            if p["force"] != force:
                continue
            c = p["class"]
            ax.scatter(float(p["ratio"]), int(p["substeps"]), c=COLOURS[c], marker=MARKERS[c], s=70)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("density ratio rho_s / rho_f")
        ax.set_title("coupling.force = %s" % force)
        ax.axvline(1.0, color="#aaaaaa", lw=0.8, ls=":")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("DEM sub-steps per LBM step")
    handles = [plt.Line2D([], [], ls="", marker=MARKERS[k], color=COLOURS[k], label=k)
               for k in ["stable", "inaccurate", "unstable", "refused"]]
    fig.legend(handles=handles, loc="lower center", ncol=4)
    fig.suptitle("Coupled map: two settling discs, 8 cells/d, kappa 0.75, 0.03 s")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(PNG, dpi=110)
    print("wrote", os.path.relpath(PNG, ROOT))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.environ.get("COSIM_BUILD_DIR",
                                                          os.path.join(ROOT, "build")))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    if args.plot_only:
        with open(CSV) as f:
            points = list(csv.DictReader(f))
        plot(points)
        return
    grid = [(d, s, f) for d in DENSITIES for s in SUBSTEPS for f in FORCES]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        points = list(pool.map(lambda g: run_point(args.build, *g), grid))
    classify_accuracy(points)
    write_csv(points)
    print("wrote", os.path.relpath(CSV, ROOT))
    plot(points)


if __name__ == "__main__":
    main()
