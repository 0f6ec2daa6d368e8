#!/usr/bin/env bash
# Makes OUT_DIR/specimen.vtp when it is missing: the lab-size jointed granite box of the shear
# speed figures (110 x 55 x 55 mm, rmin 1 mm, the granite calibrated at that rmin, a 15 deg
# saw-tooth of 20 mm wavelength at mid-height; about 20,400 particles).
# Usage: samples/benchmark-specimen.sh OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
out=$1
bin=build/bin
[ -x $bin/rj-specimen ] || bash scripts/build.sh
mkdir -p "$out"
[ -f "$out/specimen.vtp" ] && exit 0
$bin/rj-import --synthetic sawtooth --angle 15deg --wavelength 20mm --size 120mm,60mm \
  --resolution 1mm -o "$out/sawtooth.vtp" --report "$out/sawtooth.json"
$bin/rj-specimen --shape box --size 110mm,55mm,55mm --rmin 1mm --seed 1 \
  --material samples/calibration/granite-calibrated-rmin1mm.ini --joint "$out/sawtooth.vtp" \
  -o "$out/specimen.vtp" --summary "$out/specimen.json"
