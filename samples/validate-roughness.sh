#!/bin/bash
# Validation study on self-affine surfaces: does the model's peak shear strength agree with
# Barton's (JRC from Z2) and Grasselli's criteria on surfaces it has never seen?
#
# Surfaces: synthetic fractal surfaces (Hurst 0.8) a little larger than the specimen, made
# at 0.5 mm (Z2's sampling interval, that of Tse & Cruden's correlation), their rms height
# scaled so that Z2 along the shear gives JRC 5, 10 and 15 exactly; 2 seeds each (2 different
# surfaces of the same JRC, different theta*max/(C+1)).
# Rock: the shipped calibrated granite (samples/calibration/granite-calibrated.ini), bonds
# breakable, at its own resolution (rmin 0.4 mm); specimens of the surface's seed.
# Tests: CNL at 0.5, 2, 5 and 10 MPa, 1.5 mm of shear (several times the peak displacement).
# Report: per surface, rj-post with Barton (JCS = the UCS the calibration reached, phi_b 30 deg
# from the smooth joint's friction) and Grasselli (sigma_t = the direct tensile strength of the
# granite, 41.2 MPa); per JRC, the two seeds as an ensemble (mean +- sd per normal stress).
# Then one case again at a finer resolution (rmin 0.3 mm) to see whether the peak converges.
#
# Usage: bash samples/validate-roughness.sh [OUT_DIR]
#   RJ_JOBS     shear tests run at once, one thread each (default: the number of cores)
#   JRCS, SEEDS, STRESSES, DISPLACEMENT, RMIN, SIZE  override the study's values (as above;
#               SIZE is the box L,W,H, the surface is L x W)
#   FINE_RMIN   the finer resolution's rmin (default 0.3mm; empty: skip it)
# Cost (2 cores): 6 specimens of about 2,900 particles and 24 shear tests, roughly an hour and
# a half; the finer case about as much again. Interrupted, it resumes: finished specimens and
# runs in OUT_DIR are kept.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
out=${1:-/tmp/rj-validate-roughness}
jobs=${RJ_JOBS:-$(nproc)}
jrcs=${JRCS:-5 10 15}
seeds=${SEEDS:-1 2}
stresses=${STRESSES:-0.5MPa 2MPa 5MPa 10MPa}
displacement=${DISPLACEMENT:-1.5mm}
rmin=${RMIN:-0.4mm}
size=${SIZE:-20mm,10mm,12mm}
fine_rmin=${FINE_RMIN-0.3mm}
material=$here/calibration/granite-calibrated.ini
tensile=41.2MPa # docs/calibration.md: direct tension of this granite, seeds 1-4
mkdir -p "$out"
# The particles of a box reach past its sides by up to their radius: the surface is the box's
# footprint plus 4 rmin along each side (rounded up to the 0.5 mm mesh).
footprint=$(echo "$size,$rmin" | tr -d m | awk -F, '{
  printf "%gmm,%gmm", 0.5 * int(2 * ($1 + 4 * $4) + 0.999), 0.5 * int(2 * ($2 + 4 * $4) + 0.999) }')

num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1" | head -1; }

# 1. Surfaces: a probe at rms 1 mm gives Z2 for that seed; Z2 scales with the rms (the same
#    seed's heights, scaled), so the rms for the target JRC follows, and is checked.
for jrc in $jrcs; do
  for seed in $seeds; do
    s=$out/jrc$jrc-seed$seed
    [ -f "$s.json" ] && continue
    "$bin/rj-import" --synthetic fractal --hurst 0.8 --rms 1mm --seed "$seed" \
      --size "$footprint" --resolution 0.5mm --report "$s-probe.json" 2> "$s-import.log"
    z2=$(num "$s-probe.json" z2_x)
    rms=$(awk -v j="$jrc" -v z="$z2" 'BEGIN { printf "%.9g", 1e-3 * 10^((j - 32.2) / 32.47) / z }')
    "$bin/rj-import" --synthetic fractal --hurst 0.8 --rms "$rms" --seed "$seed" \
      --size "$footprint" --resolution 0.5mm -o "$s.vtp" --report "$s.json.part" 2>> "$s-import.log"
    mv "$s.json.part" "$s.json"
    rm -f "$s-probe.json"
  done
done

# 2. Specimens, one per surface (the surface's seed), then the shear tests, RJ_JOBS at once.
specimen() {
  local s=$1 seed=$2 r=$3 tag=$4
  [ -f "$s-specimen$tag.vtp" ] && return 0
  OMP_NUM_THREADS=1 "$bin/rj-specimen" --shape box --size "$size" --rmin "$r" --seed "$seed" \
    --material "$material" --joint "$s.vtp" -q -o "$s-specimen$tag.part.vtp" \
    --summary "$s-specimen$tag.json" 2> "$s-specimen$tag.log" ||
    { tail -1 "$s-specimen$tag.log" >&2; return 1; }
  mv "$s-specimen$tag.part.vtp" "$s-specimen$tag.vtp"
}
shear() {
  local s=$1 sn=$2 tag=$3
  local run=$s-runs$tag/$sn
  [ -f "$run/summary.json" ] && return 0
  rm -rf "$run"
  mkdir -p "$s-runs$tag"
  OMP_NUM_THREADS=1 "$bin/rj-shear" "$s-specimen$tag.vtp" --normal-stress "$sn" \
    --shear-displacement "$displacement" --rows 300 --frames 3 --threads 1 -q -o "$run" \
    2> "$s-runs$tag/$sn.log" || { tail -1 "$s-runs$tag/$sn.log" >&2; return 1; }
}
export -f specimen shear
export out bin size material displacement
for jrc in $jrcs; do
  for seed in $seeds; do echo "$out/jrc$jrc-seed$seed $seed $rmin ''"; done
done | xargs -P "$jobs" -L 1 bash -c 'set -e; specimen "$@"' _
for jrc in $jrcs; do
  for seed in $seeds; do
    for sn in $stresses; do echo "$out/jrc$jrc-seed$seed $sn ''"; done
  done
done | xargs -P "$jobs" -L 1 bash -c 'set -e; shear "$@"' _

# 3. Reports: each surface alone (its own Grasselli parameters), each JRC's seeds together.
post_options="--material $material --tensile $tensile"
for jrc in $jrcs; do
  runs=""
  for seed in $seeds; do
    s=$out/jrc$jrc-seed$seed
    "$bin/rj-post" "$s"-runs/*/ $post_options --surface "$s.json" -o "$s-report" \
      2> "$s-report.log"
    runs="$runs $s-runs/*/"
  done
  first=$(echo "$seeds" | awk '{ print $1 }')
  # shellcheck disable=SC2086
  "$bin/rj-post" $runs $post_options --surface "$out/jrc$jrc-seed$first.json" \
    -o "$out/jrc$jrc-report" 2> "$out/jrc$jrc-report.log"
done

# 4. The finer resolution: JRC 10, the first seed, 5 MPa, rmin FINE_RMIN (same material: the
#    resolution study found its micro-properties hold from 1 to 0.4 mm).
if [ -n "$fine_rmin" ]; then
  s=$out/jrc10-seed1
  if [ -f "$s.json" ]; then
    specimen "$s" 1 "$fine_rmin" -fine
    shear "$s" 5MPa -fine
  fi
fi

# 5. The table: per surface and normal stress, the peak against Barton and Grasselli.
{
  printf "%-4s %-4s %6s %6s %8s %9s %8s %7s %8s %7s %9s %8s %7s %7s\n" JRC seed sn_MPa Z2 \
    th/C+1 peak_MPa Barton err_% Grass err_% resid_MPa dil_deg dp_mm cracks
  for jrc in $jrcs; do
    for seed in $seeds; do
      s=$out/jrc$jrc-seed$seed
      z2=$(num "$s.json" z2_x)
      theta=$(num "$s.json" theta_max_over_c_plus_1)
      # summary.csv: run, sn, sn at peak, K, peak, dp, residual, dilation, cracks (tension,
      # shear, on, off), Mohr-Coulomb, Patton, Barton fit, Barton from Z2, Grasselli, dir.
      tail -n +2 "$s-report/summary.csv" | awk -F, -v j="$jrc" -v s="$seed" -v z="$z2" \
        -v t="$theta" '{ printf "%-4s %-4s %6.1f %6.3f %8.2f %9.3f %8.3f %7.1f %8.3f %7.1f %9.3f %8.2f %7.3f %7d\n",
          j, s, $2 / 1e6, z, t, $5 / 1e6, $16 / 1e6, 100 * ($5 - $16) / $16, $17 / 1e6,
          100 * ($5 - $17) / $17, $7 / 1e6, $8, $6 * 1e3, $9 + $10 }'
    done
  done
  echo
  echo "Seed ensembles (mean +- sd of the seeds' peaks):"
  for jrc in $jrcs; do
    tail -n +2 "$out/jrc$jrc-report/strength.csv" | while IFS=, read -r sn k n ens ens_sd peak \
      peak_sd rest; do
      b=$(echo "$rest" | cut -d, -f7)
      awk -v j="$jrc" -v sn="$sn" -v n="$n" -v p="$peak" -v sd="$peak_sd" -v b="$b" \
        'BEGIN { printf "JRC %-3s sn %5.1f MPa: %d runs, peak %7.3f +- %6.3f MPa, Barton %7.3f MPa (%+.1f%%)\n",
          j, sn / 1e6, n, p / 1e6, sd / 1e6, b / 1e6, 100 * (p - b) / b }'
    done
  done
  fine=$out/jrc10-seed1-runs-fine/5MPa/summary.json
  coarse=$out/jrc10-seed1-runs/5MPa/summary.json
  if [ -f "$fine" ] && [ -f "$coarse" ]; then
    echo
    awk -v f="$(num "$fine" peak_shear_stress_pa)" -v c="$(num "$coarse" peak_shear_stress_pa)" \
      -v rf="$fine_rmin" -v rc="$rmin" 'BEGIN { printf "JRC 10 seed 1 at 5 MPa: peak %.3f MPa at rmin %s, %.3f MPa at rmin %s (%+.1f%%)\n",
        c / 1e6, rc, f / 1e6, rf, 100 * (f - c) / c }'
  fi
} | tee "$out/table.txt"
