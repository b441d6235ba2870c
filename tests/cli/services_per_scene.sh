#!/usr/bin/env bash
# A scene starts only the services it needs ("model no more than a
# scene needs"): `orchestrator services SCENE`, which the launcher starts its
# processes from, lists only `fluid` for every grain-free scene in scenes/
# (LBM and shallow water), only `grain` for a dry one, and both for grains in
# water; and a grain-free run through the launcher starts no grain service.
set -u
root="$1"
build="$2"
orchestrator="$build/orchestrator/orchestrator"
export COSIM_APP="$orchestrator"
export OMP_NUM_THREADS=1
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

count=0
for scene in "$root"/scenes/*.pbtxt "$root"/scenes/*/*.pbtxt; do
  [ -f "$scene" ] || continue
  count=$((count + 1))
  has_fluid=0 has_grains=0
  grep -q '^fluid' "$scene" && has_fluid=1
  grep -q '^grains' "$scene" && has_grains=1
  expected=""
  [ "$has_fluid" -eq 1 ] && expected="fluid"
  [ "$has_grains" -eq 1 ] && expected="${expected:+$expected }grain"
  if ! listed="$("$orchestrator" services "$scene" 2>"$work/err")"; then
    fail "$scene: services: $(cat "$work/err")"; continue
  fi
  listed="$(echo $listed)"  # one line, single spaces
  if [ "$listed" != "$expected" ]; then
    fail "$scene: services '$listed', expected '$expected'"; continue
  fi
  echo "ok   $scene: $listed"
done
[ "$count" -gt 0 ] || fail "no scenes found"

# The launcher starts what `services` lists: a grain-free run through it
# starts no grain service, which it would report as started in
# summary.json's time split.
if "$root/scripts/cosim" run "$root/scenes/tank_at_rest.pbtxt" --set run.end.T=0.1 \
  --set fluid.resolution.cells_per_reference=12 --quiet --out "$work/tank" \
  >"$work/out" 2>&1; then
  if grep -q '"grain": {' "$work/tank/summary.json"; then
    fail "tank_at_rest run: summary.json mentions a grain service"
    grep '"grain' "$work/tank/summary.json"
  else
    echo "ok   tank_at_rest run: no grain service"
  fi
else
  fail "tank_at_rest run failed"; cat "$work/out"
fi

echo "$failures failed"
[ "$failures" -eq 0 ]
