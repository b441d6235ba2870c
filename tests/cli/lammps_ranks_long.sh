#!/usr/bin/env bash
# The LAMMPS grain engine on 1 and 2 MPI ranks: the whole dry collapse (215
# discs, 0.45 s; setting and measures: lammps_ranks.bash).
#
# The ranks sum contact forces in another order, so the runs part at
# round-off (worst 1.9e-12 d at 0.01 s), the collapse amplifies it a
# thousandfold or more every 0.01 s (3.2e-9 d at 0.02 s, 1.6e-3 d at 0.03
# s) and from 0.06 s single grains no longer correspond (median 1.4 d at
# the end; the worst, a disc rolling away on the floor, 56 d). What must not
# differ is the deposit. Round-off-sized perturbations of one run show its
# spread: the DEM step changed by 2e-7 of itself on 1 rank moved the grains'
# area-weighted mean x by +4.4 % and +0.9 %, the deposit height by -6.3 %
# and -1.7 %, the run-out by +3.1 % and +1.3 %. 2 ranks against 1,
# measured: mean x -3.0 %, height +1.5 %, run-out +17 % (the front of the
# pile connected to the wall: 20 grains left out of it on 2 ranks, 33 on
# 1, and each one that stays in moves the front by up to a diameter; the
# custom DEM's run-out moves by 18 % when its step is halved). Within 8 %
# (mean x), 10 % (height) and 25 % (run-out). About a minute.
set -u
ranks_end=0.45
ranks_drift_limits="0.01:1e-9"
ranks_deposit_limits="centroid:0.08 height:0.10 runout:0.25"
source "$(dirname "$0")/lammps_ranks.bash"
