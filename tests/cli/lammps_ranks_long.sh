#!/usr/bin/env bash
# The LAMMPS grain engine on 1 and 2 MPI ranks through the launcher
# (scripts/cosim run --grain-engine lammps --grain-ranks 2: grain_service
# under mpirun, rank 0 on the wire): the small dry column (27 discs) to 0.2 s.
#
# The ranks sum contact forces in another order, so single grains drift
# apart like any chaotic granular flow (measured: median 0.11 d, worst
# 0.84 d at 0.2 s); the deposit must not: run-out within 2 % (measured
# -0.24 %) and deposit height within 10 % (measured -3.9 %, about a fifth of
# a grain diameter on a pile two grains high), and no grain lost. Long: two
# ranks on a shared two-core machine take minutes (every LAMMPS exchange
# waits for both processes to be scheduled).
set -u
source "$(dirname "$0")/cosim_common.bash"
export OMP_NUM_THREADS=1
if ! command -v mpirun >/dev/null; then
  echo "FAIL: mpirun not found (openmpi-bin)"
  exit 1
fi
dry=(--set run.end.seconds=0.2 --set grains.sample.column_height=0.005
  --set grains.sample.column_width=0.005 --set grains.gate_x=0.005 --set coupling.substeps=10)
trap 'rm -rf "$work"' EXIT
export TMPDIR="$work"
"$launcher" run "$dry_scene" --grain-engine lammps "${dry[@]}" \
  --out "$work/one" --quiet >"$work/one.log" 2>&1 || { cat "$work/one.log"; echo "FAIL: 1 rank"; exit 1; }
"$launcher" run "$dry_scene" --grain-engine lammps --grain-ranks 2 "${dry[@]}" \
  --out "$work/two" --quiet >"$work/two.log" 2>&1 || { cat "$work/two.log"; echo "FAIL: 2 ranks"; exit 1; }
/usr/bin/python3 - "$work/one" "$work/two" <<'PY'
import csv, json, math, sys
one, two = sys.argv[1], sys.argv[2]
a = list(csv.DictReader(open(one + "/final_state.csv")))
b = list(csv.DictReader(open(two + "/final_state.csv")))
ga = json.load(open(one + "/summary.json"))["grains"]
gb = json.load(open(two + "/summary.json"))["grains"]
ok = len(a) == len(b) == int(ga["grains"]) and [r["id"] for r in a] == [r["id"] for r in b]
drift = sorted(math.hypot(float(x["x"]) - float(y["x"]), float(x["y"]) - float(y["y"])) /
               (2 * float(x["r"])) for x, y in zip(a, b))
runout = float(gb["runout_m"]) / float(ga["runout_m"]) - 1
height = float(gb["deposit_height_m"]) / float(ga["deposit_height_m"]) - 1
print(f"{len(a)} grains; drift median {drift[len(drift)//2]:.3f} d, worst {drift[-1]:.3f} d; "
      f"run-out {runout:+.3e}, deposit height {height:+.3e}")
ok = ok and abs(runout) < 0.02 and abs(height) < 0.10
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
