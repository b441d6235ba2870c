#!/usr/bin/env bash
# Checkpoint and restart through the launcher, with real service processes:
# a run with run.checkpoint_interval is stopped after its first checkpoints
# (SIGTERM to the launcher, kill -9 of the grain service, kill -9 of the
# orchestrator), then `scripts/cosim run SCENE --resume DIR` continues it.
# Every output (probes.csv, .vtp/.vti frames and their .pvd series, final
# grain state, deposit, profiles, snapshots) is byte-identical to the
# uninterrupted run's, for the custom DEM (dry collapse) and the LBM (dam
# break); summary.json covers the whole run. Bad resumes exit with 2.
set -u
source "$(dirname "$0")/cosim_common.bash"

# A dry collapse of a 10 mm column, 0.15 s: a few seconds of DEM, a checkpoint
# every 0.01 s, frames every 0.02 s.
dry=(--set run.end.seconds=0.15 --set grains.sample.column_height=0.010
  --set run.checkpoint_interval.seconds=0.01 --set outputs.field_interval.seconds=0.02)
# The coarse dam break to T = 3 with a checkpoint every T = 0.25.
wet=("${long_run[@]}" --set run.checkpoint_interval.T=0.25 --set outputs.field_interval.T=0.5)

# Waits until DIR holds N complete checkpoints (orchestrator.state written);
# false after 60 s.
wait_for_checkpoints() {
  local dir="$1" n="$2" tick
  for tick in $(seq 1 1200); do
    if [ "$(ls "$dir"/checkpoints/step_*/orchestrator.state 2>/dev/null | wc -l)" -ge "$n" ]; then
      return 0
    fi
    sleep 0.05
  done
  return 1
}

# The PID of PARENT's child whose command is NAME.
child_named() {
  local parent="$1" name="$2" pid
  for pid in $(pgrep -P "$parent"); do
    if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then echo "$pid"; fi
  done
}

# name, how (term|kill-grain|kill-orchestrator), transport, scene, overrides...
interrupt_and_resume() {
  local name="$1" how="$2" transport="$3" scene_file="$4"
  shift 4
  local whole="$work/${name}_whole" out="$work/${name}_$how"
  if [ ! -d "$whole" ]; then
    "$launcher" run "$scene_file" "$@" --transport "$transport" --quiet --out "$whole" \
      >/dev/null 2>"$whole.err" || {
      fail "$name: uninterrupted run: $(cat "$whole.err")"
      return
    }
  fi
  "$launcher" run "$scene_file" "$@" --transport "$transport" --quiet --out "$out" \
    >/dev/null 2>"$out.err" &
  local launcher_pid=$!
  started_pids+=("$launcher_pid")
  if ! wait_for_checkpoints "$out" 2; then
    fail "$name/$how: no checkpoint written: $(cat "$out.err")"
    return
  fi
  case "$how" in
    term) kill -TERM "$launcher_pid" ;;
    kill-grain) kill -KILL $(child_named "$launcher_pid" grain_service) ;;
    kill-orchestrator) kill -KILL $(child_named "$launcher_pid" orchestrator) ;;
  esac
  local code=0
  wait "$launcher_pid" || code=$?
  [ "$code" -ne 0 ] || fail "$name/$how: the interrupted run exited 0 (it ended before the stop)"
  if [ -f "$out/summary.json" ] && summary_status_is "$out/summary.json" completed 2>/dev/null; then
    fail "$name/$how: the interrupted run says completed"
  fi
  local steps_before
  steps_before=$(($(wc -l <"$out/probes.csv") - 1))
  if ! "$launcher" run "$scene_file" "$@" --transport "$transport" --quiet --resume "$out" \
    >"$out.resume.out" 2>"$out.resume.err"; then
    fail "$name/$how: resume failed: $(cat "$out.resume.err")"
    return
  fi
  grep -q "resuming .* from step" "$out.resume.err" || fail "$name/$how: no resume message"
  summary_status_is "$out/summary.json" completed || fail "$name/$how: summary status"
  python3 - "$whole/summary.json" "$out/summary.json" <<'PY' || fail "$name/$how: summary steps"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["steps"] == b["steps"] == b["steps_planned"], (a["steps"], b["steps"])
PY
  if diff -r --exclude=summary.json --exclude=checkpoints "$whole" "$out" >"$work/diff"; then
    local files
    files=$(cd "$out" && find . -path ./checkpoints -prune -o -type f ! -name summary.json -print |
      wc -l)
    pass "$name/$how/$transport: stopped after $steps_before rows, resumed: $files files identical"
  else
    fail "$name/$how/$transport: resumed run differs: $(head -c 400 "$work/diff")"
  fi
}

interrupt_and_resume dry_dem term ipc "$dry_scene" "${dry[@]}" --grain-engine dem
interrupt_and_resume dry_dem kill-grain tcp "$dry_scene" "${dry[@]}" --grain-engine dem
interrupt_and_resume dam_break kill-orchestrator ipc "$scene" "${wet[@]}"

# Bad resumes: exit 2, a clear message, the folder untouched.
plain="$work/plain"
"$launcher" run "$dry_scene" "${short_dry[@]}" --in-process --quiet --out "$plain" >/dev/null 2>&1 ||
  fail "plain run failed"
before=$(md5sum "$plain/probes.csv")
code=0
"$launcher" run "$dry_scene" "${short_dry[@]}" --quiet --resume "$plain" >/dev/null \
  2>"$work/none.err" || code=$?
[ "$code" -eq 2 ] || fail "resume without a checkpoint: exit $code, expected 2"
grep -q "no complete checkpoint" "$work/none.err" ||
  fail "resume without a checkpoint: message: $(cat "$work/none.err")"
[ "$(md5sum "$plain/probes.csv")" = "$before" ] || fail "resume without a checkpoint touched probes.csv"
code=0
"$launcher" run "$dry_scene" "${dry[@]}" --set grains.material.density=2600 --quiet \
  --resume "$work/dry_dem_term" >/dev/null 2>"$work/other.err" || code=$?
[ "$code" -eq 2 ] || fail "resume of another scene: exit $code, expected 2"
grep -q "saved by a run of another scene" "$work/other.err" ||
  fail "resume of another scene: message: $(cat "$work/other.err")"
code=0
"$launcher" run "$dry_scene" "${short_dry[@]}" --quiet --resume "$work/nowhere" >/dev/null \
  2>"$work/nowhere.err" || code=$?
[ "$code" -eq 2 ] || fail "resume of a missing folder: exit $code, expected 2"
[ "$failures" -eq 0 ] && pass "bad resumes: exit 2 with the reason"
finish_test
