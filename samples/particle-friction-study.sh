#!/usr/bin/env bash
# How the particle friction moves the peak and the residual of a breaking joint. The granite of
# the paper was calibrated with frictionless particles (samples/calibration/granite-calibrated
# .ini), so its broken rock, the gouge, is frictionless too. This makes the same saw-tooth
# specimen (15 deg, 16 mm wavelength, 16 x 8 x 16 mm, rmin 0.4 mm, seed 7) with the particle
# friction set to each value given, shears it at a normal stress high enough to break the teeth,
# and prints the peak, the residual, the cracks and the gouge of each.
# Usage: samples/particle-friction-study.sh [OUT_DIR] [SIGMA_N] [SHEAR] [FRICTIONS...]
#   defaults: out/particle-friction, 20MPa, 2mm, frictions 0 0.25 0.5
# With SURFACE=fractal in the environment the joint is instead a self-affine surface (Hurst 0.8,
# rms 0.8 mm, made at 1 mm, seed 1: Z2 0.25, JRC 12.7 along x) in a 32 x 20 x 24 mm box of
# about 15,000 particles (rmin 0.4 mm, seed 7), e.g.
#   SURFACE=fractal samples/particle-friction-study.sh out/friction-fractal 5MPa 5mm
# (about 15 minutes per friction on 2 cores).
# Only the particle friction changes: the bonds are those of the calibration, so a material
# with particle friction is stronger in UCS too and would have to be recalibrated to be used.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/particle-friction}
sigma=${2:-20MPa}
shear=${3:-2mm}
shift $(($# < 3 ? $# : 3))
frictions=("$@")
[ ${#frictions[@]} -gt 0 ] || frictions=(0 0.25 0.5)
bin=build/bin
[ -x $bin/rj-shear ] || bash scripts/build.sh
mkdir -p "$out"
material=samples/calibration/granite-calibrated.ini

case ${SURFACE:-sawtooth} in
  sawtooth)
    joint="$out/sawtooth.vtp" size=16mm,8mm,16mm
    [ -f "$joint" ] ||
      $bin/rj-import --synthetic sawtooth --angle 15deg --wavelength 16mm --size 24mm,12mm \
        --resolution 0.5mm -o "$joint" --report "$out/sawtooth.json" > /dev/null 2>&1 ;;
  fractal)
    joint="$out/fractal.vtp" size=32mm,20mm,24mm
    [ -f "$joint" ] ||
      $bin/rj-import --synthetic fractal --hurst 0.8 --rms 0.8mm --seed 1 --size 40mm,28mm \
        --resolution 1mm -o "$joint" --report "$out/fractal.json" > /dev/null 2>&1 ;;
  *) echo "particle-friction-study.sh: SURFACE must be sawtooth or fractal" >&2; exit 2 ;;
esac

num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1" | head -1; }
printf "%-9s %-12s %-14s %-14s %-12s %-8s %-8s %-10s\n" friction peak_MPa peak_over_sn residual_MPa \
  residual_sn cracks gouge dn_end_mm
for mu in "${frictions[@]}"; do
  mat="$out/granite-mu$mu.ini"
  # The [particle] section's friction line only.
  awk -v mu="$mu" '/^\[/ { section = $0 } section == "[particle]" && /^friction *=/ { $0 = "friction = " mu } { print }' \
    "$material" > "$mat"
  spec="$out/specimen-mu$mu.vtp"
  [ -f "$spec" ] || $bin/rj-specimen --shape box --size $size --rmin 0.4mm --seed 7 \
    --material "$mat" --joint "$joint" -q -o "$spec" --summary "$out/specimen-mu$mu.json"
  run="$out/run-mu$mu"
  [ -f "$run/summary.json" ] || { rm -rf "$run"; $bin/rj-shear "$spec" --normal-stress "$sigma" \
    --shear-displacement "$shear" --energy -q -o "$run" > /dev/null; }
  s="$run/summary.json"
  awk -v mu="$mu" -v p="$(num "$s" peak_shear_stress_pa)" -v pn="$(num "$s" peak_normal_stress_pa)" \
    -v r="$(num "$s" residual_shear_stress_pa)" -v rn="$(num "$s" residual_normal_stress_pa)" \
    -v t="$(num "$s" tension)" -v sh="$(num "$s" shear)" -v g="$(num "$s" gouge_particles)" \
    -v dn="$(num "$s" final_normal_displacement_m)" \
    'BEGIN { printf "%-9s %-12.3f %-14.3f %-14.3f %-12.3f %-8d %-8d %-10.3f\n", mu, p / 1e6, p / pn, r / 1e6, r / rn, t + sh, g, dn * 1e3 }'
done
