#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle) with what is most wanted first, for a
# session whose device time is short: 1. test 3 at dp 0.02 for the 32 s at CFL $CFLS (cfl.sh: the
# issue-5 figure and its RMSE); 2. with CHECK=1, the quick GPU check of the prebuilt engine (parity at
# cell reach 4, the CUDA gtests); 3. with BENCH=1, test 3's step with mDBC at both half steps and
# once per step (cases_bench/test03, then a copy with mdbc_corrector = off), alternating.
# usage: [CFLS=0.5] [CT=200] [CHECK=1] [BENCH=1] bash scripts/device/priority.sh   (about 220 / 410 / 500 s)
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O=${OUT:-/tmp/out-priority}; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib PATH=/usr/local/cuda/bin:$PATH
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$O/gpu.txt"
CFLS=${CFLS:-0.5} CT=${CT:-200} OUT=$O/cfl bash scripts/device/cfl.sh > "$O/cfl.txt" 2>&1; tail -12 "$O/cfl.txt"
if [ "${CHECK:-1}" = 1 ]; then
  OUT=$O/check GPU_CHECK_PREBUILT=build/engine PARITY_CELL_REACH=4 timeout 190 scripts/gpu-check --quick --no-bench > "$O/check.txt" 2>&1
  echo "gpu-check rc $?"; grep -E 'PASS|FAIL|tests ran|PASSED|FAILED' "$O/check.txt" | tail -12
fi
if [ "${BENCH:-1}" = 1 ]; then
  rm -rf cases_bench/test03_once && cp -r cases_bench/test03 cases_bench/test03_once
  sed -i 's/^mdbc_corrector = on/mdbc_corrector = off/' cases_bench/test03_once/run.conf
  for c in test03 test03_once test03 test03_once; do
    echo "## $c" >> "$O/bench-mc.txt"
    timeout 30 build/engine/wcf-bench-gpu --case cases_bench/$c --steps 3000 --warmup 300 --profile 50 >> "$O/bench-mc.txt" 2>&1
    echo "$c: $(grep -E '^steps' "$O/bench-mc.txt" | tail -1)"
  done
fi
date -u
