#!/usr/bin/env bash
# Writes the seed inputs of each harness into tests/fuzz/corpus/NAME/ (small valid files of
# every form the readers take), from which scripts/fuzz.sh starts. Needs the normal build
# (build/bin) and python3. The first byte of a seed is the harness's selector where it has one.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin
c=tests/fuzz/corpus
mkdir -p $c/quantity $c/material $c/curve $c/mesh $c/vtp
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# quantity: dimension index byte (0 dimensionless ... 8 force), then the text.
i=0
for q in "0.5" "12%" "2mm,0.5cm,1um" "5MPa" "30deg" "2GPa/m" "0.1mm/s" "1.5ms" "2.65g/cm3" "3kN"; do
  d=$(( i < 9 ? i : 2 ))
  printf "\\x$(printf %02x $d)%s" "$q" > $c/quantity/seed-$i
  i=$((i + 1))
done

# material: the shipped files.
cp samples/granite.ini $c/material/seed-granite.ini
cp samples/calibration/granite-calibrated.ini $c/material/seed-granite-calibrated.ini
cp tests/data/granite-brazilian.ini $c/material/seed-granite-brazilian.ini

# curve: a short shear run's curve.csv ('0') and summary.json ('1'), from a tiny specimen.
$bin/rj-import --synthetic sawtooth --angle 15deg --wavelength 5mm --size 8mm,6mm \
  --resolution 1mm -o $work/saw.vtp > /dev/null 2>&1
$bin/rj-specimen --shape box --size 5mm,4mm,5mm --rmin 0.4mm --seed 1 \
  --material samples/calibration/granite-calibrated.ini --joint $work/saw.vtp -q -o $work/spec.vtp > /dev/null
$bin/rj-shear $work/spec.vtp --normal-stress 1MPa --shear-displacement 0.05mm --rows 8 -q \
  -o $work/run > /dev/null
{ printf 0; cat $work/run/curve.csv; } > $c/curve/seed-curve
{ printf 1; cat $work/run/summary.json; } > $c/curve/seed-summary

# vtp: the tiny specimen's state and the surface, without their checksums (a mutated file would
# otherwise be refused before anything past the checksum is read), compressed and raw.
strip() { sed -E 's#<DataArray type="UInt64" Name="rj_checksum"[^<]*</DataArray>##' "$1"; }
strip $work/spec.vtp > $c/vtp/seed-state.vtp
strip $work/saw.vtp > $c/vtp/seed-surface.vtp
$bin/rj-import --synthetic planar --size 2mm,2mm --resolution 1mm -o $work/plane.vtp > /dev/null 2>&1
strip $work/plane.vtp > $c/vtp/seed-plane.vtp

# mesh: one small height field (a 3 x 3 grid, 8 triangles) in each format; selector byte
# '0' .stl, '1' .ply, '2' .obj, '3' .off.
python3 - "$c/mesh" <<'PY'
import struct, sys
out = sys.argv[1]
v = [(x, y, 0.1 * ((x * 7 + y * 3) % 5)) for y in range(3) for x in range(3)]
t = []
for y in range(2):
    for x in range(2):
        a = y * 3 + x
        t += [(a, a + 1, a + 4), (a, a + 4, a + 3)]
def normal(f):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = (v[k] for k in f)
    u, w = (bx - ax, by - ay, bz - az), (cx - ax, cy - ay, cz - az)
    return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
s = "solid seed\n"
for f in t:
    s += "facet normal %g %g %g\n outer loop\n" % normal(f)
    s += "".join("  vertex %g %g %g\n" % v[k] for k in f) + " endloop\nendfacet\n"
open(out + "/seed-ascii-stl", "wb").write(b"0" + (s + "endsolid seed\n").encode())
b = bytearray(b"seed binary stl".ljust(80, b" ")) + struct.pack("<I", len(t))
for f in t:
    b += struct.pack("<3f", *normal(f)) + b"".join(struct.pack("<3f", *v[k]) for k in f) + b"\0\0"
open(out + "/seed-binary-stl", "wb").write(b"0" + bytes(b))
head = "ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" \
       "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
s = head % ("ascii", len(v), len(t)) + "".join("%g %g %g\n" % p for p in v) + \
    "".join("3 %d %d %d\n" % f for f in t)
open(out + "/seed-ascii-ply", "wb").write(b"1" + s.encode())
b = (head % ("binary_little_endian", len(v), len(t))).encode()
b += b"".join(struct.pack("<3f", *p) for p in v) + b"".join(struct.pack("<B3i", 3, *f) for f in t)
open(out + "/seed-binary-ply", "wb").write(b"1" + b)
s = "# seed\n" + "".join("v %g %g %g\n" % p for p in v) + "".join("f %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1) for f in t)
open(out + "/seed-obj", "wb").write(b"2" + s.encode())
s = "OFF\n%d %d 0\n" % (len(v), len(t)) + "".join("%g %g %g\n" % p for p in v) + "".join("3 %d %d %d\n" % f for f in t)
open(out + "/seed-off", "wb").write(b"3" + s.encode())
PY
ls -l $c/*/ | awk 'NF > 5 { n++; s += $5 } END { printf "make-seeds: %d seeds, %d bytes\n", n, s }'
