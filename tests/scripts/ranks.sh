#!/usr/bin/env bash
# Series and seeds across MPI ranks give the files of one process, byte for byte; a build
# without MPI started as several processes refuses in one line.
# Usage: ranks.sh BIN_DIR WORK_DIR with|without
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$1
work=$2
mpi=$3
material=$here/../../samples/calibration/granite-calibrated.ini
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
check() { # what, command...
  local what=$1
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; fail=1; fi
}

if [ "$mpi" = without ]; then
  # What Open MPI's and Slurm's launchers set in each process.
  for var in OMPI_COMM_WORLD_SIZE PMI_SIZE; do
    env "$var=2" "$bin/rj-shear" --resume nowhere > out.txt 2> err.txt
    code=$?
    check "rj-shear with $var=2 exits 1" test "$code" = 1
    check "rj-shear says why" grep -q "^rj-shear: error: started as 2 processes, but this rockjoint is built without MPI" err.txt
    check "in one line" test "$(wc -l < err.txt)" = 1
  done
  env OMPI_COMM_WORLD_SIZE=2 "$bin/rj-calibrate" --test ucs > out.txt 2> err.txt
  check "rj-calibrate refuses too" grep -q "built without MPI" err.txt
  env OMPI_COMM_WORLD_SIZE=2 "$bin/rj-bench" --particles 100 -q > out.txt 2> err.txt
  check "rj-bench refuses too" grep -q "built without MPI" err.txt
  exit $fail
fi

# Open MPI refuses root unless told; two ranks on however many cores there are.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
mpirun=(mpirun -n 2)

"$bin/rj-import" --synthetic sawtooth --angle 15deg --wavelength 8mm --size 16mm,8mm \
  --resolution 0.5mm -o teeth.vtp > /dev/null 2>&1 || exit 1
"$bin/rj-specimen" --shape box --size 10mm,5mm,7mm --rmin 0.4mm --seed 3 --joint teeth.vtp -q \
  --material "$material" -o specimen.vtp > /dev/null || exit 1

# A series of three: rank 0 runs the first and third, rank 1 the second.
series=(specimen.vtp --normal-stress 1MPa,2MPa,4MPa --shear-displacement 0.05mm --rows 6 -q)
"$bin/rj-shear" "${series[@]}" -o one > /dev/null || exit 1
"${mpirun[@]}" "$bin/rj-shear" "${series[@]}" -o two > two.txt || { cat two.txt; exit 1; }
for f in run.json series.csv {1,2,4}MPa/{run.json,curve.csv,summary.json,final.vtp}; do
  check "series: $f identical on 2 ranks" cmp -s "one/$f" "two/$f"
done
check "series: the same files" diff <(cd one && find . | sort) <(cd two && find . | sort)

# Stopped on both ranks, then resumed under MPI: only the unfinished runs continue.
"${mpirun[@]}" "$bin/rj-shear" "${series[@]}" --stop-after 300 -o three > /dev/null 2>&1
ls three/*/checkpoint.json > /dev/null 2>&1
check "series: --stop-after leaves checkpoints" test $? = 0
"${mpirun[@]}" "$bin/rj-shear" --resume three -q > /dev/null || { echo "FAIL resume"; fail=1; }
for f in series.csv {1,2,4}MPa/{curve.csv,summary.json,final.vtp}; do
  check "resumed series: $f identical" cmp -s "one/$f" "three/$f"
done

# A trial's seeds: rank 0 tests seeds 1 and 3, rank 1 seed 2; the same calibration.
cal=(--material "$material" --target-ucs 142.5MPa --target-young 48.4GPa --target-poisson 0.25
  --seeds 3 --max-iterations 1 --rmin 0.8mm --diameter 16mm --threads 1 -q)
"$bin/rj-calibrate" "${cal[@]}" -o one.ini --report one.json > one.txt 2> one.err
one_code=$?
"${mpirun[@]}" "$bin/rj-calibrate" "${cal[@]}" -o two.ini --report two.json > two.txt 2> two.err
two_code=$?
# One iteration does not converge (3); every rank ends so, none cut short by the others.
check "calibration: the exit code of 1 process ($one_code) on 2 ranks ($two_code)" \
  test "$two_code" = "$one_code"
check "calibration: no rank was ended early" bash -c "! grep -q 'stopped by' two.err"
check "calibration: material file identical on 2 ranks" cmp -s one.ini two.ini
check "calibration: report identical on 2 ranks" cmp -s one.json two.json
check "calibration: printed rows identical" cmp -s one.txt two.txt

# One model cut into a slab per rank (solve/slab.hpp): a bonded compression fast enough to
# break bonds and build the lists again, on 1, 2 and 4 ranks (4 oversubscribe 2 cores), writes
# the same state file, byte for byte.
bench=(--particles 3000 --steps 3000 --strain-per-step 2e-6 --threads 1 -q --packing pack.vtp)
"$bin/rj-bench" --particles 3000 --steps 1 --threads 1 -q --packing pack.vtp > /dev/null || exit 1
"$bin/rj-bench" "${bench[@]}" --save slabs1.vtp > slabs1.json || exit 1
for n in 2 4; do
  mpirun -n $n "$bin/rj-bench" "${bench[@]}" --save slabs$n.vtp > slabs$n.json || exit 1
  check "slabs: $n ranks write the state of one process" cmp -s slabs1.vtp slabs$n.vtp
  check "slabs: $n ranks report themselves" grep -q "\"ranks\":$n" slabs$n.json
  for key in cracks neighbor_builds axial_stress_pa; do
    check "slabs: $key on $n ranks as in one process" \
      test "$(grep -o "\"$key\":[^,}]*" slabs1.json)" = "$(grep -o "\"$key\":[^,}]*" slabs$n.json)"
  done
done
check "slabs: the test breaks bonds" bash -c "! grep -q '\"cracks\":0,' slabs1.json"
check "slabs: the test builds the lists again" bash -c "! grep -q '\"neighbor_builds\":1,' slabs1.json"
exit $fail
