#!/bin/bash
# Regenerate the annual-glare goldens (fixtures/golden/annual-glare/) with the reference
# Radiance 6.0a: for a few moments of the study year, the study's view rendered the Radiance
# way (reference gensky + oconv + rpict -ab 0, no jitter), NAME.hdr, with NAME.cmd holding the
# exact commands and NAME.sky.rad the reference gensky output. The test
# (crates/annual-glare/tests/study.rs) counts the solid angle over 30,000 cd/m2 of each
# picture with the study's pixel solid angles and compares it with the study's own step.
# Run from the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
OUT=$PWD/fixtures/golden/annual-glare
mkdir -p "$OUT"
cd fixtures/annual
TMP=$tmp

SITE="-a 40 -o 105 -m 105"
# the study's views: west of the array and above it, looking at it (perspective and fisheye)
VP="-vtv -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 50 -vv 50"
VF="-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180"
OPTS="-ab 0 -dj 0 -ps 1 -pj 0"
# name | month day hour | view | resolution
GOLDENS=(
  "vtv_0321_0800|3 21 8|$VP|-x 96 -y 96"
  "vtv_0415_0810|4 15 8.1666666667|$VP|-x 96 -y 96"
  "vtv_0820_0750|8 20 7.8333333333|$VP|-x 96 -y 96"
  "vtv_1020_0720|10 20 7.3333333333|$VP|-x 96 -y 96"
  "vta_0321_0800|3 21 8|$VF|-x 128 -y 128"
)
for g in "${GOLDENS[@]}"; do
  IFS='|' read -r name when view res <<< "$g"
  "$R/gensky" $when $SITE +s > "$OUT/$name.sky.rad"
  "$R/oconv" "$OUT/$name.sky.rad" skyenv.rad pv_array.rad > "$TMP/$name.oct"
  "$R/rpict" $OPTS $view $res "$TMP/$name.oct" > "$OUT/$name.hdr"
  {
    echo "gensky: gensky $when $SITE +s"
    echo "oconv: oconv $name.sky.rad skyenv.rad pv_array.rad"
    echo "rpict: rpict $OPTS $view $res $name.oct"
    echo "when: $when"
    echo "view: $view"
    echo "resolution: $res"
  } > "$OUT/$name.cmd"
  echo "$name done" >&2
done
