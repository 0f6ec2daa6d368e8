#!/usr/bin/env bash
# The sample pipeline: installs and builds, makes a rough "scanned" joint (a self-affine
# surface written as STL, imported, levelled and measured as any scan is), makes a bonded
# granite box with the joint inside (calibrated material, smooth joints), shears it at three
# normal stresses, prints the series table, writes the report (envelope fits, Barton's and
# Grasselli's predictions, each wall's damage at the peak, after it and at the end) and draws
# the joint's damage, where its asperities broke.
# Results go to out/sample/ (or the folder given as the first argument). About 10 minutes on
# 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin=build/bin
out=${1:-out/sample}
material=samples/calibration/granite-calibrated.ini
rm -rf "$out/series" "$out/report"
mkdir -p "$out"

echo "== 1. joint surface: a self-affine scan (Hurst 0.8, rms 0.5 mm), 40 x 30 mm, cropped"
$bin/rj-import --synthetic fractal --hurst 0.8 --rms 0.5mm --seed 3 --size 40mm,30mm \
  --resolution 0.5mm -o "$out/scan.stl"
$bin/rj-import "$out/scan.stl" --units m --crop 22mm,12mm -o "$out/joint.vtp" \
  --report "$out/joint.json"

echo "== 2. jointed specimen: granite box 20 x 10 x 12 mm, the joint at mid-height"
$bin/rj-specimen --shape box --size 20mm,10mm,12mm --rmin 0.4mm --seed 1 \
  --material "$material" --joint "$out/joint.vtp" \
  -o "$out/specimen.vtp" --summary "$out/specimen.json"

echo "== 3. direct shear (CNL) at 1, 5 and 10 MPa, 1 mm of shear"
$bin/rj-shear "$out/specimen.vtp" --normal-stress 1MPa,5MPa,10MPa --shear-displacement 1mm \
  --rows 200 --frames 4 -o "$out/series"

echo "== 4. report: envelopes, Barton and Grasselli, curves, damage of each wall"
$bin/rj-post "$out/series" --material "$material" --tensile 41.2MPa \
  --surface "$out/joint.json" -o "$out/report"

echo "== 5. images: the 10 MPa test's cracks, and each wall's damage on its own surface"
$bin/rj-render "$out/series/10MPa/final.vtp" -o "$out/cracks-10MPa.png" --color cracks
for wall in lower upper; do
  $bin/rj-render "$out/series/10MPa/final.vtp" -o "$out/$wall-wall-10MPa.png" \
    --color "$wall-wall-damage" --view top
done

echo
echo "== results (in $out)"
cat "$out/series/series.csv"
echo "report: $out/report/report.html"
