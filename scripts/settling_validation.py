#!/usr/bin/python3
"""Validation: a single disc settling in a closed tank (paper Figure 4).

Runs scenes/settling/settling_grain.pbtxt in-process (the same lockstep code
as the services) at tank widths of 20, 40 and 80 grain diameters and at 10,
20 (and, with --resolutions, 30) cells per diameter, the grain centred
across the tank. For each run it measures, from probes.csv:

- u(t), the grain's downward velocity (-grains_mean_vy);
- the terminal velocity U_t, the mean of u over the plateau window (the last
  PLATEAU_WINDOW_S seconds of the run), and the drift of u across it;
- the terminal Reynolds number Re = U_t d / nu;
- the error of U_t against the unbounded steady drag of a circular cylinder
  (Dennis & Chang 1970, Fornberg 1980: C_D = 2.846 at Re 10, 2.045 at 20,
  1.522 at 40, interpolated log-log), from
  0.5 rho_f U^2 d C_D(Re) = (rho_s - rho_f) g pi d^2 / 4;
- the paper's Newton model, (m + C_a m_f) du/dt = W_b - k u^2 with C_a = 1
  and k = W_b / U_t^2, whose solution is u = U_t tanh(t / tau),
  tau = (m + C_a m_f) U_t / W_b: its times to 50% and 90% of U_t against the
  simulated first crossings.

Writes docs/figures/settling_runs.csv and three charts:
docs/figures/settling_velocity.png (u(t) against the Newton model and the
reference drag), settling_width_trend.png (U_t / U_ref against the width),
settling_resolution.png (the error against cells per diameter), and prints
a markdown table for docs/coupling.md.

usage: scripts/settling_validation.py [--quick] [--widths 20,40,80] [--resolutions 10,20]
                                      [--tall 20x10,80x10,20x20] [--jobs N] [--build DIR]
                                      [--runs DIR] [--chart-only [--partial]]
--quick: one 20 d wide run at 10 cells per diameter to 0.1 s (a smoke run, in
its own folder; it prints the table and leaves docs/figures alone).
--chart-only: analyse the run folders already in --runs.
--tall: the same grain 41 d up in a tank 45 d high (Mach 0.030, so that the
hydrostatic density variation stays under 3%), run to 0.3 s: long enough
for the plateau, which the 30 d tank does not reach.
"""
import argparse
import concurrent.futures
import csv
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Run folders are read with the repository's Python package (client/python).
sys.path.insert(0, os.path.join(ROOT, "client", "python"))
import cosim  # noqa: E402
SCENE = os.path.join(ROOT, "scenes", "settling", "settling_grain.pbtxt")
FIGURES = os.path.join(ROOT, "docs", "figures")
CSV_PATH = os.path.join(FIGURES, "settling_runs.csv")

# The scene's physics (scenes/settling/settling_grain.pbtxt).
D = 0.001  # grain diameter, m
RHO_S = 2500.0  # kg/m^3
RHO_F = 1000.0  # kg/m^3
NU = 5.3e-6  # m^2/s
G = 9.81  # m/s^2
Y0 = 0.026  # initial grain centre height, m (scenes/settling/single_grain.csv)
HEIGHT = 0.030  # tank height, m
# The tall tank (--tall): 45 d high, the grain 41 d up, run to TALL_END, so
# that the fall is long enough to show where the plateau lies.
TALL_HEIGHT, TALL_Y0, TALL_MACH, TALL_END = 0.045, 0.041, 0.030, 0.3
C_A = 1.0  # added-mass coefficient of a circular cylinder

# Steady drag of a circular cylinder in unbounded flow (Dennis & Chang 1970;
# Fornberg 1980).
CD_TABLE = [(10.0, 2.846), (20.0, 2.045), (40.0, 1.522)]

PLATEAU_WINDOW_S = 0.04  # the plateau is the last 40 ms of the run
PLATEAU_DRIFT_LIMIT = 0.01  # a plateau drifts by less than 1% of U_t across it

FIELDS = ["tank", "height_d", "width_d", "cells_per_d", "nx", "ny", "steps", "dt_s", "tau", "end_s", "complete", "wall_time_s",
          "terminal_velocity_m_per_s", "plateau_drift", "final_height_m", "reynolds",
          "galileo", "reference_velocity_m_per_s", "reference_reynolds", "error",
          "newton_tau_s", "t50_sim_s", "t50_model_s", "t50_error", "t90_sim_s",
          "t90_model_s", "t90_error", "correlation_t50_s", "correlation_t50_error",
          "correlation_t90_s", "correlation_t90_error", "relative_mass_drift"]


def drag_coefficient(re):
    """C_D(Re) interpolated log-log in CD_TABLE (extrapolated from its end segments)."""
    pts = CD_TABLE
    i = 0 if re < pts[1][0] else 1
    (r0, c0), (r1, c1) = pts[i], pts[i + 1]
    slope = math.log(c1 / c0) / math.log(r1 / r0)
    return c0 * math.exp(slope * math.log(re / r0))


def reference_velocity():
    """Solve 0.5 rho_f U^2 d C_D(U d / nu) = (rho_s - rho_f) g pi d^2 / 4 by bisection."""
    weight = (RHO_S - RHO_F) * G * math.pi * D * D / 4  # submerged weight, N/m
    lo, hi = 1e-4, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        drag = 0.5 * RHO_F * mid * mid * D * drag_coefficient(mid * D / NU)
        lo, hi = (mid, hi) if drag < weight else (lo, mid)
    return 0.5 * (lo + hi)


def galileo():
    return math.sqrt((RHO_S / RHO_F - 1) * G * D ** 3) / NU


def newton_tau(terminal):
    """Time scale of u = U_t tanh(t/tau): tau = (m + C_a m_f) U_t / W_b (per unit length)."""
    return (RHO_S + C_A * RHO_F) * terminal / ((RHO_S - RHO_F) * G)


def correlation_model(terminal, end, steps=20000):
    """Newton's law with the steady drag correlation instead of f = -k u^2:
    (m + C_a m_f) du/dt = W_b - 0.5 rho_f u^2 d C_D(u d / nu) s, with C_D(Re)
    from CD_TABLE and s = (U_ref / U_t)^2 C_D(Re_ref) / C_D(Re_t) scaling the
    drag so that the model ends at the simulated U_t (the walls' share of the
    drag is taken as a constant factor). Returns (t, u) sampled by RK4."""
    u_ref = reference_velocity()
    scale = ((u_ref / terminal) ** 2 * drag_coefficient(u_ref * D / NU)
             / drag_coefficient(terminal * D / NU))
    mass = (RHO_S + C_A * RHO_F) * math.pi * D * D / 4
    weight = (RHO_S - RHO_F) * G * math.pi * D * D / 4

    def accel(u):
        if u <= 0:
            return weight / mass
        return (weight - 0.5 * RHO_F * u * u * D * drag_coefficient(u * D / NU) * scale) / mass

    dt = end / steps
    ts, us, u = [0.0], [0.0], 0.0
    for i in range(steps):
        k1 = accel(u)
        k2 = accel(u + 0.5 * dt * k1)
        k3 = accel(u + 0.5 * dt * k2)
        k4 = accel(u + dt * k3)
        u += dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6
        ts.append((i + 1) * dt)
        us.append(u)
    return ts, us


def run_folder(runs, width, cells, tall=False):
    return os.path.join(runs, f"{'tall_' if tall else ''}w{width:g}_n{cells:g}")


def run_one(build, runs, width, cells, end, tall=False):
    orchestrator = os.path.join(build, "orchestrator", "orchestrator")
    runs = os.path.abspath(runs)  # the grain file path must not resolve against the scene's folder
    length = width * D
    height, y0 = (TALL_HEIGHT, TALL_Y0) if tall else (HEIGHT, Y0)
    grains = os.path.join(runs, "grain_files")
    os.makedirs(grains, exist_ok=True)
    grain_file = os.path.join(grains, f"single_grain_{'tall_' if tall else ''}w{width:g}.csv")
    with open(grain_file, "w") as f:
        f.write("# One glass disc of diameter 1 mm, centred across the tank.\n")
        f.write(f"id,x,y,r\n0,{length / 2:.9g},{y0:.9g},{D / 2:.9g}\n")
    out = run_folder(runs, width, cells, tall)
    command = [orchestrator, "run", SCENE, "--in-process", "--quiet", "--out", out,
               "--set", f"domain.length={length:.9g}",
               "--set", f"fluid.water[0].x1={length:.9g}",
               "--set", f"grains.grain_file={grain_file}",
               "--set", f"fluid.resolution.cells_per_reference={cells:g}",
               "--set", f"run.end.seconds={end:g}"]
    if tall:
        # Taller; the Mach number lowered so that the hydrostatic
        # density variation stays under the guard's 3%.
        command += ["--set", f"domain.height={height:g}", "--set", f"fluid.h0={height:g}",
                    "--set", f"fluid.water[0].y1={height:g}",
                    "--set", f"fluid.resolution.mach={TALL_MACH:g}"]
    print(" ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in command),
          flush=True)
    start = time.time()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    print(f"  w{width:g}_n{cells:g}: {time.time() - start:.0f} s", flush=True)
    return out


def first_crossing(ts, us, level):
    for i in range(1, len(us)):
        if us[i - 1] < level <= us[i]:
            return ts[i - 1] + (level - us[i - 1]) / (us[i] - us[i - 1]) * (ts[i] - ts[i - 1])
    return float("nan")


def read_run(folder):
    run = cosim.open_run(folder)
    probes = run.probes
    ts = [float(t) for t in probes["t"]]
    us = [-float(v) for v in probes["grains_mean_vy"]]
    return ts, us, run.summary or {}


def analyse(folder, width, cells, tall=False):
    ts, us, summary = read_run(folder)
    end = ts[-1]
    window = [(t, u) for t, u in zip(ts, us) if t >= end - PLATEAU_WINDOW_S]
    terminal = sum(u for _, u in window) / len(window)
    third = max(1, len(window) // 3)
    first = sum(u for _, u in window[:third]) / third
    last = sum(u for _, u in window[-third:]) / third
    drift = (last - first) / terminal
    height = TALL_Y0 if tall else Y0
    for i in range(1, len(ts)):
        height -= 0.5 * (us[i] + us[i - 1]) * (ts[i] - ts[i - 1])
    u_ref = reference_velocity()
    tau = newton_tau(terminal)
    t50_model = tau * math.atanh(0.5)
    t90_model = tau * math.atanh(0.9)
    t50 = first_crossing(ts, us, 0.5 * terminal)
    t90 = first_crossing(ts, us, 0.9 * terminal)
    corr_t, corr_u = correlation_model(terminal, 3 * end)
    corr_t50 = first_crossing(corr_t, corr_u, 0.5 * terminal)
    corr_t90 = first_crossing(corr_t, corr_u, 0.9 * terminal)
    lattice = summary.get("lattice", {})
    return {
        "tank": "tall" if tall else "standard", "height_d": (TALL_HEIGHT if tall else HEIGHT) / D,
        "width_d": width, "cells_per_d": cells, "nx": lattice.get("nx", round(width * cells)),
        "ny": lattice.get("ny", round((TALL_HEIGHT if tall else HEIGHT) / D * cells)),
        "steps": summary.get("steps"), "dt_s": summary.get("dt_s"), "tau": lattice.get("tau"),
        "end_s": end, "wall_time_s": summary.get("wall_time_s", float("nan")),
        "complete": bool(summary),
        "terminal_velocity_m_per_s": terminal, "plateau_drift": drift,
        "final_height_m": height, "reynolds": terminal * D / NU, "galileo": galileo(),
        "reference_velocity_m_per_s": u_ref, "reference_reynolds": u_ref * D / NU,
        "error": (terminal - u_ref) / u_ref, "newton_tau_s": tau,
        "t50_sim_s": t50, "t50_model_s": t50_model, "t50_error": (t50 - t50_model) / t50_model,
        "t90_sim_s": t90, "t90_model_s": t90_model, "t90_error": (t90 - t90_model) / t90_model,
        "correlation_t50_s": corr_t50, "correlation_t50_error": (t50 - corr_t50) / corr_t50,
        "correlation_t90_s": corr_t90, "correlation_t90_error": (t90 - corr_t90) / corr_t90,
        "_model_t": corr_t, "_model_u": corr_u,
        "relative_mass_drift": summary.get("conservation", {}).get("relative_mass_drift",
                                                                    float("nan")),
        "_t": ts, "_u": us,
    }


def kept_rows(results):
    """The rows of the committed CSV for runs not analysed now, so that one
    long run can be added without re-running the rest (their u(t) curves are
    not in the CSV, so the velocity chart shows only the runs analysed now)."""
    if not os.path.exists(CSV_PATH):
        return []
    present = {(r["tank"], r["width_d"], r["cells_per_d"]) for r in results}
    kept = []
    with open(CSV_PATH) as f:
        for row in csv.DictReader(f):
            r = {}
            for k, v in row.items():
                if k in ("tank",):
                    r[k] = v
                elif k == "complete":
                    r[k] = v == "True"
                else:
                    try:
                        r[k] = float(v)
                    except (TypeError, ValueError):
                        r[k] = v
            for k in ("nx", "ny", "steps"):
                if isinstance(r.get(k), float):
                    r[k] = int(r[k])
            if (r["tank"], r["width_d"], r["cells_per_d"]) in present:
                continue
            corr_t, corr_u = correlation_model(r["terminal_velocity_m_per_s"], 3 * r["end_s"])
            for level, name in ((0.5, "t50"), (0.9, "t90")):
                model = first_crossing(corr_t, corr_u, level * r["terminal_velocity_m_per_s"])
                r[f"correlation_{name}_s"] = model
                r[f"correlation_{name}_error"] = (r[f"{name}_sim_s"] - model) / model
            kept.append(r)
    return kept


def write_csv(results):
    os.makedirs(FIGURES, exist_ok=True)
    with open(CSV_PATH, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        writer.writeheader()
        for r in results:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v)
                             for k, v in r.items() if k in FIELDS})


def chart(results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    u_ref = reference_velocity()
    widths = sorted({r["width_d"] for r in results})
    cells = sorted({r["cells_per_d"] for r in results})
    palette = {"standard": ["tab:blue", "tab:orange", "tab:green"],
               "tall": ["tab:purple", "tab:brown", "tab:red"]}
    colour = {(tank, w): palette[tank][i % 3] for tank in palette for i, w in enumerate(widths)}
    line_width = {n: lw for n, lw in zip(cells, [0.8, 1.6, 2.4, 3.0])}
    tank_label = {"standard": f"{HEIGHT / D:g} d high", "tall": f"{TALL_HEIGHT / D:g} d high"}

    # u(t) against the Newton model and the reference drag.
    fig, ax = plt.subplots(figsize=(8, 5.2))
    for r in (r for r in results if r.get("_t")):
        ax.plot(r["_t"], r["_u"], "-", color=colour[(r["tank"], r["width_d"])],
                lw=line_width[r["cells_per_d"]],
                label=f"LBM-DEM, {r['width_d']:g} d wide, {tank_label[r['tank']]}, "
                      f"{r['cells_per_d']:g} cells/d{'' if r['complete'] else ' (unfinished)'}")
    # The Newton model for the runs that reach a plateau (else the finest, widest).
    curves = [r for r in results if r.get("_t")]
    modelled = [r for r in curves if abs(r["plateau_drift"]) < PLATEAU_DRIFT_LIMIT]
    if not modelled and curves:
        modelled = [max(curves, key=lambda r: (r["cells_per_d"], r["width_d"]))]
    end = max(r["end_s"] for r in results)
    t_model = [i * end / 400 for i in range(401)]
    for r in modelled:
        tau = r["newton_tau_s"]
        ax.plot(t_model, [r["terminal_velocity_m_per_s"] * math.tanh(t / tau) for t in t_model],
                "--", color=colour[(r["tank"], r["width_d"])], lw=1,
                label=f"Newton model, C_a = 1, k from U_t ({r['width_d']:g} d wide, "
                      f"{tank_label[r['tank']]}, {r['cells_per_d']:g} cells/d)")
        if r.get("_model_t"):
            ax.plot(r["_model_t"], r["_model_u"], "-.", color=colour[(r["tank"], r["width_d"])],
                    lw=1, label=f"Newton model, C_a = 1, drag correlation C_D(Re) scaled to U_t "
                                f"({r['width_d']:g} d wide, {tank_label[r['tank']]}, "
                                f"{r['cells_per_d']:g} cells/d)")
    ax.axhline(u_ref, color="k", ls=":", lw=1.2,
               label=f"unbounded steady drag, U = {u_ref:.4f} m/s (Re {u_ref * D / NU:.1f})")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("settling velocity u (m/s)")
    ax.set_title(f"Single disc settling, Ga = {galileo():.1f}")
    ax.set_xlim(0, end)
    ax.set_ylim(0, 1.15 * u_ref)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6.5, loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(FIGURES, "settling_velocity.png"), dpi=120)
    plt.close(fig)

    # Width trend.
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for tank in ["standard", "tall"]:
        for n in cells:
            rs = sorted([r for r in results if r["cells_per_d"] == n and r["tank"] == tank],
                        key=lambda r: r["width_d"])
            if rs:
                ax.plot([r["width_d"] for r in rs],
                        [r["terminal_velocity_m_per_s"] / u_ref for r in rs],
                        "o-" if tank == "standard" else "s--",
                        label=f"{n:g} cells/d, {tank_label[tank]}, to {rs[0]['end_s']:.2g} s")
    ax.axhspan(0.95, 1.05, color="tab:green", alpha=0.12, label="within 5% of unbounded drag")
    ax.axhline(1.0, color="k", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_xticks(widths)
    ax.set_xticklabels([f"{w:g}" for w in widths])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("tank width / d")
    ax.set_ylabel("U_t (mean of the last 40 ms) / U_ref (unbounded)")
    ax.set_title("Wall effect on the settling velocity")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5)
    fig.tight_layout()
    fig.savefig(os.path.join(FIGURES, "settling_width_trend.png"), dpi=120)
    plt.close(fig)

    # Convergence with resolution.
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for tank in ["standard", "tall"]:
        for w in widths:
            rs = sorted([r for r in results if r["width_d"] == w and r["tank"] == tank],
                        key=lambda r: r["cells_per_d"])
            if rs:
                ax.plot([r["cells_per_d"] for r in rs], [100 * r["error"] for r in rs],
                        "o-" if tank == "standard" else "s--", color=colour[(tank, w)],
                        label=f"{w:g} d wide, {tank_label[tank]}, to {rs[0]['end_s']:.2g} s")
    ax.axhspan(-5, 5, color="tab:green", alpha=0.12, label="±5%")
    ax.axhline(0, color="k", ls=":", lw=1)
    ax.set_xticks(cells)
    ax.set_xticklabels([f"{n:g}" for n in cells])
    ax.set_xlabel("cells per diameter")
    ax.set_ylabel("(U_t - U_ref) / U_ref (%)")
    ax.set_title("Settling velocity error against resolution")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5)
    fig.tight_layout()
    fig.savefig(os.path.join(FIGURES, "settling_resolution.png"), dpi=120)
    plt.close(fig)


def print_table(results):
    print("| tank w x h (d) | cells/d | lattice | t_end (s) | U_t (m/s) | Re | error vs unbounded | plateau drift "
          "| t50 sim / model (ms) | t90 sim / model (ms) | t50, t90 vs correlation model "
          "| mass drift | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['width_d']:g} x {r['height_d']:g} | {r['cells_per_d']:g} | {r['nx']} x {r['ny']} "
              f"| {r['end_s']:.3f}{'' if r['complete'] else ' (unfinished)'} "
              f"| {r['terminal_velocity_m_per_s']:.4f} | {r['reynolds']:.1f} "
              f"| {100 * r['error']:+.1f}% | {100 * r['plateau_drift']:+.2f}% "
              f"| {1e3 * r['t50_sim_s']:.1f} / {1e3 * r['t50_model_s']:.1f} "
              f"({100 * r['t50_error']:+.1f}%) "
              f"| {1e3 * r['t90_sim_s']:.1f} / {1e3 * r['t90_model_s']:.1f} "
              f"({100 * r['t90_error']:+.1f}%) "
              f"| {100 * r['correlation_t50_error']:+.1f}%, {100 * r['correlation_t90_error']:+.1f}% "
              f"| {r['relative_mass_drift']:.1e} | {r['wall_time_s']:.0f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="one 20 d run at 10 cells/d")
    parser.add_argument("--widths", default="20,40,80", help="tank widths in diameters")
    parser.add_argument("--resolutions", default="10,20", help="cells per diameter")
    parser.add_argument("--end", type=float, default=0.15, help="run length, s")
    parser.add_argument("--jobs", type=int, default=1, help="runs at once")
    parser.add_argument("--build", default=os.environ.get("COSIM_BUILD_DIR",
                                                          os.path.join(ROOT, "build")))
    parser.add_argument("--runs", default=os.path.join(ROOT, "runs", "settling_validation"))
    parser.add_argument("--chart-only", action="store_true")
    parser.add_argument("--partial", action="store_true",
                        help="with --chart-only: also analyse runs still going (no summary.json)")
    parser.add_argument("--tall", default="",
                        help="also runs in the tank 45 d high, to 0.3 s: WIDTHxCELLS,... "
                             "(e.g. 20x10,80x10,20x20)")
    args = parser.parse_args()

    widths = [float(w) for w in filter(None, args.widths.split(","))]
    cells = [float(n) for n in args.resolutions.split(",")]
    end = args.end
    if args.quick:
        # A smoke run: its own folder, and the figures in docs/ left alone.
        widths, cells, end = [20.0], [10.0], 0.1
        args.runs = args.runs.rstrip("/") + "_quick"
        args.tall = ""
    cases = [(w, n, False) for n in cells for w in widths]
    for case in filter(None, args.tall.split(",")):
        w, n = case.split("x")
        cases.append((float(w), float(n), True))
    started = time.time()
    if not args.chart_only:
        if not os.path.exists(os.path.join(args.build, "orchestrator", "orchestrator")):
            sys.exit("settling_validation: orchestrator not built; run scripts/build")
        # Biggest first, so that the long runs overlap the short ones.
        order = sorted(cases, key=lambda c: -c[0] * c[1] ** 3 * (8 if c[2] else 1))
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for future in [pool.submit(run_one, args.build, args.runs, w, n,
                                       TALL_END if tall else end, tall) for w, n, tall in order]:
                future.result()
    results = []
    for w, n, tall in cases:
        folder = run_folder(args.runs, w, n, tall)
        if os.path.exists(os.path.join(folder, "summary.json")):
            results.append(analyse(folder, w, n, tall))
        elif args.partial and os.path.exists(os.path.join(folder, "probes.csv")):
            print(f"settling_validation: {folder} is unfinished; its rows so far are used",
                  file=sys.stderr)
            results.append(analyse(folder, w, n, tall))
        else:
            print(f"settling_validation: no run in {folder}; left out", file=sys.stderr)
    if not results:
        sys.exit("settling_validation: nothing to analyse")
    if not args.quick:
        results = kept_rows(results) + results
        results.sort(key=lambda r: (r["tank"] != "standard", r["cells_per_d"], r["width_d"]))
        write_csv(results)
        chart(results)
    print(f"galileo={galileo():.2f} reference_velocity={reference_velocity():.5f} "
          f"reference_reynolds={reference_velocity() * D / NU:.2f}")
    for r in results:
        print(f"tank={r['tank']} width_d={r['width_d']:g} cells_per_d={r['cells_per_d']:g} "
              f"terminal={r['terminal_velocity_m_per_s']:.5f} re={r['reynolds']:.2f} "
              f"error={r['error']:+.4f} drift={r['plateau_drift']:+.4f} "
              f"t50_error={r['t50_error']:+.4f} t90_error={r['t90_error']:+.4f} "
              f"mass_drift={r['relative_mass_drift']:.2e} wall_s={r['wall_time_s']:.0f}")
    print_table(results)
    print(f"script_wall_s={time.time() - started:.0f}")


if __name__ == "__main__":
    main()
