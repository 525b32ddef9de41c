#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): test 5a's (or CASE's) mean current profile at
# dp 0.02, 22.5 s, several flumes sharing the GPU, with the pressure reference ended at different heights
# and a chosen alpha (docs/validation.md §4, bullet "The top row, measured"). VARIANTS: space-separated
# TOP:ALPHA[:BF] (default "gencase:0.01 still:0.01 surface:0.01"; BF, physics.visc_boundary_factor, the
# case's when left out), TOP one of
#   gencase   the end 2h under the trough (top = d - 2h; physics.pressure_reference=on)
#   still     "on", then run.conf's top moved to the still level (top = d)
#   surface   carried through the surface (top = d + h; gencase's "surface", a case without waves only)
# gencase, the engine (ET s at most, default 480) and postproc compare; prints Fig. 15's top, second and bed rows.
# usage: bash scripts/device/top-row.sh      (about 340 s on an H100 for three variants; four flumes, two
#                                             cases of two, about 390 s on an H200)
# DP, TEND, BACKEND: a quick check elsewhere, e.g. DP=0.1 TEND=2 BACKEND=cpu (compare wants 2 snapshots a
# quarter). WORK: the scratch folder, distinct for two cases in one call:
#   CASE=a WORK=/tmp/a OUT=$OUT/a bash ... & CASE=b WORK=/tmp/b OUT=$OUT/b bash ... & wait
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/out-top}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib PYTHONPATH=$R/gencase:$R/postproc
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$O/gpu.txt"; date -u
W=${WORK:-/tmp/wcf-top}; rm -rf "$W"; mkdir -p "$W"
VARIANTS="${VARIANTS:-gencase:0.01 still:0.01 surface:0.01}"
name() {  # TOP:ALPHA[:BF] -> mode, alpha, bf ("" for the case's), folder name n
  IFS=: read -r mode alpha bf <<< "$1"; n=${mode}_a$alpha; [ -n "$bf" ] && n=${n}_bf$bf; return 0
}
for v in $VARIANTS; do
  name "$v"; C=$W/$n
  ref=on; [ "$mode" = surface ] && ref=surface
  b=(); [ -n "$bf" ] && b=(--set physics.visc_boundary_factor=$bf)
  python3 -m gencase "cases/paper/${CASE:-test05a_linear_shear_following}.xml" "$C" --force --set particles.dp=${DP:-0.02} \
    --set run.t_end=${TEND:-22.5} --set run.dt_out=0.25 --set physics.pressure_reference=$ref \
    --set physics.visc_alpha=$alpha "${b[@]}" > "$O/gencase-$n.txt" 2>&1 || { echo "gencase $v failed"; continue; }
  if [ "$mode" = still ]; then
    d=$(awk -F' = ' '$1=="still_water_level"{print $2}' "$C/run.conf")
    sed -i "s/^pressure_reference_top = .*/pressure_reference_top = $d/" "$C/run.conf"
  fi
  echo "$v: pressure_reference_top $(awk -F' = ' '$1=="pressure_reference_top"{print $2}' "$C/run.conf"), blend $(awk -F' = ' '$1=="pressure_reference_blend"{print $2}' "$C/run.conf"), visc_alpha $alpha, visc_boundary_factor $(awk -F' = ' '$1=="visc_boundary_factor"{print $2}' "$C/run.conf")"
  ( timeout ${ET:-480} build/engine/wcf-engine "$C" --backend ${BACKEND:-cuda} --progress 0 > "$O/engine-$n.txt" 2>&1
    timeout 60 python3 -m postproc compare "$C" > "$O/compare-$n.txt" 2>&1
    mkdir -p "$O/$n" && cp -r "$C/compare" "$C/run.conf" "$C/case.json" "$C/out/run.log" "$O/$n/" ) &
done
wait
for v in $VARIANTS; do
  name "$v"
  echo "== $v: $(grep -h finished "$O/$n/run.log" 2>/dev/null | tail -1)"
  python3 - "$O/$n/compare/current_sections.csv" "$O/$n/case.json" <<'PY' || true
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
us = abs(float(json.load(open(sys.argv[2]))["current"]["surface_velocity"]))
zs = sorted({float(r["z"]) for r in rows})
for name, z in (("top", zs[-1]), ("second", zs[-2]), ("bed", zs[0])):
    e = [100 * (float(r["u_mean"]) - float(r["u_target"])) / us for r in rows if float(r["z"]) == z]
    print(f"  {name} row z = {z:.3f} m: " + " / ".join(f"{v:+.1f}" for v in e) + " % of U_s at the five sections")
mx = {}
for r in rows:
    x = float(r["x"]); mx[x] = max(mx.get(x, 0.0), abs(float(r["u_mean"]) - float(r["u_target"])) / us)
print("  max over heights: " + " / ".join(f"{100 * mx[x]:.1f}" for x in sorted(mx)) + " %")
PY
done
date -u
