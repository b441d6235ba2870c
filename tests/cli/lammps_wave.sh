#!/usr/bin/env bash
# Fast variant of lammps_wave_long.sh: spl09 to T = 0.5 (half the CPU).
# The wave is then still forming over a column in mid-collapse, where
# LAMMPS's collapse runs slower at first (its dashpot sees the half-step
# velocity; the dry mid-collapse test measures the front -8 % at 0.1 s), and
# the crest is under 2 cells high (0.0094 h0 = 0.39 mm, cells of 0.2 mm).
# Measured: 0.00802 h0 against 0.00942 h0 (-15 %); the DEM's own crest moved
# by 12 % when only the tank was shortened to 2.5 h0, so the run-to-run
# spread is of that size. Within 25 %: the measured gap plus that spread's
# margin; the 15 % of the issue is checked at T = 1 (the long test).
set -u
wave_end_T=0.5
wave_tolerance=0.25
source "$(dirname "$0")/lammps_wave.bash"
