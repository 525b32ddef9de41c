#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): issue 5's figure, test 3 at dp 0.02 for
# the 32 s at CFL 0.5 with mDBC once per step, and what its output costs, on one card in one call:
#  1. the campaign run (gencase, engine, postproc): the gauge series from in-run probes every
#     0.05 s, snapshots every 0.25 s (the profile instants 0, 14.25, 15.5, 16 s are multiples),
#     the engine's default checkpoint interval (60 s of wall): the wall time and the RMSE;
#  2. the same case with snapshots every 0.05 s and no probes (the campaign's layout before), run by
#     the engine alone with --checkpoint-every 0 (a checkpoint at each of the 641 output times, the
#     behaviour before 7227c11) and then with the default: the cost of the checkpoints;
#  3. (CHECK=1) the quick GPU check of the prebuilt engine (parity at cell reach 4, CUDA gtests).
# usage: [CT=200] [CHECK=1] [RUNS="0 60"] bash scripts/device/ckpt.sh        (about 110 + 2 x 65 + 190 s)
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/out-ckpt}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$O/gpu.txt"; date -u
W=/tmp/wcf-ckpt
WCF_ENGINE=$R/build/engine/wcf-engine WORK=$W OUT="$O/campaign" CAMPAIGN_TIMEOUT="${CT:-200}" \
  scripts/device-campaign --cases test03 --dp 0.02 --t-end 32 --backend cuda --jobs 1 \
  --set physics.cfl=0.5 --set physics.mdbc_corrector=false --set run.probe_dt=0.05 \
  --set run.dt_out=0.25 > "$O/campaign.txt" 2>&1
echo "campaign rc $?"; grep -h finished "$W"/test03*/out/run.log | tail -1
cat "$W"/test03*/compare/rmse.csv 2>/dev/null; grep -h series_source "$W"/test03*/compare/meta.json
C=/tmp/wcf-ckpt-snap
PYTHONPATH=$R/gencase python3 -m gencase cases/paper/test03_focused_wave.xml $C --force \
  --set physics.cfl=0.5 --set physics.mdbc_corrector=false > "$O/gencase-snap.txt" 2>&1
for every in ${RUNS:-0 60}; do
  timeout 150 build/engine/wcf-engine $C --backend cuda --progress 0 --checkpoint-every $every \
    > "$O/engine-every$every.txt" 2>&1
  echo "snapshots every 0.05 s, --checkpoint-every $every: rc $? $(grep finished $C/out/run.log | tail -1)"
  cp $C/out/run.log "$O/run-every$every.log"
done
if [ "${CHECK:-1}" = 1 ]; then
  OUT=$O/check GPU_CHECK_PREBUILT=build/engine PARITY_CELL_REACH=4 timeout 250 scripts/gpu-check --quick --no-bench > "$O/check.txt" 2>&1
  echo "gpu-check rc $?"; grep -E 'PASS|FAIL|tests ran|PASSED|FAILED' "$O/check.txt" | tail -12
fi
date -u
