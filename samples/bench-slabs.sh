#!/usr/bin/env bash
# One model across MPI ranks (docs/cluster.md, "One model across ranks: slabs"): rj-bench on
# the 20,000-particle packing timed three ways in turn: one process on one thread, one process
# on 2 threads, and 2 ranks of one thread each, each holding a slab of the model; then the same
# with neighbour builds (a faster compression). Prints the loop's wall_s of each run and the
# medians; the state files of the three are compared byte for byte.
# Usage: samples/bench-slabs.sh BIN_DIR [WORK_DIR] [ROUNDS]   (BIN_DIR of a -DROCKJOINT_MPI=ON build)
set -euo pipefail
bin=$(cd "$1" && pwd)
work=${2:-/tmp/rj-bench-slabs}
rounds=${3:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mkdir -p "$work" && cd "$work"
[ -f pack.vtp ] || "$bin/rj-bench" --particles 20000 --steps 1 --threads 1 -q --packing pack.vtp > /dev/null
wall() { grep -o '"wall_s":[0-9.]*' | cut -d: -f2; }
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
for strain in 1e-7 2e-6; do
  run=(--packing pack.vtp --steps 2000 --strain-per-step "$strain" -q)
  declare -A times=()
  for k in $(seq "$rounds"); do
    times[one]+="$(OMP_WAIT_POLICY=passive "$bin/rj-bench" "${run[@]}" --threads 1 --save one.vtp | wall) "
    times[threads]+="$("$bin/rj-bench" "${run[@]}" --threads 2 --save threads.vtp | wall) "
    times[ranks]+="$(mpirun -n 2 --bind-to none "$bin/rj-bench" "${run[@]}" --threads 1 \
      --save ranks.vtp | tee ranks.json | wall) "
    cmp -s one.vtp threads.vtp && cmp -s one.vtp ranks.vtp || { echo "the states differ"; exit 1; }
  done
  echo "strain per step $strain: $(grep -o '"neighbor_builds":[0-9]*' ranks.json)," \
    "$(grep -o '"halo_bytes_per_step":[0-9]*' ranks.json)"
  for c in one threads ranks; do
    echo "  $c: wall_s ${times[$c]}-> median $(echo "${times[$c]}" | tr ' ' '\n' | grep . | median)"
  done
done
