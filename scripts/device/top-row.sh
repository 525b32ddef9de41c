#!/usr/bin/env bash
# One device call (from a bundle of scripts/device-bundle): is test 5a's top-row deficit at dp 0.02
# (-9 % of U_s at x = 5.5 m, the same with alpha 0.01 and 0.0025; docs/validation.md §4, "At dp 0.02 the
# top row does not follow alpha") the part of the column above the pressure reference's end? Test 5a at
# dp 0.02, 22.5 s, three flumes sharing the GPU: the reference as gencase sets it (top = d - 2h), ended
# at the still level (top = d) and carried through the surface (top = d + blend/2; safe without waves
# only: a current-only case's surface stays within a few mm). gencase, then run.conf's
# pressure_reference_top edited, then the engine and postproc compare; prints Fig. 15's top and bed rows.
# usage: bash scripts/device/top-row.sh                 (about 340 s on an H100)
set -u
cd "$(dirname "$0")/../.."
R=$PWD; O="${OUT:-/tmp/out-top}"; mkdir -p "$O"
export LD_LIBRARY_PATH=$R/lib PYTHONPATH=$R/gencase:$R/postproc
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$O/gpu.txt"; date -u
W=/tmp/wcf-top; rm -rf "$W"; mkdir -p "$W"
for v in gencase still surface; do
  C=$W/$v
  python3 -m gencase cases/paper/test05a_linear_shear_following.xml "$C" --force --set particles.dp=0.02 \
    --set run.t_end=22.5 --set run.dt_out=0.25 > "$O/gencase-$v.txt" 2>&1 || { echo "gencase $v failed"; continue; }
  top=$(awk -F' = ' '$1=="pressure_reference_top"{print $2}' "$C/run.conf")
  blend=$(awk -F' = ' '$1=="pressure_reference_blend"{print $2}' "$C/run.conf")
  case $v in
    still) new=1.5 ;;
    surface) new=$(python3 -c "print(1.5 + 0.5 * $blend)") ;;
    *) new=$top ;;
  esac
  sed -i "s/^pressure_reference_top = .*/pressure_reference_top = $new/" "$C/run.conf"
  echo "$v: pressure_reference_top $top -> $(awk -F' = ' '$1=="pressure_reference_top"{print $2}' "$C/run.conf"), blend $blend"
  ( timeout 480 build/engine/wcf-engine "$C" --backend cuda --progress 0 > "$O/engine-$v.txt" 2>&1
    timeout 60 python3 -m postproc compare "$C" > "$O/compare-$v.txt" 2>&1
    mkdir -p "$O/$v" && cp -r "$C/compare" "$C/run.conf" "$C/out/run.log" "$O/$v/" ) &
done
wait
for v in gencase still surface; do
  echo "== $v: $(grep -h finished "$O/$v/run.log" 2>/dev/null | tail -1)"
  python3 - "$O/$v/compare/current_sections.csv" <<'PY' || true
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
us = 0.15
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
