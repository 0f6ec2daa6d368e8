#!/usr/bin/env bash
# The sample pipeline: installs and builds, makes and measures a saw-tooth joint surface, makes
# a bonded granite box with the joint inside (calibrated material, smooth joints), shears it at
# three normal stresses, prints the series table, writes the report with the strength envelope
# and draws the joint's damage.
# Results go to out/sample/ (or the folder given as the first argument). About 10-15 minutes
# on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin=build/bin
out=${1:-out/sample}
rm -rf "$out/series" "$out/report"
mkdir -p "$out"

echo "== 1. joint surface: saw-tooth, 15 deg teeth, 8 mm wavelength, 40 x 20 mm"
$bin/rj-import --synthetic sawtooth --angle 15deg --wavelength 8mm --size 40mm,20mm \
  --resolution 0.5mm -o "$out/sawtooth.vtp" --report "$out/sawtooth.json"

echo "== 2. jointed specimen: granite box 20 x 10 x 12 mm, the joint at mid-height"
$bin/rj-specimen --shape box --size 20mm,10mm,12mm --rmin 0.4mm --seed 1 \
  --material samples/calibration/granite-calibrated.ini --joint "$out/sawtooth.vtp" \
  -o "$out/specimen.vtp" --summary "$out/specimen.json"

echo "== 3. direct shear (CNL) at 1, 5 and 10 MPa, 2 mm of shear"
$bin/rj-shear "$out/specimen.vtp" --normal-stress 1MPa,5MPa,10MPa --shear-displacement 2mm \
  --rows 200 --frames 4 -o "$out/series"

echo "== 4. report: envelope fits (Mohr-Coulomb, Patton, Barton), curves, damage maps"
$bin/rj-post "$out/series" --jcs 142.5MPa --basic-friction 30deg \
  --surface "$out/sawtooth.json" -o "$out/report"

echo "== 5. images: joint states and the damage of the 10 MPa test"
$bin/rj-render "$out/series/10MPa/final.vtp" -o "$out/joint-state-10MPa.png" --color joint-state
$bin/rj-render "$out/series/10MPa/final.vtp" -o "$out/damage-10MPa.png" --color joint-damage \
  --view top

echo
echo "== results (in $out)"
cat "$out/series/series.csv"
echo "report: $out/report/report.html"
