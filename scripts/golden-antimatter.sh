#!/bin/bash
# The antimatter-portal golden (fixtures/golden/antimatter): the mirror scene of Radiance's
# test suite (test/renders/mirror.rif: walls, a portal cut by antimatter whose cap is the
# wall's material, a glass pane in it, a dielectric cube with a bubble, a mirror), frozen by
# the reference's xform into one file with the sunset sky replaced by a uniform glow (its
# picture is not in every mirror of the suite), and rtrace -ab 0 of fisheye view rays of
# test/renders/fish.vf whose paths refract through the cube and go through the portal.
source "$(dirname "$0")/lib/golden-env.sh"
SRC=${RADIANCE_SRC:-/work/radiance-src}/test/renders
S=fixtures/scenes-antimatter
G=fixtures/golden/antimatter
mkdir -p "$S" "$G"
export RAYPATH=.:$RADIANCE_REF_LIB
(cd "$SRC" && export PATH=$RADIANCE_REF_BIN:$PATH &&
    { echo "# frozen by scripts/golden-antimatter.sh from Radiance's test/renders (mirror.rif)"
      xform basic.mat diorama_walls.rad closed_end.rad front_cap.rad glass_pane.rad \
        antimatter_portal.rad bubble_in_cube.rad mirror.rad
      printf 'void glow sky_glow\n0\n0\n4 3 3 3 0\n\nsky_glow source west_sky\n0\n0\n4 -1 0 0 180\n'
    } > "$OLDPWD/$S/mirror_portal.rad")
# the rays: every 64th view ray of a 255 x 248 fisheye, and those whose paths run through
# the cube and the portal (pixels 31032 31667 31761 ... of the view, found by comparing)
"$RADIANCE_REF_BIN/vwrays" -fa -vf "$SRC/fish.vf" -x 255 -y 248 |
    awk '$4 != 0 || $5 != 0 || $6 != 0' > "$tmp/all.rays"
awk 'NR % 64 == 1' "$tmp/all.rays" > "$S/mirror_portal.rays"
for n in 31032 31667 31761 31762 32016 32262 34584 34865 35067 35335 35593 35846 35847 35848 35849; do sed -n "${n}p" "$tmp/all.rays"; done >> "$S/mirror_portal.rays"
OPTS="-ab 0 -av .022 .022 .022 -lr 8 -lw 1e-4 -dj 0 -ds 0 -ss 0 -ov"
"$RADIANCE_REF_BIN/oconv" "$S/mirror_portal.rad" > "$tmp/m.oct"
"$RADIANCE_REF_BIN/rtrace" -h $OPTS "$tmp/m.oct" < "$S/mirror_portal.rays" > "$G/mirror_portal.out"
echo "rtrace -h $OPTS mirror_portal.rad < mirror_portal.rays" > "$G/mirror_portal.cmd"
echo "mirror_portal: $(wc -l < "$G/mirror_portal.out") records"
