#!/usr/bin/env bash
# A short dam break gives byte-identical outputs (probes.csv, profiles,
# snapshots, ParaView fields) in-process and through the fluid service over
# ipc and over tcp loopback: the same cores, the same messages, doubles as
# IEEE bits on the wire. So does a short dry collapse through the grain
# service, with each grain engine (probes, final grain states, deposit, .vtp
# frames), and two grains settling in water through both services, in the
# serial and the parallel coupling schemes.
set -u
source "$(dirname "$0")/cosim_common.bash"

# name, scene, overrides...: runs in-process, then over ipc and tcp.
compare_runs() {
  local name="$1" scene_file="$2"
  shift 2
  local base="$work/${name}_in_process"
  if ! "$launcher" run "$scene_file" "$@" --in-process --quiet --out "$base" \
    >/dev/null 2>"$base.err"; then
    fail "$name in-process run: $(cat "$base.err")"
    return
  fi
  local transport
  for transport in ipc tcp; do
    local out="$work/${name}_$transport"
    if ! "$launcher" run "$scene_file" "$@" --transport "$transport" --quiet \
      --out "$out" >"$out.out" 2>"$out.err"; then
      fail "$name/$transport run: $(cat "$out.err")"
      continue
    fi
    grep -q "results: $out/" "$out.out" || fail "$name/$transport: no results line"
    summary_status_is "$out/summary.json" completed || fail "$name/$transport: summary status"
    # Wall times differ; everything the engines wrote must not.
    if diff -r --exclude=summary.json "$base" "$out" >"$work/diff"; then
      local files
      files=$(cd "$out" && find . -type f ! -name summary.json | wc -l)
      pass "$name/$transport: $files files identical to the in-process run"
    else
      fail "$name/$transport differs from in-process: $(head -c 400 "$work/diff")"
    fi
  done
}

compare_runs dam_break "$scene" "${short_run[@]}"
[ "$(ls "$work/dam_break_ipc/profiles" | wc -l)" -eq 3 ] || fail "dam_break: expected 3 profiles"
compare_runs dry_collapse_dem "$dry_scene" "${short_dry[@]}" --grain-engine dem
compare_runs dry_collapse_box2d "$dry_scene" "${short_dry[@]}" --grain-engine box2d
[ -s "$work/dry_collapse_dem_ipc/final_state.csv" ] || fail "dry_collapse: no final_state.csv"
# Grains in water: two settling discs, coarse and short, in both coupling
# schemes. AVERAGE_TWO_STEPS: the guard refuses the scene's HOLD at 3 cells
# of hydraulic radius (the coupled stability map blows up there).
coupled=(--set grains.grain_file=two_grains.csv --set domain.length=0.012
  --set "fluid.water[0].x1=0.012" --set fluid.resolution.cells_per_reference=8
  --set coupling.hydraulic_radius_factor=0.75 --set run.end.seconds=0.01
  --set outputs.probe_interval.seconds=0.001 --set coupling.force=AVERAGE_TWO_STEPS)
settling="$root/scenes/settling/settling_grain.pbtxt"
compare_runs coupled_serial "$settling" "${coupled[@]}" --set coupling.scheme=SERIAL
compare_runs coupled_parallel "$settling" "${coupled[@]}" --set coupling.scheme=PARALLEL
if cmp -s "$work/coupled_serial_ipc/probes.csv" "$work/coupled_parallel_ipc/probes.csv"; then
  fail "the parallel scheme gave the serial scheme's probes: it is not in effect"
else
  pass "the parallel scheme differs from the serial one, as it should"
fi
finish_test
