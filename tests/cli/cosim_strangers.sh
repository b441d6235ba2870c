#!/usr/bin/env bash
# Strangers at a live run's service sockets. Over tcp the launcher keys each
# service with CURVE (a key pair per run, in the environment, never on a
# command line): 12 bytes of raw junk on the requests and heartbeat ports and
# a ZeroMQ client without keys get nothing, and the run ends with exit 0 and
# the outputs of an undisturbed run. Over ipc the sockets live in a folder
# only the owner can enter.
set -u
source "$(dirname "$0")/cosim_common.bash"

# The endpoint a running service of this launcher listens on.
service_endpoint() {
  local launcher_pid="$1" tick pid args
  for tick in $(seq 1 200); do
    for pid in $(pgrep -P "$launcher_pid"); do
      args="$({ tr '\0' ' ' <"/proc/$pid/cmdline"; } 2>/dev/null)" || continue
      if [[ "$args" == *fluid_service* && "$args" =~ --endpoint\ ([^ ]+) ]]; then
        echo "${BASH_REMATCH[1]}"
        return 0
      fi
    done
    sleep 0.05
  done
  return 1
}

undisturbed="$work/undisturbed"
if ! "$launcher" run "$scene" "${long_run[@]}" --transport tcp --quiet --out "$undisturbed" \
  >/dev/null 2>"$work/undisturbed.err"; then
  fail "the undisturbed tcp run failed: $(cat "$work/undisturbed.err")"
fi

attacked="$work/attacked"
"$launcher" run "$scene" "${long_run[@]}" --transport tcp --quiet --out "$attacked" \
  >/dev/null 2>"$work/attacked.err" &
run=$!
started_pids+=("$run")
if endpoint="$(service_endpoint "$run")"; then
  port="${endpoint##*:}"
  # No process shows a key on its command line.
  if ps -eo args= | grep -q "[C]OSIM_CURVE"; then fail "a CURVE key variable is on a command line"; fi
  wait_for_lines "$attacked/probes.csv" 4 || fail "the attacked run wrote no probes"
  if /usr/bin/python3 - "$port" >"$work/strangers.out" 2>&1 <<'PY'; then
import socket, sys, zmq
port = int(sys.argv[1])
junk = []
for p in (port, port + 1):
    s = socket.create_connection(("127.0.0.1", p))
    s.sendall(b"\x01\x02junk-bytes")  # 12 bytes that are not ZMTP
    junk.append(s)
context = zmq.Context()
stranger = context.socket(zmq.REQ)
stranger.linger = 0
stranger.connect(f"tcp://127.0.0.1:{port}")
# An 8-byte frame header and an empty Request: answered before CURVE.
stranger.send(b"\x00" * 8)
if stranger.poll(1500):
    print("a client without keys was answered:", stranger.recv())
    sys.exit(1)
print("no answer to a client without keys")
PY
    pass "strangers: $(cat "$work/strangers.out")"
  else
    fail "strangers: $(cat "$work/strangers.out")"
  fi
else
  fail "the attacked run's fluid service was not found"
fi
code=0
wait "$run" || code=$?
[ "$code" -eq 0 ] || fail "the attacked run ended with exit $code: $(tail -n 3 "$work/attacked.err")"
if diff -r --exclude=summary.json "$undisturbed" "$attacked" >"$work/diff"; then
  pass "attacked tcp run: exit 0, $(find "$attacked" -type f | wc -l) files as undisturbed"
else
  fail "the attacked run differs: $(head -c 400 "$work/diff")"
fi

# ipc: the socket folder is the owner's only.
"$launcher" run "$scene" "${long_run[@]}" --transport ipc --quiet --out "$work/ipc" \
  >/dev/null 2>"$work/ipc.err" &
run=$!
started_pids+=("$run")
if endpoint="$(service_endpoint "$run")"; then
  folder="$(dirname "${endpoint#ipc://}")"
  mode="$(stat -c %a "$folder")"
  [ "$mode" = 700 ] && pass "ipc socket folder mode $mode" || fail "ipc socket folder mode $mode"
else
  fail "the ipc run's fluid service was not found"
fi
code=0
wait "$run" || code=$?
[ "$code" -eq 0 ] || fail "the ipc run ended with exit $code: $(tail -n 3 "$work/ipc.err")"
finish_test
