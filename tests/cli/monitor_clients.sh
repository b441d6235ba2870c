#!/usr/bin/env bash
# The monitoring clients against a real orchestrator run: the terminal monitor,
# the recorder and the Python example start before the run (they wait for it),
# see it through and stop at its final frame; the recorder's PNG files decode
# at the expected size; the monitor says when no run publishes and when a
# running stream goes silent (the orchestrator stopped with SIGSTOP) and
# resumes.
set -u
root="$1"
build="$2"
orchestrator="$build/orchestrator/orchestrator"
monitor="$build/client/cosim_monitor"
recorder="$build/client/cosim_record"
watcher="$root/client/python/cosim_watch.py"
png_check="$root/tests/cli/monitor_png_check.py"
scene="$root/scenes/dam_break.pbtxt"
work="$(mktemp -d)"
endpoint="ipc://$work/monitor.sock"
failures=0
pids=()
cleanup() {
  local pid
  for pid in ${pids[@]+"${pids[@]}"}; do
    kill -CONT "$pid" 2>/dev/null || true
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL $*"
  failures=$((failures + 1))
}
pass() { echo "ok   $*"; }

# Waits for PID to exit (at most SECONDS); its exit code in $waited_code.
wait_exit() {
  local pid="$1" seconds="$2" tick
  for tick in $(seq 1 $((seconds * 20))); do
    if ! kill -0 "$pid" 2>/dev/null; then
      wait "$pid"
      waited_code=$?
      return 0
    fi
    sleep 0.05
  done
  waited_code=124
  return 1
}

# The dam break to T = 2.5 (about 5000 steps, one to a few seconds),
# monitored at 20 frames a second through the scene's monitoring block, with
# the endpoint from the command line.
run_args=(run "$scene" --in-process --quiet --set run.end.T=2.5
  --set monitoring.frame_rate_hz=20 --monitor "$endpoint")

"$monitor" "$endpoint" --give-up 60 >"$work/monitor.txt" 2>&1 &
monitor_pid=$!
"$recorder" "$endpoint" "$work/frames" --silence 30 >"$work/record.txt" 2>&1 &
record_pid=$!
/usr/bin/python3 "$watcher" "$endpoint" --timeout 60 --proto-dir "$build/client/python" \
  >"$work/watch.txt" 2>&1 &
watch_pid=$!
pids+=("$monitor_pid" "$record_pid" "$watch_pid")
sleep 0.5 # the subscriptions are in place before the first frame

if "$orchestrator" "${run_args[@]}" --out "$work/run" >"$work/run.txt" 2>&1; then
  pass "the monitored run completed"
else
  fail "the monitored run failed: $(cat "$work/run.txt")"
fi
grep -q "monitor: publishing on $endpoint" "$work/run.txt" ||
  fail "the orchestrator did not say where it publishes: $(cat "$work/run.txt")"

wait_exit "$monitor_pid" 20
if [ "$waited_code" -eq 0 ] && grep -q "^run completed at step" "$work/monitor.txt"; then
  pass "cosim_monitor reported the end of the run (exit 0)"
else
  fail "cosim_monitor exit $waited_code: $(tail -3 "$work/monitor.txt")"
fi
grep -Eq '^\[#+\.*\] +[0-9.]+%  step [0-9]+/[0-9]+  T [0-9.]+  [0-9]+ steps/s  ETA ' \
  "$work/monitor.txt" || fail "cosim_monitor printed no progress line: $(head -3 "$work/monitor.txt")"
grep -q "mass drift" "$work/monitor.txt" || fail "cosim_monitor shows no fluid diagnostics"

wait_exit "$record_pid" 20
frames=$(find "$work/frames" -name 'frame_*.png' 2>/dev/null | wc -l)
if [ "$waited_code" -eq 0 ] && [ "$frames" -ge 3 ]; then
  pass "cosim_record wrote $frames frames (exit 0)"
else
  fail "cosim_record exit $waited_code, $frames frames: $(cat "$work/record.txt")"
fi
# 960 px across a 0.399 m x 0.0855 m domain: 205.7, rounded to the even 206;
# framed by the axes, the time and the scale bar (io/png_axes.h): 1032 x 330,
# the same for every frame (this pins the layout of this code's frames).
for png in "$work/frames/frame_000001.png" "$(find "$work/frames" -name 'frame_*.png' | sort | tail -1)"; do
  if /usr/bin/python3 "$png_check" size "$png" 1032 330 >/dev/null &&
    /usr/bin/python3 "$png_check" colour "$png" 46 112 186 2000 >/dev/null &&
    /usr/bin/python3 "$png_check" colour "$png" 20 20 20 300 0,0,1032,60 >/dev/null; then
    pass "$(basename "$png") decodes at 1032x330, shows water, and its time above the picture"
  else
    fail "$(basename "$png"): $(/usr/bin/python3 "$png_check" size "$png" 1032 330 2>&1)"
  fi
done
[ "$(wc -l <"$work/frames/frames.csv")" -eq $((frames + 1)) ] ||
  fail "frames.csv does not list every frame"

wait_exit "$watch_pid" 20
if [ "$waited_code" -eq 0 ] && tail -1 "$work/watch.txt" | grep -q "END completed"; then
  pass "cosim_watch.py printed frames to the end of the run"
else
  fail "cosim_watch.py exit $waited_code: $(tail -3 "$work/watch.txt")"
fi
# One line per frame, each starting with its step, steps increasing.
if awk '$1 !~ /^[0-9]+$/ { exit 1 } NR > 1 && $1 < last { exit 1 } { last = $1 }' "$work/watch.txt" &&
  [ "$(wc -l <"$work/watch.txt")" -ge 3 ]; then
  pass "cosim_watch.py lines start with non-decreasing steps"
else
  fail "cosim_watch.py lines: $(head -3 "$work/watch.txt")"
fi

# Nobody publishing: the monitor says so, then gives up with code 4.
"$monitor" "ipc://$work/nobody.sock" --silence 1 --give-up 2 >"$work/nobody.txt" 2>&1
code=$?
if [ "$code" -eq 4 ] && grep -q "no run is publishing here yet" "$work/nobody.txt"; then
  pass "cosim_monitor says when no run publishes"
else
  fail "cosim_monitor without a run: exit $code: $(cat "$work/nobody.txt")"
fi

# A stream that goes silent mid-run (the orchestrator stopped), then resumes.
"$monitor" "$endpoint" --silence 1 --give-up 60 >"$work/silent.txt" 2>&1 &
silent_pid=$!
pids+=("$silent_pid")
sleep 0.3
"$orchestrator" "${run_args[@]}" --set run.end.T=3 --out "$work/run2" >"$work/run2.txt" 2>&1 &
run_pid=$!
pids+=("$run_pid")
for tick in $(seq 1 200); do
  grep -q "step" "$work/silent.txt" && break
  sleep 0.05
done
kill -STOP "$run_pid"
sleep 2
kill -CONT "$run_pid"
sleep 1
kill -TERM "$run_pid" 2>/dev/null
wait "$run_pid" 2>/dev/null
if grep -q "no frame for 1 s: the run has stopped, hung or lost its connection" "$work/silent.txt" &&
  grep -q "stream resumed" "$work/silent.txt"; then
  pass "cosim_monitor says when the stream goes silent and when it resumes"
else
  fail "cosim_monitor on a stopped run: $(tail -4 "$work/silent.txt")"
fi
kill "$silent_pid" 2>/dev/null

[ "$failures" -eq 0 ] && echo "all monitor client checks passed"
exit $((failures > 0 ? 1 : 0))
