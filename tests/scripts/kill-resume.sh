#!/usr/bin/env bash
# kill -9 at random moments of a small direct shear run, then --resume: curve.csv, summary.json
# and final.vtp must be byte-identical to an uninterrupted run's. Three rounds; in each the run
# is killed with SIGKILL, resumed and stopped with SIGTERM (which must exit 143 with a line
# saying how to resume), then resumed to the end. Also: a resume before any checkpoint starts
# from the beginning, and a resume of a finished run says so.
# Usage: kill-resume.sh BIN_DIR WORK_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
RANDOM=17 # the kill points vary from moment to moment anyway; the seed keeps their spread

"$bin/rj-import" --synthetic sawtooth --angle 15deg --wavelength 8mm --size 16mm,8mm \
  --resolution 0.5mm -o teeth.vtp > /dev/null 2>&1
"$bin/rj-specimen" --shape box --size 10mm,5mm,7mm --rmin 0.4mm --seed 3 --joint teeth.vtp -q \
  --material "$here/../../samples/calibration/granite-calibrated.ini" \
  -o specimen.vtp --summary specimen.json
run=(--normal-stress 1MPa --shear-displacement 0.15mm --rows 30 --checkpoint-every 300 --threads 1 -q)

start=$(date +%s%N)
"$bin/rj-shear" specimen.vtp "${run[@]}" -o whole > /dev/null
ms=$((($(date +%s%N) - start) / 1000000))
echo "uninterrupted run: $ms ms"
[ "$ms" -gt 400 ] || { echo "the run is too short to interrupt ($ms ms)"; exit 1; }

same() {
  for f in curve.csv summary.json final.vtp; do
    cmp -s "whole/$f" "$1/$f" || { echo "FAIL: $1/$f differs from the uninterrupted run's"; exit 1; }
  done
}

# Runs or resumes into $1 in the background, and waits for the given number of ms.
launch() {
  if [ -f "$1/run.json" ]; then
    "$bin/rj-shear" --resume "$1" -q 2> "$1.err" &
  else
    "$bin/rj-shear" specimen.vtp "${run[@]}" -o "$1" 2> "$1.err" &
  fi
  pid=$!
}

for round in 1 2 3; do
  dir=round$round
  # SIGKILL somewhere in the first 90% of the run.
  launch "$dir"
  sleep "$(awk -v t=$((RANDOM % (ms * 9 / 10) + 50)) 'BEGIN { print t / 1000 }')"
  kill -9 "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
  # SIGTERM somewhere in what is left: the step finishes, a checkpoint is written.
  launch "$dir"
  sleep "$(awk -v t=$((RANDOM % (ms / 2) + 50)) 'BEGIN { print t / 1000 }')"
  kill -TERM "$pid" 2> /dev/null || true
  status=0
  wait "$pid" || status=$?
  if [ "$status" -eq 143 ]; then
    grep -q "stopped by SIGTERM at step [0-9]*, checkpoint written; continue with: rj-shear --resume $dir" \
      "$dir.err" || { echo "FAIL: SIGTERM gave no resume line:"; cat "$dir.err"; exit 1; }
    [ "$(wc -l < "$dir.err")" -eq 1 ] || { echo "FAIL: more than one line on SIGTERM"; exit 1; }
    [ -f "$dir/checkpoint.json" ] || { echo "FAIL: no checkpoint after SIGTERM"; exit 1; }
  elif [ "$status" -ne 0 ]; then
    echo "FAIL: exit status $status after SIGTERM"; cat "$dir.err"; exit 1
  fi
  # To the end.
  [ -f "$dir/run.json" ] && "$bin/rj-shear" --resume "$dir" -q > /dev/null ||
    "$bin/rj-shear" specimen.vtp "${run[@]}" -o "$dir" > /dev/null
  same "$dir"
  echo "round $round: identical (SIGTERM exit $status)"
done

# A resume before the first checkpoint starts from the beginning.
"$bin/rj-shear" specimen.vtp "${run[@]}" -o early --stop-after 1 > /dev/null || [ $? -eq 75 ]
rm -f early/checkpoint.json early/checkpoint-*.vtp
"$bin/rj-shear" --resume early -q > /dev/null
same early
# A resume of a finished run says so, and leaves it as it was.
"$bin/rj-shear" --resume early 2> finished.err > /dev/null
grep -q "had finished already: nothing to resume" finished.err ||
  { echo "FAIL: a finished run's resume did not say so"; cat finished.err; exit 1; }
same early

# A tool without checkpoints (a genesis) stops at once on SIGTERM: one line, exit 143, no file.
"$bin/rj-specimen" --shape box --size 20mm,10mm,14mm --rmin 0.4mm --seed 3 \
  --material "$here/../../samples/calibration/granite-calibrated.ini" -q -o big.vtp \
  --summary big.json 2> big.err &
pid=$!
sleep 1
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
[ "$status" -eq 143 ] || { echo "FAIL: rj-specimen exit status $status after SIGTERM"; exit 1; }
[ "$(cat big.err)" = "rj-specimen: stopped by SIGTERM; no output was written (run the command again to start over)" ] ||
  { echo "FAIL: rj-specimen's line on SIGTERM:"; cat big.err; exit 1; }
[ ! -e big.vtp ] && [ ! -e big.json ] && [ -z "$(ls -A | grep '\.tmp\.')" ] ||
  { echo "FAIL: rj-specimen left output after SIGTERM"; ls -la; exit 1; }
echo "rj-specimen: stopped cleanly by SIGTERM"
echo "kill-resume: all identical, all stopped cleanly"
