#!/usr/bin/env bash
# The web monitor against a running simulation: cosim_web serves the page and
# an event stream that delivers successive frames; Debian's headless Chromium
# loads the page twice, a moment apart, and the canvas differs between the two
# screenshots (and shows water in both).
#
# Exit 77 (ctest SKIP) only when Chromium cannot run at all here: not
# installed (scripts/bootstrap installs it), or unable to render about:blank.
# MONITOR_KEEP=DIR keeps the two screenshots there, to look at.
set -u
root="$1"
build="$2"
orchestrator="$build/orchestrator/orchestrator"
web="$build/client/cosim_web"
png_check="$root/tests/cli/monitor_png_check.py"
chromium=/usr/bin/chromium
work="$(mktemp -d)"
endpoint="ipc://$work/monitor.sock"
failures=0
pids=()
cleanup() {
  local pid
  for pid in ${pids[@]+"${pids[@]}"}; do
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  if [ -n "${MONITOR_KEEP:-}" ]; then cp "$work"/*.png "$MONITOR_KEEP"/ 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL $*"
  failures=$((failures + 1))
}
pass() { echo "ok   $*"; }

# Flags for Debian's Chromium as root on a closed network (see
# /work/.library/env/machines/cpp.md): no sandbox, no GPU, no background
# connections, a fresh profile each time.
headless() {
  local profile
  profile="$(mktemp -d "$work/profile.XXXXXX")"
  timeout 90 "$chromium" --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --no-first-run --disable-quic --disable-sync \
    --user-data-dir="$profile" "$@"
}

if [ ! -x "$chromium" ]; then
  echo "SKIP: $chromium is not installed (scripts/bootstrap installs the chromium package)"
  exit 77
fi
if ! headless --dump-dom about:blank >"$work/blank.txt" 2>"$work/blank.err"; then
  echo "SKIP: chromium cannot start here: $(tail -2 "$work/blank.err")"
  exit 77
fi

"$web" "$endpoint" --port 0 >"$work/web.txt" 2>&1 &
pids+=($!)
port=""
for tick in $(seq 1 100); do
  port=$(sed -n 's|^cosim_web: serving http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/web.txt")
  [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { echo "FAIL cosim_web did not start: $(cat "$work/web.txt")"; exit 1; }
url="http://127.0.0.1:$port"

# The wet-bed dam break at 30 cells per h_l: stable to its end (T = 15) and
# long (tens of seconds), so that the bore is still moving when both
# screenshots are taken however fast the machine; stopped once they are.
"$orchestrator" run "$root/scenes/wet_dam_break.pbtxt" --in-process --quiet \
  --set fluid.resolution.cells_per_reference=30 --set monitoring.frame_rate_hz=10 \
  --monitor "$endpoint" --out "$work/run" >"$work/run.txt" 2>&1 &
run_pid=$!
pids+=("$run_pid")
for tick in $(seq 1 200); do
  curl -s --max-time 1 "$url/frame.json" | grep -q '"step"' && break
  sleep 0.05
done

# Server-sent events: at least two frames, with increasing sequence numbers.
curl -sN --max-time 1.5 "$url/events" >"$work/events.txt" 2>/dev/null
sequences=$(sed -n 's/^data: {"scene":"wet_dam_break","sequence":\([0-9]*\),.*/\1/p' "$work/events.txt")
if [ "$(echo "$sequences" | grep -c .)" -ge 2 ] &&
  [ "$(echo "$sequences" | sort -n | uniq | tr '\n' ' ')" = "$(echo "$sequences" | tr '\n' ' ')" ]; then
  pass "/events streamed $(echo "$sequences" | grep -c .) frames in increasing order"
else
  fail "/events: $(head -c 300 "$work/events.txt")"
fi

# Two screenshots a moment apart. They overlap in time (Chromium takes a few
# seconds to start), so both fall inside the run.
headless --window-size=1000,600 --screenshot="$work/first.png" "$url/" >/dev/null 2>"$work/first.err" &
first_pid=$!
sleep 1.5
headless --window-size=1000,600 --screenshot="$work/second.png" "$url/" >/dev/null 2>"$work/second.err"
wait "$first_pid"
running="the run was still going"
kill -0 "$run_pid" 2>/dev/null || running="the run had ended: $(tail -1 "$work/run.txt")"

# The view canvas sits at the top of the page: 8 px from the top, 12 px from
# the left, 960 x 60 px inside a 1 px border (the page's minimum height; the
# 4 m x 0.15 m domain would give 36 px).
canvas=12,8,974,70
for shot in first second; do
  if [ ! -s "$work/$shot.png" ]; then
    fail "no $shot screenshot: $(tail -3 "$work/$shot.err")"
  elif /usr/bin/python3 "$png_check" colour "$work/$shot.png" 46 112 186 2000 "$canvas" >/dev/null; then
    pass "the $shot screenshot shows water on the canvas"
  else
    fail "the $shot screenshot shows no water: $(/usr/bin/python3 "$png_check" colour \
      "$work/$shot.png" 46 112 186 2000 "$canvas")"
  fi
done
if [ -s "$work/first.png" ] && [ -s "$work/second.png" ]; then
  if result=$(/usr/bin/python3 "$png_check" differ "$work/first.png" "$work/second.png" "$canvas"); then
    pass "the canvas changed between the screenshots ($result; $running)"
  else
    fail "the canvas did not change between the screenshots ($result; $running)"
  fi
fi
[ "$failures" -eq 0 ] && echo "all web monitor checks passed"
exit $((failures > 0 ? 1 : 0))
