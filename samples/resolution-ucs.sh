#!/bin/bash
# How the calibrated granite's UCS, E and nu change with the resolution: 8 mm x 16 mm
# cylinders of the same material at several smallest radii, UCS at the default rate.
# Usage: bash samples/resolution-ucs.sh [OUT_DIR]   (about 10 minutes on 2 cores)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
out=${1:-/tmp/rj-resolution}
mat=$here/calibration/granite-calibrated.ini
mkdir -p "$out"
# A number from a flat JSON object.
num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1"; }
printf "%-8s %10s %10s %10s %8s %8s\n" rmin particles porosity UCS_MPa E_GPa nu
for rmin in 0.4 0.3 0.25; do
  "$bin/rj-specimen" --shape cylinder --size 8mm,16mm --rmin ${rmin}mm --seed 1 \
    --material "$mat" -o "$out/cyl-$rmin.vtp" --summary "$out/cyl-$rmin.json" -q
  "$bin/rj-calibrate" --test ucs --specimen "$out/cyl-$rmin.vtp" --report "$out/ucs-$rmin.json" -q
  awk -v r="$rmin" -v n="$(num "$out/cyl-$rmin.json" particles)" \
    -v p="$(num "$out/cyl-$rmin.json" porosity)" -v u="$(num "$out/ucs-$rmin.json" ucs_pa)" \
    -v e="$(num "$out/ucs-$rmin.json" young_secant_pa)" -v nu="$(num "$out/ucs-$rmin.json" poisson)" \
    'BEGIN { printf "%-8s %10d %10.4f %10.1f %8.2f %8.3f\n", r "mm", n, p, u / 1e6, e / 1e9, nu }'
done
