#!/usr/bin/env bash
# The paper's checks at reduced resolution, through `scripts/cosim paper` and so
# through the real services: collapses of spl05 and spl09 at 5 cells per
# mean grain diameter (the coarsest the kappa floor accepts) to T = 1, in a
# tank cut to 3.5 h0 long and 1.1 h0 high (the surface stays below 1.03 h0).
# (Three samples, spl07 added, took 97 s on 2 cores: over the default suite's budget.)
# The wave travels at about sqrt(g h0), one h0 per unit of T, so by T = 1 it
# has reached about 1.5 h0: the extremes are taken over x <= 2 h0 (the paper
# run's maxima lie near 1 h0, its minima above the column, x < 0.2 h0). The
# x = 4 h0 gauge is moved into the tank (x = 0.13 m); the test does not read
# the gauges.
# paper.py --check fails when, at T = 0.5 and T = 1:
#   - the wave amplitude, max(h/h0) - min(h/h0) over the profile, does not grow
#     strictly with hc/h0 (0.516 < 0.914);
#   - the abscissae of the maximum and the minimum of h coincide;
#   - |summary.json conservation.relative_mass_drift| >= 1e-10.
# The full five-sample check at the scenes' resolution is `scripts/cosim paper
# --check` (docs/paper.md lists its checks).
set -u
source "$(dirname "$0")/cosim_common.bash"
export OMP_NUM_THREADS=2

out="$work/paper"
if "$launcher" paper --quick --samples 05,09 --end-T 1 --check \
  --window 2 --set domain.length=0.1442 --set fluid.water[0].x1=0.1442 --set domain.height=0.0453 \
  --set "outputs.probes[1].x=0.13" \
  --out "$out/runs" --docs "$out/docs" >"$out.log" 2>&1; then
  pass "paper --quick --check: $(grep -c '^ok ' "$out.log") checks hold"
else
  fail "paper --quick --check: $(grep -E '^FAIL|error|failed' "$out.log" | head -5)"
fi
grep -E '^(ok|FAIL) ' "$out.log"

# The checks counted: monotonic amplitude at T = 0.5 and 1, two abscissa pairs
# at each, two mass drifts (8 in all); a run that checked nothing is a failure.
count=$(grep -cE '^(ok|FAIL) ' "$out.log")
[ "$count" -eq 8 ] && pass "8 checks made" || fail "expected 8 checks, made $count"

for file in paper.md paper/fig6_right.png paper/fig6_left_T1.png paper/fig5_snapshots_paper_times.png \
  paper/gauges.png; do
  [ -s "$out/docs/$file" ] && pass "wrote $file" || fail "no $file"
done
# The report's run table has a row per sample, with its mass drift.
rows=$(grep -cE '^\| spl0[59] \| 0\.[0-9]+ \|' "$out/docs/paper.md" 2>/dev/null || true)
[ "$rows" -eq 2 ] && pass "run table has 2 rows" || fail "run table has $rows rows, expected 2"
finish_test
