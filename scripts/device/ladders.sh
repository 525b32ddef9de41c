#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): stability ladders at the device scale on the GPU. AXES (default steepness,opposing),
# JOBS (default 4), MATCH (optional).
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/outK}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib WCF_PYTHON=$(command -v python3) PYTHONPATH=$R/gencase:$R/postproc
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$O/gpu.txt"; date -u
m=(); [ -n "${MATCH:-}" ] && m=(--match "$MATCH")
timeout "${KT:-540}" scripts/stability run --scale device --axes "${AXES:-steepness,opposing}" "${m[@]}" \
   --backend cuda --jobs "${JOBS:-4}" --engine "$R/${NEW:-build/engine}/wcf-engine" --out /tmp/stab > "$O/stability.txt" 2>&1
rc=$?; pkill -f wcf-engine; echo "stability rc $rc"; tail -30 "$O/stability.txt"; cp /tmp/stab/stability.* "$O"/ 2>/dev/null
for d in /tmp/stab/cases/*/; do n=$(basename "$d"); mkdir -p "$O/failed/$n"; cp "$d"/out/run.log "$d"/out/log.csv "$O/failed/$n/" 2>/dev/null; done
cat "$O/stability.md" 2>/dev/null | head -40; date -u
