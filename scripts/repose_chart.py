#!/usr/bin/python3
"""Angle of repose of a poured heap of discs against rolling resistance mu_r.

Runs build/grain_service/grain_repose_sweep (grain_service/experiments/repose.h:
a heap poured from a point onto a rough bed, its flanks fitted by straight
lines) for the custom DEM with the EPSD and the constant rolling models and
for Box2D (its constant-torque adapter), writes docs/figures/repose_angle.csv
and charts the angle against mu_r in docs/figures/repose_angle.png, with the
mu_r = 0 value marked. Each point is the mean over the seeds; bars span them.

usage: scripts/repose_chart.py [--build DIR] [--grains N] [--chart-only]
"""
import argparse
import csv
import io
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CSV_PATH = os.path.join(ROOT, "docs", "figures", "repose_angle.csv")
PNG_PATH = os.path.join(ROOT, "docs", "figures", "repose_angle.png")
MU_R = "0,0.05,0.1,0.2,0.3,0.4"
# (engine, model, seeds)
SERIES = [("dem", "epsd", 3), ("dem", "constant", 3), ("box2d", "constant", 1)]


def run(build, grains):
    tool = os.path.join(build, "grain_service", "grain_repose_sweep")
    if not os.path.exists(tool):
        sys.exit(f"repose_chart: {tool} not found; build the target grain_repose_sweep")
    processes = []
    for engine, model, seeds in SERIES:
        command = [tool, "--engine", engine, "--model", model, "--grains", str(grains),
                   "--seeds", str(seeds), "--mu-r", MU_R]
        print(" ".join(command), flush=True)
        processes.append(subprocess.Popen(command, stdout=subprocess.PIPE, text=True))
    rows = []
    for p in processes:
        out, _ = p.communicate()
        if p.returncode != 0:
            sys.exit("repose_chart: grain_repose_sweep failed")
        rows += list(csv.DictReader(io.StringIO(out)))
    os.makedirs(os.path.dirname(CSV_PATH), exist_ok=True)
    with open(CSV_PATH, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    return rows


def chart(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 4.5))
    styles = {("dem", "epsd"): ("o-", "DEM, EPSD model"),
              ("dem", "constant"): ("s--", "DEM, constant model"),
              ("box2d", "constant"): ("^:", "Box2D, constant-torque adapter")}
    for engine, model, _ in SERIES:
        groups = {}
        for r in rows:
            if r["engine"] == engine and r["model"] == model:
                groups.setdefault(float(r["mu_r"]), []).append(float(r["angle_deg"]))
        if not groups:
            continue
        mu = sorted(groups)
        mean = [sum(groups[m]) / len(groups[m]) for m in mu]
        low = [mean[k] - min(groups[m]) for k, m in enumerate(mu)]
        high = [max(groups[m]) - mean[k] for k, m in enumerate(mu)]
        style, label = styles[(engine, model)]
        ax.errorbar(mu, mean, yerr=[low, high], fmt=style, capsize=3,
                    label=f"{label} ($\\mu_r$ = 0: {mean[0]:.1f}°)")
        print(f"engine={engine} model={model} " +
              " ".join(f"mu_r{m:g}={a:.2f}" for m, a in zip(mu, mean)))
    grains = rows[0]["grains"]
    ax.set_xlabel(r"rolling resistance $\mu_r$")
    ax.set_ylabel("angle of repose (degrees)")
    ax.set_title(f"Heap of {grains} discs poured from a point onto a rough bed", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(PNG_PATH, dpi=130)
    print(f"wrote {PNG_PATH}")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--grains", type=int, default=500)
    parser.add_argument("--chart-only", action="store_true")
    args = parser.parse_args()
    if args.chart_only:
        with open(CSV_PATH) as f:
            rows = list(csv.DictReader(f))
    else:
        rows = run(args.build, args.grains)
    chart(rows)


if __name__ == "__main__":
    main()
