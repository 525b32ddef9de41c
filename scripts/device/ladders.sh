#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): stability ladders at the device scale on the GPU.
# AXES (default steepness,opposing), JOBS (default 4), MATCH (optional: plain label text, not a regex;
# several: A|B), KT (the ladder's time limit, s, default 540), WORK (the stability tool's --out, default
# /tmp/stab; give two ladders of one call their own),
# SET (optional, a gencase FIELD=VALUE added to every point: scripts/stability --set, e.g.
# open_boundary.inlet_vertical_velocity=continuity),
# KEEP=1 (keep stable points' case folders and report each: the eta gauges at x = 3, 4.5, 5.5, 6.5, 8 m,
# scripts/fast_particles.py, and the last snapshot, gzipped). Each point's run.log and log.csv, and the
# reports, land in OUT/cases/NAME/ (tar OUT in the call: the tool brings back 8 files).
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/outK}"; W="${WORK:-/tmp/stab}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib WCF_PYTHON=$(command -v python3) PYTHONPATH=$R/gencase:$R/postproc
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$O/gpu.txt"; date -u
m=(); [ -n "${MATCH:-}" ] && m=(--match "$MATCH")
k=(); [ "${KEEP:-0}" = 1 ] && k=(--keep)
[ -n "${SET:-}" ] && k+=(--set "$SET")
timeout "${KT:-540}" scripts/stability run --scale device --axes "${AXES:-steepness,opposing}" "${m[@]}" "${k[@]}" \
   --backend cuda --jobs "${JOBS:-4}" --engine "$R/${NEW:-build/engine}/wcf-engine" --out "$W" > "$O/stability.txt" 2>&1
rc=$?; echo "stability rc $rc"; tail -30 "$O/stability.txt"; cp "$W"/stability.* "$O"/ 2>/dev/null
for d in "$W"/cases/*/; do
  [ -d "$d" ] || continue
  n=$(basename "$d"); c="$O/cases/$n"; mkdir -p "$c"; cp "$d"/out/run.log "$d"/out/log.csv "$c/" 2>/dev/null
  if [ "${KEEP:-0}" = 1 ]; then
    timeout 120 python3 -m postproc gauges "$d" --eta 3 4.5 5.5 6.5 8 --out "$c/eta.csv" > /dev/null 2>&1
    timeout 120 python3 scripts/fast_particles.py "$d" > "$c/fast_particles.txt" 2>&1
    s=$(ls "$d"/out/snap_*.bin 2>/dev/null | sort | tail -1); [ -n "$s" ] && gzip -c "$s" > "$c/$(basename "$s").gz"
  fi
done
cat "$O/stability.md" 2>/dev/null | head -40; date -u
