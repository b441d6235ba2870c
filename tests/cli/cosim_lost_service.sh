#!/usr/bin/env bash
# A fluid service lost mid-run, killed (kill -9) or hung (SIGSTOP): the
# orchestrator exits with 3 within 2.5 s of the loss (detection within 2 s:
# a heartbeat timeout of 1.5 s; then the orchestrator's shutdown), names the service and its endpoint, and
# leaves a valid probes.csv and a summary.json with status "failed". Through
# the launcher, no process is left behind.
set -u
source "$(dirname "$0")/cosim_common.bash"

# signal, transport: the service and the orchestrator started directly.
lose_service() {
  local signal="$1" transport="$2" endpoint out="$work/lost_$1_$2"
  if [ "$transport" = ipc ]; then
    endpoint="ipc://$work/fluid-$signal"
  else
    endpoint="tcp://127.0.0.1:$((30000 + RANDOM % 20000))"
  fi
  "$fluid_service" --scene "$scene" "${long_run[@]}" --endpoint "$endpoint" --run-folder "$out" &
  local service=$!
  started_pids+=("$service")
  "$orchestrator" run "$scene" "${long_run[@]}" --fluid-endpoint "$endpoint" --quiet \
    --out "$out" >/dev/null 2>"$out.err" &
  local run=$!
  started_pids+=("$run")
  if ! wait_for_lines "$out/probes.csv" 6; then
    fail "$signal/$transport: the run did not start: $(cat "$out.err")"
    return
  fi
  local t0 t1 code=0
  t0=$(date +%s.%N)
  kill -"$signal" "$service"
  wait "$run" || code=$?
  t1=$(date +%s.%N)
  local seconds
  seconds=$(echo "$t1 - $t0" | bc)
  kill -KILL "$service" 2>/dev/null
  wait "$service" 2>/dev/null
  [ "$code" -eq 3 ] || fail "$signal/$transport: exit code $code, expected 3"
  grep -qF "the fluid service ($endpoint) stopped answering: no heartbeat for 1.5 s" "$out.err" ||
    fail "$signal/$transport: message does not name the service: $(cat "$out.err")"
  if [ "$(echo "$seconds < 2.5" | bc)" -ne 1 ]; then
    fail "$signal/$transport: detected after $seconds s (limit 2.5 s)"
  fi
  valid_probes_csv "$out/probes.csv" || fail "$signal/$transport: probes.csv invalid"
  summary_status_is "$out/summary.json" failed || fail "$signal/$transport: summary.json"
  any_alive "$service" "$run" && fail "$signal/$transport: a process is left"
  pass "$signal/$transport: exit 3 after $seconds s, $(($(wc -l <"$out/probes.csv") - 2)) rows kept"
}

lose_service KILL ipc
lose_service KILL tcp
lose_service STOP ipc

# Through the launcher: kill -9 its service (fluid, then grain); the launcher
# exits with 3 and nothing it started survives.
for case in fluid/ipc fluid/tcp grain/ipc; do
  role="${case%/*}"
  transport="${case#*/}"
  if [ "$role" = fluid ]; then
    run_scene="$scene"
    run_args=("${long_run[@]}")
  else
    run_scene="$dry_scene"
    run_args=(${long_dry[@]+"${long_dry[@]}"})
  fi
  out="$work/launcher_${role}_$transport"
  "$launcher" run "$run_scene" ${run_args[@]+"${run_args[@]}"} --transport "$transport" \
    --quiet --out "$out" >/dev/null 2>"$out.err" &
  launcher_pid=$!
  started_pids+=("$launcher_pid")
  if ! wait_for_lines "$out/probes.csv" 6; then
    fail "launcher/$case: the run did not start: $(cat "$out.err")"
    continue
  fi
  children=$(pgrep -P "$launcher_pid" | tr '\n' ' ')
  service=$(pgrep -P "$launcher_pid" -f "${role}_service")
  code=0
  kill -KILL "$service"
  wait "$launcher_pid" || code=$?
  [ "$code" -eq 3 ] || fail "launcher/$case: exit code $code, expected 3"
  grep -q "the $role service (.*) stopped answering" "$out.err" ||
    fail "launcher/$case: message: $(cat "$out.err")"
  # shellcheck disable=SC2086
  any_alive $children && fail "launcher/$case: processes left: $children"
  valid_probes_csv "$out/probes.csv" || fail "launcher/$case: probes.csv invalid"
  summary_status_is "$out/summary.json" failed || fail "launcher/$case: summary.json"
  pass "launcher/$case: exit 3, none of $children left"
done
finish_test
