#!/usr/bin/env bash
# A 2-run direct shear series timed three ways, on one machine: one process on one thread, one
# process on 2 threads, and 2 MPI ranks of one thread each (the series' runs shared). Prints
# each run's wall time and the ratios; the outputs of all three are compared byte for byte.
# Usage: samples/bench-ranks.sh BIN_DIR [WORK_DIR] [REPEATS]   (BIN_DIR of a -DROCKJOINT_MPI=ON build)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$(cd "$1" && pwd)
work=${2:-/tmp/rj-bench-ranks}
repeats=${3:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$work" && mkdir -p "$work" && cd "$work"
"$bin/rj-import" --synthetic sawtooth --angle 15deg --wavelength 8mm --size 24mm,12mm \
  --resolution 0.5mm -o teeth.vtp > /dev/null 2>&1
"$bin/rj-specimen" --shape box --size 14mm,7mm,10mm --rmin 0.4mm --seed 5 --joint teeth.vtp -q \
  --material "$here/calibration/granite-calibrated.ini" -o specimen.vtp --summary specimen.json
echo "specimen: $(grep -o '"particles": [0-9]*' specimen.json)"
series=(specimen.vtp --normal-stress 2MPa,5MPa --shear-displacement 0.2mm --rows 20 -q)
seconds() { # label, command...: wall seconds of the command
  local label=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > /dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}'
}
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
declare -A times
for k in $(seq "$repeats"); do
  rm -rf one two ranks
  times[one]+="$(seconds one "$bin/rj-shear" "${series[@]}" --threads 1 -o one) "
  times[two]+="$(seconds two "$bin/rj-shear" "${series[@]}" --threads 2 -o two) "
  times[ranks]+="$(seconds ranks mpirun -n 2 "$bin/rj-shear" "${series[@]}" --threads 1 -o ranks) "
  for f in series.csv 2MPa/final.vtp 5MPa/final.vtp 2MPa/curve.csv 5MPa/curve.csv; do
    cmp -s "one/$f" "two/$f" && cmp -s "one/$f" "ranks/$f" || { echo "$f differs"; exit 1; }
  done
done
for c in one two ranks; do
  m=$(echo "${times[$c]}" | tr ' ' '\n' | grep . | median)
  printf '%-6s runs: %s s; median %.2f s\n' "$c" "${times[$c]}" "$m"
  eval "median_$c=$m"
done
awk -v r="$median_ranks" -v o="$median_one" -v t="$median_two" 'BEGIN {
  printf "2 ranks x 1 thread / 1 process x 1 thread: %.3f\n", r / o
  printf "2 ranks x 1 thread / 1 process x 2 threads: %.3f\n", r / t }'
