#!/usr/bin/env bash
# The sample pipeline, as far as the tools have landed: installs and builds, measures a
# synthetic saw-tooth joint surface, makes a bonded granite cylinder with the calibrated
# material, compresses it to failure (UCS test), and draws the specimen.
# Results go to out/sample/ (or the folder given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin=build/bin
out=${1:-out/sample}
mkdir -p "$out"

echo "== 1. joint surface: saw-tooth, 15 deg teeth, 10 mm wavelength, 50 x 50 mm"
$bin/rj-import --synthetic sawtooth --angle 15deg --wavelength 10mm --size 50mm,50mm \
  --resolution 0.5mm -o "$out/sawtooth.vtp" --report "$out/sawtooth.json"

echo "== 2. bonded specimen: granite cylinder 10 mm x 20 mm (calibrated material)"
$bin/rj-specimen --shape cylinder --size 10mm,20mm --rmin 0.4mm --seed 1 \
  --material samples/calibration/granite-calibrated.ini \
  -o "$out/cylinder.vtp" --summary "$out/cylinder.json"

echo "== 3. uniaxial compression to failure"
$bin/rj-calibrate --test ucs --specimen "$out/cylinder.vtp" --csv "$out/ucs.csv" \
  > "$out/ucs.json"

echo "== 4. image of the specimen"
$bin/rj-render "$out/cylinder.vtp" -o "$out/cylinder.png" --view iso --color radius_m

echo
echo "== results (in $out)"
field() { grep -o "\"$2\": *[^,}]*" "$1" | head -n 1 | sed 's/.*: *//'; }
echo "surface:  Z2 along the shear $(field "$out/sawtooth.json" z2_x) (tan 15 deg = 0.2679)," \
  "JRC $(field "$out/sawtooth.json" jrc_x)"
echo "specimen: $(field "$out/cylinder.json" particles) particles," \
  "$(field "$out/cylinder.json" bonds) bonds, porosity $(field "$out/cylinder.json" porosity)"
echo "UCS test: $(cat "$out/ucs.json")"
echo "image:    $out/cylinder.png"
