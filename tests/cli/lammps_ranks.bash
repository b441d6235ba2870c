# Shared by lammps_ranks.sh and lammps_ranks_long.sh: the dry collapse
# (scenes/dry_collapse.pbtxt, 215 discs) with the LAMMPS grain engine on 1
# and on 2 MPI ranks through the launcher (--grain-ranks 2: grain_service
# under mpirun, rank 0 on the wire), to run.end.seconds = $ranks_end. Every
# grain-state frame (grains.csv, every 0.01 s) of the two runs is compared:
# the same ids in the same order, none lost, and the distance between a
# grain's two positions in diameters. The caller sets the limits:
# $ranks_drift_limits, "t:d ..." (the worst distance at t s at most d
# diameters), and $ranks_deposit_limits, "measure:tolerance ..." (2 ranks
# against 1, relative: runout, height, centroid = the area-weighted mean x
# of all grains at the end).
# Sourced, not run (ctest runs only *.sh).
source "$(dirname "${BASH_SOURCE[0]}")/cosim_common.bash"
export OMP_NUM_THREADS=1
export TMPDIR="$work"
if ! command -v mpirun >/dev/null; then
  echo "FAIL: mpirun not found (openmpi-bin)"
  exit 1
fi
for ranks in 1 2; do
  if ! "$launcher" run "$dry_scene" --grain-engine lammps --grain-ranks $ranks \
    --set run.end.seconds="$ranks_end" --out "$work/ranks$ranks" --quiet >"$work/ranks$ranks.log" 2>&1; then
    cat "$work/ranks$ranks.log"
    echo "FAIL: $ranks rank(s)"
    exit 1
  fi
done
/usr/bin/python3 - "$work/ranks1" "$work/ranks2" "$ranks_drift_limits" "$ranks_deposit_limits" <<'PY'
import csv, json, math, sys
one_dir, two_dir = sys.argv[1], sys.argv[2]
drift_limits = [tuple(map(float, w.split(":"))) for w in sys.argv[3].split()]
deposit_limits = [(w.split(":")[0], float(w.split(":")[1])) for w in sys.argv[4].split()]
def frames(folder):
    out = {}
    for r in csv.DictReader(l for l in open(folder + "/grains.csv") if not l.startswith("#")):
        out.setdefault(round(float(r["t"]), 6), []).append(r)
    return out
a, b = frames(one_dir), frames(two_dir)
one = json.load(open(one_dir + "/summary.json"))["grains"]
two = json.load(open(two_dir + "/summary.json"))["grains"]
ok = sorted(a) == sorted(b) and int(one["grains"]) == int(two["grains"])
drift = {}
for t in sorted(a):
    x, y = a[t], b.get(t, [])
    if [r["id"] for r in x] != [r["id"] for r in y] or len(x) != int(one["grains"]):
        print(f"FAIL: the grains at t = {t} differ in number, ids or order")
        ok = False
        continue
    drift[t] = sorted(math.hypot(float(p["x"]) - float(q["x"]), float(p["y"]) - float(q["y"])) /
                      (2 * float(p["radius"])) for p, q in zip(x, y))
    print(f"t = {t:.3f} s: 1 against 2 ranks, distance median {drift[t][len(drift[t]) // 2]:.3e} d, "
          f"worst {drift[t][-1]:.3e} d")
for key in ("grains_outside_pile", "front_settling_time_sqrt_H_over_g"):
    print(f"{key}: 1 rank {one[key]}, 2 ranks {two[key]}")
for t, limit in drift_limits:
    # Frames fall on coupling steps, within one of the interval's multiple.
    near = min(drift, key=lambda k: abs(k - t)) if drift else None
    worst = drift[near][-1] if near is not None and abs(near - t) < 1e-3 else math.inf
    if not worst <= limit:
        print(f"FAIL: worst distance at t = {t} s is {worst:.3e} d, above {limit:g} d")
        ok = False
def centroid(folder):
    rows = list(csv.DictReader(l for l in open(folder + "/final_state.csv") if not l.startswith("#")))
    w = [float(r["r"]) ** 2 for r in rows]
    return sum(wi * float(r["x"]) for wi, r in zip(w, rows)) / sum(w)
measures = {"runout": lambda f, s: float(s["runout_m"]), "height": lambda f, s: float(s["deposit_height_m"]),
            "centroid": lambda f, s: centroid(f)}
for name, tolerance in deposit_limits:
    m1, m2 = measures[name](one_dir, one), measures[name](two_dir, two)
    print(f"{name}: 1 rank {m1:.6g} m, 2 ranks {m2:.6g} m, {m2 / m1 - 1:+.3e} (within {tolerance})")
    ok = ok and abs(m2 / m1 - 1) <= tolerance
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
