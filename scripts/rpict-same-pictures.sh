#!/bin/bash
# Byte-identity of two rpict builds on the pictures a speed change must not alter: the
# PV fisheye (-ab 0 at 1024 px, -ps 1, -ab 1 with and without -ps 1), the room (-ab 0,
# -z -ps 2 with its distance file, the -vth fisheye at -ab 1), materials.rad (-ab 0,
# -ps 1 -pj 0, -ab 1). The header lines with the time (CAPDATE, GMT) are left out of
# the comparison.
# Usage: scripts/rpict-same-pictures.sh OLD_RPICT NEW_RPICT   (exit 1 if any differs)
set -uo pipefail
cd "$(dirname "$0")/.."
A=${1:?old rpict}
B=${2:?new rpict}
eval "$(../shared/tools/radiance-ref)"
export RAYPATH=.:$RADIANCE_REF_LIB
export RADIANCE_RS_LIB=$PWD/lib
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
cd fixtures/scenes-rpict
"$RADIANCE_REF_BIN/oconv" sky_jun21_10h.rad skyenv.rad pv_array.rad > "$D/pv.oct"
"$RADIANCE_REF_BIN/oconv" sky_jun21_10h.rad skyenv.rad room.rad > "$D/room.oct"
"$RADIANCE_REF_BIN/oconv" materials.rad > "$D/mat.oct"
VMAT="-vp 0 -3 2 -vd 0 1 -0.3 -vu 0 0 1 -vh 60 -vv 45"
VROOM="-vp 1 2.5 1.2 -vd 1 0 0 -vu 0 0 1 -vh 70 -vv 50"
VROOMH="-vth -vp 2 2.5 1.5 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180"
VPV="-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180"
CASES=(
  "pv_ab0|$VPV -x 1024 -y 1024|pv"
  "pv_ps1|$VPV -x 1024 -y 1024 -ps 1|pv"
  "pv_ab1|$VPV -x 256 -y 256 -ab 1|pv"
  "pv_ab1_ps1|$VPV -x 256 -y 256 -ps 1 -pj 0 -ab 1 -aa .1 -ad 512 -as 128|pv"
  "room_ab0|$VROOM -x 512 -y 512|room"
  "room_z_ps2|$VROOM -x 512 -y 512 -ps 2 -z ZFILE|room"
  "room_vth_ab1|$VROOMH -x 256 -y 256 -ab 1|room"
  "mat_ab0|$VMAT -x 512 -y 512|mat"
  "mat_ab0_ps1|$VMAT -x 256 -y 256 -ps 1 -pj 0|mat"
  "mat_ab1|$VMAT -x 256 -y 256 -ab 1|mat"
)
# render BIN OPTS OCT OUT: the picture without its time lines; the -z file to OUT.z
render() {
  local bin=$1 opts=$2 oct=$3 out=$4
  # shellcheck disable=SC2086
  "$bin" ${opts//ZFILE/$out.z} "$D/$oct.oct" 2>/dev/null | grep -av -e '^CAPDATE=' -e '^GMT=' \
    | sed -e "s|$out.z|ZFILE|" > "$out"
}
fail=0
for c in "${CASES[@]}"; do
  IFS='|' read -r name opts oct <<< "$c"
  render "$A" "$opts" "$oct" "$D/a_$name"
  render "$B" "$opts" "$oct" "$D/b_$name"
  r=same
  cmp -s "$D/a_$name" "$D/b_$name" || { r=DIFFERENT; fail=1; }
  if [ -f "$D/a_$name.z" ]; then
    if cmp -s "$D/a_$name.z" "$D/b_$name.z"; then r="$r, distances same"; else r="$r, distances DIFFERENT"; fail=1; fi
  fi
  echo "$name: $r"
done
exit $fail
