#!/bin/bash
# Checks a calibrated material as a user gets it: fresh cylinders made by rj-specimen at the
# material's own resolution and size (its [calibration] section), each tested by
# rj-calibrate --test ucs; prints every seed's UCS, E and nu, their mean and sd, and the
# mean's error against the calibration's targets.
# Usage: bash samples/check-calibration.sh MATERIAL.ini FIRST_SEED COUNT [OUT_DIR]
#   e.g. seeds 1-5 (the calibration's own) and 101-105 (seeds it did not use):
#   bash samples/check-calibration.sh samples/calibration/granite-calibrated.ini 101 5
# About a minute per seed at 15 particles across on one core. Threads: OMP_NUM_THREADS.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RJ_BIN:-$here/../build/bin}
mat=$1
first=$2
count=$3
out=${4:-/tmp/rj-check-$(basename "$mat" .ini)}
mkdir -p "$out"
# A value of the [calibration] section.
cal() { sed -n '/^\[calibration\]/,/^\[/p' "$mat" | sed -n "s/^$1 *= *//p" | head -1; }
num() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1"; }
rmin=$(cal rmin)
ratio=$(cal ratio)
d=$(cal diameter)
h=$(cal height)
[ -n "$rmin" ] || { echo "check-calibration: $mat has no [calibration] section" >&2; exit 1; }
printf "%-6s %9s %10s %8s %7s\n" seed particles UCS_MPa E_GPa nu
rows=$out/rows.txt
: > "$rows"
for seed in $(seq "$first" $((first + count - 1))); do
  "$bin/rj-specimen" --shape cylinder --size "$d,$h" --rmin "$rmin" --ratio "$ratio" \
    --seed "$seed" --material "$mat" -q -o "$out/cyl-$seed.vtp" --summary "$out/cyl-$seed.json"
  "$bin/rj-calibrate" --test ucs --specimen "$out/cyl-$seed.vtp" --report "$out/ucs-$seed.json" -q
  echo "$seed $(num "$out/cyl-$seed.json" particles) $(num "$out/ucs-$seed.json" ucs_pa)" \
    "$(num "$out/ucs-$seed.json" young_secant_pa) $(num "$out/ucs-$seed.json" poisson)" >> "$rows"
  tail -1 "$rows" | awk '{ printf "%-6s %9d %10.2f %8.2f %7.4f\n", $1, $2, $3 / 1e6, $4 / 1e9, $5 }'
done
awk -v tu="$(cal target_ucs)" -v te="$(cal target_young)" -v tn="$(cal target_poisson)" '
  { n++; u[n] = $3; e[n] = $4; v[n] = $5; su += $3; se += $4; sv += $5 }
  END {
    mu = su / n; me = se / n; mv = sv / n
    for (k = 1; k <= n; k++) { du += (u[k] - mu)^2; de += (e[k] - me)^2; dv += (v[k] - mv)^2
      w = (u[k] - tu) / tu; if (w < 0) w = -w; if (w > worst) worst = w }
    sd = (n > 1) ? n - 1 : 1
    printf "%-6s %9s %10.2f %8.2f %7.4f\n", "mean", "", mu / 1e6, me / 1e9, mv
    printf "%-6s %9s %10.2f %8.2f %7.4f\n", "sd", "", sqrt(du / sd) / 1e6, sqrt(de / sd) / 1e9, sqrt(dv / sd)
    printf "mean against the targets: UCS %+.2f%%, E %+.2f%%, nu %+.4f; worst seed UCS %.2f%% off\n",
      100 * (mu - tu) / tu, 100 * (me - te) / te, mv - tn, 100 * worst }' "$rows"
