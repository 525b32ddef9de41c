#!/bin/bash
# focus-scale spot checks with the inlet buffer's w from continuity (dp 0.1, to 18 s)
cd /work/main
E=/work/main/build/engine/wcf-engine
run() { name=$1; xml=$2; shift 2; d=/tmp/s30/stab/$name; rm -rf $d
  sets=(); for s in "$@"; do sets+=(--set "$s"); done
  .venv/bin/gencase cases/paper/$xml $d "${sets[@]}" --set open_boundary.inlet_vertical_velocity=continuity > $d.gencase.log 2>&1 || { echo "$name gencase failed"; return; }
  /usr/bin/time -f "%e s" $E $d --threads 1 --progress 0 > $d.log 2>&1; echo "$name rc=$? $(tail -1 $d.log)"; }
common="particles.dp=0.1 geometry.length=22 run.t_end=18 run.dt_out=0.1"
run steep05 test03_focused_wave.xml $common waves.focus_amplitude=0.5 &
run opp039 test12_focused_power_opposing.xml $common current.surface_velocity=-0.39 &
wait
run lowc0_5 test03_focused_wave.xml $common constants.c0=19.18 &
run cfl07 test03_focused_wave.xml $common physics.cfl=0.7 &
wait
