#!/usr/bin/env bash
# Is the direct shear of breakable rock quasi-static? Shears a breakable 15 deg saw-tooth
# (16 mm wavelength, teeth 2.1 mm tall, the calibrated granite, a 16 x 8 x 16 mm box of rmin
# 0.4 mm) at 80 MPa, where the teeth break, at the default velocity and at half of it, and
# prints both peaks and how far apart they are.
# Usage: samples/rate-study-breakable.sh [OUT_DIR] [NORMAL_STRESS]   (default out/rate-study, 80MPa)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/rate-study}
stress=${2:-80MPa}
bin=build/bin
[ -x $bin/rj-shear ] || bash scripts/build.sh
mkdir -p "$out"
if [ ! -f "$out/specimen.vtp" ]; then
  $bin/rj-import --synthetic sawtooth --angle 15deg --wavelength 16mm --size 24mm,12mm \
    --resolution 0.5mm -o "$out/sawtooth.vtp" --report "$out/sawtooth.json"
  $bin/rj-specimen --shape box --size 16mm,8mm,16mm --rmin 0.4mm --seed 7 \
    --material samples/calibration/granite-calibrated.ini --joint "$out/sawtooth.vtp" \
    -o "$out/specimen.vtp" --summary "$out/specimen.json"
fi
peak() { grep -o '"peak_shear_stress_pa": [0-9.e+-]*' "$1/summary.json" | awk '{print $2}'; }
speed() { grep -o '"velocity_m_per_s": [0-9.e+-]*' "$1/summary.json" | awk '{print $2}'; }
rm -rf "$out/default" "$out/half"
$bin/rj-shear "$out/specimen.vtp" --normal-stress "$stress" --shear-displacement 0.5mm \
  --rows 40 -q -o "$out/default" > /dev/null
half=$(awk -v v="$(speed "$out/default")" 'BEGIN { printf "%.9g", v / 2 }')
$bin/rj-shear "$out/specimen.vtp" --normal-stress "$stress" --shear-displacement 0.5mm \
  --rows 40 --velocity "$half" -q -o "$out/half" > /dev/null
awk -v a="$(peak "$out/default")" -v b="$(peak "$out/half")" -v v="$(speed "$out/default")" 'BEGIN {
  printf "peak at %.4g m/s: %.4g MPa; at half: %.4g MPa; difference %.2f%% of the slower\n",
         v, a / 1e6, b / 1e6, 100 * (a - b) / b }'
