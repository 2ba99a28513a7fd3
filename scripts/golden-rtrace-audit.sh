#!/bin/bash
# Regenerate the rtrace-rs goldens of fixtures/scenes-audit (the last differences
# checked between our renderer and the reference 6.0a rtrace: coincident surfaces,
# transparent BRTDfunc, mesh normals under transmitting materials, mist with light
# sources, ray contributions in a medium). Each fixtures/golden/rtrace-audit/<name>.out
# has a <name>.cmd with the exact command.
source "$(dirname "$0")/lib/golden-env.sh"
S=fixtures/scenes-audit
G=fixtures/golden/rtrace-audit
# fixtures/scenes-mat2 for the mat2 mist scene's files
export RAYPATH=.:$S:fixtures/scenes-mat2:$RADIANCE_REF_LIB
mkdir -p "$G"
DET="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"

python3 $S/make_rays.py coincide > $S/coincide.rays
python3 $S/make_rays.py brtd > $S/brtd.rays
python3 $S/make_rays.py mirralt > $S/mirralt.rays
python3 $S/make_rays.py mesh > $S/mesh.rays
# each mist ray 300 times (srcscatter() samples its positions along the ray at random)
python3 $S/make_rays.py mistsrc 300 > $S/mistsrc.rays
python3 $S/make_rays.py mistrelay 300 > $S/mistrelay.rays
python3 $S/make_rays.py mistspot 300 > $S/mistspot.rays

# 6.0a's rayreject(): transparency, then the side hit, then the later modifier
rtrace_golden coincide_det "$S/coincide.rad" $S/coincide.rays "$DET -av .05 .05 .05 -ovm"
# 6.0a's istransp() of BRTDfunc: -i passes through one with specular transmission
rtrace_golden brtd_irrad "$S/brtdtrans.rad" $S/brtd.rays "$DET -i -av .05 .05 .05 -ov"
rtrace_golden brtd_det "$S/brtdtrans.rad" $S/brtd.rays "$DET -av .05 .05 .05 -ov"
# ... and m_mirror hands ambient rays to a transparent alternate (random ambient
# directions: compared as means of the 200 repeats)
rtrace_golden brtd_mirralt "$S/brtdtrans.rad" $S/mirralt.rays "-ab 1 -aa 0 -ad 512 -as 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8 -av 0 0 0 -ov"
# usesPhongSmoothing() on mesh hits: vertex normals bend transmitted rays unless the
# mesh's modifier is named "Phong"
rtrace_golden meshphong_det "$S/meshphong.rad" $S/mesh.rays "$DET -av .05 .05 .05 -ov"
# ... and on a mesh whose triangles take their materials from the mesh (obj2mesh -a):
# the half under a trans named "Phong" sees straight through, the other half does not
python3 - > $S/phongmat.obj <<'PY'
import math
n = 5
def z(x, y): return 0.15 * math.sin(2.1 * x + 0.3) * math.cos(1.7 * y)
def nrm(x, y):
    h = 1e-4
    dx = (z(x + h, y) - z(x - h, y)) / (2 * h); dy = (z(x, y + h) - z(x, y - h)) / (2 * h)
    l = math.sqrt(dx * dx + dy * dy + 1); return (-dx / l, -dy / l, 1 / l)
print("# bumpy 2 m x 2 m grid, vertex normals, materials Phong and clear (written by scripts/golden-rtrace-audit.sh)")
for j in range(n):
    for i in range(n):
        print("v %.6f %.6f %.6f" % (i * 0.5, j * 0.5, z(i * 0.5, j * 0.5)))
for j in range(n):
    for i in range(n):
        print("vn %.6f %.6f %.6f" % nrm(i * 0.5, j * 0.5))
cur = None
for j in range(n - 1):
    for i in range(n - 1):
        m = "Phong" if i < 2 else "clear"
        if m != cur:
            print("usemtl " + m); cur = m
        a = j * n + i + 1
        print("f %d//%d %d//%d %d//%d" % (a, a, a + 1, a + 1, a + n + 1, a + n + 1))
        print("f %d//%d %d//%d %d//%d" % (a, a, a + n + 1, a + n + 1, a + n, a + n))
PY
"$RADIANCE_REF_BIN/obj2mesh" -a $S/phongmats.rad $S/phongmat.obj $S/phongmat.rtm
rtrace_golden meshpseudo_det "$S/meshpseudo.rad" $S/mesh.rays "$DET -av .05 .05 .05 -ovm"
# ... and with the vertex normals of smooth.obj reversed (pointing against the triangles'
# own normals: raynormal()'s orientation fix)
python3 -c '
import sys
print("# fixtures/scenes-mesh/smooth.obj with its vertex normals reversed (written by scripts/golden-rtrace-audit.sh)")
for l in open(sys.argv[1]).read().splitlines()[1:]:
    w = l.split()
    print("vn %.6f %.6f %.6f" % tuple(-float(x) for x in w[1:]) if w and w[0] == "vn" else l)
' fixtures/scenes-mesh/smooth.obj > $S/flipnormals.obj
"$RADIANCE_REF_BIN/obj2mesh" $S/flipnormals.obj $S/flipnormals.rtm
sed 's|fixtures/scenes-mesh/smooth.rtm|fixtures/scenes-audit/flipnormals.rtm|' $S/meshphong.rad > $S/meshflip.rad
rtrace_golden meshflip_det "$S/meshflip.rad" $S/mesh.rays "$DET -av .05 .05 .05 -ovn"
# raycontrib(): -oV and -oW carry the primary ray's extinction by the medium (-me)
rtrace_golden mist_contrib "fixtures/scenes-mat2/mist.rad" fixtures/scenes-mat2/mist.rays "$DET -av .05 .05 .05 -me .02 .02 .03 -ma .5 .5 .5 -mg .3 -ovVW"
# srcscatter(): in-scattering of the sources a mist names (random sample positions:
# compared as means of the 300 repeats), one sample per ray (-ms 0) and up to 16 (-ms .1)
rtrace_golden mistsrc_ms0 "$S/mistsrc.rad" $S/mistsrc.rays "$DET -av .02 .02 .02 -ov"
rtrace_golden mistsrc_ms01 "$S/mistsrc.rad" $S/mistsrc.rays "$DET -av .02 .02 .02 -ms .1 -me .01 .01 .01 -ma .4 .4 .4 -ov"
# its distinct warnings (the unknown source of mist nofog)
sort -u "$tmp/err" > "$G/mistsrc_ms01.err"
# a mist naming a source seen in a mirror ("mir>lamp"): 6.0a looks the names up when a
# ray first meets the mist, which the virtual source pretest (-dp) does before it has
# made the virtual source (unknown then); without the pretest the name is found
rtrace_golden mistrelay_dp512 "$S/mistrelay.rad" $S/mistrelay.rays "$DET -av .02 .02 .02 -ms .1 -dp 512 -ov"
sort -u "$tmp/err" > "$G/mistrelay_dp512.err"
rtrace_golden mistrelay_dp0 "$S/mistrelay.rad" $S/mistrelay.rays "$DET -av .02 .02 .02 -ms .1 -dp 0 -ov"
sort -u "$tmp/err" > "$G/mistrelay_dp0.err"
# a mist naming a spotlight and an illum
rtrace_golden mistspot "$S/mistspot.rad" $S/mistspot.rays "$DET -av .02 .02 .02 -ms .1 -ov"
