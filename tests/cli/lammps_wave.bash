# Shared by lammps_wave.sh and lammps_wave_long.sh: the underwater collapse
# of spl09 through the services, once with --grain-engine dem (the
# reference) and once with --grain-engine lammps, in the setting the Box2D
# comparison was charted in (docs/paper/beyond.md: 5 cells per mean
# diameter, kappa 0.5, a 5 h0 tank), to run.end.T = $wave_end_T. The wave's
# amplitude is the highest surface elevation above h0 within 2 h0 of the
# left wall in the surface profile at the end (as scripts/beyond_paper.py's
# profile_extremes reads it); the test passes when LAMMPS's is within
# $wave_tolerance of the DEM's. Sourced, not run (ctest runs only *.sh).
source "$(dirname "${BASH_SOURCE[0]}")/cosim_common.bash"
export OMP_NUM_THREADS=1
export TMPDIR="$work"
h0=0.0412
length=0.206  # 5 h0
T="$wave_end_T"
wave_run=(--set fluid.resolution.cells_per_reference=5 --set run.end.T="$T"
  --set domain.length=$length --set "fluid.water[0].x1=$length"
  --set outputs.field_interval.T="$T" --set run.checkpoint_interval.T="$T"
  --set coupling.hydraulic_radius_factor=0.5)
for i in 1 2 3 4 5 6; do
  wave_run+=(--set "outputs.profiles[$i].T=$T" --set "outputs.snapshots[$i].T=$T")
done
for engine in dem lammps; do
  if ! "$launcher" run "$root/scenes/collapse/spl09.pbtxt" --grain-engine $engine "${wave_run[@]}" \
    --out "$work/$engine" --quiet >"$work/$engine.log" 2>&1; then
    cat "$work/$engine.log"
    echo "FAIL: spl09 with --grain-engine $engine"
    exit 1
  fi
done
/usr/bin/python3 - "$work" "$T" "$h0" "$wave_tolerance" <<'PY'
import csv, sys
work, T, h0, tolerance = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
def amplitude(engine):
    path = f"{work}/{engine}/profiles/surface_T{float(T):g}.csv"
    rows = csv.DictReader(line for line in open(path) if not line.startswith("#"))
    return max(float(r["h"]) / h0 - 1 for r in rows if float(r["x"]) <= 2 * h0)
dem, lammps = amplitude("dem"), amplitude("lammps")
ratio = lammps / dem - 1
print(f"wave amplitude at T = {T}: dem {dem:.5f} h0, lammps {lammps:.5f} h0, lammps/dem - 1 = {ratio:+.3f}"
      f" (within {tolerance})")
ok = dem > 0 and abs(ratio) <= tolerance
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
