#!/usr/bin/env bash
# A fluid service started on another scene (a different --set) is refused at
# the handshake: exit 2, a message naming the scene digest mismatch, no run
# folder. The protocol
# version mismatch is tested on the wire in tests/cosim/test_service_process.
set -u
source "$(dirname "$0")/cosim_common.bash"

endpoint="ipc://$work/fluid"
mkdir "$work/service_cwd"
(cd "$work/service_cwd" && exec "$fluid_service" --scene "$scene" "${short_run[@]}" \
  --set fluid.resolution.mach=0.09 --endpoint "$endpoint" --run-folder . \
  2>"$work/service.err") &
service=$!
started_pids+=("$service")
code=0
"$orchestrator" run "$scene" "${short_run[@]}" --fluid-endpoint "$endpoint" --quiet \
  --out "$work/out" >/dev/null 2>"$work/run.err" || code=$?
[ "$code" -eq 2 ] || fail "digest: exit code $code, expected 2"
grep -q "the fluid service refused the handshake: fluid service: scene digest mismatch" \
  "$work/run.err" || fail "digest: message: $(cat "$work/run.err")"
[ -e "$work/out" ] && fail "digest: the run folder was created"
# The refusing service stays up (the launcher stops what it started) and
# stops cleanly on SIGTERM, having written nothing.
if any_alive "$service"; then
  kill -TERM "$service"
  service_code=0
  wait "$service" || service_code=$?
  [ "$service_code" -eq 0 ] || fail "digest: the service exited with $service_code on SIGTERM"
else
  fail "digest: the service died after refusing the handshake"
fi
[ -z "$(ls -A "$work/service_cwd")" ] || fail "digest: the service wrote $(ls "$work/service_cwd")"
pass "digest: $(grep -o 'scene digest mismatch.*' "$work/run.err" | head -c 120)"

# No service at all on the endpoint: the orchestrator gives up after the
# startup timeout (10 s is too long for a test; the GoogleTest covers it with
# a short one). A service that refuses its command line exits 2 at once.
code=0
"$fluid_service" --scene "$scene" --endpoint "http://x" 2>"$work/bad.err" || code=$?
[ "$code" -eq 2 ] && grep -q "use ipc://PATH or tcp://HOST:PORT" "$work/bad.err" ||
  fail "bad endpoint: code $code, $(cat "$work/bad.err")"
code=0
"$fluid_service" --scene "$root/tests/bad_scenes/unknown_field.pbtxt" --endpoint "$endpoint" \
  --run-folder "$work/bad_run" 2>"$work/bad.err" || code=$?
[ "$code" -eq 2 ] && grep -q "$(head -n 1 "$root/tests/bad_scenes/unknown_field.expect")" \
  "$work/bad.err" || fail "bad scene: code $code, $(cat "$work/bad.err")"
pass "bad endpoint and bad scene refused with exit 2"
finish_test
