#!/bin/bash
# Regenerate the rpict drawsources goldens (fixtures/golden/rpict/pv_sun_vta_ps4.*, pv_sun_edge*.*) with the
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

# The sun's outline at pixel-row edges (issue 17): 384 x 384 -vta fisheyes of the PV
# array at -ps 1 -pj 0, each row drawn by its own drawsources() call. The reference is
# built with reciprocal math: its drawsources() tests `(double)ymax/vres < y` as
# `ymax*(1/vres) < y`, and 209*(1/384) is one unit in the last place below 209/384, so
# where the outline's top corner pokes into row 209 (174 from the top) alone, the
# vertices clipped to that row's lower edge reset ymax to 208 and 6.0a leaves the row
# undrawn (sun_edge0 and sun_edge3); sun_edge6's outline has two vertices there, the last
# of them the corner, and the row is drawn.
edge_opts="-vta -vp -7.8 -0.1 6.6 -vd -0.605007 -0.793167 -0.069662 -vu 0.320 -0.037 1 -vh 180 -vv 180 -x 384 -y 384 -ps 1 -pj 0 -dj 0 -ds 0 -ss 0 -ab 0"
for k in 0 3 6; do
    name=pv_sun_edge$k
    "$R/oconv" "sun_edge$k.rad" skyenv_uniform.rad pv_array.rad > "$tmp/edge$k.oct"
    # shellcheck disable=SC2086
    "$R/rpict" $edge_opts "$tmp/edge$k.oct" > "$OUT/$name.hdr"
    {
        echo "# in fixtures/scenes-rpict, RAYPATH=.:\$RADIANCE_REF_LIB, Radiance 6.0a"
        echo "oconv sun_edge$k.rad skyenv_uniform.rad pv_array.rad > pv_edge$k.oct"
        echo "rpict $edge_opts pv_edge$k.oct > $name.hdr"
        echo "scene: pv_edge$k.oct"
        echo "options: $edge_opts"
    } > "$OUT/$name.cmd"
    echo "golden $name done" >&2
done
