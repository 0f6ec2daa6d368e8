#!/usr/bin/env bash
# Times a direct shear test of a 20,000-particle jointed granite box to 5 mm of shear at the
# default (quasi-static) velocity: the speed figure of the direct shear.
# Usage: samples/benchmark-shear.sh [OUT_DIR] [RUNS]   (default out/benchmark-shear, 3 runs)
# The specimen (110 x 55 x 55 mm, the size of a lab shear box, rmin 1 mm, a 15 deg saw-tooth of
# 20 mm wavelength at mid-height) is made once and kept, of the granite calibrated at its rmin
# (samples/calibration/granite-calibrated-rmin1mm.ini). Each run's wall time comes from
# /usr/bin/time -v; the median is printed at the end. Run it on a quiet machine: the figure is
# the wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/benchmark-shear}
runs=${2:-3}
bin=build/bin
[ -x $bin/rj-shear ] || bash scripts/build.sh
command -v /usr/bin/time > /dev/null || { apt-get install -y --no-install-recommends time; }
mkdir -p "$out"

bash samples/benchmark-specimen.sh "$out"
grep -o '"particles": [0-9]*' "$out/specimen.json"

times=()
for k in $(seq 1 "$runs"); do
  rm -rf "$out/run$k"
  /usr/bin/time -v -o "$out/time$k.txt" $bin/rj-shear "$out/specimen.vtp" --normal-stress 5MPa \
    --shear-displacement 5mm -q -o "$out/run$k"
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$out/time$k.txt")
  seconds=$(echo "$wall" | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
  echo "run $k: wall $wall ($seconds s), load average $(cut -d' ' -f1-3 /proc/loadavg)"
  times+=("$seconds")
done
printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR] = $1} END {
  m = (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2
  printf "median wall time of %d runs: %.1f s (%.1f min)\n", NR, m, m / 60 }'
