#!/bin/sh
# Calibrates the seed paper's granite (lab UCS 142.5 MPa, E 48.4 GPa, particle friction 0;
# Poisson's ratio 0.25 assumed) from samples/granite.ini at the resolution of a joint model:
# rmin 0.4 mm (samples/run-pipeline.sh) by default, or the rmin given as the first argument
# (1mm: samples/benchmark-shear.sh). Cylinders 15 particles across (15 (rmin + rmax): 15.96 mm
# x 31.92 mm at rmin 0.4 mm), 5 seeds per trial, targets matched on their mean. Writes
# samples/calibration/granite-calibrated.ini (rmin 0.4 mm) or
# granite-calibrated-rmin<RMIN>.ini, with the table (.txt) and the report (.json).
# A second argument is the starting material (default samples/granite.ini): the 1 mm file was
# calibrated from the 0.4 mm one, since at the same particles across the model nearly scales
# with the grain size (docs/calibration.md), and at most 4 iterations:
#   sh samples/calibrate-granite.sh 1mm samples/calibration/granite-calibrated.ini
# Threads: RJ_THREADS (default 1; the seeds run in parallel, results the same).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
rmin=${1:-0.4mm}
material=${2:-$here/granite.ini}
iterations=8
[ $# -ge 2 ] && iterations=4
out=$here/calibration
mkdir -p "$out"
if [ "$rmin" = 0.4mm ]; then name=granite-calibrated; else name=granite-calibrated-rmin$rmin; fi
start=$(date +%s)
OMP_NUM_THREADS=${RJ_THREADS:-1} nice -n 19 "$bin/rj-calibrate" --material "$material" \
  --target-ucs 142.5MPa --target-young 48.4GPa --target-poisson 0.25 \
  --tolerance 1% --max-iterations "$iterations" --rmin "$rmin" --ratio 1.66 --seeds 5 --seed 1 \
  --threads "${RJ_THREADS:-1}" \
  -o "$out/$name.ini" --report "$out/$name.json" | tee "$out/$name.txt"
echo "calibration took $(( $(date +%s) - start )) s" | tee -a "$out/$name.txt"
