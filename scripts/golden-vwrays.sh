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
# double output (-fd), the order of 6.0a's compiled viewray followed (src/view.rs);
# not here: most hemispherical views (the reference's setview takes 2 sin(h/2) from
# libmvec's vector sin, which is 1 ulp off glibc's sin for -vh 90, 100, 120, 150, 180
# on this machine; 170 and the default 45 agree) and planispheric ones (vector sin and
# cos)
g double-perspective hash - vwrays -fd -x 40 -y 30 -vtv -vp 1.1 2.3 .7 -vh 60 -vv 45
g double-hemi hash - vwrays -fd -x 40 -y 30 -vth -vh 170 -vv 170 -vd .3 .8 -.2 -vu 0 0 1
g double-hemi-fore hash - vwrays -fd -x 40 -y 30 -vth -vh 170 -vv 170 -vo .3
g double-cylinder hash - vwrays -fd -x 40 -y 30 -vtc -vh 200 -vv 80 -vd .3 .7 .2
g double-cylinder-360 hash - vwrays -fd -x 40 -y 30 -vtc -vh 360 -vv 60 -vp 1.1 2.3 .7
g double-jitter hash - vwrays -fd -x 40 -y 30 -pj .7 -vtv
g double-jitter-cylinder hash - vwrays -fd -x 40 -y 30 -pj 1 -vtc -vh 90 -vv 40
g double-shift hash - vwrays -fd -x 40 -y 30 -vth -vs .3 -vl -.2 -pj .5
g double-shift-perspective hash - vwrays -fd -x 40 -y 30 -vtv -vs .2 -vl .1
g double-fore-aft hash - vwrays -fd -x 40 -y 30 -vtv -vh 30 -vv 20 -vo 1 -va 5
g double-angular hash - vwrays -fd -x 40 -y 30 -vta -vh 180 -vv 180 -pj 1
g double-aperture hash - vwrays -fd -c 3 -pj 1 -pd .05 -x 12 -y 9 -vtv -vh 50 -vv 40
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
