#!/bin/bash
# Regenerate the rtrace-rs goldens for the materials, patterns and textures of
# fixtures/scenes-mat2 from the reference Radiance rtrace. Each golden
# fixtures/golden/rtrace-mat2/<name>.out has a <name>.cmd with the exact command; the
# *.err goldens hold the reference's error message for bad input scenes.
set -euo pipefail
cd "$(dirname "$0")/.."
eval "$(../shared/tools/radiance-ref)"
S=fixtures/scenes-mat2
G=fixtures/golden/rtrace-mat2
# lib/ for helvet.fnt (the reference install has no fonts)
export RAYPATH=.:$S:$RADIANCE_REF_LIB:lib
mkdir -p "$G"
DET="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# the test picture for colorpict (8 x 6, a coloured checker)
[ -f $S/check.hdr ] || "$RADIANCE_REF_BIN/pcomb" -x 8 -y 6 -e 'ro=if(x-4,.9,.2);go=if(y-3,.8,.1)+.01*x;bo=.1+.1*y' > $S/check.hdr
python3 $S/make_rays.py > $S/mat2.rays
python3 $S/make_rays.py aniso > $S/aniso.rays
python3 $S/make_rays.py text > $S/text.rays
python3 $S/make_rays.py mist > $S/mist.rays
python3 $S/make_rays.py anti > $S/anti.rays

# golden NAME "SCENE FILES" RAYS "RTRACE OPTIONS"
golden() {
    local name=$1 scene=$2 rays=$3 opts=$4
    "$RADIANCE_REF_BIN/oconv" $scene > "$tmp/$name.oct"
    echo "oconv $scene > $name.oct; rtrace -h- $opts $name.oct < $rays" > "$G/$name.cmd"
    "$RADIANCE_REF_BIN/rtrace" -h- $opts "$tmp/$name.oct" < "$rays" > "$G/$name.out" 2> "$tmp/err"; sort -u "$tmp/err" >&2
    echo "$name: $(wc -l < "$G/$name.out") records"
}

golden mat2_det "$S/mat2.rad" $S/mat2.rays "$DET -av 0.05 0.05 0.05 -ov"
golden mat2_refl "$S/mat2.rad" $S/mat2.rays "$DET -av 0.05 0.05 0.05 -orxRX"
golden mat2_back "$S/mat2.rad" $S/mat2.rays "$DET -bv- -av 0.05 0.05 0.05 -ov"
golden aniso_det "$S/aniso.rad" $S/aniso.rays "$DET -av 0.05 0.05 0.05 -ov"
golden aniso_refl "$S/aniso.rad" $S/aniso.rays "$DET -av 0.05 0.05 0.05 -orxRX"
golden text_det "$S/text.rad" $S/text.rays "$DET -av 0.05 0.05 0.05 -ov"
golden mist_det "$S/mist.rad" $S/mist.rays "$DET -av 0.05 0.05 0.05 -ov"
golden mist_refl "$S/mist.rad" $S/mist.rays "$DET -av 0.05 0.05 0.05 -me .02 .02 .03 -ma .5 .5 .5 -mg .3 -orxRX"
golden anti_det "$S/anti.rad" $S/anti.rays "$DET -av 0.05 0.05 0.05 -ovrx"
golden anti_first_det "$S/anti_first.rad" $S/anti.rays "$DET -av 0.05 0.05 0.05 -ovrx"
