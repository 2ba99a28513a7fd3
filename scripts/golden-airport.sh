#!/bin/bash
# Regenerate the airport goldens (fixtures/golden/airport/) with the reference Radiance 6.0a:
# the airport case study's design (fixtures/airport) seen from the tower's eye point,
# rendered the Radiance way at moments of the year (reference gensky + oconv + rpict -ab 0,
# no jitter): NAME.hdr, NAME.cmd with the exact commands. crates/annual-glare/tests/airport.rs
# counts the solid angle over 30,000 cd/m2 of each picture and compares it with the study's
# step. The view is a perspective toward the array (more pixels on the panels than the
# study's fisheye at the same cost). Run from the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
OUT=$PWD/fixtures/golden/airport
mkdir -p "$OUT"
cd fixtures/airport
TMP=$tmp
SITE="-a 42.93 -o 71.44 -m 75"
VIEW="-vtv -vp -150 5 41.6 -vd 1 0 -0.16 -vu 0 0 1 -vh 70 -vv 35"
RES="-x 280 -y 140"
OPTS="-ab 0 -dj 0 -ps 1 -pj 0"
SCENE="materials.rad pv_material.rad site.rad pv_array.rad"
# name | month day hour (standard time, decimal)
MOMENTS=(
  "m0301_0700|3 1 7"
  "m0410_0620|4 10 6.3333333333"
  "m0615_0600|6 15 6"
  "m0720_0620|7 20 6.3333333333"
  "m0830_0700|8 30 7"
  "m1015_0720|10 15 7.3333333333"
  "m1215_0800|12 15 8"
  "m0621_1200|6 21 12"
)
for m in "${MOMENTS[@]}"; do
  IFS='|' read -r name when <<< "$m"
  "$R/gensky" $when $SITE +s > "$TMP/sky.rad"
  "$R/oconv" "$TMP/sky.rad" skyenv.rad $SCENE > "$TMP/$name.oct"
  "$R/rpict" $OPTS $VIEW $RES "$TMP/$name.oct" > "$OUT/$name.hdr"
  {
    echo "gensky: gensky $when $SITE +s"
    echo "oconv: oconv sky.rad skyenv.rad $SCENE"
    echo "rpict: rpict $OPTS $VIEW $RES $name.oct"
    echo "when: $when"
    echo "view: $VIEW"
    echo "resolution: $RES"
  } > "$OUT/$name.cmd"
  echo "$name done" >&2
done
