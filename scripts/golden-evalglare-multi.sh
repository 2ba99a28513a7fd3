#!/usr/bin/env bash
# evalglare 3.06's multi-image mode (-Q): small pictures pasted into a main picture, each
# evaluated as it is and scaled per scan, one line of glare sources per paste. Tiles made
# here with the reference pcomb and pcompos (fixtures/glare/multi/), goldens in
# fixtures/golden/evalglare-multi/ (stdout, stderr, exit status; see scripts/lib/golden-tool.sh),
# compared by crates/evalglare-rs/tests/multi_golden.rs.
source "$(dirname "$0")/lib/golden-env.sh"
R=$RADIANCE_REF_BIN
T=fixtures/glare/multi
mkdir -p "$T"
# A graded tile with a 2e5 cd/m2 disc and a smaller 8e4 one.
$R/pcomb -x 60 -y 50 -e 'sp=if(9-((x-20)*(x-20)+(y-30)*(y-30)),2e5,0);sp2=if(4-((x-45)*(x-45)+(y-10)*(y-10)),8e4*(1+0.01*x),0);l=if(sp-1,sp,if(sp2-1,sp2,100+40*x));ro=l/179;go=l/179;bo=l/179;' > $T/spots.hdr
# (Negative positions, which 3.06 clamps to 0, crash it, as do pictures that do not fit.)
# Pieces of the luminaire fisheye (its ceiling spots and panel), and of the photograph-like
# room render, cut with pcompos.
$R/pcompos -x 80 -y 70 fixtures/glare/lum-vta.hdr -120 -60 > $T/lum-piece.hdr
$R/pcompos -x 100 -y 60 fixtures/glare/lum-vta.hdr -70 -20 > $T/lum-ceiling.hdr
$R/pcompos -x 40 -y 40 fixtures/glare/room-vta.hdr -80 -80 > $T/room-sun.hdr
G=fixtures/golden/evalglare-multi
source scripts/lib/golden-tool.sh
P=fixtures/pictures
V=fixtures/glare/room-vta.hdr
L=fixtures/glare/lum-vta.hdr
g() { golden "$@"; }
g two-images-default-threshold file - evalglare -Q 2 2 $T/spots.hdr 30 40 2 0.5 $T/lum-piece.hdr 100 90 1.5 3 $V
g two-images-threshold file - evalglare -b 1000 -Q 2 2 $T/spots.hdr 30 40 2 0.5 $T/lum-piece.hdr 100 90 1.5 3 $V
g one-image-no-scans file - evalglare -b 2000 -Q 1 0 $T/room-sun.hdr 80 80 $V
g no-images file - evalglare -Q 0 0 $V
g same-place-peaks file - evalglare -b 300 -Y 20000 -r 0.3 -Q 2 3 $T/lum-piece.hdr 120 110 0.5 2 10 $T/lum-ceiling.hdr 70 160 1 0.1 4 $L
g peak-limit-low file - evalglare -b 150 -Y 900 -Q 1 2 $T/lum-ceiling.hdr 60 150 1.2 0.8 $L
g posindex-guth file - evalglare -b 800 -P 1 -Q 2 1 $T/spots.hdr 120 60 1.5 $T/room-sun.hdr 10 140 2 $V
g perspective-main file - evalglare -b 500 -Q 2 1 $T/spots.hdr 100 60 2 $T/lum-piece.hdr 20 10 1 fixtures/glare/room-vtv.hdr
g radius-small file - evalglare -b 1000 -r 0.05 -Q 1 1 $T/spots.hdr 40 40 1 $V
g view-from-command-line file - evalglare -vta -vh 180 -vv 180 -vd 0 1 0.2 -b 1000 -Q 1 1 $T/spots.hdr 40 40 2 $V
g at-the-corner file - evalglare -b 1000 -Q 1 1 $T/room-sun.hdr 0 0 3 $V
g at-the-far-corner file - evalglare -b 1000 -Q 1 1 $T/room-sun.hdr 160 160 3 $V
g same-tile-twice file - evalglare -b 400 -Q 3 1 $T/spots.hdr 30 40 1 $T/spots.hdr 30 40 2 $T/spots.hdr 130 120 0.5 $V
echo "evalglare -Q: $(wc -l < "$G/manifest.tsv") goldens"
