#!/usr/bin/env bash
# grain_make_samples --name: the further samples of "Beyond the paper".
# - --aspect: a 40-grain column is re-compacted until hc/W is within 0.5 % of 2,
#   or the closest of 6 trials is kept; a 4-grain-wide column's packing fraction
#   scatters by about 1 % from trial to trial, so the test allows 3 %;
# - the committed aspect-ratio samples hold spl07's very diameters (same count,
#   same seed: only the column's width differs), to 1e-12 m;
# - the committed size-distribution samples reach spl07's hc within 0.5 %
#   (the tool's target), and their diameters lie in [0.8, 1.2] mm;
# - bad arguments exit 2.
set -u
source "$(dirname "$0")/cosim_common.bash"
tool="$build/grain_service/grain_make_samples"
samples="$root/scenes/samples"

log="$work/aspect.log"
if "$tool" --name t --count 40 --aspect 2 --out-dir "$work" >"$log" 2>&1; then
  pass "aspect 2 sample made"
else
  fail "grain_make_samples --aspect 2 failed: $(tail -2 "$log")"
fi
/usr/bin/python3 - "$work/t.csv" "$log" <<'PY' && pass "40 grains, aspect within 3 % of 2" || fail "aspect sample"
import csv, re, sys
rows = [l for l in open(sys.argv[1]) if not l.startswith("#")]
count = len(list(csv.DictReader(rows)))
aspect = float(re.search(r"aspect=([0-9.]+)", open(sys.argv[2]).read()).group(1))
print(f"count {count} aspect {aspect}")
sys.exit(0 if count == 40 and abs(aspect / 2 - 1) < 0.03 else 1)
PY

/usr/bin/python3 - "$samples" <<'PY' && pass "committed further samples" || fail "committed further samples"
import csv, os, sys
def read(name):
    lines = open(os.path.join(sys.argv[1], name + ".csv")).readlines()
    head = {k: v for l in lines if l.startswith("#") for k, v in (w.split("=", 1) for w in l.split() if "=" in w)}
    grains = list(csv.DictReader([l for l in lines if not l.startswith("#")]))
    return head, sorted(2 * float(g["r"]) for g in grains)
_, ref = read("spl07")
ref_head, _ = read("spl07")
ok = True
for name in ("spl07_a1", "spl07_a4"):
    _, d = read(name)
    same = len(d) == len(ref) and max(abs(a - b) for a, b in zip(d, ref)) < 1e-12
    print(name, "same diameters as spl07:", same)
    ok &= same
for name in ("spl07_gsd_narrow", "spl07_gsd_wide"):
    head, d = read(name)
    miss = float(head["height_m"]) / float(ref_head["height_m"]) - 1
    inside = 0.8e-3 - 1e-12 <= d[0] and d[-1] <= 1.2e-3 + 1e-12
    print(name, f"hc off spl07's by {miss:+.4f}; diameters {d[0]:.6g} to {d[-1]:.6g}")
    ok &= abs(miss) < 0.005 and inside
sys.exit(0 if ok else 1)
PY

for args in "--name t" "--name t --count 40 --aspect 2 --height 0.01" "--name t --count 40 --beta-a -1"; do
  "$tool" $args --out-dir "$work" >/dev/null 2>&1
  code=$?
  [ "$code" -eq 2 ] && pass "exit 2 for: $args" || fail "exit $code for: $args"
done
finish_test
