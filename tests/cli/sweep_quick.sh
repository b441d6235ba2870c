#!/usr/bin/env bash
# `scripts/cosim sweep --quick` on the standing-wave sweep: three
# resolutions (8, 16, 24 cells per depth, TRT, double) to t = 1.5 s (two
# periods), through the real launcher and services, into a temp folder.
# Asserts: one CSV row per grid point with the contract's columns, every row
# ok, the period within 2% of omega^2 = g k tanh(k h) (Lamb 1932, art. 228)
# at every point (the full sweep measures 0.3% to 0.6%, below),
# the CPU time growing from the coarsest to the finest point, and the chart
# and accuracy_choices.csv written with their schema; a bad sweep file is
# refused with exit code 2.
# Not asserted: that the error falls with resolution. It does not here: the
# full sweep (docs/speed-accuracy.md) measures 0.3% to 0.6% at every level
# from 8 to 48 cells per depth, a floor set by the viscosity (+0.18%, Lamb
# art. 349) and the lattice compressibility at Mach 0.08 (about +0.1%), which
# the lattice's own error at 8 cells already lies under; the coarse point's
# signed error is the lowest.
set -u
source "$(dirname "$0")/cosim_common.bash"
export OMP_NUM_THREADS=1

out="$work/sweep"
if "$launcher" sweep "$root/bench/sweeps/standing_wave.json" --quick --out "$out" >"$work/sweep.log" 2>&1; then
  pass "sweep --quick ran: $(grep -c '^sweep: \[' "$work/sweep.log") runs"
else
  fail "sweep --quick exited $?: $(tail -5 "$work/sweep.log")"
fi
if python3 - "$out" <<'PY'; then
import csv, os, sys
out = sys.argv[1]
contract = ("case,method,resolution,operator,precision,boundary,engine,substeps,scheme,"
            "overrides,error,wall_s,cpu_s,status").split(",")
with open(os.path.join(out, "speed_accuracy_standing_wave.csv")) as f:
    reader = csv.DictReader(f)
    header = reader.fieldnames
    rows = list(reader)
assert header[:len(contract)] == contract, header
assert len(rows) == 3, f"{len(rows)} rows, expected 3"
assert all(r["status"] == "ok" for r in rows), [r["status"] for r in rows]
assert all(r["case"] == "standing_wave" for r in rows)
by_res = {int(r["resolution"]): float(r["error"]) for r in rows}
assert sorted(by_res) == [8, 16, 24], by_res
assert all(e < 0.02 for e in by_res.values()), f"period error over 2%: {by_res}"
assert all(float(r["cpu_s"]) > 0 and float(r["wall_s"]) > 0 for r in rows)
cpu = {int(r["resolution"]): float(r["cpu_s"]) for r in rows}
assert cpu[24] > cpu[8], f"cpu time does not grow with resolution: {cpu}"
assert all("fluid.resolution.cells_per_reference=" in r["overrides"] for r in rows)
assert os.path.getsize(os.path.join(out, "speed_accuracy_standing_wave.png")) > 10000
with open(os.path.join(out, "accuracy_choices.csv")) as f:
    reader = csv.DictReader(f)
    assert reader.fieldnames == "case,target,overrides,method,resolution,error,cpu_s".split(","), reader.fieldnames
    choices = list(reader)
for c in choices:
    assert float(c["error"]) <= float(c["target"]), c
print("errors by resolution:", by_res, "choices:", [(c["target"], c["resolution"]) for c in choices])
PY
  pass "CSV schema, 3 rows within 2% of the dispersion relation, cpu grows with resolution, chart and choices written"
else
  fail "sweep outputs (see above)"
fi
# A bad sweep file is refused with exit code 2, naming the file and the field.
printf '{"case": "x", "scene": "scenes/standing_wave.pbtxt", "kind": "standing_wave",\n "axes": {"resolution": {"base": "8", "values": {"8": []}}},\n "grid": [{"operator": "*"}]}\n' >"$work/bad_sweep.json"
"$launcher" sweep "$work/bad_sweep.json" --out "$work/bad" >"$work/bad.log" 2>&1
code=$?
if [ "$code" -eq 2 ] && grep -qF "bad_sweep.json: grid[0].operator: no such axis" "$work/bad.log"; then
  pass "a bad sweep file is refused (exit 2, file and field named)"
else
  fail "bad sweep file: exit $code: $(cat "$work/bad.log")"
fi
finish_test
