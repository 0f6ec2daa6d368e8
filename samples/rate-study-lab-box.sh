#!/usr/bin/env bash
# Is the default shear velocity quasi-static at the size of a lab shear box? Shears the specimen
# of samples/benchmark-shear.sh (20,378 particles, 110 x 55 x 55 mm, the calibrated granite at
# rmin 1 mm, a 15 deg saw-tooth) at 5 MPa to 1 mm, 100 rows:
#   1. without the quasi-static check (--inertia-bound 0) at half, once and twice the default
#      velocity, printing each peak: the shear stress, the normal stress the joint carries then,
#      their ratio, where it came and the upper block's inertia at that row;
#   2. with the check (the default), from the default velocity, and again from half the velocity
#      the first run ended at: the halving test of what a user gets.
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
shear() { # name, extra options
  local name=$1
  shift
  rm -rf "$out/$name"
  $bin/rj-shear "$out/specimen.vtp" --normal-stress "$stress" --shear-displacement 1mm \
    --rows 100 -q -o "$out/$name" "$@" > /dev/null
}
report() {
  awk -v n="$1" -v v="$(field "$out/$1" velocity_m_per_s)" -v u="$(field "$out/$1" start_up_m)" \
    -v t="$(field "$out/$1" peak_shear_stress_pa)" -v s="$(field "$out/$1" peak_normal_stress_pa)" \
    -v d="$(field "$out/$1" peak_shear_displacement_m)" -v i="$(field "$out/$1" peak_inertia_ratio)" \
    -v r="$(field "$out/$1" restarts)" 'BEGIN {
    printf "%-14s %.4g m/s, start-up %.3g mm, %d restarts: peak tau %.4g MPa at %.4g mm, sigma_n there %.4g MPa, ratio %.4f, inertia %.2f%%\n",
           n, v, u * 1e3, r, t / 1e6, d * 1e3, s / 1e6, t / s, 100 * i }'
}
scaled() { awk -v v="$1" -v f="$2" 'BEGIN { printf "%.9g", v * f }'; }

shear unchecked --inertia-bound 0
v=$(field "$out/unchecked" velocity_m_per_s)
shear unchecked-half --inertia-bound 0 --velocity "$(scaled "$v" 0.5)"
shear unchecked-double --inertia-bound 0 --velocity "$(scaled "$v" 2)"
for name in unchecked-half unchecked unchecked-double; do report $name; done

shear checked
shear checked-half --velocity "$(scaled "$(field "$out/checked" velocity_m_per_s)" 0.5)"
for name in checked checked-half; do report $name; done
awk -v a="$(field "$out/checked" peak_shear_stress_pa)" -v b="$(field "$out/checked-half" peak_shear_stress_pa)" \
  'BEGIN { printf "with the check, halving moves the peak by %.2f%%\n", 100 * (a - b) / b }'
