#!/usr/bin/env bash
# scripts/paraview_state.py under Debian's ParaView (pvbatch, in a virtual X
# display: Debian builds ParaView for X, without offscreen EGL or OSMesa)
# opens a small run's folder and saves a screenshot that shows water (the
# area under the fill-0.5 contour, in the script's water colour) and the two
# grains (glyph discs, in its grain colour), each covering about the area
# the run's fields say. Exits 77 (skipped) only when no X server can start.
set -u
source "$(dirname "$0")/cosim_common.bash"

for tool in pvbatch xvfb-run; do
  command -v "$tool" >/dev/null || { fail "$tool is missing (scripts/bootstrap installs it)"; exit 1; }
done
out="$work/run"
if ! "$launcher" run "$root/scenes/settling/settling_grain.pbtxt" "${paraview_run[@]}" \
  --in-process --quiet --out "$out" >"$work/run.out" 2>"$work/run.err"; then
  fail "the run failed: $(tail -3 "$work/run.err")"
  exit 1
fi
shot="$work/state.png"
# On a loaded machine a fresh virtual display sometimes refuses pvbatch's
# first connection ("bad X server connection"): up to three displays are
# tried, each on a number of its own (other tests may hold xvfb-run's :99).
started=0
for attempt in 1 2 3; do
  if xvfb-run -n $((200 + (RANDOM % 700))) -s "-screen 0 1280x1024x24" pvbatch \
    "$root/scripts/paraview_state.py" "$out" --screenshot "$shot" --size 400x800 \
    >"$work/pv.out" 2>"$work/pv.err"; then
    started=1
    break
  fi
  grep -q "xvfb-run: error\|cannot open display\|bad X server connection" "$work/pv.err" || break
done
if [ "$started" -eq 0 ]; then
  if grep -q "xvfb-run: error\|cannot open display\|bad X server connection" "$work/pv.err"; then
    echo "SKIP: no X server for pvbatch after 3 tries: $(grep -v '^ *[0-9]* *0x' "$work/pv.err" | head -3)"
    exit 77
  fi
  fail "pvbatch: $(grep -v '^ *[0-9]* *0x' "$work/pv.err" | tail -5)"
  exit 1
fi
[ -s "$shot" ] || { fail "no screenshot"; exit 1; }

/usr/bin/python3 - "$shot" "$out" <<'PY' && pass "screenshot shows water and grains" || fail "screenshot"
import json, sys
import matplotlib.image as mpimg
import numpy as np

image = mpimg.imread(sys.argv[1])[:, :, :3]  # floats in [0, 1]
def near(colour, tolerance=0.12):
    return np.all(np.abs(image - np.array(colour)) < tolerance, axis=2)
# The colours of scripts/paraview_state.py (lit flat from the camera).
water = near([0.20, 0.45, 0.85], 0.2)
grain = near([0.85, 0.55, 0.20], 0.2)
background = near([1.0, 1.0, 1.0], 0.02)
height, width = water.shape
print("water %.3f, grains %.4f, background %.3f of %dx%d pixels"
      % (water.mean(), grain.mean(), background.mean(), width, height))
# The tank is 12 mm x 30 mm, water to 27 mm, in a 400 x 800 picture with
# margins: water covers about a sixth of it. Two discs of 1 mm diameter
# cover 2 (pi/4) / (12 x 27) = 0.48 % of the water's area (less the part of
# the water they hide).
assert water.mean() > 0.08, water.mean()
ratio = grain.sum() / (water.sum() + grain.sum())
assert 0.0025 < ratio < 0.01, ratio
assert background.mean() > 0.02, background.mean()  # the air above the water
# Water lies below the air: the water's mean row is below the background's.
rows = np.arange(height)[:, None] * np.ones((1, width))
assert rows[water].mean() > rows[background].mean()
# The grains are inside the water, in the middle of the tank.
columns = np.ones((height, 1)) * np.arange(width)[None, :]
assert abs(columns[grain].mean() / width - 0.5) < 0.1, columns[grain].mean() / width
PY

echo "$failures failed"
[ "$failures" -eq 0 ]
