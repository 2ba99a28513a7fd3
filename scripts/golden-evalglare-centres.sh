#!/usr/bin/env bash
# Goldens of evalglare's glare-source centres (fixtures/golden/evalglare-centres/): pictures
# with several small and large sources (the measured photograph, fisheye and perspective
# renders of fixtures/glare/luminaires.rad and room.rad made here with the reference rpict)
# and evalglare 3.06's -d output for task areas (-L -t -T), thresholds (-b factor and
# absolute), peak extraction (-y -Y -x), search radii (-r), smoothing (-s) and checkfiles
# (-c). crates/evalglare-rs/tests/centres_golden.rs compares every source's pixel count,
# centre, direction and position index as printed (NAME.cmd: the command, NAME.txt: stdout).
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=".:$RADIANCE_REF_LIB"
R=$RADIANCE_REF_BIN
G=fixtures/glare
O=fixtures/golden/evalglare-centres
MEASURED=../shared/data/measured/evalglare-fisheye-2003-11-04.hdr
mkdir -p "$O"
rm -f "$O"/*.cmd "$O"/*.txt

# --- pictures ---------------------------------------------------------------------------
$R/oconv $G/sky.rad $G/room.rad $G/luminaires.rad > /tmp/eg-lum.oct
RP="-ab 0 -av 0.3 0.3 0.3 -ps 1 -dj 0 -ds 0 -dp 0"
$R/rpict $RP -vta -vp 3 1 1.2 -vd 0 1 0.35 -vu 0 0 1 -vh 180 -vv 180 -x 240 -y 240 /tmp/eg-lum.oct > $G/lum-vta.hdr
$R/rpict $RP -vth -vp 2.5 1.5 1.2 -vd 0.3 1 0.6 -vu 0 0 1 -vh 180 -vv 180 -x 200 -y 200 /tmp/eg-lum.oct > $G/lum-vth.hdr
$R/rpict $RP -vtv -vp 3 0.5 1.2 -vd 0 1 0.45 -vu 0 0 1 -vh 80 -vv 60 -x 320 -y 240 /tmp/eg-lum.oct > $G/lum-vtv.hdr
$R/rpict $RP -vtv -vp 1 1 1.5 -vd 0.6 1 0.2 -vu 0 0 1 -vh 60 -vv 45 -x 200 -y 150 /tmp/eg-lum.oct > $G/lum-vtv-side.hdr
rm -f /tmp/eg-lum.oct

# --- reference runs ---------------------------------------------------------------------
# gold NAME PICTURE OPTIONS...: stdout to NAME.txt, the command to NAME.cmd ("CHECK" among
# the options: a checkfile in a scratch directory).
SCR=$tmp
gold() {
  local name=$1 pic=$2; shift 2
  local args=() a
  for a in "$@"; do
    if [ "$a" = CHECK ]; then args+=("$SCR/$name.hdr"); else args+=("$a"); fi
  done
  echo "evalglare $* $pic" > "$O/$name.cmd"
  $R/evalglare "${args[@]}" "$pic" > "$O/$name.txt" 2>/dev/null || true
}
# The issue's case: a 3-pixel source in one column whose centre sits on a pixel edge.
gold photo-task-1500 $MEASURED -L 400 500 0.6 1.2 -b 1500 -d
gold photo-task-1500-check $MEASURED -L 400 500 0.6 1.2 -b 1500 -d -c CHECK
gold photo-1000 $MEASURED -d -b 1000
gold photo-2500-radius $MEASURED -d -b 2500 -r 0.1
gold photo-task-factor3 $MEASURED -d -T 300 420 0.5 -b 3
gold photo-peak10k $MEASURED -d -b 1500 -y -Y 10000
gold photo-nopeak $MEASURED -d -b 1200 -x
gold photo-smooth $MEASURED -d -b 2000 -s -t 393 393 0.4
gold lum-vta $G/lum-vta.hdr -d
gold lum-vta-500 $G/lum-vta.hdr -d -b 500 -c CHECK
gold lum-vta-task $G/lum-vta.hdr -d -L 80 140 0.3 0.5 -b 3
gold lum-vta-peak $G/lum-vta.hdr -d -b 200 -y -Y 2000
gold lum-vta-nopeak $G/lum-vta.hdr -d -b 200 -x
gold lum-vta-smooth $G/lum-vta.hdr -d -b 300 -s -r 0.3
gold lum-vth $G/lum-vth.hdr -d -b 400
gold lum-vth-task $G/lum-vth.hdr -d -T 100 60 0.4 -b 4
gold lum-vtv $G/lum-vtv.hdr -d -b 800
gold lum-vtv-peak $G/lum-vtv.hdr -d -b 150 -Y 1500 -c CHECK
gold lum-vtv-side $G/lum-vtv-side.hdr -d -b 100 -r 0.15
gold lum-vtv-side-task $G/lum-vtv-side.hdr -d -t 100 40 0.2 -b 5 -s
gold room-vta-100 $G/room-vta.hdr -d -b 100 -y -Y 5000
gold room-vth-peak $G/room-vth.hdr -d -Y 1e6
# (-b 500 would make the whole facade one source: the background is then 0, which 3.06
# prints as -0.000000 and its UGP as -nan; see the README)
gold facade-vtv-3000 $G/facade-vtv.hdr -d -b 3000 -L 120 90 0.2 0.3
gold synthetic-1000 $G/synthetic-vta.hdr -d -b 1000 -r 0.4
echo "evalglare centres: $(ls "$O"/*.cmd | wc -l) goldens, $(cat "$O"/*.txt | awk '/No pixels/{n=$1; t+=n} END{print t}') sources"
