#!/bin/bash
# Resolution study: the granite calibrated at three particle sizes (rmin 1 mm, 0.6 mm, 0.4 mm;
# cylinders 15 particles across, 5 seeds each, as samples/calibrate-granite.sh), then every
# material tested at every resolution on 5 seeds the calibrations did not use (101-105),
# specimens made by rj-specimen at that resolution's calibration size, tested by
# rj-calibrate --test ucs. Prints the 3 x 3 table of mean UCS, E and nu (with sd).
# Usage: bash samples/resolution-study.sh [OUT_DIR]
# Cost: every cylinder has about 6,100 particles (a minute per genesis and UCS test on one
# core); 3 calibrations of 4-8 iterations x 5 seeds and 45 checks: 3-4 hours on one core.
# Threads: RJ_THREADS (default 1).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
out=${1:-/tmp/rj-resolution-study}
threads=${RJ_THREADS:-1}
mkdir -p "$out"
sizes="1mm 0.6mm 0.4mm"
for r in $sizes; do
  [ -f "$out/granite-$r.ini" ] && continue
  OMP_NUM_THREADS=$threads "$bin/rj-calibrate" --material "$here/granite.ini" \
    --target-ucs 142.5MPa --target-young 48.4GPa --target-poisson 0.25 --tolerance 1% \
    --max-iterations 8 --rmin "$r" --ratio 1.66 --seeds 5 --seed 1 --threads "$threads" -q \
    -o "$out/granite-$r.ini" --report "$out/granite-$r.json" > "$out/granite-$r.txt" || true
done
num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1"; }
printf "%-10s %-10s %16s %14s %14s\n" material tested_at UCS_MPa E_GPa nu
for m in $sizes; do
  for r in $sizes; do
    rows=$out/$m-at-$r.txt
    : > "$rows"
    mm=${r%mm}
    d=$(awk -v r="$mm" 'BEGIN { printf "%.6g", 15 * r * 2.66 }')
    for seed in 101 102 103 104 105; do
      s=$out/cyl-$m-at-$r-$seed
      OMP_NUM_THREADS=$threads "$bin/rj-specimen" --shape cylinder --size "${d}mm,$(awk -v d="$d" 'BEGIN { print 2 * d }')mm" \
        --rmin "$r" --ratio 1.66 --seed "$seed" --material "$out/granite-$m.ini" -q \
        -o "$s.vtp" --summary "$s.json" 2> /dev/null
      OMP_NUM_THREADS=$threads "$bin/rj-calibrate" --test ucs --specimen "$s.vtp" --report "$s-ucs.json" -q
      echo "$(num "$s-ucs.json" ucs_pa) $(num "$s-ucs.json" young_secant_pa) $(num "$s-ucs.json" poisson)" >> "$rows"
      rm -f "$s.vtp"
    done
    awk -v m="$m" -v r="$r" '{ n++; u[n] = $1; e[n] = $2; v[n] = $3; su += $1; se += $2; sv += $3 }
      END { mu = su / n; me = se / n; mv = sv / n
        for (k = 1; k <= n; k++) { du += (u[k] - mu)^2; de += (e[k] - me)^2; dv += (v[k] - mv)^2 }
        printf "%-10s %-10s %8.1f +- %4.1f %7.2f +- %4.2f %7.3f +- %5.3f\n", m, r, mu / 1e6,
          sqrt(du / (n - 1)) / 1e6, me / 1e9, sqrt(de / (n - 1)) / 1e9, mv, sqrt(dv / (n - 1)) }' "$rows"
  done
done | tee "$out/table.txt"
