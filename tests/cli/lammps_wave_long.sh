#!/usr/bin/env bash
# The coupled run with the LAMMPS grain engine: spl09 to T = 1 through the
# services, the wave's amplitude against the custom DEM's (setting and
# measure: lammps_wave.bash). Measured: 0.01820 h0 against 0.01830 h0
# (-0.5 %), the crest 0.7 to 1.0 h0 from the wall. Within 15 %. About a
# minute per engine.
set -u
wave_end_T=1
wave_tolerance=0.15
source "$(dirname "$0")/lammps_wave.bash"
