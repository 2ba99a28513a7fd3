#!/bin/bash
# Regenerate the rtrace-rs mesh and instance goldens from the reference Radiance:
# obj2mesh makes the .rtm files from our .obj fixtures, oconv the instanced octrees, and
# rtrace the outputs. Each fixtures/golden/rtrace-mesh/<name>.out has a <name>.cmd with the
# exact reference commands. Run from anywhere; paths are relative to the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
# lib/ for helvet.fnt (the reference install has no fonts)
export RAYPATH=.:$RADIANCE_REF_LIB:lib
S=fixtures/scenes-mesh
G=fixtures/golden/rtrace-mesh
mkdir -p "$G"
DET="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"

# the .obj meshes (written by this script; deterministic): a bumpy 2 m x 2 m grid of 32
# triangles with vertex normals and uv (smooth), without either (flat), with normals and
# two usemtl materials (twomat)
python3 - "$S" <<'PY'
import math, sys
d = sys.argv[1]
n = 5
def z(x, y): return 0.15*math.sin(2.1*x+0.3)*math.cos(1.7*y)
def nrm(x, y):
    h = 1e-4
    dx = (z(x+h, y)-z(x-h, y))/(2*h); dy = (z(x, y+h)-z(x, y-h))/(2*h)
    l = math.sqrt(dx*dx+dy*dy+1); return (-dx/l, -dy/l, 1/l)
def write(fn, normals, uv, mats):
    with open(f"{d}/{fn}", 'w') as f:
        f.write("# bumpy 2 m x 2 m grid of %d triangles (written for the rtrace-rs mesh goldens)\n" % (2*(n-1)**2))
        for j in range(n):
            for i in range(n):
                x, y = i*0.5, j*0.5
                f.write("v %.6f %.6f %.6f\n" % (x, y, z(x, y)))
        if normals:
            for j in range(n):
                for i in range(n):
                    f.write("vn %.6f %.6f %.6f\n" % nrm(i*0.5, j*0.5))
        if uv:
            for j in range(n):
                for i in range(n):
                    f.write("vt %.6f %.6f\n" % (i/(n-1), j/(n-1)))
        cur = None
        for j in range(n-1):
            for i in range(n-1):
                if mats:
                    m = mats[0] if i < 2 else mats[1]
                    if m != cur:
                        f.write("usemtl %s\n" % m); cur = m
                a = j*n+i+1
                def v(k):
                    if uv and normals: return "%d/%d/%d" % (k, k, k)
                    if normals: return "%d//%d" % (k, k)
                    if uv: return "%d/%d" % (k, k)
                    return str(k)
                f.write("f %s %s %s\n" % (v(a), v(a+1), v(a+n+1)))
                f.write("f %s %s %s\n" % (v(a), v(a+n+1), v(a+n)))
write('smooth.obj', True, True, None)
write('flat.obj', False, False, None)
write('twomat.obj', True, False, ['red', 'blue'])
PY

# data made by the reference tools (committed; see fixtures/scenes-mesh/SOURCES.md)
"$RADIANCE_REF_BIN/obj2mesh" $S/smooth.obj $S/smooth.rtm
"$RADIANCE_REF_BIN/obj2mesh" $S/flat.obj $S/flat.rtm
"$RADIANCE_REF_BIN/obj2mesh" -a $S/mats.rad $S/twomat.obj $S/twomat.rtm
"$RADIANCE_REF_BIN/obj2mesh" -a $S/patmats.rad $S/twomat.obj $S/patmesh.rtm
"$RADIANCE_REF_BIN/oconv" $S/sub.rad > $S/sub.oct
"$RADIANCE_REF_BIN/oconv" -f $S/sub.rad > $S/subf.oct
"$RADIANCE_REF_BIN/oconv" $S/patsub.rad > $S/patsub.oct
# nested instances: patmid.oct places patsub.oct and patmesh.rtm; textmid.oct textsub.oct
"$RADIANCE_REF_BIN/oconv" $S/patmid.rad > $S/patmid.oct
"$RADIANCE_REF_BIN/obj2mesh" -a $S/textmats.rad $S/twomat.obj $S/textmesh.rtm
"$RADIANCE_REF_BIN/oconv" $S/textsub.rad > $S/textsub.oct
"$RADIANCE_REF_BIN/oconv" $S/textmid.rad > $S/textmid.oct
# mirrors, prisms and lights inside an instance and a mesh (instance_relays, instance_lights)
"$RADIANCE_REF_BIN/oconv" $S/relays_sub.rad > $S/relays_sub.oct
"$RADIANCE_REF_BIN/obj2mesh" -a $S/relaymats.rad $S/twomat.obj $S/relaymesh.rtm
"$RADIANCE_REF_BIN/obj2mesh" -a $S/relaymats2.rad $S/twomat.obj $S/relaymesh2.rtm

# rays: a grid looking down on each mesh and a few slanted ones
python3 - "$S" <<'PY'
import sys, math
d = sys.argv[1]
def grid(fn, x0, x1, y0, y1, n, extra):
    with open(f"{d}/{fn}", "w") as f:
        for j in range(n):
            for i in range(n):
                x = x0 + (x1 - x0) * (i + 0.37) / n
                y = y0 + (y1 - y0) * (j + 0.61) / n
                f.write(f"{x:.5f} {y:.5f} 3 0 0 -1\n")
        for k in range(extra):
            a = 2 * math.pi * k / extra
            dx, dy, dz = 0.4 * math.cos(a), 0.4 * math.sin(a), -1
            l = math.sqrt(dx * dx + dy * dy + dz * dz)
            f.write(f"{(x0+x1)/2:.5f} {(y0+y1)/2:.5f} 3 {dx/l:.6f} {dy/l:.6f} {dz/l:.6f}\n")
grid("smooth.rays", 0, 2, 0, 2, 12, 16)
grid("flat_xf.rays", -0.2, 4.5, -0.2, 2.2, 14, 16)
grid("twomat.rays", 0, 2, 0, 5, 12, 16)
grid("instance.rays", -4.5, 4.5, -1.5, 4.5, 16, 16)
grid("patmesh.rays", -0.5, 4.5, -0.5, 3, 14, 8)
grid("instance_pat.rays", -4.5, 4.5, -1.5, 4.5, 16, 8)
grid("instance_nested.rays", -5, 6.5, -1.5, 6, 22, 8)
grid("instance_text.rays", -4.5, 5, -3.5, 4.7, 30, 8)
# text_spacing: rows across the four text lines, looking down
with open(f"{d}/text_spacing.rays", "w") as f:
    for k in range(4):
        for j in range(6):
            for i in range(200):
                f.write(f"{-1.5 + 0.025 * i:.5f} {2 * k + 1.48 - 0.5 * j / 6:.5f} 1 0 0 -1\n")
PY
python3 - "$S" <<'PY'
import sys, math
d = sys.argv[1]
# eye rays: a grid looking down on the floor, and fans from three eye points towards the
# mirrors, the panels, the instances and the mesh
with open(f"{d}/instance_relays.rays", "w") as f:
    n = 20
    for j in range(n):
        for i in range(n):
            x = -9.5 + 19 * (i + 0.37) / n
            y = -9.5 + 15.5 * (j + 0.61) / n
            f.write(f"{x:.5f} {y:.5f} 8 0 0 -1\n")
    eyes = [(0, -9, 1.6), (-8, -8, 2.5), (7, -3, 1.2)]
    targets = [(3.5, 4, 1.2), (-4, 1, 1.5), (-5, -5, 1), (5, -7, 0.3), (2.5, -2.5, 3), (-4.5, 0.5, 2.2), (2.5, 6, 3.2), (2, 1, 3.5)]
    for e in eyes:
        for t in targets:
            for k in range(12):
                a = 2 * math.pi * k / 12
                r = 0.02 + 0.03 * (k % 4)
                dx, dy, dz = t[0] - e[0], t[1] - e[1], t[2] - e[2]
                l = math.sqrt(dx * dx + dy * dy + dz * dz)
                dx, dy, dz = dx / l + r * math.cos(a), dy / l + r * math.sin(a), dz / l + r * math.sin(2 * a)
                l = math.sqrt(dx * dx + dy * dy + dz * dz)
                f.write(f"{e[0]} {e[1]} {e[2]} {dx/l:.6f} {dy/l:.6f} {dz/l:.6f}\n")
# -I points: a grid on the floor (normal up) and on the back wall (normal -y)
with open(f"{d}/instance_relays_irr.rays", "w") as f:
    n = 16
    for j in range(n):
        for i in range(n):
            x = -9.5 + 19 * (i + 0.37) / n
            y = -9.5 + 15.5 * (j + 0.61) / n
            f.write(f"{x:.5f} {y:.5f} 0.01 0 0 1\n")
    for j in range(4):
        for i in range(16):
            x = -9.5 + 19 * (i + 0.5) / 16
            z = 0.2 + 3.6 * (j + 0.5) / 4
            f.write(f"{x:.5f} 5.99 {z:.5f} 0 -1 0\n")
    # and under the canopy (normal down)
    for j in range(4):
        for i in range(8):
            f.write(f"{0.25 + 0.5 * i:.5f} {0.25 + 0.5 * j:.5f} 3.49 0 0 -1\n")
PY

# golden NAME SCENE "RTRACE OPTIONS"
golden() {
    local name=$1 scene=$2 opts=$3
    "$RADIANCE_REF_BIN/oconv" $scene > "$tmp/$name.oct"
    echo "oconv $scene > $name.oct; rtrace -h- $opts $name.oct < $S/$name.rays" > "$G/$name.cmd"
    "$RADIANCE_REF_BIN/rtrace" -h- $opts "$tmp/$name.oct" < "$S/$name.rays" > "$G/$name.out" 2> "$tmp/err"
    sort -u "$tmp/err" >&2
    echo "$name: $(wc -l < "$G/$name.out") records"
}
golden smooth $S/smooth.rad "$DET -ovnNcLpsmM"
golden flat_xf $S/flat_xf.rad "$DET -ovnNcLpsmM"
golden twomat $S/twomat.rad "$DET -ovnNcLpsmM"
golden instance $S/instance.rad "$DET -ovnNcLpsmM"
golden patmesh $S/patmesh.rad "$DET -ovnNcLpsmM"
golden instance_pat $S/instance_pat.rad "$DET -ovnNcLpsmM"
golden instance_nested $S/instance_nested.rad "$DET -ovnNcLpsmM"
golden instance_text $S/instance_text.rad "$DET -ovnNcLpsmM"

# golden_err NAME SCENE RAYS "RTRACE OPTIONS": as golden, with rays from $S/RAYS.rays and
# the reference's warnings (sorted, once each) in NAME.err
golden_err() {
    local name=$1 scene=$2 rays=$3 opts=$4
    "$RADIANCE_REF_BIN/oconv" $scene > "$tmp/$name.oct"
    echo "oconv $scene > $name.oct; rtrace -h- $opts $name.oct < $S/$rays.rays" > "$G/$name.cmd"
    "$RADIANCE_REF_BIN/rtrace" -h- $opts "$tmp/$name.oct" < "$S/$rays.rays" > "$G/$name.out" 2> "$tmp/err"
    sort -u "$tmp/err" > "$G/$name.err"
    echo "$name: $(wc -l < "$G/$name.out") records, $(wc -l < "$G/$name.err") warnings"
}
# relays and sources inside instances and a mesh are neither (marksources() and
# markvirtuals() scan only the scene's own surfaces), at -dr 0, 1 and 2, rays and -I
for dr in 0 1 2; do
    golden_err instance_relays_dr$dr $S/instance_relays.rad instance_relays "$DET -dr $dr -ovnNcLlpsmM"
    golden_err instance_relays_I_dr$dr $S/instance_relays.rad instance_relays_irr "$DET -dr $dr -I -ov"
done
golden_err instance_lights $S/instance_lights.rad instance_relays "$DET -dr 2 -ovnNcLlpsmM"
# text spacings that overflow font.c's shorts (lib/helvet.fnt along RAYPATH)
golden_err text_spacing $S/text_spacing.rad text_spacing "$DET -ov"
