#!/usr/bin/env bash
# What the services cost a grain-free scene: the dam break (scenes/dam_break.pbtxt,
# its own outputs) in-process and through its service over ipc, as
# interleaved pairs in the same window, for one or more builds (each run with
# the launcher of its own tree). Only the ratio within a pair means anything
# on a shared host.
#
#   bench/bench_grain_free_ipc.sh [--pairs N] [--T T] BUILD [BUILD...]
#
# Prints key=value lines per build (b1, b2, ... in the order given):
#   b<k>_build, b<k>_steps
#   b<k>_pair<i>_in_process_s, b<k>_pair<i>_ipc_s   summary.json's wall time
#   b<k>_ipc_over_in_process_median, b<k>_ipc_over_in_process_all
#   b<k>_ipc_us_per_step_median                      (ipc - in-process) / steps
#   b<k>_ipc_over_in_process_cpu_median, _cpu_all    user + system CPU seconds of
#     the whole launch (start-up of every process included): on a host so loaded
#     that the runs wait for a core, the wall-time ratio drifts, the CPU one less.
# Never fails on timing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
pairs=5 T=1 builds=()
while [ $# -gt 0 ]; do
  case "$1" in
    --pairs) pairs="${2:?}"; shift 2 ;;
    --T) T="${2:?}"; shift 2 ;;
    -h | --help) sed -n '2,19p' "$0"; exit 0 ;;
    -*) echo "bench_grain_free_ipc: unknown option '$1'" >&2; exit 2 ;;
    *) builds+=("$(cd "$1" && pwd)"); shift ;;
  esac
done
[ "${#builds[@]}" -gt 0 ] || builds=("$root/build")
[[ "$pairs" =~ ^[1-9][0-9]*$ ]] || { echo "bench_grain_free_ipc: --pairs must be a positive integer" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
json_number() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }

run_once() { # build, mode, out
  local build="$1" mode="$2" out="$3" launcher="$root/scripts/cosim"
  [ -x "$(dirname "$build")/scripts/cosim" ] && launcher="$(dirname "$build")/scripts/cosim"
  local mode_args=(--in-process)
  [ "$mode" = in_process ] || mode_args=(--transport "$mode")
  COSIM_APP="$build/orchestrator/orchestrator" COSIM_BUILD_DIR="$build" /usr/bin/time \
    -f "%U %S" -o "$out.cpu" "$launcher" run "$root/scenes/dam_break.pbtxt" --set "run.end.T=$T" \
    "${mode_args[@]}" --quiet --out "$out" >"$out.log" 2>&1 || true
  local status
  status="$(/usr/bin/python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); print(d["status"], d.get("failure", ""))' "$out/summary.json")"
  # A failed run's time means nothing: say why, on stderr, and fail.
  if [ "${status%% *}" != completed ]; then
    echo "bench_grain_free_ipc: $build $mode: $status" >&2
    tail -3 "$out.log" >&2
    exit 3
  fi
  echo "$(json_number "$out/summary.json" wall_time_s) $(awk '{print $1 + $2}' "$out.cpu")"
}

for k in "${!builds[@]}"; do
  echo "b$((k + 1))_build=${builds[$k]}"
  : >"$work/ratio_$k"
  : >"$work/us_$k"
  : >"$work/cpu_$k"
done
echo "pairs=$pairs"
echo "end_T=$T"
for i in $(seq 1 "$pairs"); do
  for k in "${!builds[@]}"; do
    b="${builds[$k]}"
    # Alternate which member of the pair runs first.
    if [ $((i % 2)) -eq 1 ]; then
      read -r local_s local_cpu < <(run_once "$b" in_process "$work/run_l")
      read -r ipc_s ipc_cpu < <(run_once "$b" ipc "$work/run_i")
    else
      read -r ipc_s ipc_cpu < <(run_once "$b" ipc "$work/run_i")
      read -r local_s local_cpu < <(run_once "$b" in_process "$work/run_l")
    fi
    echo "b$((k + 1))_pair${i}_in_process_cpu_s=$local_cpu"
    echo "b$((k + 1))_pair${i}_ipc_cpu_s=$ipc_cpu"
    awk -v a="$local_cpu" -v b="$ipc_cpu" 'BEGIN {printf "%.4f\n", b / a}' >>"$work/cpu_$k"
    steps="$(json_number "$work/run_i/summary.json" steps)"
    echo "b$((k + 1))_steps=$steps"
    echo "b$((k + 1))_pair${i}_in_process_s=$local_s"
    echo "b$((k + 1))_pair${i}_ipc_s=$ipc_s"
    awk -v a="$local_s" -v b="$ipc_s" 'BEGIN {printf "%.4f\n", b / a}' >>"$work/ratio_$k"
    awk -v a="$local_s" -v b="$ipc_s" -v n="$steps" 'BEGIN {printf "%.2f\n", 1e6 * (b - a) / n}' \
      >>"$work/us_$k"
  done
done
for k in "${!builds[@]}"; do
  echo "b$((k + 1))_ipc_over_in_process_median=$(median <"$work/ratio_$k")"
  echo "b$((k + 1))_ipc_over_in_process_all=$(paste -sd, "$work/ratio_$k")"
  echo "b$((k + 1))_ipc_us_per_step_median=$(median <"$work/us_$k")"
  echo "b$((k + 1))_ipc_over_in_process_cpu_median=$(median <"$work/cpu_$k")"
  echo "b$((k + 1))_ipc_over_in_process_cpu_all=$(paste -sd, "$work/cpu_$k")"
done
