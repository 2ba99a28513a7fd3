#!/usr/bin/env bash
# Golden outputs of the reference vwrays (Radiance 6.0a) for rad-picture's tests:
# fixtures/golden/vwrays/ (see scripts/lib/golden-tool.sh for the files kept).
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/vwrays
source scripts/lib/golden-tool.sh
P=fixtures/pictures
g() { golden "$@"; }
g persp file - vwrays -x 4 -y 3 -vtv
g fisheye-float hash - vwrays -ff -x 16 -y 16 -vta -vh 180 -vv 180 -vp 1 2 3 -vd 0 1 -1
g hemi-float hash - vwrays -ff -x 10 -y 7 -vth -vh 170 -vv 170
# Not kept, known differences: -fd of -vth rays (2 of 420 doubles one unit in the last
# place apart: rad-picture's viewray), -c N>1 with -pj (6.0a draws another jitter), and
# -pd with -vo (6.0a focuses elsewhere).
g clipped file - vwrays -x 5 -y 5 -vtv -va 10 -vo 1
g cylinder file - vwrays -x 6 -y 4 -vtc -vh 270 -vv 90
g planisphere file - vwrays -x 6 -y 4 -vts -vh 200
g parallel file - vwrays -x 6 -y 4 -vtl -vh 10 -vv 5
g jitter hash - vwrays -x 8 -y 8 -pj .7 -vtv
g aperture hash - vwrays -x 8 -y 8 -pd .1 -vtv -vd 1 1 0
g aperture-fisheye hash - vwrays -x 8 -y 8 -pd .1 -vta -vd 1 1 0
g aperture-jitter hash - vwrays -x 8 -y 8 -pd .1 -pj 1 -vts
g aperture-cyl hash - vwrays -x 8 -y 8 -pd .05 -vtc
g aperture-parallel hash - vwrays -x 8 -y 8 -pd .05 -vtl -vh 2 -vv 2
g aperture-hemi hash - vwrays -x 8 -y 8 -pd .05 -vth
g dims file - vwrays -d -x 640 -y 480 -vtv -vh 60 -vv 40
g dims-pa0 file - vwrays -d -pa 0 -x 640 -y 480 -vtv -vh 60 -vv 40
g dims-picture file - vwrays -d $P/render-vta.hdr
g picture file - vwrays $P/render-vtv.hdr
g picture-orient hash - vwrays -ff $P/orient5.hdr
g repeat file - vwrays -c 3 -x 3 -y 2
g viewfile file - vwrays -vf $P/render-vta.hdr -x 4 -y 4
g stdin-pixels file "|printf '0 0\n3.5 2\n-1 7 12.25 0.5\n'" vwrays -i -x 16 -y 8 -vta -vh 180 -vv 180
g stdin-repeat file "|printf '1 1 2 2\n'" vwrays -i -c 2 -x 4 -y 4
g stdin-float hash "|printf '0 0\n3 3\n'" vwrays -i -ff -x 4 -y 4 -vth
g stdin-unbuffered file "|printf '0 0\n'" vwrays -i -u -x 4 -y 4
# -c with -pj: 6.0a's stratified jitter (initurand(1024), urand, multisamp); -pd with -vo:
# the aperture around the view point, then the fore clipping along the new direction
g repeat-jitter file - vwrays -c 3 -pj 1 -x 5 -y 4 -vtv -vh 40 -vv 30
g repeat-jitter-fisheye file - vwrays -c 4 -pj .7 -x 4 -y 4 -vth -vh 180 -vv 180
g repeat-jitter-float hash - vwrays -ff -c 5 -pj .3 -x 6 -y 5 -vta -vd 1 1 0 -vh 150 -vv 150
g stdin-repeat-jitter file "|printf '1 1 2.5 2\n0 3\n'" vwrays -i -c 3 -pj 1 -x 4 -y 4 -vtc -vh 270 -vv 60
g aperture-fore file - vwrays -pd .1 -vo 1 -x 5 -y 4 -vtv -vp 1 2 3 -vd .3 1 -.2 -vh 60 -vv 45 -vs .1 -vl -.2
g aperture-fore-aft file - vwrays -pd .2 -vo .5 -va 3 -x 5 -y 4 -vth -vh 180 -vv 180
g aperture-fore-parallel file - vwrays -pd .2 -vo 1 -x 4 -y 3 -vtl -vh 4 -vv 3
g aperture-fore-repeat-jitter file - vwrays -c 2 -pj 1 -pd .05 -vo .3 -x 4 -y 3 -vts -vh 180 -vv 180
g aperture-fore-float hash - vwrays -ff -pd .1 -vo 2 -c 2 -x 6 -y 4 -vtv -vh 50 -vv 40
# bad input
g bad-noview file - vwrays -vf fixtures/pictures/nonexistent.vf -x 4
g bad-x file - vwrays -x 0
g bad-y file - vwrays -y -3
g bad-hsize file - vwrays -vth -vh 200
g bad-type file - vwrays -vtq
g bad-format file - vwrays -fF -x 2 -y 2
g bad-persp file - vwrays -vtv -vh 180
g bad-up file - vwrays -vtv -vu 0 1 0
g bad-picture file - vwrays $P/tiny.hdr
g bad-args file - vwrays a b c
g bad-none file - vwrays
g bad-stdin file "|printf '1 2\nx y\n'" vwrays -i -x 4 -y 4
echo "vwrays: $(wc -l < "$G/manifest.tsv") goldens"
