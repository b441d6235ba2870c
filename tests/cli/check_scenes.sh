#!/usr/bin/env bash
# `scripts/cosim check` accepts every scene in scenes/ and prints the derived
# parameters users rely on.
set -u
root="$1"
build="$2"
export COSIM_APP="$build/orchestrator/orchestrator"
failures=0
count=0
for scene in "$root"/scenes/*.pbtxt "$root"/scenes/*/*.pbtxt; do
  [ -f "$scene" ] || continue
  count=$((count + 1))
  if ! out="$("$root/scripts/cosim" check "$scene" 2>&1)"; then
    echo "FAIL $scene:"; echo "$out"; failures=$((failures + 1)); continue
  fi
  if ! grep -q "scene is valid" <<<"$out"; then
    echo "FAIL $scene: no verdict"; echo "$out"; failures=$((failures + 1)); continue
  fi
  # LBM scenes print the lattice; grain scenes the DEM step.
  if grep -q "model: SHALLOW_WATER" "$scene"; then
    want="shallow-water model"
  elif grep -q "^fluid" "$scene"; then
    want="relaxation: tau"
  else
    want="DEM: critical step"
  fi
  if ! grep -q "$want" <<<"$out"; then
    echo "FAIL $scene: lacks '$want'"; echo "$out"; failures=$((failures + 1)); continue
  fi
  echo "ok   $scene"
done
echo "$((count - failures)) passed, $failures failed"
[ "$count" -gt 0 ] && [ "$failures" -eq 0 ]
