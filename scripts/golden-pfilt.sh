#!/usr/bin/env bash
# Golden outputs of the reference pfilt (Radiance 6.0a) for rad-pictools' tests:
# fixtures/golden/pfilt/ (see scripts/lib/golden-tool.sh for the files kept), and the
# test pictures they filter, made here by the reference pcomb, rpict and pfilt into
# fixtures/golden/pfilt/pictures/ (SOURCES.md there lists them).
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/pfilt
source scripts/lib/golden-tool.sh
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
P=fixtures/pictures
Q=$G/pictures
mkdir -p "$Q"
# a small bright source (9 pixels over 4000 W/sr/m2) on a dark graded sky, so that the
# two-pass exposure leaves it out of the mean and -n draws stars from it
"$R/pcomb" -x 64 -y 48 -e 'h=if(2.5-((x-40)^2+(y-30)^2),1,0);ro=if(h,5000,.02+.001*x);go=if(h,4800,.03);bo=if(h,4000,.05+.0005*y)' > "$Q/sun.hdr"
# odd sizes, a gradient in every channel
"$R/pcomb" -x 61 -y 37 -e 'ro=x/xres+.01;go=y/yres+.02;bo=.3+.2*sin(x*y/50)' > "$Q/odd.hdr"
# pixel aspect other than 1 (PIXASPECT= in its header)
"$R/pfilt" -1 -x 40 -y 40 "$Q/odd.hdr" > "$Q/aspect.hdr"
# an EXPOSURE= already in the header (the two-pass exposure of sun.hdr)
"$R/pfilt" "$Q/sun.hdr" > "$Q/exposed.hdr"
# a 360 degree cylindrical panorama (pfilt's filters wrap around it) and a fisheye
"$R/oconv" $P/tiny-scene.rad > "$tmp/tiny.oct"
"$R/rpict" -vtc -vp 0 0 1.5 -vd 0 1 0 -vu 0 0 1 -vh 360 -vv 60 -x 96 -y 32 -ps 1 -ab 0 "$tmp/tiny.oct" > "$Q/cyl360.hdr" 2>/dev/null
"$R/rpict" -vta -vp 0 -3 1.5 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180 -x 70 -y 70 -ps 1 -ab 0 "$tmp/tiny.oct" > "$Q/fisheye.hdr" 2>/dev/null
# all black (no pixel for the mean), a truncated picture, a picture claiming 20000 x 20000
"$R/pcomb" -x 8 -y 8 -e 'ro=0;go=0;bo=0' > "$Q/black.hdr"
head -c 2000 $P/grad.hdr > "$Q/truncated.hdr"
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 20000 +X 20000\n' > "$Q/huge.hdr"
head -c 600 $P/grad.hdr | tail -c 200 >> "$Q/huge.hdr"
printf '#?RADIANCE\nNCOMP=4\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 1\n\x80\x80\x80\x81' > "$Q/ncomp4.hdr"
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n' > "$Q/nosize.hdr"
g() { golden "$@"; }
# sizes: defaults, /N, absolute, mixed, enlargement, the 2^28-pixel line
g plain file - pfilt $P/grad.hdr
g half file - pfilt -x /2 -y /2 $P/grad.hdr
g thirds file - pfilt -x /2 -y /3 $Q/odd.hdr
g absolute file - pfilt -x 20 -y 10 $Q/odd.hdr
g mixed file - pfilt -x 50 -y /3 $Q/odd.hdr
g enlarge file - pfilt -x 100 -y 70 $Q/odd.hdr
g enlarge-gauss file - pfilt -x 100 -y 70 -r .6 $Q/odd.hdr
g x0 file - pfilt -x 0 -y 0 $P/grad.hdr
g x-negative file - pfilt -x -5 $P/grad.hdr
# filters
g gauss file - pfilt -x /2 -y /2 -r .6 $Q/odd.hdr
g gauss-same file - pfilt -r 1 $Q/odd.hdr
g gauss-wide file - pfilt -x /3 -y /3 -r 1.5 $Q/odd.hdr
g gauss-photo hash - pfilt -x /4 -y /4 -r .6 $P/evalglare-fisheye-2003-11-04.hdr
g gauss-test hash - pfilt -x /3 -y /3 -r .6 $P/radiance-test.hdr
g box-after-r file - pfilt -r .6 -b -x /2 -y /2 $Q/odd.hdr
g thresh file - pfilt -m .25 -x /2 -y /2 $Q/sun.hdr
g thresh-photo hash - pfilt -m .3 -x /3 -y /3 $P/evalglare-fisheye-2003-11-04.hdr
g thresh-r file - pfilt -m .5 -r .8 -x /2 -y /2 $Q/odd.hdr
g thresh-same file - pfilt -m .4 $Q/fisheye.hdr
# passes and exposure
g one-pass file - pfilt -1 -x /2 -y /2 $Q/odd.hdr
g two-pass file - pfilt -1 -2 -x /2 -y /2 $Q/odd.hdr
g exposure file - pfilt -1 -e 2 $Q/odd.hdr
g stops-plus file - pfilt -1 -e +1.5 $Q/odd.hdr
g stops-minus file - pfilt -e -2 $Q/odd.hdr
g channels file - pfilt -er 2 -eg 1.2 -eb .5 $Q/odd.hdr
g channels-one-pass file - pfilt -1 -eb 3 -e 2 $Q/odd.hdr
g exposed file - pfilt -x /2 -y /2 $Q/exposed.hdr
# pixel aspect
g aspect-in file - pfilt -x /2 -y /2 $Q/aspect.hdr
g aspect-p1 file - pfilt -p 1 $Q/aspect.hdr
g aspect-p2 file - pfilt -x 40 -y 40 -p 2 $Q/odd.hdr
g aspect-c file - pfilt -c -x 40 -y 20 $Q/odd.hdr
g aspect-pc file - pfilt -c -p .5 -x /2 $Q/odd.hdr
# star patterns
g stars file - pfilt -n 8 $Q/sun.hdr
g stars-gauss file - pfilt -n 8 -x /2 -y /2 -r .6 $Q/sun.hdr
g stars-spread file - pfilt -n 6 -s .001 -h 50 $Q/sun.hdr
g stars-avghot file - pfilt -a -n 4 $Q/sun.hdr
g stars-exposed file - pfilt -n 8 $Q/exposed.hdr
g stars-one-pass file - pfilt -1 -n 8 $Q/sun.hdr
g stars-odd-n file - pfilt -n 5 -h 1 -x /2 -y /2 $Q/sun.hdr
# orientations, formats, views
g orient1 file - pfilt -x /2 -y /3 $P/orient1.hdr
g orient5 file - pfilt -x /2 -y /3 -r .6 $P/orient5.hdr
g orient7 file - pfilt -x 30 -y 11 -p 1 $P/orient7.hdr
g xyze file - pfilt -x /2 -y /2 $P/xyze.hdr
g xyze-stars file - pfilt -n 4 -h 3 $P/xyze.hdr
g cylinder file - pfilt -x /2 -y /2 -r .6 $Q/cyl360.hdr
g cylinder-box file - pfilt -x 60 -y 20 $Q/cyl360.hdr
g cylinder-thresh file - pfilt -m .3 -x /2 -y /2 $Q/cyl360.hdr
g fisheye file - pfilt -x /2 -y /2 -r .6 $Q/fisheye.hdr
g render file - pfilt -x /2 -y /2 $P/render-vta.hdr
# standard input
g stdin file $Q/odd.hdr pfilt -x /2 -y /2
g stdin-one-pass file $Q/odd.hdr pfilt -1 -x /2 -y /2 -r .6
# bad input
g bad-option file - pfilt -q $P/grad.hdr
g bad-exposure-option file - pfilt -eq 2 $P/grad.hdr
g bad-exposure file - pfilt -e 0 $P/grad.hdr
g bad-exposure-huge file - pfilt -e 1e30 $P/grad.hdr
g bad-nofile file - pfilt fixtures/pictures/nonexistent.hdr
g bad-two-files file - pfilt $P/grad.hdr $P/grad.hdr
g bad-notpicture file - pfilt $P/SOURCES.md
g bad-octree file - pfilt $P/tiny-scene.oct
g bad-nosize file - pfilt $Q/nosize.hdr
g bad-truncated file - pfilt $Q/truncated.hdr
g bad-truncated-one-pass file - pfilt -1 $Q/truncated.hdr
g bad-huge file - pfilt $Q/huge.hdr
g bad-huge-one-pass file - pfilt -1 $Q/huge.hdr
g bad-dark file - pfilt $Q/black.hdr
g bad-ncomp file - pfilt $Q/ncomp4.hdr
g bad-x-div0 file - pfilt -x /0 $P/grad.hdr
g bad-y-div0 file - pfilt -y /0 $P/grad.hdr
g bad-x-negdiv file - pfilt -x /-2 $P/grad.hdr
g bad-empty-stdin file - pfilt
cat > "$Q/SOURCES.md" <<'SRC'
# Test pictures of pfilt's goldens

Made by the reference Radiance 6.0a with `scripts/golden-pfilt.sh` (the commands are in
that script): sun.hdr (pcomb: a 9-pixel source over 4000 W/sr/m2 on a dark sky), odd.hdr
(pcomb, 61 x 37 gradients), aspect.hdr (pfilt -1 -x 40 -y 40 of odd.hdr: PIXASPECT=),
exposed.hdr (pfilt of sun.hdr: EXPOSURE=), cyl360.hdr and fisheye.hdr (rpict -vtc -vh 360
and -vta of fixtures/pictures/tiny-scene.rad), black.hdr (pcomb, all zero); written by the
script: truncated.hdr (the first 2000 bytes of grad.hdr), huge.hdr (a 20000 x 20000 header
over 200 bytes), ncomp4.hdr (NCOMP=4 without a spectral format), nosize.hdr (no resolution
line).
SRC
echo "pfilt: $(wc -l < "$G/manifest.tsv") goldens"
# over 2^28 output pixels (6.0a streams them; so do we): about 6 s of CPU, so in a
# directory of its own that an ignored test checks (scripts/bench-pictools.sh runs it)
G=fixtures/golden/pfilt-big
source scripts/lib/golden-tool.sh
g big-output hash - pfilt -1 -x 16400 -y 16400 $P/tiny.hdr
echo "pfilt-big: $(wc -l < "$G/manifest.tsv") goldens"
