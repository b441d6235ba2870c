#!/usr/bin/env bash
# Runs every shipped scene (short end times; spl09 to T = 0.5) through the
# services with two builds, the reference and the current one, and checks that
# they write the same physics (tests/regression/compare_run_folders.py): the
# arrays of every ParaView frame byte for byte (decoded, compressed or not),
# the rows of every CSV file (its comment lines aside), .pvd series
# and checkpoints byte for byte (the checkpoints' wall-clock fields aside),
# snapshot PNGs by name only (their drawing is not physics),
# and every value of summary.json but its timings and provenance. A
# refactoring that changes no physics must pass it.
#
# The reference build is made once from a commit (default: the one in
# tests/regression/reference_commit) in a git worktree under
# build-reference/, so the comparison always runs on this machine's compiler
# and CPU: the fluid kernel is built for the host (-march=native), so stored
# digests would not carry from one machine to another.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
usage() {
  cat <<EOF
usage: tests/regression/compare_with_reference.sh [options]

  --reference-commit C  commit whose build is the reference
                        (default: $(cat "$root/tests/regression/reference_commit" 2>/dev/null || echo '?'))
  --reference-build DIR an existing build of the reference (skips making one)
  --current-build DIR   the build to check (default: build/, built if stale)
  --only REGEX          only the cases whose name matches (e.g. 'spl09|dam')
  --list                print the cases and exit
  --keep DIR            keep the run folders in DIR (default: a temporary folder)

Exit 0 when every case writes the same physics, 1 when one differs, 2 on bad options.
EOF
}

reference_commit="$(cat "$root/tests/regression/reference_commit")"
reference_build=""
current_build=""
only=""
keep=""
list=0
while [ $# -gt 0 ]; do
  case "$1" in
    --reference-commit) reference_commit="${2:?--reference-commit needs a value}"; shift 2 ;;
    --reference-build) reference_build="${2:?--reference-build needs a value}"; shift 2 ;;
    --current-build) current_build="${2:?--current-build needs a value}"; shift 2 ;;
    --only) only="${2:?--only needs a value}"; shift 2 ;;
    --keep) keep="${2:?--keep needs a value}"; shift 2 ;;
    --list) list=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "compare_with_reference: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

# name | scene (relative to scenes/) | launcher arguments. Each case ends
# early, with an output of every kind inside its window.
cases=(
  "dam_break|dam_break.pbtxt|--set run.end.T=0.6 --set outputs.profiles[1].T=0.5 --set outputs.snapshots[1].T=0.5"
  "wet_dam_break|wet_dam_break.pbtxt|--set run.end.T=1"
  "wet_dam_break_shallow_water|wet_dam_break_shallow_water.pbtxt|--set run.end.T=2"
  "tank_at_rest|tank_at_rest.pbtxt|--set run.end.T=0.5"
  "standing_wave|standing_wave.pbtxt|--set run.end.seconds=0.2"
  "dry_collapse_dem|dry_collapse.pbtxt|--set run.end.seconds=0.05 --grain-engine dem"
  "dry_collapse_box2d|dry_collapse.pbtxt|--set run.end.seconds=0.05 --grain-engine box2d"
  "settling_grain|settling/settling_grain.pbtxt|--set run.end.seconds=0.1"
  "spl05|collapse/spl05.pbtxt|--set run.end.T=0.05 --set run.checkpoint_interval.T=0.04"
  "spl06|collapse/spl06.pbtxt|--set run.end.T=0.05"
  "spl07|collapse/spl07.pbtxt|--set run.end.T=0.05"
  "spl07_a1|collapse/spl07_a1.pbtxt|--set run.end.T=0.05"
  "spl07_a4|collapse/spl07_a4.pbtxt|--set run.end.T=0.05"
  "spl07_gsd_narrow|collapse/spl07_gsd_narrow.pbtxt|--set run.end.T=0.05"
  "spl07_gsd_wide|collapse/spl07_gsd_wide.pbtxt|--set run.end.T=0.05"
  "spl08|collapse/spl08.pbtxt|--set run.end.T=0.05 --grain-engine box2d"
  "spl09|collapse/spl09.pbtxt|--set run.end.T=0.5"
)

if [ "$list" -eq 1 ]; then
  for c in "${cases[@]}"; do echo "${c%%|*}"; done
  exit 0
fi

# Scenes the reference build cannot run: its engine came later (LAMMPS).
# Their engine's own tests hold them.
no_reference=("dry_collapse_100k.pbtxt")

# Every scene in scenes/ must have a case, so a new scene cannot slip past.
for scene_file in "$root"/scenes/*.pbtxt "$root"/scenes/*/*.pbtxt; do
  relative="${scene_file#"$root/scenes/"}"
  covered=0
  for skipped in "${no_reference[@]}"; do [ "$skipped" = "$relative" ] && covered=1; done
  for c in "${cases[@]}"; do
    rest="${c#*|}"
    [ "${rest%%|*}" = "$relative" ] && covered=1
  done
  if [ "$covered" -eq 0 ]; then
    echo "compare_with_reference: scenes/$relative has no case in this script" >&2
    exit 2
  fi
done

if [ -z "$reference_build" ]; then
  tree="$root/build-reference/$reference_commit"
  if [ ! -x "$tree/build/orchestrator/orchestrator" ]; then
    echo "compare_with_reference: building the reference $reference_commit in $tree" >&2
    if [ ! -d "$tree" ]; then
      git -C "$root" worktree add --detach "$tree" "$reference_commit" >/dev/null
    fi
    COSIM_BUILD_DIR="$tree/build" "$tree/scripts/build"
  fi
  reference_build="$tree/build"
fi
if [ -z "$current_build" ]; then
  "$root/scripts/build"
  current_build="$root/build"
fi
for b in "$reference_build" "$current_build"; do
  [ -x "$b/orchestrator/orchestrator" ] || {
    echo "compare_with_reference: no orchestrator in $b" >&2
    exit 2
  }
done
reference_build="$(cd "$reference_build" && pwd)"
current_build="$(cd "$current_build" && pwd)"

if [ -n "$keep" ]; then
  work="$keep"
  mkdir -p "$work"
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
fi

# Checkpoint files hold, besides the state, the wall-clock time of the run so
# far (the orchestrator's clocks, the LBM model's compute time) and a checksum
# that covers it: those are zeroed in a copy, the LBM distributions are
# compared as the values of the liquid cells (lbm_state), the rest must match
# byte for byte. So is the byte size of probes.csv, which its units line
# changed (its rows are compared with the file's).
python_wire="$work/python_wire"
mkdir -p "$python_wire"
protoc --python_out="$python_wire" -I "$root/proto" "$root/proto/cosim.proto" \
  "$root/proto/checkpoint.proto"
same_checkpoint() {
  PYTHONPATH="$python_wire" /usr/bin/python3 - "$1" "$2" <<'PY'
import struct, sys
import checkpoint_pb2
def canonical(path):
    data = open(path, "rb").read()
    if path.endswith("orchestrator.state"):
        m = checkpoint_pb2.OrchestratorState()
        m.ParseFromString(data)
        for field in ("fluid_clock", "grain_clock", "wall_s", "checksum", "probe_bytes"):
            if field in m.DESCRIPTOR.fields_by_name:
                m.ClearField(field)
        return m.SerializeToString(deterministic=True)
    m = checkpoint_pb2.ServiceState()
    m.ParseFromString(data)
    if "checksum" in m.DESCRIPTOR.fields_by_name:
        m.ClearField("checksum")  # covers the wall-clock fields, and is new since some references
    if m.role == "fluid" and m.engine == "lbm":
        blob = bytearray(m.engine_state)
        (n,) = struct.unpack_from("<Q", blob, 0)
        blob[8 + n:16 + n] = bytes(8)  # the model's compute seconds
        m.engine_state = lbm_state(bytes(blob[8:8 + n])) + bytes(blob[8 + n:])
    return m.SerializeToString(deterministic=True)
# The LBM engine's state with its distributions decoded: a state of two
# buffers ("LBM1") and one streamed in place ("LBM2") hold the same physics
# in different places. Kept: the current state's nine distributions of the
# fluid and interface cells (no other cell's are ever read) and every other
# field byte for byte.
def lbm_state(engine):
    import numpy as np
    magic, real, nx, ny = struct.unpack_from("<IIii", engine, 0)
    dtype = np.float64 if real == 8 else np.float32
    at = 16
    def vector(itemsize, dt):
        nonlocal at
        (count,) = struct.unpack_from("<Q", engine, at)
        v = np.frombuffer(engine, dtype=dt, count=count, offset=at + 8)
        at += 8 + count * itemsize
        return v
    buffers = [vector(real, dtype) for _ in range(2 if magic == 0x314D424C else 1)]
    rest = at
    vector(8, np.float64), vector(8, np.float64), vector(8, np.float64)  # fill[0], fill[1], mass
    node = vector(1, np.uint8)
    vector(1, np.uint8), vector(4, np.int32)  # conversion marks, tile counts
    (cur,) = struct.unpack_from("<i", engine, at)
    width = nx + 2
    plane = buffers[0].size // 9
    cells = np.nonzero(np.isin(node & 0x0F, (1, 2)))[0]
    cx, cy = (0, 1, 0, -1, 0, 1, -1, -1, 1), (0, 0, 1, 0, -1, 1, 1, -1, -1)
    opposite = (0, 3, 4, 1, 2, 7, 8, 5, 6)
    planes = []
    for q in range(9):
        if len(buffers) == 2:
            planes.append(buffers[cur][q * plane + cells])
        else:
            shift = cx[q] + cy[q] * width if q in (1, 2, 5, 6) else 0
            s = q if cur == 0 else opposite[q]
            planes.append(buffers[0][s * plane + cells + shift])
    return struct.pack("<Iii", real, nx, ny) + np.stack(planes).tobytes() + engine[rest:]
sys.exit(0 if canonical(sys.argv[1]) == canonical(sys.argv[2]) else 1)
PY
}

# Compares two run folders; prints what differs.
compare_folders() {
  local a="$1" b="$2" f
  if ! /usr/bin/python3 "$root/tests/regression/compare_run_folders.py" "$a" "$b"; then return 1; fi
  while IFS= read -r f; do
    if [ ! -f "$b/$f" ]; then
      echo "only in $a: $f"
      return 1
    fi
    if ! cmp -s "$a/$f" "$b/$f" && ! same_checkpoint "$a/$f" "$b/$f"; then
      echo "checkpoint $f differs beyond its wall-clock fields"
      return 1
    fi
  done < <(cd "$a" && find . -name '*.state' | sort)
  if [ "$(cd "$a" && find . -name '*.state' | sort)" != "$(cd "$b" && find . -name '*.state' | sort)" ]; then
    echo "the checkpoint files differ in number or name"
    return 1
  fi
}

run_case() {
  local build="$1" out="$2" scene="$3"
  shift 3
  # Each build with the launcher of its own tree (the folder above it), on
  # the same scene files.
  local launcher="$root/scripts/cosim"
  [ -x "$(dirname "$build")/scripts/cosim" ] && launcher="$(dirname "$build")/scripts/cosim"
  COSIM_APP="$build/orchestrator/orchestrator" COSIM_BUILD_DIR="$build" \
    "$launcher" run "$root/scenes/$scene" --quiet --out "$out" "$@" >"$out.log" 2>&1
}

failures=0
compared=0
for c in "${cases[@]}"; do
  name="${c%%|*}"
  rest="${c#*|}"
  scene="${rest%%|*}"
  read -r -a args <<<"${rest#*|}"
  if [ -n "$only" ] && ! [[ "$name" =~ $only ]]; then continue; fi
  compared=$((compared + 1))
  start=$SECONDS
  ok=1
  for side in reference current; do
    build="$reference_build"
    [ "$side" = current ] && build="$current_build"
    rm -rf "$work/${name}_$side"
    if ! run_case "$build" "$work/${name}_$side" "$scene" "${args[@]}"; then
      echo "FAIL $name: the $side run failed: $(tail -3 "$work/${name}_$side.log")"
      ok=0
    fi
  done
  if [ "$ok" -eq 1 ]; then
    a="$work/${name}_reference"
    b="$work/${name}_current"
    files=$(cd "$a" && find . -type f ! -name '*.png' | wc -l)
    pictures=$(cd "$a" && find . -type f -name '*.png' | wc -l)
    if ! compare_folders "$a" "$b" >"$work/$name.diff" 2>&1; then
      echo "FAIL $name: outputs differ: $(head -8 "$work/$name.diff" | tr '\n' ' ')"
      ok=0
    else
      echo "ok   $name: $files files with the same physics, $pictures snapshot PNGs by name ($((SECONDS - start)) s)"
    fi
  fi
  [ "$ok" -eq 1 ] || failures=$((failures + 1))
done

if [ "$compared" -eq 0 ]; then
  echo "compare_with_reference: no case matches '$only'" >&2
  exit 2
fi
echo "reference $reference_commit ($reference_build) against $current_build:" \
  "$((compared - failures)) of $compared cases with the same physics"
[ "$failures" -eq 0 ]
