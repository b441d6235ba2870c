#!/usr/bin/env bash
# Speed of two builds as interleaved A/B pairs in the same window: the fluid
# kernel (bench_fluid) and the coupled default scene (spl09 through the
# services). On a shared host absolute times drift from minute to minute, so
# only the ratio of the two members of a pair means anything. Prints
# key=value lines; never fails on timing.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() {
  cat <<EOF
usage: bench/ab_compare.sh --a BUILD_A --b BUILD_B [--pairs N] [--coupled-T T] [--only fluid|coupled]

  --a, --b       two build folders (each run with the launcher of its own tree)
  --pairs N      interleaved pairs per benchmark (default 3)
  --coupled-T T  end time of the spl09 run, in T = t sqrt(g/h0) (default 0.25)
  --only WHAT    run only the fluid kernel or only the coupled benchmark
EOF
}

a="" b="" pairs=3 coupled_T=0.25 only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --a) a="${2:?}"; shift 2 ;;
    --b) b="${2:?}"; shift 2 ;;
    --pairs) pairs="${2:?}"; shift 2 ;;
    --coupled-T) coupled_T="${2:?}"; shift 2 ;;
    --only) only="${2:?}"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "ab_compare: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[ -n "$a" ] && [ -n "$b" ] || { usage >&2; exit 2; }
[[ "$pairs" =~ ^[1-9][0-9]*$ ]] || { echo "ab_compare: --pairs must be a positive integer" >&2; exit 2; }
a="$(cd "$a" && pwd)"
b="$(cd "$b" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
value_of() { sed -n "s/^$1=//p" "$2" | head -1; }

echo "build_a=$a"
echo "build_b=$b"
echo "pairs=$pairs"

if [ "$only" != coupled ]; then
  for key in periodic1024_trt_double_2t_mlups periodic1024_trt_float_2t_mlups dam_break_mlups; do
    : >"$work/ratio_$key"
  done
  for i in $(seq 1 "$pairs"); do
    "$a/bench/bench_fluid" >"$work/fluid_a_$i"
    "$b/bench/bench_fluid" >"$work/fluid_b_$i"
    for key in periodic1024_trt_double_2t_mlups periodic1024_trt_float_2t_mlups dam_break_mlups; do
      va="$(value_of "$key" "$work/fluid_a_$i")"
      vb="$(value_of "$key" "$work/fluid_b_$i")"
      echo "pair${i}_${key}_a=$va"
      echo "pair${i}_${key}_b=$vb"
      awk -v x="$va" -v y="$vb" 'BEGIN {printf "%.4f\n", y / x}' >>"$work/ratio_$key"
    done
  done
  for key in periodic1024_trt_double_2t_mlups periodic1024_trt_float_2t_mlups dam_break_mlups; do
    echo "${key}_b_over_a_median=$(median <"$work/ratio_$key")"
    echo "${key}_b_over_a_all=$(paste -sd, "$work/ratio_$key")"
  done
fi

if [ "$only" != fluid ]; then
  : >"$work/ratio_coupled"
  # Outputs off but for the summary: the measure is the coupled step.
  args=(--quiet --set "run.end.T=$coupled_T" --set run.checkpoint_interval.T=1000
    --set outputs.field_interval.T=1000 --set outputs.probe_interval.T=1000)
  for i in $(seq 1 "$pairs"); do
    for side in a b; do
      build="$a"
      [ "$side" = b ] && build="$b"
      launcher="$root/scripts/cosim"
      [ -x "$(dirname "$build")/scripts/cosim" ] && launcher="$(dirname "$build")/scripts/cosim"
      COSIM_APP="$build/orchestrator/orchestrator" COSIM_BUILD_DIR="$build" "$launcher" run \
        "$root/scenes/collapse/spl09.pbtxt" "${args[@]}" --out "$work/spl09_$side" \
        >"$work/spl09_$side.log" 2>&1
      /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["steps_per_second"])' \
        "$work/spl09_$side/summary.json" >"$work/sps_$side"
    done
    va="$(cat "$work/sps_a")"
    vb="$(cat "$work/sps_b")"
    echo "pair${i}_spl09_steps_per_second_a=$va"
    echo "pair${i}_spl09_steps_per_second_b=$vb"
    awk -v x="$va" -v y="$vb" 'BEGIN {printf "%.4f\n", y / x}' >>"$work/ratio_coupled"
  done
  echo "spl09_steps_per_second_b_over_a_median=$(median <"$work/ratio_coupled")"
  echo "spl09_steps_per_second_b_over_a_all=$(paste -sd, "$work/ratio_coupled")"
fi
