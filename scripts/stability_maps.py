#!/usr/bin/python3
"""Stability maps: runs the map tools and charts their CSVs.

    scripts/stability_maps.py [--build DIR] [--plot-only]

Runs build/bench/bench_fluid_stability_map (shear wave; dry dam break at 32
and 64 cells per h0) and build/bench/bench_grain_stability_map, writes their
CSVs to docs/figures/stability_{shear_wave,dam_break_32,dam_break_64,dem}.csv
and charts each as the .png of the same name, with the stability
guard's refusal lines read from common/stability_guard.h (kGuardThresholds).
--plot-only redraws from the committed CSVs.
"""
import argparse
import csv
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIGURES = os.path.join(ROOT, "docs", "figures")
COLOURS = {"stable": "#2e8b3d", "inaccurate": "#e69b00", "unstable": "#c8102e"}
MARKERS = {"stable": "o", "inaccurate": "s", "unstable": "x"}
OPERATORS = ["BGK", "TRT", "BGK+Smagorinsky", "TRT+Smagorinsky"]


def guard_thresholds():
    """Default member values of GuardThresholds, by name."""
    text = open(os.path.join(ROOT, "common", "stability_guard.h")).read()
    values = {}
    for name, value in re.findall(r"(?:double|int)\s+(\w+)\s*=\s*([0-9.eE+\-]+)\s*;", text):
        values[name] = float(value)
    return values


def run_tools(build):
    bench = os.path.join(build, "bench")
    scene = os.path.join(ROOT, "scenes", "dam_break.pbtxt")
    fluid = os.path.join(bench, "bench_fluid_stability_map")
    runs = [
        [fluid, "--flow", "shear_wave", "--out", os.path.join(FIGURES, "stability_shear_wave.csv")],
        [fluid, "--flow", "dam_break", "--cells", "32", "--scene", scene, "--out",
         os.path.join(FIGURES, "stability_dam_break_32.csv")],
        [fluid, "--flow", "dam_break", "--cells", "64", "--scene", scene, "--out",
         os.path.join(FIGURES, "stability_dam_break_64.csv")],
        [os.path.join(bench, "bench_grain_stability_map"), "--out",
         os.path.join(FIGURES, "stability_dem.csv")],
    ]
    for command in runs:
        print("running", " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c
                                  for c in command), flush=True)
        subprocess.run(command, check=True)


def legend_handles():
    return [plt.Line2D([], [], linestyle="", marker=MARKERS[v], color=COLOURS[v], label=v)
            for v in ("stable", "inaccurate", "unstable")]


def chart_fluid(flow, title, guard):
    path = os.path.join(FIGURES, "stability_%s.csv" % flow)
    rows = list(csv.DictReader(open(path)))
    fig, axes = plt.subplots(2, 2, figsize=(10, 8), sharex=True, sharey=True)
    for ax, op in zip(axes.flat, OPERATORS):
        points = [r for r in rows if r["operator"] == op]
        for verdict in ("stable", "inaccurate", "unstable"):
            xs = [float(r["tau_margin"]) for r in points if r["verdict"] == verdict]
            ys = [float(r["mach"]) for r in points if r["verdict"] == verdict]
            ax.scatter(xs, ys, marker=MARKERS[verdict], color=COLOURS[verdict], s=45)
        # The guard refuses tau - 1/2 <= margin and Mach above mach_error.
        if "Smagorinsky" in op:
            margin = guard["subgrid_tau_margin_error"]
        elif op == "BGK":
            margin = guard["bgk_tau_margin_error"]
        else:
            margin = guard["trt_tau_margin_error"]
        if margin > 0:
            ax.axvspan(1e-5, margin, color="grey", alpha=0.18, lw=0)
        mach_limit = guard["bgk_subgrid_mach_error"] if op == "BGK+Smagorinsky" else \
            guard["mach_error"]
        ax.axhspan(mach_limit, 2.0, color="grey", alpha=0.18, lw=0)
        ax.set_xscale("log")
        ax.set_xlim(5e-5, 2)
        ax.set_ylim(0, 1.08)
        ax.set_title(op)
        ax.grid(alpha=0.3, which="both")
    for ax in axes[1]:
        ax.set_xlabel("tau - 1/2")
    for ax in axes[:, 0]:
        ax.set_ylabel("peak Mach number")
    handles = legend_handles() + [plt.Rectangle((0, 0), 1, 1, color="grey", alpha=0.18,
                                                label="refused by the guard")]
    fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    out = os.path.join(FIGURES, "stability_%s.png" % flow)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", os.path.relpath(out, ROOT))


def chart_dem(guard):
    rows = list(csv.DictReader(open(os.path.join(FIGURES, "stability_dem.csv"))))
    fig, ax = plt.subplots(figsize=(7.5, 5.4))
    for verdict in ("stable", "inaccurate", "unstable"):
        xs = [float(r["dt_fraction"]) for r in rows if r["verdict"] == verdict]
        ys = [float(r["restitution"]) for r in rows if r["verdict"] == verdict]
        ax.scatter(xs, ys, marker=MARKERS[verdict], color=COLOURS[verdict], s=45)
    ax.axvspan(guard["dem_dt_fraction_error"], 3, color="grey", alpha=0.18, lw=0)
    ax.axvline(guard["dem_dt_fraction_default"], color="k", ls="--", lw=1)
    ax.text(guard["dem_dt_fraction_default"] * 1.05, 0.52, "default fraction", rotation=90,
            va="center", fontsize=8)
    ax.set_xscale("log")
    ax.set_xlim(0.007, 2.5)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("DEM step / critical step")
    ax.set_ylabel("restitution coefficient e")
    ax.grid(alpha=0.3, which="both")
    handles = legend_handles() + [plt.Rectangle((0, 0), 1, 1, color="grey", alpha=0.18,
                                                label="refused by the guard")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4,
              fontsize=8, frameon=False)
    ax.set_title("DEM: binary collision and resting column (custom engine)")
    fig.tight_layout()
    out = os.path.join(FIGURES, "stability_dem.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", os.path.relpath(out, ROOT))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.environ.get("COSIM_BUILD_DIR",
                                                          os.path.join(ROOT, "build")))
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    os.makedirs(FIGURES, exist_ok=True)
    if not args.plot_only:
        run_tools(args.build)
    guard = guard_thresholds()
    chart_fluid("shear_wave", "Decaying shear wave, periodic 16 x 32 (error: decay rate "
                "against exp(-nu k^2 t))", guard)
    for cells in (32, 64):
        chart_fluid("dam_break_%d" % cells, "Dry dam break, %d cells per h0, to T = 2 (error: "
                    "front against TRT+Smagorinsky water at Mach 0.05)" % cells, guard)
    chart_dem(guard)
    return 0


if __name__ == "__main__":
    sys.exit(main())
