#!/usr/bin/env bash
# The runtime detector through the launcher: an
# unstable run exits with code 3 within 100 steps of the first cell over
# Mach 0.5, names the step, the cell (x, y) and the quantity, and keeps what
# it wrote: probes.csv rows (valid, every one below Mach 0.5) and a
# summary.json with status "failed" whose step count matches.
#
# The scene passes the guard but runs too fast: scenes/dam_break.pbtxt with
# fluid.h0 a quarter of the real column (0.057 m of water, h0 = 0.0143 m) at
# Mach 0.25. The guard sizes the time step for a front at 2 sqrt(g h0); the
# front of the real column runs about twice as fast and passes Mach 0.5
# near T = 1.8 (about 250 steps at 10 cells per h0; the tank is cut to
# 0.2 m, which the front does not reach by then).
set -u
source "$(dirname "$0")/cosim_common.bash"

unstable=(--set fluid.h0=0.0143 --set fluid.resolution.mach=0.25
  --set fluid.resolution.cells_per_reference=10 --set outputs.field_interval.T=100
  --set domain.length=0.2)
# One OpenMP thread: the lattice is small, and on a loaded machine a team of
# two spinning at every probe step (total_mass) made this run 20 times slower.
export OMP_NUM_THREADS=1

check_unstable_run() {  # label, launcher arguments...
  local label="$1" out="$work/$1" code=0
  shift
  "$launcher" check "$scene" "${unstable[@]}" >/dev/null 2>"$out.check" ||
    fail "$label: the guard refuses the scene: $(cat "$out.check")"
  "$launcher" run "$scene" "${unstable[@]}" "$@" --quiet --out "$out" >/dev/null 2>"$out.err" ||
    code=$?
  [ "$code" -eq 3 ] || { fail "$label: exit code $code, expected 3: $(cat "$out.err")"; return; }
  local message step
  message=$(grep -o 'the fluid became unstable at step [0-9]*.*' "$out.err" | head -n 1)
  [ -n "$message" ] || { fail "$label: no detector message: $(cat "$out.err")"; return; }
  step=$(echo "$message" | sed -E 's/.*at step ([0-9]+).*/\1/')
  echo "$message" | grep -qE 'cell \(x, y\) = \([0-9]+, [0-9]+\)' ||
    fail "$label: the message names no cell: $message"
  echo "$message" | grep -qE 'Mach number [0-9.]+ above 0.5' ||
    fail "$label: the message names no quantity: $message"
  valid_probes_csv "$out/probes.csv" || fail "$label: probes.csv invalid"
  summary_status_is "$out/summary.json" failed || fail "$label: summary.json status"
  # The rows written so far: every one below Mach 0.5 (the detector stops at
  # the first step over it, so no row shows it), the last within 100 steps
  # of the named one, and summary.json counts the same steps.
  python3 - "$out/probes.csv" "$out/summary.json" "$step" <<'PY' || fail "$label: outputs"
import csv, json, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
summary = json.load(open(sys.argv[2]))
step = int(sys.argv[3])
last = int(rows[-1]["step"])
assert all(float(r["vmax_mach"]) <= 0.5 for r in rows), "a kept row is over Mach 0.5"
assert 0 < step - last <= 100, (step, last)
assert summary["steps"] == step - 1, (summary["steps"], step)
assert "at step %d" % step in summary["failure"], summary["failure"]
PY
  pass "$label: exit 3 at step $step, $(($(wc -l <"$out/probes.csv") - 2)) probe rows kept"
}

check_unstable_run services
check_unstable_run in_process --in-process
finish_test
