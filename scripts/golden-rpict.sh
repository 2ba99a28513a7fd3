#!/bin/bash
# Regenerate the rpict goldens (fixtures/golden/rpict/) with the reference Radiance 6.0a.
# Each golden NAME has: NAME.hdr (reference rpict picture), NAME_128.hdr (the same reduced
# by the reference `pfilt -1 -r 1 -x 128 -y 128 -pa 1`, Radiance's test/renders/Makefile
# reduction), and NAME.cmd (the exact commands). Run from the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
OUT=$PWD/fixtures/golden/rpict
mkdir -p "$OUT"
cd fixtures/scenes-rpict

"$R/oconv" materials.rad > "$tmp/materials.oct"
"$R/oconv" sky_jun21_10h.rad skyenv.rad room.rad > "$tmp/room.oct"
"$R/oconv" sky_jun21_10h.rad skyenv.rad pv_array.rad > "$tmp/pv.oct"
"$R/oconv" sun_jun21_10h.rad skyenv_uniform.rad room.rad > "$tmp/room_u.oct"
"$R/oconv" sun_jun21_10h.rad skyenv_uniform.rad pv_array.rad > "$tmp/pv_u.oct"

# name | octree (its scene files, for our rpict) | rpict options
VMAT="-vp 0 -3 2 -vd 0 1 -0.3 -vu 0 0 1 -vh 60 -vv 45"
VROOM="-vp 1 2.5 1.2 -vd 1 0 0 -vu 0 0 1 -vh 70 -vv 50"
VROOMH="-vth -vp 2 2.5 1.5 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180"
VPV="-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180"
VPVP="-vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 60 -vv 60"
NOJIT="-ps 1 -pj 0 -dj 0 -ds 0 -ss 0 -dr 0"
GOLDENS=(
  "materials_ab0|materials.oct|$VMAT -x 256 -y 256 $NOJIT"
  "materials_ab0_ps4|materials.oct|$VMAT -x 256 -y 256 -dr 0"
  "materials_ab1_mc|materials.oct|$VMAT -x 256 -y 256 -dr 0 -ab 1 -aa 0 -ad 512 -as 0"
  "room_ab0|room.oct|$VROOM -x 256 -y 256 $NOJIT"
  "room_ab2_cache|room.oct|$VROOM -x 256 -y 256 -ab 2 -aa 0.1 -ad 512 -as 128 -ar 64"
  "room_vth_ab1_mc|room.oct|$VROOMH -x 256 -y 256 -ab 1 -aa 0 -ad 512 -as 0"
  "pv_vta_ab0|pv.oct|$VPV -x 400 -y 400 $NOJIT"
  "pv_vta_ab1|pv.oct|$VPV -x 400 -y 400 -ps 1 -pj 0 -ab 1 -aa 0.1 -ad 512 -as 128"
  "pv_vtv_ab0|pv.oct|$VPVP -x 256 -y 256 $NOJIT"
  "room_u_ab0|room_u.oct|$VROOM -x 256 -y 256 $NOJIT"
  "room_u_ab1_mc|room_u.oct|$VROOM -x 256 -y 256 -ab 1 -aa 0 -ad 512 -as 0"
  "room_u_ab2_cache|room_u.oct|$VROOM -x 256 -y 256 -ab 2 -aa 0.1 -ad 512 -as 128 -ar 64"
  "room_u_vth_ab1|room_u.oct|$VROOMH -x 256 -y 256 -ab 1 -aa 0.1 -ad 512 -as 128"
  "pv_u_vta_ab0|pv_u.oct|$VPV -x 400 -y 400 $NOJIT"
  "pv_u_vta_ab1|pv_u.oct|$VPV -x 400 -y 400 -ps 1 -pj 0 -ab 1 -aa 0.1 -ad 512 -as 128"
  "pv_u_vta_ab1_mc|pv_u.oct|$VPV -x 400 -y 400 -ps 1 -pj 0 -ab 1 -aa 0 -ad 256 -as 0"
)
ONLY=${1:-}
for g in "${GOLDENS[@]}"; do
  IFS='|' read -r name oct opts <<< "$g"
  if [ -n "$ONLY" ] && [[ $name != $ONLY ]]; then continue; fi
  # shellcheck disable=SC2086
  "$R/rpict" $opts "$tmp/$oct" > "$OUT/$name.hdr"
  "$R/pfilt" -1 -r 1 -x 128 -y 128 -pa 1 "$OUT/$name.hdr" > "$OUT/${name}_128.hdr"
  {
    echo "# in fixtures/scenes-rpict, RAYPATH=.:\$RADIANCE_REF_LIB, Radiance 6.0a"
    case $oct in
      materials.oct) echo "oconv materials.rad > materials.oct" ;;
      room.oct) echo "oconv sky_jun21_10h.rad skyenv.rad room.rad > room.oct" ;;
      pv.oct) echo "oconv sky_jun21_10h.rad skyenv.rad pv_array.rad > pv.oct" ;;
      room_u.oct) echo "oconv sun_jun21_10h.rad skyenv_uniform.rad room.rad > room_u.oct" ;;
      pv_u.oct) echo "oconv sun_jun21_10h.rad skyenv_uniform.rad pv_array.rad > pv_u.oct" ;;
    esac
    echo "rpict $opts $oct > $name.hdr"
    echo "pfilt -1 -r 1 -x 128 -y 128 -pa 1 $name.hdr > ${name}_128.hdr"
    echo "scene: $oct"
    echo "options: $opts"
  } > "$OUT/$name.cmd"
  echo "golden $name done" >&2
done

# A reference ambient file (Radiance 6.0a layout, magic 561), for the -af reading test.
if [ -z "$ONLY" ] || [[ ambfile == $ONLY ]]; then
  rm -f "$OUT/pv_u_ab1.amb"
  "$R/rpict" $VPV -x 32 -y 32 -ab 1 -aa 0.2 -ad 256 -as 64 -af "$OUT/pv_u_ab1.amb" "$tmp/pv_u.oct" > /dev/null
  echo "rpict $VPV -x 32 -y 32 -ab 1 -aa 0.2 -ad 256 -as 64 -af pv_u_ab1.amb pv_u.oct > /dev/null" > "$OUT/pv_u_ab1.amb.cmd"
fi

# rpict -defaults listings (the option defaults, and as other options change them).
if [ -z "$ONLY" ] || [[ defaults == $ONLY ]]; then
  "$R/rpict" -defaults > "$OUT/defaults.out"
  echo "rpict -defaults > defaults.out" > "$OUT/defaults.out.cmd"
  "$R/rpict" -w- -u+ -ab 2 -x 100 -pm 0.5 -defaults > "$OUT/defaults_changed.out"
  echo "rpict -w- -u+ -ab 2 -x 100 -pm 0.5 -defaults > defaults_changed.out" > "$OUT/defaults_changed.out.cmd"
fi
