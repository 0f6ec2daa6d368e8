#!/usr/bin/env bash
# rj-bench beside YADE JCFpm in one run on one machine: the same kind of 20,000-particle bonded
# packing compressed uniaxially, timed in turn (rj-bench, YADE, rj-bench, ...) so that both see
# the same load, with the medians and their ratio at the end. Absolute figures on a shared
# machine move by tens of percent from run to run; the ratio of neighbouring runs moves less.
#
# Usage: bash samples/bench-peers.sh PEERS_DIR [THREADS] [RUNS]
#   PEERS_DIR  a folder holding run_yade_quick.sh (a YADE JCFpm harness that prints one JSON
#              line with particle_steps_per_s); YADE itself comes from Debian's yade package,
#              installed here when missing
#   THREADS    threads of each program (default 2), RUNS runs of each (default 3)
# rj-bench's packing is made once and kept in out/bench-peers/ (its genesis is not timed).
set -euo pipefail
cd "$(dirname "$0")/.."
peers=${1:?usage: bench-peers.sh PEERS_DIR [THREADS] [RUNS]}
threads=${2:-2}
runs=${3:-3}
[ -f "$peers/run_yade_quick.sh" ] ||
  { echo "bench-peers: no run_yade_quick.sh in $peers" >&2; exit 2; }
[ -x build/bin/rj-bench ] || bash scripts/build.sh
command -v yade > /dev/null || bash scripts/install-deps.sh yade
out=out/bench-peers
mkdir -p "$out"

rate() { sed -n 's/.*"particle_steps_per_s": *\([0-9.eE+-]*\).*/\1/p' | tail -1; }
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
ours=()
theirs=()
ratios=()
for k in $(seq 1 "$runs"); do
  r=$(build/bin/rj-bench --particles 20000 --threads "$threads" --packing "$out/packing.vtp" -q | rate)
  y=$(bash "$peers/run_yade_quick.sh" "$threads" | rate)
  [ -n "$r" ] && [ -n "$y" ] || { echo "bench-peers: run $k printed no rate" >&2; exit 1; }
  echo "run $k: rj-bench $r, YADE JCFpm $y particle-steps/s, load average $(cut -d' ' -f1-3 /proc/loadavg)"
  ours+=("$r")
  theirs+=("$y")
  ratios+=("$(awk -v r="$r" -v y="$y" 'BEGIN { print r / y }')")
done
r=$(printf '%s\n' "${ours[@]}" | median)
y=$(printf '%s\n' "${theirs[@]}" | median)
q=$(printf '%s\n' "${ratios[@]}" | median)
awk -v r="$r" -v y="$y" -v q="$q" -v t="$threads" -v n="$runs" 'BEGIN {
  printf "medians of %d runs on %d threads: rj-bench %.3g, YADE JCFpm %.3g particle-steps/s; median ratio of the runs %.1fx\n",
    n, t, r, y, q }'
