#!/usr/bin/env bash
# `scripts/cosim check|run SCENE --accuracy 1%|3%|10%` end to end, against the
# fixture tests/common/accuracy_choices_fixture.csv (the sweep's schema,
# made-up numbers): the choice and why are printed and applied through the
# --set path (the lattice follows), the user's --set wins, bad targets, unmet
# targets, a missing table and a bad table line are bad input (exit 2), and a
# run through the services takes the choice on both sides.
set -u
root="$1"
build="$2"
export COSIM_APP="$build/orchestrator/orchestrator"
export OMP_NUM_THREADS=1
launcher="$root/scripts/cosim"
fixture="$root/tests/common/accuracy_choices_fixture.csv"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
pass() { echo "ok   $*"; }

expect_output() {  # label, file, fixed strings...
  local label="$1" file="$2" s
  shift 2
  for s in "$@"; do
    grep -qF -- "$s" "$file" || { fail "$label: lacks '$s':"; cat "$file"; return 1; }
  done
  pass "$label"
}

expect_bad_input() {  # label, expected message, launcher arguments...
  local label="$1" expected="$2" code=0
  shift 2
  "$launcher" "$@" >"$work/out" 2>"$work/err" || code=$?
  if [ "$code" -ne 2 ]; then
    fail "$label: exit code $code, expected 2"; cat "$work/out" "$work/err"; return
  fi
  expect_output "$label" "$work/err" "$expected"
}

# wet_dam_break at 3%: the 20 cells per h0 row (h0 = 0.1 m, domain 4 m x 0.15 m).
wet="$root/scenes/wet_dam_break.pbtxt"
if "$launcher" check "$wet" --accuracy 3% --accuracy-table "$fixture" >"$work/out" 2>&1; then
  expect_output "check wet_dam_break --accuracy 3%" "$work/out" \
    "accuracy: target 3%" "scene kind: grain-free, water at two levels" \
    "chosen: wet_dam_break row $fixture:8" "error 2.1%, cpu 41 s" \
    "applied: --set fluid.resolution.cells_per_reference=20 --set fluid.collision.op=TRT" \
    "not taken" "--set run.end.T=5" "1%: none of the sweep's configurations met it" \
    "10%: method trt+smagorinsky, float, resolution 10" "lattice: 800 x 30 cells" "scene is valid"
else
  fail "check wet_dam_break --accuracy 3%: exit code $?"; cat "$work/out"
fi

# 10% picks 10 cells per h0: the lattice halves.
"$launcher" check "$wet" --accuracy 10% --accuracy-table "$fixture" >"$work/out" 2>&1 ||
  fail "check --accuracy 10%: exit code $?"
expect_output "check wet_dam_break --accuracy 10%" "$work/out" \
  "--set fluid.precision=FLOAT" "lattice: 400 x 15 cells"

# The user's --set wins over the choice.
"$launcher" check "$wet" --accuracy 10% --accuracy-table "$fixture" \
  --set fluid.resolution.cells_per_reference=16 >"$work/out" 2>&1 ||
  fail "check --accuracy 10% --set: exit code $?"
expect_output "user --set wins" "$work/out" \
  "replaced by your --set: --set fluid.resolution.cells_per_reference=10" \
  "lattice: 640 x 24 cells"

# A dry scene has no fluid choice: it runs as written, with or without a table.
"$launcher" check "$root/scenes/dry_collapse.pbtxt" --accuracy 3% \
  --accuracy-table "$work/none.csv" >"$work/out" 2>&1 || fail "check dry --accuracy: exit code $?"
expect_output "dry scene: no choice" "$work/out" "no choice to make" "scene is valid"

expect_bad_input "bad target" "choose 1%, 3% or 10%" \
  check "$wet" --accuracy 5% --accuracy-table "$fixture"
expect_bad_input "unmet target" "the best target available is 3%" \
  check "$wet" --accuracy 1% --accuracy-table "$fixture"
expect_bad_input "missing table" "the speed/accuracy sweep has not been run" \
  check "$wet" --accuracy 3% --accuracy-table "$work/none.csv"
{ head -n 6 "$fixture"; echo "wet_dam_break,0.03,fluid.precision=FLOAT,m,20,0.021"; } \
  >"$work/bad.csv"
expect_bad_input "bad table line" "$work/bad.csv:7: cpu_s: missing" \
  check "$wet" --accuracy 3% --accuracy-table "$work/bad.csv"

# The guard still judges the scene as chosen: plain TRT (your --set) at the
# 1% row's 32 cells per h0 puts the tank's tau within 1e-4 of 1/2.
expect_bad_input "the guard sees the choice" "(--accuracy 1% applied --set fluid.resolution.cells_per_reference=32" \
  check "$root/scenes/tank_at_rest.pbtxt" --accuracy 1% --accuracy-table "$fixture" \
  --set fluid.collision.smagorinsky=false

# The launcher's default table is the repository's; until the sweep has run
# it is absent.
default_table="$root/docs/figures/accuracy_choices.csv"
code=0
"$launcher" check "$wet" --accuracy 3% >"$work/out" 2>"$work/err" || code=$?
if [ -f "$default_table" ]; then
  if [ "$code" -eq 0 ]; then
    expect_output "default table" "$work/out" "chosen: wet_dam_break row $default_table:"
  elif [ "$code" -eq 2 ]; then
    expect_output "default table, target unmet" "$work/err" "no configuration of the sweep"
  else
    fail "default table: exit code $code"; cat "$work/err"
  fi
elif [ "$code" -eq 2 ]; then
  expect_output "default table absent" "$work/err" "$default_table not found" "has not been run"
else
  fail "default table absent: exit code $code, expected 2"; cat "$work/out" "$work/err"
fi

# A run through the services: the tank at rest (a standing-wave kind) at 10%
# takes 12 cells per h0 and float storage on both sides (the services refuse
# a scene whose digest differs from the orchestrator's).
tank="$root/scenes/tank_at_rest.pbtxt"
code=0
"$launcher" run "$tank" --accuracy 10% --accuracy-table "$fixture" --set run.end.T=0.2 \
  --quiet --out "$work/tank" >"$work/out" 2>"$work/err" || code=$?
if [ "$code" -ne 0 ]; then
  fail "run --accuracy 10%: exit code $code"; cat "$work/out" "$work/err"
else
  expect_output "run --accuracy 10%: the choice on stderr" "$work/err" \
    "accuracy: target 10%" "--set fluid.resolution.cells_per_reference=12"
  expect_output "run --accuracy 10%: summary.json" "$work/tank/summary.json" \
    "fluid.resolution.cells_per_reference=12" "fluid.precision=FLOAT" '"nx": 21'
fi

# The orchestrator program takes --accuracy itself, in process and for
# `services`.
code=0
"$COSIM_APP" run "$tank" --accuracy 10% --accuracy-table "$fixture" --set run.end.T=0.2 \
  --in-process --quiet --out "$work/tank_in_process" >"$work/out" 2>"$work/err" || code=$?
if [ "$code" -ne 0 ]; then
  fail "orchestrator run --accuracy --in-process: exit code $code"; cat "$work/out" "$work/err"
else
  expect_output "orchestrator run --accuracy --in-process" "$work/tank_in_process/summary.json" \
    "fluid.resolution.cells_per_reference=12" '"nx": 21'
fi
listed="$("$COSIM_APP" services "$tank" --accuracy 10% --accuracy-table "$fixture" 2>&1)"
[ "$listed" = fluid ] && pass "services --accuracy" || fail "services --accuracy: '$listed'"

echo "$failures failed"
[ "$failures" -eq 0 ]
