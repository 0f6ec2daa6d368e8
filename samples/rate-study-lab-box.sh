#!/usr/bin/env bash
# Is the default shear velocity quasi-static at the size of a lab shear box? Shears the specimen
# of samples/benchmark-shear.sh (20,378 particles, 110 x 55 x 55 mm, the calibrated granite at
# rmin 1 mm, a 15 deg saw-tooth) at 5 MPa to 1 mm at half, once and twice the default velocity,
# and prints each peak: the shear stress, the normal stress the joint carries then, their ratio
# and where it came.
# Usage: samples/rate-study-lab-box.sh [OUT_DIR] [NORMAL_STRESS]   (default out/rate-lab-box, 5MPa)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/rate-lab-box}
stress=${2:-5MPa}
bin=build/bin
[ -x $bin/rj-shear ] || bash scripts/build.sh
mkdir -p "$out"
bash samples/benchmark-specimen.sh "$out"
field() { grep -o "\"$2\": [0-9.e+-]*" "$1/summary.json" | awk '{print $2}'; }
rm -rf "$out/default"
$bin/rj-shear "$out/specimen.vtp" --normal-stress "$stress" --shear-displacement 1mm --rows 100 \
  -q -o "$out/default" > /dev/null
v=$(field "$out/default" velocity_m_per_s)
for name in half double; do
  factor=$([ $name = half ] && echo 0.5 || echo 2)
  rm -rf "$out/$name"
  $bin/rj-shear "$out/specimen.vtp" --normal-stress "$stress" --shear-displacement 1mm \
    --rows 100 --velocity "$(awk -v v="$v" -v f=$factor 'BEGIN { printf "%.9g", v * f }')" -q \
    -o "$out/$name" > /dev/null
done
for name in half default double; do
  awk -v n=$name -v v="$(field "$out/$name" velocity_m_per_s)" \
    -v t="$(field "$out/$name" peak_shear_stress_pa)" -v s="$(field "$out/$name" peak_normal_stress_pa)" \
    -v d="$(field "$out/$name" peak_shear_displacement_m)" 'BEGIN {
    printf "%-8s %.4g m/s: peak tau %.4g MPa at %.4g mm, sigma_n there %.4g MPa, ratio %.4f\n",
           n, v, t / 1e6, d * 1e3, s / 1e6, t / s }'
done
