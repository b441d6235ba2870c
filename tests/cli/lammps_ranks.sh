#!/usr/bin/env bash
# Fast variant of lammps_ranks_long.sh: the dry collapse's first 0.02 s on
# 1 and 2 ranks. Before the collapse has amplified the ranks' different
# force summation order, the two runs must agree to round-off: measured
# worst 1.9e-12 d at 0.01 s and 3.2e-9 d at 0.02 s (the growth is about a
# thousandfold per 0.01 s then). Within 1e-9 d and 1e-6 d: round-off
# agreement with a margin of about 500 and 300, and far below the contacts'
# overlaps (up to 1e-2 d).
set -u
ranks_end=0.02
ranks_drift_limits="0.01:1e-9 0.02:1e-6"
ranks_deposit_limits=""
source "$(dirname "$0")/lammps_ranks.bash"
