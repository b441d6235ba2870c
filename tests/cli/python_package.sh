#!/usr/bin/env bash
# The Python package client/python (cosim): open_run on two fresh runs (a
# short dam break with field frames, a short dry collapse with grain frames),
# checked for columns, units and shapes (python_package_check.py), once from
# the source tree (PYTHONPATH) and once installed offline into a virtual
# environment with pip, as client/python/README.md says; the installed
# package carries the monitor's wire module.
set -u
source "$(dirname "$0")/cosim_common.bash"
python=/usr/bin/python3
check="$root/tests/cli/python_package_check.py"

wet="$work/wet"
dry="$work/dry"
"$orchestrator" run "$scene" "${short_run[@]}" --in-process --quiet --out "$wet" \
  >/dev/null 2>"$work/wet.err" || fail "the dam break did not run: $(tail -3 "$work/wet.err")"
"$orchestrator" run "$dry_scene" "${short_dry[@]}" --in-process --quiet --out "$dry" \
  >/dev/null 2>"$work/dry.err" || fail "the dry collapse did not run: $(tail -3 "$work/dry.err")"

if (cd "$work" && PYTHONPATH="$root/client/python" "$python" "$check" "$wet" "$dry") \
  >"$work/source.txt" 2>&1; then
  pass "from the source tree: $(tail -2 "$work/source.txt" | head -1)"
else
  fail "from the source tree: $(grep -E 'FAIL|Error|error' "$work/source.txt" | head -5)"
fi

# Installed: from a copy, so that pip's in-tree build leaves the repository
# alone; the copy keeps proto/ beside client/ for the wire module.
mkdir -p "$work/src/client"
cp -r "$root/client/python" "$work/src/client/"
rm -rf "$work/src/client/python/build" "$work/src/client/python/"*.egg-info
cp -r "$root/proto" "$work/src/"
# Debian's pip from the system's site-packages (no copy of pip into the venv:
# that alone takes longer than the rest of this test).
export PIP_DISABLE_PIP_VERSION_CHECK=1
if "$python" -m venv --without-pip --system-site-packages "$work/venv" >"$work/venv.txt" 2>&1 &&
  "$work/venv/bin/python" -m pip install --no-index --no-build-isolation \
    "$work/src/client/python" >>"$work/venv.txt" 2>&1; then
  pass "pip install --no-index --no-build-isolation ./client/python into a venv"
  if (cd "$work" && "$work/venv/bin/python" "$check" "$wet" "$dry") >"$work/venv_check.txt" 2>&1 &&
    grep -q "cosim from $work/venv/" "$work/venv_check.txt"; then
    pass "installed: $(tail -2 "$work/venv_check.txt" | head -1)"
  else
    fail "installed: $(grep -E 'FAIL|Error|error|cosim from' "$work/venv_check.txt" | head -5)"
  fi
  if (cd "$work" && "$work/venv/bin/python" -c \
    'import cosim.monitor as m; assert m._wire_module().__name__ == "cosim._wire.cosim_pb2"') \
    >"$work/wire.txt" 2>&1; then
    pass "the installed package carries the monitor's wire module"
  else
    fail "installed wire module: $(tail -2 "$work/wire.txt")"
  fi
else
  fail "pip install into a venv: $(tail -5 "$work/venv.txt")"
fi
finish_test
