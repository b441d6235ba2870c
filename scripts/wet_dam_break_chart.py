#!/usr/bin/python3
"""Wet-bed dam break, 2D free-surface LBM against the 1D shallow-water model.

Runs the validation test build/tests/fluid_test_lbm_wet_dam_break
(h_r/h_l = 0.5, free-slip bed, 48 h_l, 20 cells per h_l, TRT and
BGK; with --long the 40-cell variant fluid_test_lbm_wet_dam_break_long),
which writes the profiles it compares and its measures when
COSIM_WET_DAM_BREAK_PROFILES names a folder, and charts both models at
T = 5, 10 and 15 on one figure, docs/figures/wet_dam_break_profiles.png: the
plateau window is shaded, and the bore positions the test compares (the
volume-equivalent step, dashed) are marked, with the test's percentages.

usage: scripts/wet_dam_break_chart.py [--build DIR] [--long] [--out DIR] [--chart-only]
"""
import argparse
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Run folders are read with the repository's Python package (client/python).
sys.path.insert(0, os.path.join(ROOT, "client", "python"))
import cosim  # noqa: E402
PNG_PATH = os.path.join(ROOT, "docs", "figures", "wet_dam_break_profiles.png")
H_LEFT, X_DAM = 0.1, 2.0  # metres, as in tests/fluid/test_lbm_wet_dam_break.h
TIMES = [5, 10, 15]
OPS = ["TRT", "BGK"]


def read_csv(path):
    """The columns of a profile CSV file as lists of floats."""
    return cosim.read_csv(path).as_lists()


def run_test(build, long_variant, out):
    name = "fluid_test_lbm_wet_dam_break" + ("_long" if long_variant else "")
    binary = os.path.join(build, "tests", name)
    if not os.path.exists(binary):
        sys.exit(f"wet_dam_break_chart: {binary} not found; run scripts/build")
    os.makedirs(out, exist_ok=True)
    env = dict(os.environ, COSIM_WET_DAM_BREAK_PROFILES=out, OMP_NUM_THREADS="1")
    print(f"wet_dam_break_chart: {binary}", flush=True)
    code = subprocess.call([binary], env=env)
    if code != 0:
        print(f"wet_dam_break_chart: the test failed (exit {code}); charting what it wrote", flush=True)


def chart(out, cells, png):
    fig, axes = plt.subplots(len(TIMES), 1, figsize=(10, 2.6 * len(TIMES)), sharex=True)
    colours = {"TRT": "tab:blue", "BGK": "tab:orange"}
    for ax, T in zip(axes, TIMES):
        sw = None
        notes = []
        for op in OPS:
            tag = f"{op}_{cells:g}"
            profile_path = os.path.join(out, f"{tag}_lbm_T{T}.csv")
            if not os.path.exists(profile_path):
                continue
            lbm = read_csv(profile_path)
            sw = read_csv(os.path.join(out, f"{tag}_sw_T{T}.csv"))
            m = read_csv(os.path.join(out, f"{tag}_measures.csv"))
            k = m["T"].index(T)
            ax.plot([(x - X_DAM) / H_LEFT for x in lbm["x"]], [h / H_LEFT for h in lbm["h"]],
                    color=colours[op], lw=1, label=f"2D LBM {op}, {cells:g} cells/h_l")
            ax.axvline((m["bore_lbm"][k] - X_DAM) / H_LEFT, color=colours[op], ls="--", lw=0.8)
            notes.append(f"{op}: plateau {100 * (m['plateau_lbm'][k] / m['plateau_sw'][k] - 1):+.2f}%, "
                         f"bore {100 * ((m['bore_lbm'][k] - X_DAM) / (m['bore_sw'][k] - X_DAM) - 1):+.2f}%")
            x0, x1 = (m["x0"][k] - X_DAM) / H_LEFT, (m["x1"][k] - X_DAM) / H_LEFT
            bore_sw = (m["bore_sw"][k] - X_DAM) / H_LEFT
        if sw is None:
            continue
        ax.plot([(x - X_DAM) / H_LEFT for x in sw["x"]], [h / H_LEFT for h in sw["h"]], color="k",
                lw=1.2, label="1D shallow water")
        ax.axvspan(x0, x1, color="0.9", zorder=0, label="plateau window")
        ax.axvline(bore_sw, color="k", ls="--", lw=0.8)
        ax.set_xlim(-T - 2, 1.0 * T + 6)
        ax.set_ylim(0.4, 1.05)
        ax.set_ylabel("h / h_l")
        ax.set_title(f"T = t sqrt(g/h_l) = {T}:  " + ";  ".join(notes), fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower left")
    axes[-1].set_xlabel("(x - x_dam) / h_l   (dashed: volume-equivalent bore positions)")
    fig.suptitle("Wet-bed dam break h_r/h_l = 0.5, free-slip bed: 2D LBM against 1D shallow water",
                 fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(png), exist_ok=True)
    fig.savefig(png, dpi=110)
    print(f"wet_dam_break_chart: wrote {os.path.relpath(png, ROOT)}", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--long", action="store_true", help="the 40-cell variant (label long)")
    p.add_argument("--out", default=os.path.join(ROOT, "runs", "wet_dam_break_chart"))
    p.add_argument("--png", default=PNG_PATH)
    p.add_argument("--chart-only", action="store_true", help="chart what --out already holds")
    a = p.parse_args()
    if not a.chart_only:
        run_test(a.build, a.long, a.out)
    chart(a.out, 40 if a.long else 20, a.png)


if __name__ == "__main__":
    main()
