#!/usr/bin/env bash
# A short dam break gives byte-identical outputs (probes.csv, profiles,
# snapshots, ParaView fields) in-process and through the fluid service over
# ipc and over tcp loopback: the same cores, the same messages, doubles as
# IEEE bits on the wire. So does a short dry collapse through the grain
# service, with each grain engine (probes, final grain states, deposit, .vtp
# frames).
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
finish_test
