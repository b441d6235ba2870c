#!/usr/bin/env bash
# The command line that scripts/beyond_paper.py relies on (beyond the
# paper), without running a collapse:
# - `scripts/cosim paper --beyond --help` reaches beyond_paper.py;
# - `--set outputs.probes[4]...` one past the end of spl09's four probes appends
#   a fifth (the 8 h0 gauge) that the scene check accepts; [5] is out of range
#   (exit 2, naming the index that would append);
# - the kappa values the report says are refused are refused at that resolution
#   (the stability guard's two-cell gap), and 0.69 at 8 cells is accepted.
set -u
source "$(dirname "$0")/cosim_common.bash"
spl09="$root/scenes/collapse/spl09.pbtxt"

if "$launcher" paper --beyond --help 2>&1 | grep -q "Beyond the paper"; then
  pass "paper --beyond --help reaches beyond_paper.py"
else
  fail "paper --beyond --help"
fi

gauge8=(--set "outputs.probes[4].name=gauge8" --set "outputs.probes[4].kind=WATER_DEPTH"
  --set "outputs.probes[4].x=0.3296")
"$orchestrator" check "$spl09" "${gauge8[@]}" >"$work/append.log" 2>&1
code=$?
[ "$code" -eq 0 ] && pass "a fifth probe appended and accepted" || fail "append: exit $code $(tail -2 "$work/append.log")"
"$orchestrator" check "$spl09" --set "outputs.probes[5].x=0.1" >"$work/range.log" 2>&1
code=$?
if [ "$code" -eq 2 ] && grep -q "index 4 appends one" "$work/range.log"; then
  pass "index two past the end: exit 2"
else
  fail "index two past the end: exit $code $(tail -2 "$work/range.log")"
fi

check_kappa() { # resolution kappa expected-exit
  "$orchestrator" check "$spl09" --set "fluid.resolution.cells_per_reference=$1" \
    --set "coupling.hydraulic_radius_factor=$2" >"$work/kappa.log" 2>&1
  local code=$?
  [ "$code" -eq "$3" ] && pass "kappa $2 at $1 cells/d: exit $code" || fail "kappa $2 at $1 cells/d: exit $code, expected $3"
}
check_kappa 5 0.5 0
check_kappa 5 0.6 2
check_kappa 8 0.69 0
check_kappa 8 0.8 2
finish_test
