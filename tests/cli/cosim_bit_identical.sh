#!/usr/bin/env bash
# A short dam break gives byte-identical outputs (probes.csv, profiles,
# snapshots, ParaView fields) in-process and through the fluid service over
# ipc and over tcp loopback: the same cores, the same messages, doubles as
# IEEE bits on the wire.
set -u
source "$(dirname "$0")/cosim_common.bash"

"$launcher" run "$scene" "${short_run[@]}" --in-process --quiet --out "$work/in_process" \
  >/dev/null 2>"$work/in_process.err" || fail "in-process run: $(cat "$work/in_process.err")"

for transport in ipc tcp; do
  out="$work/$transport"
  if ! "$launcher" run "$scene" "${short_run[@]}" --transport "$transport" --quiet \
    --out "$out" >"$work/$transport.out" 2>"$work/$transport.err"; then
    fail "$transport run: $(cat "$work/$transport.err")"
    continue
  fi
  grep -q "results: $out/" "$work/$transport.out" || fail "$transport: no results line"
  summary_status_is "$out/summary.json" completed || fail "$transport: summary status"
  # Wall times differ; everything the engines wrote must not.
  if diff -r --exclude=summary.json "$work/in_process" "$out" >"$work/diff"; then
    files=$(cd "$out" && find . -type f ! -name summary.json | wc -l)
    pass "$transport: $files files identical to the in-process run"
  else
    fail "$transport differs from in-process: $(head -c 400 "$work/diff")"
  fi
  [ "$(ls "$out/profiles" | wc -l)" -eq 3 ] || fail "$transport: expected 3 profiles"
done
finish_test
