#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): current-only cases at dp 0.02 (density as rho - rho0), the paper's 32 s, with the
# mean level along the flume. CASES (default test05a,test06a,test06b), JOBS, CT (campaign timeout, s), TEND,
# EXTRA (more device-campaign arguments, split on spaces: --no-vtk --set physics.pressure_reference=on).
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/outJ}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$O/gpu.txt"; date -u
W=${WORK:-/tmp/wcf-j}
WCF_ENGINE=$R/${NEW:-build/engine}/wcf-engine WORK=$W OUT="$O" CAMPAIGN_TIMEOUT="${CT:-390}" scripts/device-campaign --cases "${CASES:-test05a,test06a,test06b}" \
   --dp 0.02 --t-end "${TEND:-32}" --backend cuda --jobs "${JOBS:-3}" ${EXTRA:-} > "$O/campaign.txt" 2>&1
echo "campaign rc $?"; tail -12 "$O/campaign.txt"; date -u
if [ "${LEVEL:-1}" = 1 ]; then
  for d in "$W"/test0*/; do
    [ -f "$d/.done" ] || continue
    PYTHONPATH=$R/gencase:$R/postproc timeout 120 python3 -m postproc gauges "$d" --eta 0.5 1 2 3 4 5 6 7 8 9 10 10.5 \
       --out "$d/level.csv" > /dev/null 2>&1 &
  done; wait
  source scripts/device-env.sh; device_pack "$W" "$O/campaign-level"
fi
date -u
