#!/bin/bash
# Regenerate the rpict drawsources golden (fixtures/golden/rpict/pv_sun_vta_ps4.*) with the
# reference Radiance 6.0a: a 200x200 fisheye (no pixel jitter, so that the sample positions
# are rpict's own) with the 0.5-degree gensky sun in view, at
# rpict's default adaptive sampling (-ps 4), where only rpict's drawsources pass puts the
# sun into the picture. Run from the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
OUT=$PWD/fixtures/golden/rpict
mkdir -p "$OUT"
cd fixtures/scenes-rpict
"$R/oconv" sky_jun21_10h.rad skyenv.rad pv_array.rad > "$tmp/pv.oct"
name=pv_sun_vta_ps4
opts="-vta -vp -7.8 -0.1 6.6 -vd 0.652658 -0.109559 0.3 -vu 0 0 1 -vh 180 -vv 180 -x 200 -y 200 -pj 0"
# shellcheck disable=SC2086
"$R/rpict" $opts "$tmp/pv.oct" > "$OUT/$name.hdr"
{
  echo "# in fixtures/scenes-rpict, RAYPATH=.:\$RADIANCE_REF_LIB, Radiance 6.0a"
  echo "oconv sky_jun21_10h.rad skyenv.rad pv_array.rad > pv.oct"
  echo "rpict $opts pv.oct > $name.hdr"
  echo "scene: pv.oct"
  echo "options: $opts"
} > "$OUT/$name.cmd"
echo "golden $name done" >&2
