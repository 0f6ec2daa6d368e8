#!/bin/bash
# Scale without an empirical law: one rough surface cropped to several lengths, each sheared at
# the same normal stress at the same particle size, and rj-post's plots of the peak strength
# and the peak displacement against the length (Bandis et al. 1981: the peak strength falls and
# the peak displacement grows with the joint's size).
#
# The surface: a synthetic self-affine one (Hurst 0.8, rms 1 mm at 100 mm, made at 0.5 mm), or
# any scan (SURFACE=FILE, with UNITS=mm|m). Crops of L x L/2 mm, centred; boxes L x L/2 x 0.6 L.
#
# Usage: bash samples/scale-series.sh [OUT_DIR]
#   SIZES         crop lengths, mm (default "25 50 100")
#   NORMAL_STRESS (default 5MPa); RMIN (default 0.4mm, the calibrated granite's); SEEDS ("1")
#   DISPLACEMENT  shear displacement as a share of L (default 0.04: 4 mm at 100 mm)
#   SURFACE, UNITS  a scan instead of the synthetic surface; RMS its rms height (default 1mm)
#   RJ_THREADS    threads of each test (default: the number of cores)
#   MAX_PARTICLES sizes whose box would hold more particles are not run; their particle count
#                 and an estimate of the time are printed instead (default 60000)
# Interrupted, it resumes: finished specimens and runs in OUT_DIR are kept.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
out=${1:-/tmp/rj-scale-series}
sizes=${SIZES:-25 50 100}
sn=${NORMAL_STRESS:-5MPa}
rmin=${RMIN:-0.4mm}
seeds=${SEEDS:-1}
share=${DISPLACEMENT:-0.04}
rms=${RMS:-1mm}
threads=${RJ_THREADS:-$(env -u OMP_NUM_THREADS nproc)}
max_particles=${MAX_PARTICLES:-60000}
material=$here/calibration/granite-calibrated.ini
mkdir -p "$out"

largest=0
for L in $sizes; do largest=$(awk -v a="$largest" -v b="$L" 'BEGIN { print (b > a ? b : a) }'); done
# The surface, a little larger than the largest box (its particles reach past the box's sides).
margin=$(echo "$rmin" | tr -d m | awk '{ print 8 * $1 }')
if [ -z "${SURFACE:-}" ]; then
  src=$out/surface.vtp
  [ -f "$src" ] || "$bin/rj-import" --synthetic fractal --hurst 0.8 --rms "$rms" --seed 1 \
    --size "$(awk -v l="$largest" -v m="$margin" 'BEGIN { printf "%gmm,%gmm", l + m, l / 2 + m }')" \
    --resolution 0.5mm -o "$src" 2> "$out/surface.log"
  units=(--units m)
else
  src=$SURFACE
  units=(--units "${UNITS:-mm}")
fi

# Particles in a box: its volume x (1 - porosity) over the mean particle volume (radii uniform
# in [rmin, 1.66 rmin]).
particles() {
  awk -v l="$1" -v r="${rmin%mm}" 'BEGIN {
    v = l * (l / 2) * (0.6 * l); m = 0
    for (k = 0; k < 100; ++k) { x = r * (1 + 0.66 * (k + 0.5) / 100); m += 4.18879 * x^3 / 100 }
    printf "%d", 0.64 * v / m }'
}

runs=""
for L in $sizes; do
  n=$(particles "$L")
  if [ "$n" -gt "$max_particles" ]; then
    # Measured here: about 4.5e6 particle-steps per second on 2 cores; 5e-5 rmin per step.
    steps=$(awk -v l="$L" -v s="$share" -v r="${rmin%mm}" 'BEGIN { printf "%d", 1.2 * s * l / (5e-5 * r) }')
    awk -v l="$L" -v n="$n" -v st="$steps" 'BEGIN {
      printf "L = %s mm: about %d particles, %d steps: about %.1f hours on 2 cores; not run (MAX_PARTICLES)\n",
        l, n, st, n * st / 4.5e6 / 3600 }'
    continue
  fi
  crop=$out/crop-$L.vtp
  [ -f "$crop" ] || "$bin/rj-import" "$src" "${units[@]}" \
    --crop "$(awk -v l="$L" -v m="$margin" 'BEGIN { printf "%gmm,%gmm", l + m / 2, l / 2 + m / 2 }')" \
    -o "$crop" --report "$out/crop-$L.json" 2> "$out/crop-$L.log"
  for seed in $seeds; do
    s=$out/L$L-seed$seed
    if [ ! -f "$s.vtp" ]; then
      "$bin/rj-specimen" --shape box --size "${L}mm,$(awk -v l="$L" 'BEGIN { print l / 2 }')mm,$(awk -v l="$L" 'BEGIN { print 0.6 * l }')mm" \
        --rmin "$rmin" --seed "$seed" --material "$material" --joint "$crop" --threads "$threads" \
        -q -o "$s.part.vtp" --summary "$s.json" 2> "$s.log" || { tail -1 "$s.log" >&2; exit 1; }
      mv "$s.part.vtp" "$s.vtp"
    fi
    if [ ! -f "$s-run/summary.json" ]; then
      rm -rf "$s-run"
      "$bin/rj-shear" "$s.vtp" --normal-stress "$sn" \
        --shear-displacement "$(awk -v l="$L" -v s="$share" 'BEGIN { print l * s }')mm" \
        --rows 200 --threads "$threads" -q -o "$s-run" > /dev/null 2> "$s-run.log" ||
        { tail -1 "$s-run.log" >&2; exit 1; }
    fi
    runs="$runs $s-run"
  done
done
[ -n "$runs" ] || { echo "no size was run" >&2; exit 1; }
# shellcheck disable=SC2086
"$bin/rj-post" $runs --material "$material" -o "$out/report" 2> "$out/report.log"
num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1" | head -1; }
{
  printf "%8s %5s %10s %10s %12s %8s\n" L_mm seed particles peak_MPa peak_ds_mm cracks
  for L in $sizes; do
    for seed in $seeds; do
      s=$out/L$L-seed$seed
      [ -f "$s-run/summary.json" ] || continue
      awk -v l="$L" -v sd="$seed" -v n="$(num "$s.json" particles)" \
        -v p="$(num "$s-run/summary.json" peak_shear_stress_pa)" \
        -v d="$(num "$s-run/summary.json" peak_shear_displacement_m)" \
        -v t="$(num "$s-run/summary.json" tension)" -v h="$(num "$s-run/summary.json" shear)" \
        'BEGIN { printf "%8s %5s %10d %10.3f %12.3f %8d\n", l, sd, n, p / 1e6, d * 1e3, t + h }'
    done
  done
} | tee "$out/table.txt"
echo "report: $out/report/report.html (scale_strength.png, scale_displacement.png)"
