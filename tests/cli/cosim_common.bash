# Shared by the tests/cli/cosim_*.sh tests: the programs, a short dam break,
# and checks on run folders. Sourced, not run (ctest runs only *.sh).
root="$1"
build="$2"
export COSIM_APP="$build/orchestrator/orchestrator"
orchestrator="$COSIM_APP"
fluid_service="$build/fluid_service/fluid_service"
grain_service="$build/grain_service/grain_service"
launcher="$root/scripts/cosim"
scene="$root/scenes/dam_break.pbtxt"
dry_scene="$root/scenes/dry_collapse.pbtxt"
work="$(mktemp -d)"
failures=0

# A coarse dam break whose profiles and snapshots fall inside T = 0.3 (about
# 200 steps, well under a second).
short_run=(--set run.end.T=0.3 --set fluid.resolution.cells_per_reference=20
  --set "outputs.profiles[1].T=0.1" --set "outputs.profiles[2].T=0.2"
  --set "outputs.snapshots[1].T=0.1" --set "outputs.snapshots[2].T=0.2"
  --set "outputs.snapshots[3].T=0.3")
# The dam break to T = 3 at 40 cells per h0 (about 4200 steps, 1 to 2 s of
# CPU after the start-up): long enough to interrupt. At 20 cells per h0 the
# whole run computed in 0.4 s, which the launcher tests' signal, sent after
# the first probe rows, missed on a loaded machine.
long_run=(--set fluid.resolution.cells_per_reference=40)

# A dry collapse of a small column (a few dozen discs, built in a fraction of
# a second), 0.02 s of it; and the full column to its 0.45 s end, for about
# a minute of DEM: long enough to interrupt.
short_dry=(--set run.end.seconds=0.02 --set grains.sample.column_height=0.005
  --set grains.sample.column_width=0.005 --set grains.gate_x=0.005)
long_dry=()

# Two discs settling in a tank with a free surface, with ParaView frames at
# t = 0, 0.01 and 0.02 s (a 96 x 240 lattice, a second or two): for the
# tests of the ParaView files and the ParaView state script.
paraview_run=(--set grains.grain_file=two_grains.csv --set domain.length=0.012
  --set "fluid.water[0].x1=0.012" --set "fluid.water[0].y1=0.027"
  --set fluid.resolution.cells_per_reference=8 --set coupling.hydraulic_radius_factor=0.75
  --set coupling.force=AVERAGE_TWO_STEPS --set run.end.seconds=0.02
  --set outputs.probe_interval.seconds=0.001 --set outputs.field_interval.seconds=0.01)

fail() {
  echo "FAIL $*"
  failures=$((failures + 1))
}

pass() { echo "ok   $*"; }

# Every process this test started is stopped, even when a check fails.
started_pids=()
cleanup_started() {
  local pid
  for pid in ${started_pids[@]+"${started_pids[@]}"}; do
    kill -KILL "$pid" 2>/dev/null || true
    kill -CONT "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup_started EXIT

# Waits until FILE has at least N lines; false after 20 s.
wait_for_lines() {
  local file="$1" lines="$2" tick
  for tick in $(seq 1 400); do
    if [ -f "$file" ] && [ "$(wc -l <"$file")" -ge "$lines" ]; then return 0; fi
    sleep 0.05
  done
  return 1
}

# probes.csv as the lockstep loop writes it: the units line (a unit for every
# column), a header, then rows with as many numeric fields, every line complete.
valid_probes_csv() {
  python3 - "$1" <<'PY'
import csv, math, sys
path = sys.argv[1]
text = open(path).read()
assert text.endswith("\n"), "last line incomplete"
lines = text.splitlines()
assert lines[0].startswith("# units: "), lines[0]
units = [c.split("=", 1) for c in lines[0][len("# units: "):].split(",")]
rows = list(csv.reader(lines[1:]))
assert rows[0][:3] == ["step", "t", "T"], rows[0]
assert [name for name, _ in units] == rows[0], (units, rows[0])
assert all(unit and unit != "unknown" for _, unit in units), units
assert len(rows) > 1, "no data rows"
for row in rows[1:]:
    assert len(row) == len(rows[0]), row
    assert all(math.isfinite(float(v)) for v in row), row
PY
}

# summary.json parses and has the given status.
summary_status_is() {
  python3 - "$1" "$2" <<'PY'
import json, sys
summary = json.load(open(sys.argv[1]))
assert summary["status"] == sys.argv[2], summary["status"]
PY
}

# True while any of the given PIDs runs.
any_alive() {
  local pid
  for pid in "$@"; do
    if kill -0 "$pid" 2>/dev/null; then return 0; fi
  done
  return 1
}

finish_test() {
  echo "$failures failed"
  [ "$failures" -eq 0 ]
}
