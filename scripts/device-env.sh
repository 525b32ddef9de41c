# Sourced by the device wrappers (scripts/device-campaign, scripts/device-tradeoff): the set-up of a
# lent device machine, a bare Ubuntu with python3 + numpy/scipy/pandas/matplotlib/lxml but no .venv
# and no network, and the packing of light results into one archive (the device tool brings back a
# limited number of files and folder depth).
#   source scripts/device-env.sh; device_setup ROOT; ...; device_pack WORK DEST
# device_setup: campaign.py and tradeoff.py run the gencase/postproc commands of the .venv; where there
# is none, shims in its place run the system python3 on the sources. lib/ (libcudart.so.13 carried
# beside an engine built elsewhere) goes on LD_LIBRARY_PATH; WCF_ENGINE defaults to
# build/engine/wcf-engine. Sets DEVICE_PY3 (the python3 used).

device_setup() {
  local root="$1" tool
  DEVICE_PY3="$(command -v "${WCF_PYTHON3:-python3}")"
  if ! [ -x "$root/.venv/bin/gencase" ]; then
    mkdir -p "$root/.venv/bin"
    for tool in gencase postproc; do
      printf '#!/usr/bin/env bash\nPYTHONPATH="%s/gencase:%s/postproc" exec "%s" -m %s "$@"\n' \
        "$root" "$root" "$DEVICE_PY3" "$tool" > "$root/.venv/bin/$tool"
      chmod +x "$root/.venv/bin/$tool"
    done
  fi
  [ -d "$root/lib" ] && export LD_LIBRARY_PATH="$root/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  export WCF_ENGINE="${WCF_ENGINE:-$root/build/engine/wcf-engine}"
  export PYTHONPATH="$root/gencase:$root/postproc"
  export MPLBACKEND=Agg
  "$DEVICE_PY3" -c 'import numpy, scipy, pandas, matplotlib, lxml' ||
    { echo "device: python3 lacks one of numpy, scipy, pandas, matplotlib, lxml" >&2; return 2; }
}

# device_pack WORK DEST: the light results of a campaign-layout directory WORK (summary.*, figures/,
# logs/, and per case compare/, gauges *.csv, out/log.csv, out/run.log, case.json, run.conf,
# .done/.failed; the snapshots stay on the machine) into DEST.tar.gz, with DEST's summary.md beside it.
device_pack() {
  local work="$1" dest="$2" d name
  mkdir -p "$dest"
  cp "$work"/summary.* "$dest"/ 2>/dev/null
  cp -r "$work"/figures "$work"/logs "$dest"/ 2>/dev/null
  for d in "$work"/*/; do
    name=$(basename "$d"); [ -f "$d/case.json" ] || continue
    mkdir -p "$dest/$name/out"
    cp -r "$d"/compare "$dest/$name/" 2>/dev/null
    cp "$d"/case.json "$d"/run.conf "$d"/.done "$d"/.failed "$d"/*.csv "$dest/$name/" 2>/dev/null
    cp "$d"/out/log.csv "$d"/out/run.log "$dest/$name/out/" 2>/dev/null
  done
  tar czf "$dest.tar.gz" -C "$(dirname "$dest")" "$(basename "$dest")" &&
    { cp "$dest"/summary.md "$(dirname "$dest")/" 2>/dev/null; rm -rf "$dest"; }
}
