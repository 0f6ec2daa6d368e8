#!/usr/bin/env bash
# Every tool's output, into a full file system and into a read-only one: one line on stderr
# naming the file, a non-zero exit, and no file (nor temporary) left behind. Needs to mount a
# small tmpfs (root); exits 77 (skipped) where it cannot.
# Usage: disk-full.sh BIN_DIR WORK_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$1
work=$2
material=$here/../../samples/calibration/granite-calibrated.ini
umount "$work/full" "$work/ro" 2> /dev/null
rm -rf "$work"
mkdir -p "$work/full" "$work/ro"
cd "$work"
mount -t tmpfs -o size=64k tmpfs full 2> /dev/null || { echo "cannot mount a tmpfs: skipped"; exit 77; }
mount -t tmpfs -o ro,size=64k tmpfs ro 2> /dev/null || { umount full; echo "skipped"; exit 77; }
trap 'umount "$work/full" "$work/ro" 2> /dev/null' EXIT

"$bin/rj-import" --synthetic sawtooth --angle 15deg --wavelength 8mm --size 16mm,8mm \
  --resolution 0.5mm -o teeth.vtp > /dev/null 2>&1 || exit 1
"$bin/rj-specimen" --shape box --size 10mm,5mm,7mm --rmin 0.4mm --seed 3 --joint teeth.vtp -q \
  --material "$material" -o specimen.vtp --summary specimen.json || exit 1
"$bin/rj-shear" specimen.vtp --normal-stress 1MPa --shear-displacement 0.02mm --rows 4 -q \
  -o run > /dev/null || exit 1
"$bin/rj-shear" specimen.vtp --normal-stress 2MPa --shear-displacement 0.02mm --rows 4 -q \
  -o run2 > /dev/null || exit 1
"$bin/rj-specimen" --shape cylinder --size 4mm,8mm --rmin 0.4mm --seed 3 -q \
  --material "$material" -o cylinder.vtp > /dev/null || exit 1

fail=0
# expect NAME DIR FILE COMMAND...: COMMAND must fail with one error line naming FILE (besides
# any warnings about the input), leaving DIR as it was.
expect() {
  local name=$1 dir=$2 file=$3
  shift 3
  local before
  before=$(ls -A "$dir")
  "$@" > /dev/null 2> err.txt
  local status=$?
  local lines
  lines=$(grep -c "error:" err.txt)
  if [ "$status" -eq 0 ]; then
    echo "FAIL $name: exit 0"; fail=1
  elif [ "$lines" -ne 1 ] || ! grep "error:" err.txt | grep -q "$file"; then
    echo "FAIL $name: stderr is not one error line naming $file:"; cat err.txt; fail=1
  elif [ "$(ls -A "$dir")" != "$before" ]; then
    echo "FAIL $name: left $(ls -A "$dir")"; fail=1
  else
    echo "ok   $name: $(grep "error:" err.txt)"
  fi
}

for dir in full ro; do
  expect "rj-import ($dir)" $dir $dir/surface.vtp \
    "$bin/rj-import" --synthetic sawtooth --angle 15deg --wavelength 8mm --size 40mm,40mm \
    --resolution 0.2mm -o $dir/surface.vtp
  expect "rj-specimen ($dir)" $dir $dir/s.vtp \
    "$bin/rj-specimen" --shape box --size 10mm,5mm,7mm --rmin 0.4mm --seed 3 -q \
    --material "$material" -o $dir/s.vtp --summary specimen2.json
  expect "rj-render ($dir)" $dir $dir/image.png \
    "$bin/rj-render" run/final.vtp -o $dir/image.png --width 1200 --height 900
  # The report is a folder: it appears whole or not at all.
  expect "rj-post ($dir)" $dir $dir/report \
    "$bin/rj-post" run run2 -o $dir/report
  # rj-calibrate's files are small: the disk is filled to the last block first.
  [ $dir = ro ] || dd if=/dev/zero of=full/filler bs=4k 2> /dev/null
  expect "rj-calibrate --test ($dir)" $dir $dir/ucs.csv \
    "$bin/rj-calibrate" --test ucs --specimen cylinder.vtp --csv $dir/ucs.csv --report ucs.json -q
  expect "rj-calibrate --report ($dir)" $dir $dir/ucs.json \
    "$bin/rj-calibrate" --test ucs --specimen cylinder.vtp --report $dir/ucs.json -q
  rm -f full/filler
done
# rj-shear: run.json fits the full disk, the final state does not. The run directory stays,
# resumable, with whole files only: no temporary, no final.vtp, no summary.json.
"$bin/rj-shear" specimen.vtp --normal-stress 1MPa --shear-displacement 0.02mm --rows 4 -q \
  -o full/run > /dev/null 2> err.txt
status=$?
if [ "$status" -ne 0 ] && [ "$(grep -c "error:" err.txt)" -eq 1 ] &&
  grep -q "cannot write full/run/final.vtp: No space left on device" err.txt &&
  [ -z "$(ls -A full/run | grep -e '\.tmp\.' -e final.vtp -e summary.json)" ]; then
  echo "ok   rj-shear (full): $(cat err.txt); left $(ls full/run | tr '\n' ' ')"
else
  echo "FAIL rj-shear (full): exit $status, left $(ls -A full/run | tr '\n' ' '):"; cat err.txt; fail=1
fi
rm -rf full/run
expect "rj-shear (ro)" ro ro/run \
  "$bin/rj-shear" specimen.vtp --normal-stress 1MPa --shear-displacement 0.02mm --rows 4 -q \
  -o ro/run
exit $fail
