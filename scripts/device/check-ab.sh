#!/usr/bin/env bash
# One device call (run it from a bundle made by scripts/device-bundle, docs/performance.md):
#   1. the GPU check of $NEW (gpu-check --quick --no-bench on the prebuilt binaries);
#   2. test 3's step (wcf-bench-gpu on cases_bench/test03), $OLD (if present) and $NEW alternating,
#      $NEW also with --packed 1 and 2;
#   3. ncu: the force gather (sections speed of light, memory, occupancy, warp states, scheduler)
#      of $OLD and $NEW --packed 2, and every kernel's duration over a few steps of $NEW;
#   4. with CT > 0: test 3, the full 32 s at dp 0.02 and CFL 0.3, with $NEW (CT: campaign timeout, s).
# usage: [NEW=build/engine] [OLD=build/engine-old] [CT=0] [SKIP_CHECK=1] [NCU=0] bash scripts/device/check-ab.sh
# Logs in $OUT (default /tmp/out-check-ab).
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/out-check-ab}"; mkdir -p "$O"
NEW=${NEW:-build/engine}; OLD=${OLD:-build/engine-old}
export LD_LIBRARY_PATH=$R/lib PATH=/usr/local/cuda/bin:$PATH
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$O/gpu.txt"
date -u | tee -a "$O/gpu.txt"
if [ "${SKIP_CHECK:-0}" != 1 ]; then
  OUT="$O/check" GPU_CHECK_PREBUILT=$NEW PARITY_CELL_REACH=4 timeout 170 scripts/gpu-check --quick --no-bench > "$O/check.txt" 2>&1
  echo "gpu-check rc $?"; grep -E 'PASS|FAIL|tests ran|PASSED|FAILED' "$O/check.txt" | tail -8
fi
variants=("$NEW" "$NEW --packed 1" "$NEW --packed 2")
[ -x "$OLD/wcf-bench-gpu" ] && variants=("$OLD" "${variants[@]}")
for rep in 1 2; do for v in "${variants[@]}"; do
  set -- $v; b=$1; shift
  echo "## $v rep $rep" >> "$O/bench.txt"
  timeout 60 "$b/wcf-bench-gpu" --case cases_bench/test03 --steps 3000 --warmup 300 --profile 50 "$@" >> "$O/bench.txt" 2>&1
  echo "$v rep $rep: $(grep -E '^steps' "$O/bench.txt" | tail -1)"
done; done
if [ "${NCU:-1}" = 1 ] && command -v ncu >/dev/null; then
  ncu_variants=("$NEW --packed 2"); [ -x "$OLD/wcf-bench-gpu" ] && ncu_variants=("$OLD" "${ncu_variants[@]}")
  for v in "${ncu_variants[@]}"; do
    set -- $v; b=$1; shift; tag=$(echo "$v" | tr -c 'A-Za-z0-9\n' '_')
    timeout 100 ncu --clock-control none -k regex:interaction --launch-skip 20 --launch-count 1 \
      --section SpeedOfLight --section MemoryWorkloadAnalysis --section Occupancy \
      --section WarpStateStats --section LaunchStats --section SchedulerStats --section ComputeWorkloadAnalysis \
      "$b/wcf-bench-gpu" --case cases_bench/test03 --steps 40 --warmup 5 --profile 0 "$@" > "$O/ncu-$tag.txt" 2>&1
    echo "ncu $v rc $?"; grep -E 'Duration|Throughput|Achieved Occupancy|Registers Per|Stall|Hit Rate|Issued Warp|Eligible' "$O/ncu-$tag.txt" | head -30
  done
  timeout 100 ncu --clock-control none --metrics gpu__time_duration.sum --csv --launch-skip 400 --launch-count 60 \
    "$NEW/wcf-bench-gpu" --case cases_bench/test03 --packed 2 --steps 60 --warmup 5 --profile 0 > "$O/ncu-step.csv" 2>&1
  echo "ncu step rc $?"; grep -c gpu__time "$O/ncu-step.csv"
fi
date -u
if [ "${CT:-0}" -gt 0 ]; then
  WCF_ENGINE=$R/$NEW/wcf-engine WORK=/tmp/wcf-l OUT="$O" CAMPAIGN_TIMEOUT="$CT" scripts/device-campaign --cases test03 \
     --dp 0.02 --t-end 32 --backend cuda --jobs 1 --set physics.cfl=0.3 > "$O/campaign.txt" 2>&1
  echo "campaign rc $?"; tail -5 "$O/campaign.txt"
  tail -2 /tmp/wcf-l/test03*/out/run.log 2>/dev/null
fi
date -u
