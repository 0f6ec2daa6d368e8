#!/bin/bash
# The commands of docs/tutorial.md, in order: a scanned joint to a strength report. The "scan"
# is a self-affine surface the project generates (Hurst 0.8, rms 0.5 mm, 40 x 30 mm at
# 0.5 mm), written as binary STL in metres, then imported as any scan is: levelled, centred,
# measured, cropped.
# Usage: bash samples/tutorial.sh [OUT_DIR]  (about 4 minutes on 2 cores, once built)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
out=${1:-/tmp/rj-tutorial}
mkdir -p "$out"
cd "$out"
material=$here/calibration/granite-calibrated.ini
set -x
"$bin/rj-import" --synthetic fractal --hurst 0.8 --rms 0.5mm --seed 3 --size 40mm,30mm \
  --resolution 0.5mm -o scan.stl
"$bin/rj-import" scan.stl --units m --report scan.json
"$bin/rj-import" scan.stl --units m --crop 22mm,12mm -o joint.vtp --report joint.json
"$bin/rj-render" joint.vtp --color height_m --view iso --width 1000 --height 625 -o joint.png
"$bin/rj-specimen" --shape box --size 20mm,10mm,12mm --rmin 0.4mm --seed 1 \
  --material "$material" --joint joint.vtp -o specimen.vtp --summary specimen.json
rm -rf series report
"$bin/rj-shear" specimen.vtp --normal-stress 1MPa,5MPa,10MPa --shear-displacement 1mm \
  --rows 200 --frames 4 -o series
"$bin/rj-post" series --material "$material" --tensile 41.2MPa --surface joint.json -o report
size=(--width 1000 --height 625)
"$bin/rj-render" series/10MPa/final.vtp --color upper-wall-damage --view top "${size[@]}" -o upper-wall.png
"$bin/rj-render" series/10MPa/final.vtp --color lower-wall-damage --view top "${size[@]}" -o lower-wall.png
"$bin/rj-render" series/10MPa/final.vtp --color joint-contact --view top "${size[@]}" -o contact.png
"$bin/rj-render" series/10MPa/final.vtp --color cracks --view iso "${size[@]}" -o cracks.png
