#!/usr/bin/env bash
# Rewrites every golden file under tests/regression/golden/ from the code at
# HEAD: runs the tests labelled "regression" (ctest -L regression, the long
# ones too) with COSIM_REGENERATE_GOLDEN set to the commit, so that each writes
# its values, with that commit in its header, instead of comparing with them.
# Then runs them again as usual, against the files just written.
#
#   tests/regression/regenerate_golden.sh [BUILD_DIR]   (default: build)
#
# The commit is `git rev-parse HEAD`, with "-dirty" appended when the work
# tree has uncommitted changes outside the golden files (values from code no
# commit holds).
# Commit the rewritten files with the change that moved them, and say why the
# values moved.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
[[ -d $build ]] || { echo "no build folder $build (cmake -S . -B build first)" >&2; exit 2; }

commit=$(git -C "$root" rev-parse HEAD)
if [[ -n $(git -C "$root" status --porcelain --untracked-files=no -- . ':!tests/regression/golden') ]]; then
  commit="$commit-dirty"
fi

cmake --build "$build" -j"$(nproc)"
echo "regenerating golden values at commit $commit"
COSIM_REGENERATE_GOLDEN=$commit ctest --test-dir "$build" -L regression --output-on-failure
ctest --test-dir "$build" -L regression --output-on-failure
git -C "$root" status --short -- tests/regression/golden
