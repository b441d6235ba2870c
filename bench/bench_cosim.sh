#!/usr/bin/env bash
# Overhead of the multi-process co-simulation: each scene runs in-process and
# through its services over ipc and over tcp loopback, one after the other on
# the same machine, and the wall times are compared.
#
#   bench/bench_cosim.sh [BUILD_DIR]     (default build/)
#
# Prints key=value lines:
#   <case>_steps, <case>_in_process_s, <case>_<transport>_s
#   <case>_<transport>_ratio           wall time multi-process / in-process
#   <case>_<transport>_us_per_step     (multi-process - in-process) / steps
# Never fails on timing. BENCH_FLUID_T (default 1, at the scene's default
# resolution), BENCH_GRAIN_SECONDS (default 0.05) and BENCH_COUPLED_T
# (default 0.05, the spl09 collapse) set the run lengths;
# BENCH_REPEAT (default 3) keeps the best of several runs of each, which
# filters out the noise of a shared machine. bench_cosim_messaging measures
# the messaging alone.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
export COSIM_APP="$build/orchestrator/orchestrator"
launcher="$root/scripts/cosim"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
repeat="${BENCH_REPEAT:-3}"

json_number() { # file key
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"
}

# Prints the best wall time (summary.json's, which leaves out start-up) of
# `repeat` runs, and the steps: scene, mode, overrides...
best_wall() {
  local scene="$1" mode="$2" best="" wall steps i
  shift 2
  for i in $(seq 1 "$repeat"); do
    local out="$work/run"
    local mode_args=(--in-process)
    [ "$mode" = in_process ] || mode_args=(--transport "$mode")
    "$launcher" run "$scene" "$@" "${mode_args[@]}" --quiet --out "$out" >/dev/null 2>&1
    wall="$(json_number "$out/summary.json" wall_time_s)"
    steps="$(json_number "$out/summary.json" steps)"
    if [ -z "$best" ] || awk -v a="$wall" -v b="$best" 'BEGIN { exit !(a < b) }'; then
      best="$wall"
    fi
  done
  echo "$best $steps"
}

bench_case() { # name, scene, overrides...
  local name="$1" scene="$2"
  shift 2
  local base steps
  read -r base steps < <(best_wall "$scene" in_process "$@")
  echo "${name}_steps=$steps"
  echo "${name}_in_process_s=$base"
  for transport in ipc tcp; do
    local wall
    read -r wall _ < <(best_wall "$scene" "$transport" "$@")
    echo "${name}_${transport}_s=$wall"
    awk -v name="${name}_${transport}" -v wall="$wall" -v base="$base" -v steps="$steps" \
      'BEGIN { printf "%s_ratio=%.4f\n%s_us_per_step=%.1f\n", name, wall / base,
               name, 1e6 * (wall - base) / steps }'
  done
}

echo "cores=$(nproc)"
bench_case fluid_dam_break "$root/scenes/dam_break.pbtxt" --set "run.end.T=${BENCH_FLUID_T:-1}"
bench_case grain_dry_collapse "$root/scenes/dry_collapse.pbtxt" \
  --set "run.end.seconds=${BENCH_GRAIN_SECONDS:-0.05}"
# The issue's case: the spl09 collapse at its default resolution, coupled.
# Outputs off but the probes, so that the time is the coupled steps'.
bench_case coupled_spl09 "$root/scenes/collapse/spl09.pbtxt" \
  --set "run.end.T=${BENCH_COUPLED_T:-0.05}" --set run.checkpoint_interval.T=100 \
  --set outputs.field_interval.T=100
