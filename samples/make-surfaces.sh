#!/usr/bin/env bash
# Regenerates the sample joint surfaces in samples/surfaces/ with rj-import --synthetic, each in
# a different output format, with its JSON report beside it. Then re-imports one of them as a
# "scan" would be (a file without units) to show the conditioning path.
#   samples/make-surfaces.sh [path/to/rj-import]     (default: build/bin/rj-import)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
import="$(realpath -m "${1:-${RJ_IMPORT:-$here/../build/bin/rj-import}}")"
[ -x "$import" ] || { echo "make-surfaces: $import not found: build first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$here/surfaces"
# Relative names, so that the reports do not carry this machine's paths.
cd "$here/surfaces"
out=.

# 40 mm x 40 mm, small enough to commit (the whole folder stays under 200 KB).
"$import" --synthetic planar --size 40mm,40mm --resolution 5mm \
  -o "$out/planar.vtp" --report "$out/planar.json"
# Patton's saw-tooth: Z2 = tan 20° = 0.364 along x, 0 across.
"$import" --synthetic sawtooth --angle 20deg --wavelength 10mm --size 40mm,40mm --resolution 2.5mm \
  -o "$out/sawtooth-20deg.stl" --report "$out/sawtooth-20deg.json"
# Ratchet: faces +x at 15°, vertical backs face -x.
"$import" --synthetic sawtooth --asymmetric --angle 15deg --wavelength 10mm --size 40mm,40mm \
  --resolution 2.5mm -o "$out/ratchet-15deg.ply" --report "$out/ratchet-15deg.json"
# Sinusoid of amplitude 1 mm, wavelength 20 mm: rms slope 2π·1/20/√2 = 0.222 (0.216 for the
# chords of a 2.5 mm mesh).
"$import" --synthetic sinusoid --amplitude 1mm --wavelength 20mm --size 40mm,40mm --resolution 2.5mm \
  -o "$out/sinusoid.obj" --report "$out/sinusoid.json"
# Self-affine rough joint, H = 0.8, Rq = 0.5 mm.
"$import" --synthetic fractal --hurst 0.8 --rms 0.5mm --seed 42 --size 40mm,40mm --resolution 2mm \
  -o "$out/fractal-H0.8.stl" --report "$out/fractal-H0.8.json"
# The fractal as a scan in millimetres would arrive: re-import, condition and measure it.
"$import" "$out/fractal-H0.8.stl" --units m --crop 30mm,30mm --sampling 1mm \
  -o "$out/fractal-H0.8-cropped.vtp" --report "$out/fractal-H0.8-cropped.json"
du -ch ./* | tail -1 >&2
