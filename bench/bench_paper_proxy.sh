#!/usr/bin/env bash
# A short stand-in for the paper study's wall time (`scripts/cosim paper`:
# the five collapses spl05-spl09 to T = 4, through the services): each
# collapse to a short end time with two builds, interleaved, outputs off but
# the summary. Each run with the launcher of its build's own tree.
#
#   bench/bench_paper_proxy.sh --a BUILD_A --b BUILD_B [--T T] [--pairs N]
#
# Prints key=value lines: <scene>_pair<i>_wall_s_a/_b (summary.json's wall
# time, start-up left out), <scene>_b_over_a, total_wall_s_a/_b (sums over
# the scenes and pairs), total_b_over_a. Never fails on timing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
a="" b="" T=0.25 pairs=1
while [ $# -gt 0 ]; do
  case "$1" in
    --a) a="$(cd "${2:?}" && pwd)"; shift 2 ;;
    --b) b="$(cd "${2:?}" && pwd)"; shift 2 ;;
    --T) T="${2:?}"; shift 2 ;;
    --pairs) pairs="${2:?}"; shift 2 ;;
    -h | --help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "bench_paper_proxy: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$a" ] && [ -n "$b" ] || { sed -n '2,12p' "$0" >&2; exit 2; }
[[ "$pairs" =~ ^[1-9][0-9]*$ ]] || { echo "bench_paper_proxy: --pairs must be a positive integer" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
args=(--quiet --set "run.end.T=$T" --set run.checkpoint_interval.T=1000
  --set outputs.field_interval.T=1000 --set outputs.probe_interval.T=1000)

wall_of() { # build, scene, out
  local build="$1" launcher="$root/scripts/cosim"
  [ -x "$(dirname "$build")/scripts/cosim" ] && launcher="$(dirname "$build")/scripts/cosim"
  COSIM_APP="$build/orchestrator/orchestrator" COSIM_BUILD_DIR="$build" "$launcher" run "$2" \
    "${args[@]}" --out "$3" >"$3.log" 2>&1 || { echo "bench_paper_proxy: $2 failed: $(tail -1 "$3.log")" >&2; exit 3; }
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["wall_time_s"])' "$3/summary.json"
}

echo "build_a=$a"
echo "build_b=$b"
echo "end_T=$T"
total_a=0 total_b=0
for i in $(seq 1 "$pairs"); do
  for name in spl05 spl06 spl07 spl08 spl09; do
    scene="$root/scenes/collapse/$name.pbtxt"
    # Alternate which build runs first.
    if [ $(((i + 10#${name#spl}) % 2)) -eq 0 ]; then
      wa="$(wall_of "$a" "$scene" "$work/a")"
      wb="$(wall_of "$b" "$scene" "$work/b")"
    else
      wb="$(wall_of "$b" "$scene" "$work/b")"
      wa="$(wall_of "$a" "$scene" "$work/a")"
    fi
    echo "${name}_pair${i}_wall_s_a=$wa"
    echo "${name}_pair${i}_wall_s_b=$wb"
    awk -v x="$wa" -v y="$wb" -v n="${name}_pair${i}" 'BEGIN {printf "%s_b_over_a=%.4f\n", n, y / x}'
    total_a="$(awk -v s="$total_a" -v x="$wa" 'BEGIN {print s + x}')"
    total_b="$(awk -v s="$total_b" -v x="$wb" 'BEGIN {print s + x}')"
  done
done
echo "total_wall_s_a=$total_a"
echo "total_wall_s_b=$total_b"
awk -v x="$total_a" -v y="$total_b" 'BEGIN {printf "total_b_over_a=%.4f\n", y / x}'
