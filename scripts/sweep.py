#!/usr/bin/python3
"""Speed against accuracy: `scripts/cosim sweep SWEEP_FILE... [--out DIR] [--quick]`.

A sweep file (JSON, bench/sweeps/<case>.json) names a scene, the case kind
(which error metric against which reference), the axes and the grid:

  {"case": "standing_wave", "scene": "scenes/standing_wave.pbtxt",
   "kind": "standing_wave", "reference": {...the kind's parameters...},
   "base": ["run.end.seconds=2.95"],            # every run: trims the scene
   "columns": {"operator": "TRT", ...},          # CSV columns no axis sets
   "axes": {"resolution": {"column": "resolution", "base": "24",
                           "values": {"12": ["fluid.resolution.cells_per_reference=12"], ...}},
            "operator": {"column": "operator", "base": "TRT", "values": {...}}},
   "grid": [{"resolution": "*", "operator": "*"}, {"precision": "*"}],
   "quick": {"base": [...], "grid": [...]}}      # --quick replaces base and grid

Each grid block is the product of the listed axes (a list of labels, or "*"
for all); every other axis stays at its base value. An axis value is a list
of --set overrides; "grains.engine=NAME" is passed as --grain-engine NAME.
Every run goes through the real launcher (scripts/cosim run SCENE --set ...
--quiet --out DIR) and becomes one row of DIR/speed_accuracy_<case>.csv
(DIR = docs/figures unless --out is given; run folders under
runs/sweep/<case>/, or DIR/runs/ with --out). Its columns:

  case,method,resolution,operator,precision,boundary,engine,substeps,scheme,
  overrides,error,wall_s,cpu_s,status, then extra columns

`overrides` are the configuration's own --set overrides (the axes' values,
joined by ';'); the sweep's trimming of the scene (`base`) is in the extra
column base_overrides. error is relative (0.012 = 1.2%), cpu_s the user +
system CPU time of all the run's processes (children's rusage), status ok,
unstable (exit 3), refused (exit 2, the guard) or failed. A re-run replaces
the case's rows with the same overrides and drops rows no longer in the grid.

After the runs (or alone: `sweep.py chart [DIR]`), the chart step draws
DIR/speed_accuracy_<case>.png (error against CPU time, log-log, one line per
method = everything but resolution, the Pareto front marked) and writes
DIR/accuracy_choices.csv (case,target,overrides,method,resolution,error,cpu_s):
for targets 1%, 3% and 10%, the fastest ok configuration within the target.

Options: --out DIR, --quick, --reuse (keep rows whose run folder is complete
with the same overrides), --only N (run just the grid points whose overrides
contain the text N, for a partial re-run).
"""

import argparse
import bisect
import csv
import glob
import itertools
import json
import math
import os
import resource
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Run folders are read with the repository's Python package (client/python).
sys.path.insert(0, os.path.join(ROOT, "client", "python"))
import cosim  # noqa: E402
LAUNCHER = os.path.join(ROOT, "scripts", "cosim")
FIGURES = os.path.join(ROOT, "docs", "figures")
COLUMNS = ["case", "method", "resolution", "operator", "precision", "boundary", "engine",
           "substeps", "scheme", "overrides", "error", "wall_s", "cpu_s", "status"]
# Extra columns after the contract's.
EXTRA = ["value", "reference_value", "error_signed", "error_vs_drag", "force", "mach", "steps",
         "base_overrides", "run"]
METHOD_COLUMNS = ["operator", "precision", "boundary", "engine", "substeps", "scheme", "force", "mach"]
# Numbers in a method's name say what they are.
METHOD_PREFIX = {"substeps": "substeps=", "mach": "Ma="}
CHOICE_COLUMNS = ["case", "target", "overrides", "method", "resolution", "error", "cpu_s"]
TARGETS = [0.01, 0.03, 0.10]
EXIT_STATUS = {0: "ok", 2: "refused", 3: "unstable"}


# ------------------------------------------------------------------ metrics
# Each kind measures one value from a run folder and says what it is compared
# with: an analytic reference, or the run of the case's reference point.

def read_columns(path):
    """The columns of a run's CSV file as lists of floats ({} without rows)."""
    table = cosim.read_csv(path)
    return table.as_lists() if len(table) else {}


def standing_wave_period(run, ref):
    """Period from the zero crossings of eta(t) - mean at the antinode probe
    (or of the difference between two antinodes in opposition),
    as tests/fluid/test_lbm_standing_wave.cpp measures the mode amplitude."""
    p = read_columns(os.path.join(run, "probes.csv"))
    t = p["t"]
    if "opposite_probe" in ref:
        # Antinodes in opposition: the difference cancels the mean level and
        # the even (second-harmonic) modes.
        s = [a - b for a, b in zip(p[ref["probe"]], p[ref["opposite_probe"]])]
    else:
        eta = p[ref["probe"]]
        mean = sum(eta) / len(eta)
        s = [e - mean for e in eta]
    crossings = [t[i - 1] + (t[i] - t[i - 1]) * s[i - 1] / (s[i - 1] - s[i])
                 for i in range(1, len(s)) if (s[i - 1] < 0) != (s[i] < 0)]
    if len(crossings) < 4:
        return None
    return 2.0 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)


def standing_wave_theory(ref):
    """omega^2 = g k tanh(k h) (Lamb 1932, art. 228)."""
    k = 2 * math.pi / ref["wavelength"]
    return 2 * math.pi / math.sqrt(ref["g"] * k * math.tanh(k * ref["depth"]))


def read_profile(run, name):
    p = read_columns(os.path.join(run, "profiles", f"surface_{name}.csv"))
    return p["x"], p["h"]


def interpolate(xs, ys, x):
    i = min(max(bisect.bisect_left(xs, x), 1), len(xs) - 1)
    w = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
    return ys[i - 1] + w * (ys[i] - ys[i - 1])


def profile_rms(run, ref, reference_run):
    """RMS of h_LBM - h_SW over the LBM's columns, over the depth scale."""
    x, h = read_profile(run, ref["profile"])
    xr, hr = read_profile(reference_run, ref["profile"])
    diff = [h[i] - interpolate(xr, hr, x[i]) for i in range(len(x))]
    return math.sqrt(sum(d * d for d in diff) / len(diff)) / ref["depth_scale"]


def terminal_velocity(run, ref):
    """Mean settling speed over the last plateau_window_s of the run
    (settling_validation.py's definition)."""
    p = read_columns(os.path.join(run, "probes.csv"))
    end = p["t"][-1]
    window = [-v for t, v in zip(p["t"], p["grains_mean_vy"]) if t >= end - ref["plateau_window_s"]]
    return sum(window) / len(window)


def drag_reference_velocity():
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import settling_validation  # the steady cylinder drag reference, not a copy
    return settling_validation.reference_velocity()


def max_depth(run, ref):
    """max h/h0 over x <= window h0 (docs/paper.md's wave amplitude)."""
    x, h = read_profile(run, ref["profile"])
    h0 = ref["h0"]
    return max(hv / h0 for xv, hv in zip(x, h) if xv <= ref["window"] * h0)


KINDS = {
    # value(run, ref) and the reference: "theory" (a function of ref) or "finest".
    "standing_wave": {"value": standing_wave_period, "theory": standing_wave_theory},
    "shallow_water_rms": {"value": None},  # the value is itself the error
    "settling": {"value": terminal_velocity, "reference": "finest"},
    "collapse_max_depth": {"value": max_depth, "reference": "finest"},
}


# ------------------------------------------------------------------ the grid

def bad_input(message):
    """A bad sweep file or command line: exit code 2, as the launcher's."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def load_sweep(path, quick):
    try:
        with open(path) as f:
            sweep = json.load(f)
    except json.JSONDecodeError as e:
        bad_input(f"{path}:{e.lineno}: {e.msg}")
    for field in ("case", "scene", "kind", "axes", "grid"):
        if field not in sweep:
            bad_input(f"{path}: {field}: missing")
    if sweep["kind"] not in KINDS:
        bad_input(f"{path}: kind: {sweep['kind']} is not one of {', '.join(KINDS)}")
    if "resolution" not in sweep["axes"]:
        bad_input(f"{path}: axes.resolution: missing (every sweep varies the resolution)")
    if quick and "quick" in sweep:
        sweep.update(sweep["quick"])
    for name, axis in sweep["axes"].items():
        if axis.get("base") not in axis.get("values", {}):
            bad_input(f"{path}: axes.{name}.base: {axis.get('base')} is not among its values")
    for i, block in enumerate(sweep["grid"]):
        for name, labels in block.items():
            if name not in sweep["axes"]:
                bad_input(f"{path}: grid[{i}].{name}: no such axis")
            if labels != "*" and any(l not in sweep["axes"][name]["values"] for l in labels):
                bad_input(f"{path}: grid[{i}].{name}: {labels} names a value the axis does not have")
    return sweep


def grid_points(sweep):
    """The grid's points, each {axis: label}, without duplicates, in file order."""
    axes = sweep["axes"]
    points, seen = [], set()
    for block in sweep["grid"]:
        names = list(block)
        choices = []
        for name in names:
            labels = list(axes[name]["values"]) if block[name] == "*" else block[name]
            choices.append(labels)
        for combo in itertools.product(*choices):
            point = {n: axes[n]["base"] for n in axes}
            point.update(dict(zip(names, combo)))
            key = tuple(point[n] for n in axes)
            if key not in seen:
                seen.add(key)
                points.append(point)
    return points


def point_overrides(sweep, point):
    sets = []
    for name, axis in sweep["axes"].items():
        sets += axis["values"][point[name]]
    return sets


def point_columns(sweep, point):
    cols = {c: "-" for c in METHOD_COLUMNS + ["resolution"]}
    cols.update(sweep.get("columns", {}))
    for name, axis in sweep["axes"].items():
        cols[axis.get("column", name)] = point[name]
    cols["method"] = " ".join(METHOD_PREFIX.get(c, "") + cols[c] for c in METHOD_COLUMNS if cols[c] != "-")
    return cols


def is_reference_point(sweep, point):
    """The point the 'finest' kinds measure against: every axis at its base,
    resolution at its finest value."""
    axes = sweep["axes"]
    finest = max(axes["resolution"]["values"], key=float)
    return all(point[n] == (finest if n == "resolution" else axes[n]["base"]) for n in axes)


def run_folder(runs, point):
    return os.path.join(runs, "_".join(f"{k}-{v}" for k, v in point.items()).replace("/", "-"))


def launch(scene, out, sets):
    """One run through the launcher; returns (exit code, wall s, cpu s)."""
    cmd = [LAUNCHER, "run", scene, "--quiet", "--out", out]
    for s in sets:
        if s.startswith("grains.engine="):
            cmd += ["--grain-engine", s.split("=", 1)[1]]
        else:
            cmd += ["--set", s]
    print("sweep: " + " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd),
          flush=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    # The services and the orchestrator run as the launcher's children, each
    # waited for, so their CPU time lands in RUSAGE_CHILDREN.
    code = subprocess.call(cmd, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return code, wall, cpu


# ------------------------------------------------------------------ CSV rows

def csv_path(figures, case):
    return os.path.join(figures, f"speed_accuracy_{case}.csv")


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def write_rows(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS + EXTRA, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    os.replace(tmp, path)


def fmt(v):
    return "" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.6g}"


def fill_errors(sweep, rows, reference_key):
    """error (and error_vs_drag) from each row's value and the case's reference."""
    kind = KINDS[sweep["kind"]]
    ref = sweep.get("reference", {})
    reference = None
    if kind.get("reference") == "finest":
        finest = [r for r in rows if r["overrides"] == reference_key and r["status"] == "ok" and r["value"]]
        reference = float(finest[0]["value"]) if finest else None
    elif "theory" in kind:
        reference = kind["theory"](ref)
    drag = drag_reference_velocity() if sweep["kind"] == "settling" else None
    for r in rows:
        r["reference_value"] = fmt(reference)
        value = float(r["value"]) if r.get("value") else None
        if sweep["kind"] == "shallow_water_rms":
            signed = value
        elif value is not None and reference:
            signed = (value - reference) / reference
        else:
            signed = None
        r["error_signed"] = fmt(signed)
        r["error"] = fmt(abs(signed)) if signed is not None else ""
        if drag is not None and value is not None:
            r["error_vs_drag"] = fmt((value - drag) / drag)


# ------------------------------------------------------------------ sweep

def run_sweep(args):
    sweep = load_sweep(args.sweep_file, args.quick)
    case = sweep["case"]
    kind = KINDS[sweep["kind"]]
    figures = os.path.abspath(args.out) if args.out else FIGURES
    runs = os.path.join(figures, "runs", case) if args.out else os.path.join(ROOT, "runs", "sweep", case)
    os.makedirs(runs, exist_ok=True)
    scene = os.path.join(ROOT, sweep["scene"])
    base = sweep.get("base", [])
    ref = sweep.get("reference", {})
    points = grid_points(sweep)
    # The reference point first, so that every row's error is known when written.
    points.sort(key=lambda p: not is_reference_point(sweep, p))
    path = csv_path(figures, case)
    keys = {";".join(point_overrides(sweep, p)) for p in points}
    old = [r for r in read_rows(path) if r["overrides"] in keys]
    rows = {r["overrides"]: r for r in old}
    reference_key = ";".join(point_overrides(sweep, points[0]))

    reference_run = None
    if sweep["kind"] == "shallow_water_rms":
        # The 1D model at high resolution, at the same time: one run per sweep.
        reference_run = os.path.join(runs, "reference_shallow_water")
        sets = sweep["reference_base"]
        stamp = os.path.join(reference_run, "sweep_overrides.json")
        if not (os.path.exists(stamp) and json.load(open(stamp)) == sets):
            code, wall, cpu = launch(os.path.join(ROOT, sweep["reference_scene"]), reference_run, sets)
            if code != 0:
                sys.exit(f"sweep: the shallow-water reference failed (exit {code}); see {reference_run}")
            json.dump(sets, open(stamp, "w"))
            print(f"sweep: shallow-water reference: {cpu:.1f} s cpu", flush=True)

    started = time.monotonic()
    cpu_total = 0.0
    for n, point in enumerate(points):
        sets = point_overrides(sweep, point)
        key = ";".join(sets)
        if args.only and args.only not in key:
            continue
        out = run_folder(runs, point)
        stamp = os.path.join(out, "sweep_overrides.json")
        if (args.reuse and key in rows and os.path.exists(stamp)
                and json.load(open(stamp)) == base + sets):
            print(f"sweep: reusing {os.path.relpath(out, ROOT)}", flush=True)
            rows[key].update(point_columns(sweep, point))
            continue
        code, wall, cpu = launch(scene, out, base + sets)
        cpu_total += cpu
        status = EXIT_STATUS.get(code, "failed")
        row = {"case": case, "overrides": key, "base_overrides": ";".join(base),
               "wall_s": f"{wall:.2f}", "cpu_s": f"{cpu:.2f}", "status": status,
               "run": os.path.relpath(out, figures if args.out else ROOT)}
        row.update(point_columns(sweep, point))
        value = None
        if status == "ok":
            try:
                if sweep["kind"] == "shallow_water_rms":
                    value = profile_rms(out, ref, reference_run)
                else:
                    value = kind["value"](out, ref)
            except (OSError, KeyError, ValueError, ZeroDivisionError) as e:
                print(f"sweep: {out}: cannot measure ({e})", flush=True)
            if value is None:
                row["status"] = "failed"
        row["value"] = fmt(value)
        summary = os.path.join(out, "summary.json")
        if os.path.exists(summary):
            row["steps"] = json.load(open(summary)).get("steps", "")
        if os.path.isdir(out):
            json.dump(base + sets, open(stamp, "w"))
        rows[key] = row
        ordered = [rows[";".join(point_overrides(sweep, p))] for p in points
                   if ";".join(point_overrides(sweep, p)) in rows]
        fill_errors(sweep, ordered, reference_key)
        write_rows(path, ordered)
        print(f"sweep: [{n + 1}/{len(points)}] {row['method']} res {row['resolution']}: {row['status']} "
              f"error {row['error'] or '-'} cpu {cpu:.1f} s wall {wall:.1f} s", flush=True)
    ordered = [rows[k] for k in (";".join(point_overrides(sweep, p)) for p in points) if k in rows]
    fill_errors(sweep, ordered, reference_key)
    write_rows(path, ordered)
    print(f"sweep: {case}: {len(ordered)} rows in {os.path.relpath(path, ROOT)}; "
          f"this call {cpu_total:.0f} s cpu, {time.monotonic() - started:.0f} s wall", flush=True)
    chart_all(figures)


# ------------------------------------------------------------------ charts

def pareto(rows):
    """The ok rows no other ok row beats on both cpu and error, by cpu."""
    front, best = [], math.inf
    for r in sorted(rows, key=lambda r: (float(r["cpu_s"]), float(r["error"]))):
        if float(r["error"]) < best:
            front.append(r)
            best = float(r["error"])
    return front


def measured(rows):
    """ok rows with a positive error (the reference run of a 'finest' case has 0)."""
    return [r for r in rows if r["status"] == "ok" and r["error"] and float(r["error"]) > 0]


def short_labels(methods):
    """Each method by the words that tell it from the others, and the words they share."""
    words = [m.split() for m in methods]
    shared = [w for w in words[0] if all(w in ws for ws in words[1:])] if len(words) > 1 else []
    labels = [" ".join(w for w in ws if w not in shared) or "all" for ws in words]
    return labels, " ".join(shared)


def log_axis_labels(axis, low, high):
    """Numbers at 1, 2, 5 times powers of ten on a log axis (also when it spans less
    than a decade, where matplotlib's defaults crowd the minor labels)."""
    import matplotlib.ticker as ticker

    subs = (1.0, 2.0, 5.0) if high / max(low, 1e-300) < 30 else (1.0,)
    axis.set_major_locator(ticker.LogLocator(base=10, subs=subs))
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.NullFormatter())


def chart_case(path, rows, case):
    import textwrap

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    ok = measured(rows)
    methods = list(dict.fromkeys(r["method"] for r in rows))
    labels, shared = short_labels(methods)
    markers = "osD^v<>phX*"
    for i, m in enumerate(methods):
        rs = sorted([r for r in ok if r["method"] == m], key=lambda r: float(r["cpu_s"]))
        if not rs:
            continue
        ax.plot([float(r["cpu_s"]) for r in rs], [float(r["error"]) for r in rs],
                marker=markers[i % len(markers)], ls="-" if len(rs) > 1 else "none",
                color=f"C{i % 10}", lw=1, ms=5, label=labels[i])
        for r in rs:
            ax.annotate(r["resolution"], (float(r["cpu_s"]), float(r["error"])), fontsize=7,
                        xytext=(3, 3), textcoords="offset points", color=f"C{i % 10}")
    front = pareto(ok)
    if front:
        ax.step([float(r["cpu_s"]) for r in front], [float(r["error"]) for r in front], where="post",
                color="k", lw=1.6, alpha=0.5, zorder=0)
        ax.plot([float(r["cpu_s"]) for r in front], [float(r["error"]) for r in front], "o", ms=11,
                mfc="none", mec="k", label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    if ok:
        cpu = [float(r["cpu_s"]) for r in ok]
        err = [float(r["error"]) for r in ok]
        log_axis_labels(ax.xaxis, min(cpu), max(cpu))
        log_axis_labels(ax.yaxis, min(err), max(err))
        # The accuracy targets near the data only, so that they do not stretch the axis.
        low, high = min(err) / 3, max(err) * 3
        for t in TARGETS:
            if low <= t <= high:
                ax.axhline(t, color="0.6", lw=0.6, ls=":")
    ax.set_xlabel("CPU time of the run (s, user + system, all processes)")
    ax.set_ylabel("relative error (\u2013)")
    ax.set_title(f"{case}: error against CPU time (labels: cells per reference length)", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    entries = len(ax.get_legend_handles_labels()[1])
    if ok:
        # Room above the data for the legend, which stays inside the frame.
        lo, hi = math.log10(min(err)), math.log10(max(err))
        span = max(hi - lo, 0.3)
        ax.set_ylim(10 ** (lo - 0.1 * span), 10 ** (hi + (0.25 + 0.1 * ((entries + 1) // 2)) * span))
    ax.legend(fontsize=8, loc="upper center", framealpha=0.9, ncol=2 if entries > 3 else 1,
              title=textwrap.shorten(shared, 60) if shared else None, title_fontsize=7)
    notes = []
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        by_status = {}
        for r in failed:
            by_status.setdefault((r["status"], labels[methods.index(r["method"])]), []).append(r["resolution"])
        notes.append("not plotted: " + "; ".join(
            f"{label} at {', '.join(res)} {status}" for (status, label), res in by_status.items()))
    if shared and len(shared) > 60:
        notes.append("every method: " + shared)
    if notes:
        fig.text(0.01, 0.01, "\n".join(textwrap.fill(n, 130) for n in notes), fontsize=7, va="bottom")
    fig.tight_layout(rect=(0, 0.03 * (1 + sum(len(textwrap.wrap(n, 130)) for n in notes)) if notes else 0, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def chart_all(figures):
    choices = []
    for path in sorted(glob.glob(os.path.join(figures, "speed_accuracy_*.csv"))):
        rows = read_rows(path)
        if not rows:
            continue
        case = rows[0]["case"]
        chart_case(path[:-4] + ".png", rows, case)
        ok = [r for r in rows if r["status"] == "ok" and r["error"]]
        for target in TARGETS:
            within = [r for r in ok if float(r["error"]) <= target]
            if within:
                best = min(within, key=lambda r: float(r["cpu_s"]))
                choices.append({"case": case, "target": f"{target:g}", "overrides": best["overrides"],
                                "method": best["method"], "resolution": best["resolution"],
                                "error": best["error"], "cpu_s": best["cpu_s"]})
        print(f"sweep: chart {os.path.relpath(path[:-4] + '.png', ROOT)}; Pareto front of {case}: " +
              ", ".join(f"({r['cpu_s']} s, {float(r['error']):.3g}, {r['method']} res {r['resolution']})"
                        for r in pareto(measured(rows))), flush=True)
    with open(os.path.join(figures, "accuracy_choices.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CHOICE_COLUMNS)
        w.writeheader()
        for c in choices:
            w.writerow(c)
    if os.path.abspath(figures) == os.path.abspath(FIGURES):
        write_report(figures)


# ------------------------------------------------------------------ report

SWEEPS = os.path.join(ROOT, "bench", "sweeps")
DOC = os.path.join(ROOT, "docs", "speed-accuracy.md")
NOTES = os.path.join(SWEEPS, "notes.md")  # the measured findings, in words


def pct(v):
    return f"{100 * float(v):.3g}%"


def axis_effects(rows):
    """For each method column, pairs of ok rows that differ only there: the
    CPU ratio and the two errors."""
    ok = [r for r in rows if r["status"] == "ok" and r["error"]]
    keyed = ["resolution"] + METHOD_COLUMNS
    effects = []
    for col in METHOD_COLUMNS:
        values = list(dict.fromkeys(r.get(col, "-") for r in rows))
        if len(values) < 2:
            continue
        for a, b in itertools.combinations(values, 2):
            pairs = []
            for ra in ok:
                if ra.get(col, "-") != a:
                    continue
                for rb in ok:
                    if rb.get(col, "-") == b and all(ra.get(k, "-") == rb.get(k, "-") for k in keyed if k != col):
                        pairs.append((ra, rb))
            if pairs:
                effects.append((col, a, b, pairs))
    return effects


def write_report(figures):
    sweeps = {}
    for path in sorted(glob.glob(os.path.join(SWEEPS, "*.json"))):
        with open(path) as f:
            s = json.load(f)
        sweeps[s["case"]] = (os.path.relpath(path, ROOT), s)
    lines = ["# Speed against accuracy", "",
             "What each modelling choice costs (CPU time) and buys (error against the case's own",
             "reference), measured by `scripts/cosim sweep`. Regenerate with",
             "", "```sh"]
    lines += ["scripts/cosim sweep bench/sweeps/*.json   # every case, in one command"]
    lines += [f"scripts/cosim sweep {sweeps[c][0]}" for c in sweeps]
    lines += ["```", "",
              "Each run goes through the real launcher and services (`scripts/cosim run SCENE --set ...`),",
              "one row per run in `docs/figures/speed_accuracy_<case>.csv`; the charts, this page and",
              "`docs/figures/accuracy_choices.csv` (read by `--accuracy`) are redrawn at the end of every",
              "sweep (or alone: `scripts/sweep.py chart`).",
              "",
              "**CPU times** are user + system time of all the run's processes (orchestrator and",
              "services, `OMP_NUM_THREADS=1`), on a shared 2-core machine under load from other jobs:",
              "they are indicative, and the **ratios** between runs of the same sweep are what to read.",
              "Errors are relative (0.01 = 1%). A method is every choice but the resolution; the labels",
              "on the points are the resolution. The Pareto front (circled) holds the runs that no other",
              "run beats on both CPU time and error.", ""]
    for path in sorted(glob.glob(os.path.join(figures, "speed_accuracy_*.csv"))):
        rows = read_rows(path)
        if not rows:
            continue
        case = rows[0]["case"]
        sweep_file, sweep = sweeps.get(case, ("?", {}))
        lines += [f"## {case}", "", sweep.get("description", ""), "",
                  f"Sweep file `{sweep_file}`, scene `{sweep.get('scene', '?')}`"
                  + (f", trimmed with `{'; '.join(sweep['base'])}`" if sweep.get("base") else "") + ".", "",
                  f"![{case}](figures/speed_accuracy_{case}.png)", ""]
        total = sum(float(r["cpu_s"]) for r in rows)
        lines += [f"{len(rows)} runs, {total:.0f} CPU s in all.", "",
                  "| target | fastest configuration within it | error | CPU s |", "|---|---|---|---|"]
        ok = [r for r in rows if r["status"] == "ok" and r["error"]]
        for t in TARGETS:
            within = [r for r in ok if float(r["error"]) <= t]
            if within:
                b = min(within, key=lambda r: float(r["cpu_s"]))
                lines.append(f"| {t:.0%} | {b['method']}, resolution {b['resolution']} (`{b['overrides']}`) "
                             f"| {pct(b['error'])} | {float(b['cpu_s']):.1f} |")
            else:
                lines.append(f"| {t:.0%} | none of the sweep's runs | | |")
        front = pareto(measured(rows))
        lines += ["", "Pareto front (cpu_s, error, configuration): " + "; ".join(
            f"({float(r['cpu_s']):.1f} s, {pct(r['error'])}, {r['method']} res {r['resolution']})" for r in front)
            + ".", ""]
        effects = axis_effects(rows)
        if effects:
            lines += ["What each axis costs and buys (pairs of runs that differ in that choice only):", "",
                      "| axis | A -> B | resolution | CPU B / A | error A | error B |", "|---|---|---|---|---|---|"]
            for col, a, b, pairs in effects:
                for ra, rb in pairs:
                    lines.append(f"| {col} | {a} -> {b} | {ra['resolution']} "
                                 f"| {float(rb['cpu_s']) / float(ra['cpu_s']):.2f} "
                                 f"| {pct(ra['error'])} | {pct(rb['error'])} |")
            lines.append("")
        bad = [r for r in rows if r["status"] != "ok"]
        if bad:
            lines += ["Runs that did not give an error: " + "; ".join(
                f"{r['method']} res {r['resolution']}: {r['status']}" for r in bad) + ".", ""]
        if case == "settling_grain":
            lines += ["Against the unbounded steady cylinder drag (Dennis & Chang 1970, Fornberg 1980, "
                      "`scripts/settling_validation.py`; the 20 d tank's walls slow the grain by several "
                      "percent, so this error does not converge to 0):", "",
                      "| configuration | U_t (m/s) | error vs drag |", "|---|---|---|"]
            lines += [f"| {r['method']} res {r['resolution']} | {float(r['value']):.4f} | "
                      f"{100 * float(r['error_vs_drag']):+.1f}% |" for r in rows if r.get("error_vs_drag")]
            lines.append("")
    if os.path.exists(NOTES):
        lines += [open(NOTES).read().rstrip(), ""]
    with open(DOC, "w") as f:
        f.write("\n".join(lines))
    print(f"sweep: wrote {os.path.relpath(DOC, ROOT)}", flush=True)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "chart":
        p = argparse.ArgumentParser(prog="sweep.py chart", description="charts and accuracy_choices.csv")
        p.add_argument("dir", nargs="?", default=FIGURES)
        a = p.parse_args(sys.argv[2:])
        chart_all(os.path.abspath(a.dir))
        return
    p = argparse.ArgumentParser(prog="scripts/cosim sweep", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep_files", nargs="+", metavar="SWEEP_FILE",
                   help="one or more; `scripts/cosim sweep bench/sweeps/*.json` regenerates every case")
    p.add_argument("--out", default=None, help="CSV, charts and run folders (default docs/figures)")
    p.add_argument("--quick", action="store_true", help="the sweep file's quick grid")
    p.add_argument("--reuse", action="store_true", help="keep rows whose run is complete")
    p.add_argument("--only", default=None, help="run only grid points whose overrides contain this")
    args = p.parse_args()
    for sweep_file in args.sweep_files:
        if not os.path.exists(sweep_file):
            bad_input(f"{sweep_file}: no such sweep file")
        load_sweep(sweep_file, args.quick)  # a bad file is refused before any build
    if "COSIM_APP" not in os.environ:
        # One build here, none per run.
        subprocess.check_call([os.path.join(ROOT, "scripts", "build")])
        build = os.environ.get("COSIM_BUILD_DIR", os.path.join(ROOT, "build"))
        os.environ["COSIM_APP"] = os.path.join(build, "orchestrator", "orchestrator")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    for sweep_file in args.sweep_files:
        args.sweep_file = sweep_file
        run_sweep(args)


if __name__ == "__main__":
    main()
