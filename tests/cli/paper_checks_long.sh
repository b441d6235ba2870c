#!/usr/bin/env bash
# The paper's checks on all five samples (label long; about 10 minutes on 2
# cores): `scripts/cosim paper --quick --check` runs spl05 to spl09 through
# the real services at 5 cells per mean grain diameter to T = 2, in the
# scenes' own tank (8 h0 long), and fails unless, at every profile time from
# T = 0.5 to 2 (the issue names T = 1 and 2):
#   - the wave amplitude, max(h/h0) - min(h/h0) over x <= 6 h0, grows strictly
#     with hc/h0 across the five samples (0.516 to 0.914);
#   - each sample's maximum and minimum of h lie at different abscissae;
#   - every run completes with |relative mass drift| < 1e-10.
# The window is paper.py's default, 6 h0: the part of the tank the wave
# reaches by T = 4 (docs/paper.md), so a run to T = 2 keeps the whole wave in it.
# tests/cli/paper_checks.sh is the default suite's two-sample, T = 1 variant.
set -u
source "$(dirname "$0")/cosim_common.bash"
export OMP_NUM_THREADS=2

out="$work/paper"
if "$launcher" paper --quick --end-T 2 --check --window 6 \
  --out "$out/runs" --docs "$out/docs" >"$out.log" 2>&1; then
  pass "paper --quick --end-T 2 --check: $(grep -c '^ok ' "$out.log") checks hold"
else
  fail "paper --quick --end-T 2 --check: $(grep -E '^FAIL|error|failed' "$out.log" | head -5)"
fi
grep -E '^(ok|FAIL) ' "$out.log"
# At least T = 1 and T = 2 checked, each with the amplitude and five abscissa
# pairs, and five mass drifts.
for T in 1 2; do
  grep -qE "^ok +T = $T: amplitude max-min of h/h0 grows" "$out.log" &&
    pass "T = $T: amplitude grows with hc/h0 over the five samples" ||
    fail "T = $T: no passing amplitude check"
  pairs=$(grep -cE "^ok +T = $T: spl0[5-9] x_max" "$out.log")
  [ "$pairs" -eq 5 ] && pass "T = $T: 5 abscissa pairs differ" || fail "T = $T: $pairs abscissa pairs"
done
drifts=$(grep -cE '^ok +spl0[5-9]: \|relative mass drift\|' "$out.log")
[ "$drifts" -eq 5 ] && pass "5 mass drifts under 1e-10" || fail "$drifts mass drifts under 1e-10"
finish_test
