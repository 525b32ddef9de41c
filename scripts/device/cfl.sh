#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): test 3 at dp 0.02 for the paper's 32 s
# at each CFL of CFLS (default "0.5 0.3"), one after the other on the one GPU, so each engine wall
# time is the card's alone: the issue-5 figure (32 s of test 3) and the CFL axis of the trade at
# dp 0.02. Prints per CFL the engine wall (out/run.log), the steps and the RMSE of compare.
# usage: [CFLS="0.5 0.3"] [CT=250] [NEW=build/engine] bash scripts/device/cfl.sh     (CT: per run, s)
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/out-cfl}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$O/gpu.txt"; date -u
for cfl in ${CFLS:-0.5 0.3}; do
  W=/tmp/wcf-cfl-$cfl
  WCF_ENGINE=$R/${NEW:-build/engine}/wcf-engine WORK=$W OUT="$O/cfl-$cfl" CAMPAIGN_TIMEOUT="${CT:-250}" \
    scripts/device-campaign --cases test03 --dp 0.02 --t-end 32 --backend cuda --jobs 1 \
    --set physics.cfl="$cfl" > "$O/campaign-$cfl.txt" 2>&1
  echo "CFL $cfl: campaign rc $?"
  grep -h -E 'wall|steps' "$W"/test03*/out/run.log 2>/dev/null | tail -3
  cat "$W"/test03*/compare/rmse.csv 2>/dev/null
  date -u
done
