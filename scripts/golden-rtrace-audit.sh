#!/bin/bash
# Regenerate the rtrace-rs goldens of fixtures/scenes-audit (the last differences
# checked between our renderer and the reference 6.0a rtrace: coincident surfaces,
# transparent BRTDfunc, mesh normals under transmitting materials). Each fixtures/golden/rtrace-audit/<name>.out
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
