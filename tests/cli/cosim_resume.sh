#!/usr/bin/env bash
# Checkpoint and restart through the launcher, with real service processes:
# a dry collapse (custom DEM) with run.checkpoint_interval is stopped after
# its first checkpoint (SIGTERM to the launcher over ipc; kill -9 of the
# orchestrator over tcp), then `scripts/cosim run SCENE --resume DIR`
# continues it. Every output (probes.csv, .vtp frames and their .pvd series,
# final grain state, deposit) is byte-identical to the uninterrupted run's;
# summary.json covers the whole run. The uninterrupted run is made
# in-process (byte-identical to a multi-process one, by
# cosim_bit_identical.sh) to keep the test short. Bad resumes exit with 2. (The LBM, the
# shallow-water model and the failure path are covered in-process by
# tests/orchestrator/test_checkpoint.cpp; in-process and multi-process runs
# are byte-identical by cosim_bit_identical.sh.)
set -u
source "$(dirname "$0")/cosim_common.bash"
# One OpenMP thread: the results do not depend on it, and a team spinning on a
# loaded machine makes the small lattice's whole-field scans many times slower.
export OMP_NUM_THREADS=1

# The small dry column of the other tests (27 discs) in frames of 10 DEM
# steps, to 0.2 s: about 8000 steps, two seconds or so over ipc (messaging
# dominates), a checkpoint every 0.01 s (about 400 steps), frames every 0.02 s.
dry=(--set run.end.seconds=0.2 --set grains.sample.column_height=0.005
  --set grains.sample.column_width=0.005 --set grains.gate_x=0.005 --set coupling.substeps=10
  --set run.checkpoint_interval.seconds=0.01 --set outputs.field_interval.seconds=0.02)
# Waits until DIR holds a complete checkpoint (orchestrator.state written);
# false after 60 s. Polls with shell builtins only, to react quickly.
wait_for_checkpoint() {
  local dir="$1" tick file
  for tick in $(seq 1 3000); do
    for file in "$dir"/checkpoints/step_*/orchestrator.state; do
      [ -e "$file" ] && return 0
    done
    sleep 0.02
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
# The uninterrupted run is made once per name.
interrupt_and_resume() {
  local name="$1" how="$2" transport="$3" scene_file="$4"
  shift 4
  local whole="$work/${name}_whole" out="$work/${name}_$how"
  if [ ! -d "$whole" ]; then
    "$launcher" run "$scene_file" "$@" --in-process --quiet --out "$whole" \
      >/dev/null 2>"$whole.err" || {
      fail "$name: uninterrupted run: $(cat "$whole.err")"
      return
    }
  fi
  "$launcher" run "$scene_file" "$@" --transport "$transport" --quiet --out "$out" \
    >/dev/null 2>"$out.err" &
  local launcher_pid=$!
  started_pids+=("$launcher_pid")
  if ! wait_for_checkpoint "$out"; then
    fail "$name/$how: no checkpoint written: $(cat "$out.err")"
    return
  fi
  local victim="$launcher_pid" signal=TERM
  case "$how" in
    kill-grain) victim=$(child_named "$launcher_pid" grain_service) signal=KILL ;;
    kill-orchestrator) victim=$(child_named "$launcher_pid" orchestrator) signal=KILL ;;
  esac
  if [ -z "$victim" ]; then
    fail "$name/$how: the run ended before it could be stopped"
    return
  fi
  kill -"$signal" "$victim"
  local code=0
  wait "$launcher_pid" || code=$?
  [ "$code" -ne 0 ] || fail "$name/$how: the interrupted run exited 0 (it ended before the stop)"
  if [ -f "$out/summary.json" ] && summary_status_is "$out/summary.json" completed 2>/dev/null; then
    fail "$name/$how: the interrupted run says completed"
  fi
  local steps_before
  steps_before=$(($(wc -l <"$out/probes.csv") - 2))
  if ! "$launcher" run "$scene_file" "$@" --transport "$transport" --quiet --resume "$out" \
    >"$out.resume.out" 2>"$out.resume.err"; then
    fail "$name/$how: resume failed: $(cat "$out.resume.err")"
    return
  fi
  grep -q "resuming .* from step" "$out.resume.err" || fail "$name/$how: no resume message"
  python3 - "$whole/summary.json" "$out/summary.json" <<'PY' || fail "$name/$how: summary.json"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["status"] == "completed", b["status"]
assert a["steps"] == b["steps"] == b["steps_planned"], (a["steps"], b["steps"])
assert a["grains"] == b["grains"], (a["grains"], b["grains"])  # run-out, settling time...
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
interrupt_and_resume dry_dem kill-orchestrator tcp "$dry_scene" "${dry[@]}" --grain-engine dem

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
[ "$failures" -eq 0 ] && pass "bad resumes: exit 2 with the reason"
finish_test
