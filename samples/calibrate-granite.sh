#!/bin/sh
# Calibrates the seed paper's granite (lab UCS 142.5 MPa, E 48.4 GPa, particle friction 0;
# Poisson's ratio 0.25 assumed) from samples/granite.ini on a 8 mm x 16 mm cylinder with
# rmin 0.4 mm (about 7.5 particles across the diameter). Writes into samples/calibration/.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
out=$here/calibration
mkdir -p "$out"
start=$(date +%s)
nice -n 19 "$bin/rj-calibrate" --material "$here/granite.ini" \
  --target-ucs 142.5MPa --target-young 48.4GPa --target-poisson 0.25 \
  --tolerance 1% --max-iterations 10 --diameter 8mm --rmin 0.4mm --seed 1 \
  -o "$out/granite-calibrated.ini" --report "$out/granite-calibration.json" | tee "$out/granite-calibration.txt"
echo "calibration took $(( $(date +%s) - start )) s" | tee -a "$out/granite-calibration.txt"
