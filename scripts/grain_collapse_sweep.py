#!/usr/bin/python3
"""Dry granular column collapse: run-out against aspect ratio, both engines,
flat and rough beds and a few rolling-resistance coefficients.

Runs scenes/dry_collapse.pbtxt through scripts/cosim run (in-process: the
same lockstep code as the services, bit-identical, without process start-up)
for aspect ratios a = H/L from 0.5 to 8 with the
custom DEM and with Box2D, collects each run's summary.json into
docs/figures/grain_collapse_sweep.csv and charts the normalised run-out
(L_f - L_0)/L_0 against a, log-log, in docs/figures/grain_collapse_runout.png,
with the experimental laws for quasi-2D collapses for comparison (Lube et al.
2005: (L_f - L_0)/L_0 = 1.2 a below a ~ 1.8 and 1.9 a^(2/3) above a ~ 2.8;
Lajeunesse et al. 2005 find the same two regimes).

Cases (CASES below): a flat floor with mu_r = 0, 0.1 and 0.3, and a rough bed
(grains.rough_bed) with mu_r = 0. The DEM uses the EPSD rolling model (static
rolling resistance), Box2D its constant-model torque. Every run adds a
tangential spring k_t = 1e5 N/m per m (k_n/5) to the scene's contact law, so
that piles can stick (regularised Coulomb friction alone creeps).

Each point is the mean of --seeds runs (default 1) with different sample
seeds; with more than one, the bars span the smallest and largest run.
--jobs runs that many at once.

usage: scripts/grain_collapse_sweep.py [--build DIR] [--runs DIR] [--seeds K] [--jobs J]
                                       [--chart-only]
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ASPECTS = [0.5, 1.0, 2.0, 4.0, 8.0]
ENGINES = ["dem", "box2d"]
# (label, mu_r, rough bed)
CASES = [("flat", 0.0, False), ("flat", 0.1, False), ("flat", 0.3, False), ("rough", 0.0, True)]
TANGENTIAL_SPRING = 1.0e5  # N/m per m
CSV_PATH = os.path.join(ROOT, "docs", "figures", "grain_collapse_sweep.csv")
PNG_PATH = os.path.join(ROOT, "docs", "figures", "grain_collapse_runout.png")
FIELDS = ["engine", "bed", "mu_r", "rolling_model", "seed", "aspect_ratio", "grains", "column_width_m", "column_height_m", "runout_m",
          "runout_over_width", "final_height_over_height", "grains_outside_pile",
          "front_settling_time_T", "end_T"]


def run_sweep(build_dir, runs_dir, seeds, jobs):
    orchestrator = os.path.join(build_dir, "orchestrator", "orchestrator")
    if not os.path.exists(orchestrator):
        sys.exit(f"grain_collapse_sweep: {orchestrator} not found; run scripts/build")
    env = dict(os.environ, COSIM_APP=orchestrator)
    launcher = os.path.join(ROOT, "scripts", "cosim")
    scene = os.path.join(ROOT, "scenes", "dry_collapse.pbtxt")
    width = 0.010  # grains.sample.column_width of the scene, m
    gravity = 9.81
    def one(engine, bed, mu_r, rough, aspect, seed):
        out = os.path.join(runs_dir, f"{engine}_{bed}_mur{mu_r:g}_a{aspect:g}_s{seed}")
        height = aspect * width
        end = 10.0 * math.sqrt(height / gravity)  # 10 sqrt(H/g)
        model = "EPSD" if engine == "dem" else "CONSTANT"
        command = [launcher, "run", scene, "--in-process", "--quiet", "--out", out,
                   "--grain-engine", engine,
                   "--set", f"grains.sample.seed={seed}",
                   "--set", f"grains.sample.column_height={height:.6g}",
                   "--set", f"grains.contact.k_t={TANGENTIAL_SPRING:g}",
                   "--set", f"grains.contact.mu_r={mu_r:g}",
                   "--set", f"grains.contact.rolling_model={model}",
                   "--set", f"run.end.seconds={end:.6g}"]
        if rough:
            command += ["--set", f"grains.rough_bed.seed={seed + 100}"]
        print(" ".join(command[1:]), flush=True)
        subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        grains = summary["grains"]
        actual_width = float(grains["column_width_m"])
        actual_height = float(grains["column_height_m"])
        return {
            "engine": engine, "bed": bed, "mu_r": mu_r,
            "rolling_model": model.lower() if mu_r > 0 else "none", "seed": seed,
            "aspect_ratio": actual_height / actual_width,
            "grains": int(grains["grains"]),
            "column_width_m": actual_width, "column_height_m": actual_height,
            "runout_m": float(grains["runout_m"]),
            "runout_over_width": float(grains["runout_m"]) / actual_width,
            "final_height_over_height": float(grains["deposit_height_m"]) / actual_height,
            "grains_outside_pile": int(grains["grains_outside_pile"]),
            "front_settling_time_T": float(grains["front_settling_time_sqrt_H_over_g"]),
            "end_T": summary["t_end_s"] / math.sqrt(actual_height / gravity),
        }

    tasks = [(engine, bed, mu_r, rough, aspect, seed)
             for engine in ENGINES for (bed, mu_r, rough) in CASES
             for aspect in ASPECTS for seed in range(11, 11 + seeds)]
    # The biggest columns first, so that the pool ends on short runs.
    tasks.sort(key=lambda t: -t[4])
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        rows = list(pool.map(lambda t: one(*t), tasks))
    rows.sort(key=lambda r: (r["engine"], r["bed"], r["mu_r"], r["aspect_ratio"], r["seed"]))
    os.makedirs(os.path.dirname(CSV_PATH), exist_ok=True)
    with open(CSV_PATH, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    return rows


def read_rows():
    with open(CSV_PATH) as f:
        return list(csv.DictReader(f))


def mean_points(rows, engine, bed, mu_r):
    """(mean aspect ratio, mean, min, max run-out) per requested aspect ratio."""
    groups = {}
    for r in rows:
        if r["engine"] != engine or r["bed"] != bed or abs(float(r["mu_r"]) - mu_r) > 1e-12:
            continue
        # The requested aspect ratio nearest to the generated column's.
        actual = float(r["aspect_ratio"])
        key = min(ASPECTS, key=lambda a: abs(math.log(actual / a)))
        groups.setdefault(key, []).append((float(r["aspect_ratio"]),
                                           float(r["runout_over_width"])))
    points = []
    for key in sorted(groups):
        group = groups[key]
        runouts = [g[1] for g in group]
        points.append((sum(g[0] for g in group) / len(group), sum(runouts) / len(runouts),
                       min(runouts), max(runouts)))
    return points


def chart(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import math

    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    engine_style = {"dem": ("-", "DEM"), "box2d": ("--", "Box2D")}
    case_style = {("flat", 0.0): ("o", "C0"), ("flat", 0.1): ("s", "C1"),
                  ("flat", 0.3): ("^", "C2"), ("rough", 0.0): ("D", "C3")}
    means = {}
    for engine in ENGINES:
        for (bed, mu_r, _) in CASES:
            points = mean_points(rows, engine, bed, mu_r)
            means[(engine, bed, mu_r)] = points
            if not points:
                continue
            line, engine_label = engine_style[engine]
            marker, color = case_style[(bed, mu_r)]
            a = [p[0] for p in points]
            mean = [p[1] for p in points]
            low = [p[1] - p[2] for p in points]
            high = [p[3] - p[1] for p in points]
            label = f"{engine_label}, {bed} bed, $\\mu_r$ = {mu_r:g}"
            ax.errorbar(a, mean, yerr=[low, high], marker=marker, color=color, linestyle=line,
                        capsize=3, label=label, markerfacecolor="none" if engine == "box2d" else color)
    ax.set_xscale("log")
    ax.set_yscale("log")
    a_lo = [0.4 + 0.01 * k for k in range(0, 261)]
    a_hi = [2.0 + 0.05 * k for k in range(0, 141)]
    ax.loglog(a_lo, [1.2 * a for a in a_lo], "k--", linewidth=1,
              label=r"$1.2\,a$ (experiments, small $a$)")
    ax.loglog(a_hi, [1.9 * a ** (2.0 / 3.0) for a in a_hi], "k:", linewidth=1.2,
              label=r"$1.9\,a^{2/3}$ (experiments, large $a$)")
    ax.set_xlabel(r"aspect ratio $a = H_0/L_0$")
    ax.set_ylabel(r"run-out $(L_f - L_0)/L_0$")
    seeds = len({r["seed"] for r in rows})
    ax.set_title(f"Dry column collapse, discs, t = 10 sqrt(H/g), {seeds} seed(s) per point\n"
                 "DEM: EPSD rolling resistance; Box2D: constant-torque adapter", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(PNG_PATH, dpi=130)
    print(f"wrote {PNG_PATH}")
    # Local log-log slopes between the two smallest and the two largest
    # aspect ratios, for the note in docs/grains.md.
    for (engine, bed, mu_r), points in means.items():
        if len(points) >= 3:
            low = math.log(points[1][1] / points[0][1]) / math.log(points[1][0] / points[0][0])
            high = math.log(points[-1][1] / points[-2][1]) / math.log(points[-1][0] / points[-2][0])
            print(f"engine={engine} bed={bed} mu_r={mu_r:g} slope_small_a={low:.3f} "
                  f"slope_large_a={high:.3f} " +
                  " ".join(f"a{p[0]:.2f}={p[1]:.3f}" for p in points))


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--runs", default=os.path.join(ROOT, "runs", "grain_collapse_sweep"))
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--chart-only", action="store_true",
                        help="redraw the chart from docs/figures/grain_collapse_sweep.csv")
    args = parser.parse_args()
    rows = read_rows() if args.chart_only else run_sweep(args.build, args.runs, args.seeds, args.jobs)
    chart(rows)


if __name__ == "__main__":
    main()
