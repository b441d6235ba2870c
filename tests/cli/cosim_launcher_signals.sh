#!/usr/bin/env bash
# SIGTERM to the launcher, or SIGINT to its process group (Ctrl-C), mid-run: it stops the
# orchestrator (which writes summary.json, status "interrupted") and the service,
# exits with 130, and leaves no process behind: fluid over ipc and tcp, grain
# over ipc, and in-process. kill -9 of the orchestrator: the launcher exits 3
# and writes summary.json (status "failed", the signal named) itself. And
# kill -9 of the launcher leaves no process behind either.
set -u
source "$(dirname "$0")/cosim_common.bash"
# Job control: each launcher gets a process group of its own, as in an
# interactive shell, and does not inherit the SIGINT that background jobs of
# a script ignore.
set -m

for case in TERM/ipc/fluid TERM/tcp/fluid INT/ipc/fluid TERM/ipc/grain INT/in-process/fluid; do
  IFS=/ read -r signal transport role <<<"$case"
  out="$work/$signal-$transport-$role"
  if [ "$transport" = in-process ]; then
    "$launcher" run "$scene" "${long_run[@]}" --in-process --quiet --out "$out" \
      >/dev/null 2>"$out.err" &
  elif [ "$role" = fluid ]; then
    "$launcher" run "$scene" "${long_run[@]}" --transport "$transport" --quiet --out "$out" \
      >/dev/null 2>"$out.err" &
  else
    "$launcher" run "$dry_scene" ${long_dry[@]+"${long_dry[@]}"} --transport "$transport" \
      --quiet --out "$out" >/dev/null 2>"$out.err" &
  fi
  launcher_pid=$!
  started_pids+=("$launcher_pid")
  if ! wait_for_lines "$out/probes.csv" 6; then
    fail "$case: the run did not start: $(cat "$out.err")"
    continue
  fi
  children=$(pgrep -P "$launcher_pid" | tr '\n' ' ')
  expected_children=2
  [ "$transport" != in-process ] || expected_children=1
  [ "$(echo "$children" | wc -w)" -eq "$expected_children" ] ||
    fail "$case: expected $expected_children children, got '$children'"
  code=0
  t0=$(date +%s.%N)
  if [ "$signal" = INT ]; then
    # Ctrl-C: the terminal signals the whole foreground process group.
    kill -INT -- "-$launcher_pid"
  else
    kill -TERM "$launcher_pid"
  fi
  wait "$launcher_pid" || code=$?
  seconds=$(echo "$(date +%s.%N) - $t0" | bc)
  [ "$code" -eq 130 ] || fail "$case: exit code $code, expected 130"
  # shellcheck disable=SC2086
  any_alive $children && fail "$case: processes left: $children"
  if [ "$transport" = ipc ] && pgrep -f "cosim-$launcher_pid-" >/dev/null; then
    fail "$case: a process with the launcher's endpoint is left"
  fi
  ls "${TMPDIR:-/tmp}/cosim-$launcher_pid-"* >/dev/null 2>&1 && fail "$case: ipc files left"
  valid_probes_csv "$out/probes.csv" || fail "$case: probes.csv invalid"
  summary_status_is "$out/summary.json" interrupted || fail "$case: summary.json status"
  grep -q "interrupted by SIG$signal" "$out/summary.json" ||
    fail "$case: summary lacks the reason: $(grep -o "\"failure\": *\"[^\"]*\"" "$out/summary.json")"
  pass "$case: stopped in $seconds s, none of $children left"
done
# kill -9 of the orchestrator (remote and in-process): no summary.json from
# it, so the launcher writes one, exits 3 and stops the service.
for transport in ipc in-process; do
  out="$work/KILL-orchestrator-$transport"
  mode=(--transport ipc)
  [ "$transport" = ipc ] || mode=(--in-process)
  "$launcher" run "$scene" "${long_run[@]}" "${mode[@]}" --quiet --out "$out" >/dev/null \
    2>"$out.err" &
  launcher_pid=$!
  started_pids+=("$launcher_pid")
  if ! wait_for_lines "$out/probes.csv" 6; then
    fail "KILL orchestrator/$transport: the run did not start: $(cat "$out.err")"
    continue
  fi
  children=$(pgrep -P "$launcher_pid" | tr '\n' ' ')
  orchestrator_pid=$(pgrep -P "$launcher_pid" -x orchestrator)
  kill -KILL "$orchestrator_pid"
  code=0
  wait "$launcher_pid" || code=$?
  [ "$code" -eq 3 ] || fail "KILL orchestrator/$transport: exit code $code, expected 3"
  # shellcheck disable=SC2086
  any_alive $children && fail "KILL orchestrator/$transport: processes left: $children"
  valid_probes_csv "$out/probes.csv" || fail "KILL orchestrator/$transport: probes.csv invalid"
  if summary_status_is "$out/summary.json" failed &&
    grep -q "killed by SIGKILL" "$out/summary.json" && grep -q "killed by SIGKILL" "$out.err"; then
    pass "KILL orchestrator/$transport: exit 3, summary.json by the launcher, none left"
  else
    fail "KILL orchestrator/$transport: summary $(head -c 300 "$out/summary.json" 2>&1)"
  fi
  ls "$out"/.summary.* >/dev/null 2>&1 && fail "KILL orchestrator/$transport: temporary left"
done
# kill -9 of the launcher itself: no trap can run, but its children were
# started with --stop-with-parent, so the kernel sends them SIGTERM; they stop
# (the orchestrator writing summary.json) within a few seconds (6 s allowed:
# a loaded machine delays the last step).
out="$work/KILL-launcher"
"$launcher" run "$scene" "${long_run[@]}" --quiet --out "$out" >/dev/null 2>"$out.err" &
launcher_pid=$!
started_pids+=("$launcher_pid")
if wait_for_lines "$out/probes.csv" 6; then
  children=$(pgrep -P "$launcher_pid" | tr '\n' ' ')
  # shellcheck disable=SC2086
  started_pids+=($children)
  kill -KILL "$launcher_pid"
  wait "$launcher_pid" 2>/dev/null
  for tick in $(seq 1 120); do
    # shellcheck disable=SC2086
    any_alive $children || break
    sleep 0.05
  done
  # shellcheck disable=SC2086
  if any_alive $children; then
    fail "KILL launcher: processes left 6 s later: $children"
  else
    pass "KILL launcher: none of $children left after $(echo "$tick * 0.05" | bc) s"
  fi
  for tick in $(seq 1 80); do [ -f "$out/summary.json" ] && break; sleep 0.05; done
  # The kernel's SIGTERM (--stop-with-parent) interrupts the orchestrator.
  summary_status_is "$out/summary.json" interrupted || fail "KILL launcher: summary.json status"
else
  fail "KILL launcher: the run did not start: $(cat "$out.err")"
fi
finish_test
