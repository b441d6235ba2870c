#!/usr/bin/env bash
# Every scene in tests/bad_scenes/ must be refused by `scripts/cosim check`
# and `scripts/cosim run`: exit code 2, a message containing the text stored in
# the case's .expect file (the field or the line), and no output folder.
set -u
root="$1"
build="$2"
export COSIM_APP="$build/orchestrator/orchestrator"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
cases=0

expect_refusal() {  # name, expected text, command...
  local name="$1" expected="$2"
  shift 2
  local out="$work/out_$name"
  "$@" --out "$out" >"$work/stdout" 2>"$work/stderr"
  local code=$?
  cases=$((cases + 1))
  if [ "$code" -ne 2 ]; then
    echo "FAIL $name: exit code $code, expected 2"; cat "$work/stderr"; failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$expected" "$work/stderr"; then
    echo "FAIL $name: message lacks '$expected':"; cat "$work/stderr"; failures=$((failures + 1)); return
  fi
  if [ -e "$out" ]; then
    echo "FAIL $name: created $out"; failures=$((failures + 1)); return
  fi
  echo "ok   $name: $(head -n 1 "$work/stderr")"
}

for scene in "$root"/tests/bad_scenes/*.pbtxt; do
  name="$(basename "$scene" .pbtxt)"
  expected="$(head -n 1 "${scene%.pbtxt}.expect")"
  # check takes --out too (and ignores it), so both calls share one helper.
  expect_refusal "check_$name" "$expected" "$root/scripts/cosim" check "$scene"
  expect_refusal "run_$name" "$expected" "$root/scripts/cosim" run "$scene"
done

good="$root/scenes/dam_break.pbtxt"
expect_refusal missing_scene_file "no_such_scene.pbtxt: scene file not found" \
  "$root/scripts/cosim" run "$root/tests/bad_scenes/no_such_scene.pbtxt"
expect_refusal set_unknown_path "unknown field 'resolutoin'" \
  "$root/scripts/cosim" run "$good" --set fluid.resolutoin.mach=0.05
expect_refusal set_not_a_number "is not a number" \
  "$root/scripts/cosim" check "$good" --set fluid.density=heavy
expect_refusal set_bad_enum "one of BGK, TRT" \
  "$root/scripts/cosim" run "$good" --set fluid.collision.op=MRT
expect_refusal set_index_out_of_range "out of range" \
  "$root/scripts/cosim" run "$good" --set outputs.probes[9].x=0.1
expect_refusal set_makes_scene_unstable "fluid.resolution.mach" \
  "$root/scripts/cosim" run "$good" --set fluid.resolution.mach=0.6
# An index past 32 bits once wrapped to 0 and edited the wrong entry.
expect_refusal set_index_wraps_32_bits "index 4294967296 out of range" \
  "$root/scripts/cosim" run "$good" --set "outputs.probes[4294967296].x=0.1"
expect_refusal set_not_finite "must be a finite number" \
  "$root/scripts/cosim" check "$good" --set fluid.density=nan
expect_refusal set_string_not_utf8 "name: is not valid UTF-8" \
  "$root/scripts/cosim" check "$good" --set "name=$(printf 'bad\377')"
# The dam break at 120 cells per h0 with the default Smagorinsky constant
# passed check, then went unstable at T = 2.1 (Mach 0.65).
expect_refusal set_fine_lattice_needs_smagorinsky_constant \
  "Fix: set fluid.collision.smagorinsky_constant to 0.2" \
  "$root/scripts/cosim" check "$good" --set fluid.resolution.cells_per_reference=120
expect_refusal unknown_option "unknown option --fast" \
  "$root/scripts/cosim" run "$good" --fast

echo "$((cases - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
