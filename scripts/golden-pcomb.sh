#!/usr/bin/env bash
# Golden outputs of the reference pcomb (Radiance 6.0a) for rad-pictools' tests:
# fixtures/golden/pcomb/ (see scripts/lib/golden-tool.sh for the files kept).
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/pcomb
source scripts/lib/golden-tool.sh
P=fixtures/pictures
g() { golden "$@"; }
g plain file - pcomb $P/grad.hdr
g two-coefs file - pcomb -s 2 $P/grad.hdr -c 1 .5 .2 $P/expo.hdr
g neighbours file - pcomb -e 'ro=ri(1)*2;go=gi(1,-1,1);bo=li(1,3,-2)' $P/grad.hdr
g original file - pcomb -o $P/expo.hdr
g original-coef file - pcomb -o -c 1 2 3 $P/radiance-test.hdr
g lo-we file - pcomb -h -e 'lo=li(1)*WE' $P/render-vta.hdr
g view-vta file - pcomb -e 'ro=S(1)*1e4;go=Dx(1)+1;bo=T(1)+Oz(1)' $P/render-vta.hdr
g view-vtv file - pcomb -e 'ro=S(1)*1e4;go=Dx(1)+1;bo=T(1)+Oz(1)' $P/render-vtv.hdr
g view-odd file - pcomb -e 'ro=S(1)*1e5;go=Dx(1);bo=Dz(1)' $P/render-odd.hdr
g view-fish file - pcomb -e 'ro=S(1);go=Ox(1);bo=Dz(1)' $P/mirror_fish.hdr
g view-noview file - pcomb -e 'ro=S(1);go=S(1);bo=T(1)+T(1)' $P/tiny.hdr
g resize file - pcomb -x xmax/2 -y 7 $P/grad.hdr
g resize-window file - pcomb -x xmax/3 -y ymax*2 -e 'ro=ri(1,-1,40);go=gi(1,200,-100);bo=li(1,-3.5,2.5)' $P/radiance-test.hdr
g no-input file - pcomb -x 50 -y 40 -e 'ro=x/xres;go=y/yres;bo=if(x-y,1,0)'
g dot file - pcomb -x 100 -y 100 -e 'ro=b;go=b;bo=b;b=if((x-50)^2+(y-50)^2-25^2,0,1)'
g orient1 file - pcomb $P/orient1.hdr
g orient5 file - pcomb -e 'ro=ri(1,2,3);go=Dx(1);bo=S(1)' $P/orient5.hdr
g xyze file - pcomb $P/xyze.hdr
g xyze-mixed file - pcomb -e 'lo=li(1)' $P/xyze.hdr $P/grad.hdr
g exposures file - pcomb -e 'ro=re(1)*ri(1);go=le(2)*gi(2);bo=pa(1)+nfiles+be(2)' $P/radiance-test.hdr $P/radiance-test.hdr
g threshold file - pcomb -e 'lo=if(li(1)*WE-30000,1,0)' $P/evalglare-fisheye-2003-11-04.hdr
g threshold-photo hash - pcomb -e 'ro=if(li(1)-.5,ri(1),0);go=gi(1)/le(1);bo=bi(1,-2,2)' $P/evalglare-fisheye-2003-11-04.hdr
g stdin file $P/grad.hdr pcomb -s .5 -
g command file - pcomb '!cat fixtures/pictures/tiny.hdr' -s 3 $P/tiny.hdr
g file-picdiff file - pcomb -f fixtures/cal/picdiff.cal $P/grad.hdr $P/grad-wobble.hdr
g file-testimg file - pcomb -f fixtures/cal/testimg.cal -x 128
g file-fisheye hash - pcomb -f fixtures/cal/fisheye_corr.cal -e 'ro=ri(1)*corr;go=gi(1)*corr;bo=bi(1)*corr' $P/render-vta.hdr
g file-xyzrgb file - pcomb -f fixtures/cal/xyz_rgb.cal $P/xyze.hdr
g float file - pcomb -ff -e 'ro=ri(1)-.5' $P/grad.hdr
g float-lo file - pcomb -ff -e 'lo=-li(1)+.5' -e 'ro=-1' $P/grad.hdr
g warn-domain file - pcomb -e 'ro=ri(3)' $P/grad.hdr
g nowarn file - pcomb -w -e 'ro=ri(3)' $P/grad.hdr
g header-off file - pcomb -h -w -h $P/tiny.hdr
# bad input
g bad-mismatch file - pcomb $P/grad.hdr $P/tiny.hdr
g bad-syntax file - pcomb -e 'ro=1+;' $P/grad.hdr
g bad-divzero file - pcomb -e 'ro=1/0' $P/tiny.hdr
g bad-nofile file - pcomb fixtures/pictures/nonexistent.hdr
g bad-nocal file - pcomb -f nonexistent.cal $P/grad.hdr
g bad-res file - pcomb -x 0 $P/grad.hdr
g bad-option file - pcomb $P/grad.hdr -q
g bad-notpicture file - pcomb fixtures/pictures/SOURCES.md
g bad-undefined file - pcomb -e 'ro=zz' $P/tiny.hdr
# float matrices as input (6.0a: FORMAT=float with NCOMP 1 or 3, NROWS=/NCOLS= for the
# size or a resolution line), made by the reference pcomb -ff into $G/matrices/, and a
# hyperspectral picture, which 6.0a's pcomb refuses
M=$G/matrices
mkdir -p "$M"
"$RADIANCE_REF_BIN/pcomb" -ff -e 'ro=ri(1)-.2;go=gi(1)*3;bo=bi(1)' $P/grad.hdr > "$M/grad3.mtx"
"$RADIANCE_REF_BIN/pcomb" -ff -e 'lo=li(1)*2-.1' $P/grad.hdr > "$M/grad1.mtx"
printf '#?RADIANCE\nNCOMP=3\nFORMAT=float\n\n-Y 2 +X 3\n' > "$M/resline.mtx"
tail -c 72 "$M/grad3.mtx" >> "$M/resline.mtx"
printf '#?RADIANCE\nNCOMP=2\nNROWS=1\nNCOLS=2\nFORMAT=float\n\n12345678abcdefgh' > "$M/ncomp2.mtx"
printf '#?RADIANCE\nNCOMP=3\nBigEndian=1\nNROWS=1\nNCOLS=2\nFORMAT=float\n\n12345678abcdefgh12345678' > "$M/bigendian.mtx"
g matrix3 file - pcomb -e 'ro=ri(1)*2;go=gi(1);bo=li(1)' $M/grad3.mtx
g matrix1 file - pcomb -e 'ro=ri(1);go=gi(1)+bi(1);bo=li(1)' $M/grad1.mtx
g matrix-float file - pcomb -ff -e 'ro=ri(1)*2;go=gi(1);bo=bi(1)' $M/grad3.mtx
g matrix-mixed file - pcomb -e 'ro=ri(1)+ri(2);go=gi(3);bo=bi(2)' $M/grad3.mtx $M/grad1.mtx $P/grad.hdr
g matrix-resline file - pcomb -e 'ro=ri(1);go=gi(1);bo=bi(1)' $M/resline.mtx
g matrix-original file - pcomb -o $M/grad3.mtx
g matrix-no-header file - pcomb -h -x 7 -y 5 $M/grad1.mtx
g bad-matrix-ncomp file - pcomb $M/ncomp2.mtx
g bad-matrix-endian file - pcomb $M/bigendian.mtx
g bad-spectral file - pcomb fixtures/golden/pfilt-spectral/pictures/s8.hdr
echo "pcomb: $(wc -l < "$G/manifest.tsv") goldens"
