#!/usr/bin/env bash
# Goldens of evalglare-rs: the test pictures of fixtures/glare/ (rendered and synthetic,
# made here with the reference rpict/oconv/pcomb) and the reference evalglare's standard
# output for each option set, with the command line beside it (.cmd) and, for runs with
# -c, the checkfile (.check.hdr).
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=".:$RADIANCE_REF_LIB"
R=$RADIANCE_REF_BIN
G=fixtures/glare
O=fixtures/golden/evalglare-rs
MEASURED=../shared/data/measured/evalglare-fisheye-2003-11-04.hdr
mkdir -p "$O"

# --- test pictures --------------------------------------------------------------------
# Interior: sun through the window, three projections.
$R/oconv $G/sky.rad $G/sun-interior.rad $G/room.rad > /tmp/eg-room.oct
RP="-ab 0 -av 0.3 0.3 0.3 -ps 1 -dj 0 -ds 0 -dp 0"
$R/rpict $RP -vta -vp 3 1 1.2 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180 -x 200 -y 200 /tmp/eg-room.oct > $G/room-vta.hdr
$R/rpict $RP -vth -vp 3 1 1.2 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180 -x 200 -y 200 /tmp/eg-room.oct > $G/room-vth.hdr
$R/rpict $RP -vtv -vp 3 1 1.2 -vd 0 1 0.1 -vu 0 0 1 -vh 90 -vv 70 -x 240 -y 180 /tmp/eg-room.oct > $G/room-vtv.hdr
# Exterior: the sun mirrored by a metal panel towards a viewer 10 m away.
$R/oconv $G/sky.rad $G/sun-exterior.rad $G/facade.rad > /tmp/eg-facade.oct
$R/rpict $RP -vtv -vp 0 -10 1.6 -vd 0 1 0.15 -vu 0 0 1 -vh 60 -vv 45 -x 240 -y 180 /tmp/eg-facade.oct > $G/facade-vtv.hdr
$R/rpict $RP -vta -vp 0 -10 1.6 -vd 0 1 0.15 -vu 0 0 1 -vh 180 -vv 180 -x 200 -y 200 /tmp/eg-facade.oct > $G/facade-vta.hdr
rm -f /tmp/eg-room.oct /tmp/eg-facade.oct
# Synthetic -vta: graded background, a window, a 6-pixel sun reflection of 5e6 cd/m2.
SYN='sun=if(36-((x-205)*(x-205)+(y-170)*(y-170)),5e6,0);win=if(x-60,if(240-x,if(y-160,if(260-y,3000,0),0),0),0);l=if(sun-1,sun,if(win-1,win,150+100*y/300));ro=l/179;go=l/179;bo=l/179;'
$R/pcomb -x 300 -y 300 -e "$SYN" | $R/getinfo -a "VIEW= -vta -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180" > $G/synthetic-vta.hdr
$R/pcomb -x 300 -y 300 -e 'm=if(x-60,if(240-x,if(y-160,if(260-y,1,0),0),0),0);ro=m;go=m;bo=m;' > $G/synthetic-mask.hdr

# --- reference runs ---------------------------------------------------------------------
# gold NAME PICTURE OPTIONS...: stdout to NAME.txt, the command to NAME.cmd; a "-c CHECK"
# among the options writes NAME.check.hdr.
gold() {
  local name=$1 pic=$2; shift 2
  local args=() a
  for a in "$@"; do
    if [ "$a" = CHECK ]; then args+=("$O/$name.check.hdr"); else args+=("$a"); fi
  done
  echo "evalglare ${args[*]} $pic" > "$O/$name.cmd"
  $R/evalglare "${args[@]}" "$pic" > "$O/$name.txt" 2>/dev/null || true
}
gold measured-radiance-test $MEASURED -L 400 500 0.6 1.2 -B 0.4 -b 2500 -d -c CHECK
gold measured-default $MEASURED
gold measured-detail $MEASURED -d
gold measured-factor5 $MEASURED -d -b 5
gold measured-task-smooth $MEASURED -d -T 393 393 0.6 -r 0.3 -s -c CHECK
gold measured-nopeak $MEASURED -d -x
gold measured-peak20k $MEASURED -d -Y 20000 -r 0.15
gold measured-detail2-extev $MEASURED -D -i 5000
gold measured-q1 $MEASURED -d -q 1 -P 1
gold measured-q2-lowlight $MEASURED -d -q 2 -C l+
gold measured-zone1 $MEASURED -d -l 393 393 0.8 -k 20
gold measured-vill $MEASURED -V
gold measured-fast1 $MEASURED -1 -i 3000
gold measured-fast2 $MEASURED -2 800 -i 3000
gold measured-userview $MEASURED -d -vta -vh 180 -vv 180 -vd 0 0 1 -vu 0 1 0
gold measured-guth $MEASURED -d -G 2
gold room-vta $G/room-vta.hdr -d -c CHECK
gold room-vth $G/room-vth.hdr -d
gold room-vtv $G/room-vtv.hdr -d -b 4
gold facade-vtv $G/facade-vtv.hdr -d -c CHECK
gold facade-vta $G/facade-vta.hdr -d -s -B 0.3
gold synthetic-mask $G/synthetic-vta.hdr -A $G/synthetic-mask.hdr -t 150 150 0.3 -b 2000
gold synthetic-uniform $G/synthetic-vta.hdr -d -u 1 0 0 -c CHECK
gold synthetic-dgpcoef $G/synthetic-vta.hdr -d -w 2 1 1.87 2 1 5.87e-05 0.092 0.159 -b 3000
# Reference for the reflected-glare metric: with an absolute threshold of 30,000 cd/m2 and
# no peak extraction, evalglare's omega_sources is the solid angle of the pixels over the
# threshold and E_v_dir their (cosine-weighted) illuminance.
gold reflected-facade-vta $G/facade-vta.hdr -d -b 30000 -x
gold reflected-synthetic-vta $G/synthetic-vta.hdr -d -b 30000 -x
gold reflected-measured $MEASURED -d -b 30000 -x
# Picture corrections (-m/-M/-N/-O write a corrected picture; only the printed output is a
# golden, the *.out.hdr files go to a scratch directory), position-index and Guth-cut
# pictures (-p, -g: the checkfile is the output), filling (-I), -k, -G 1 and -G 3.
SCR=$tmp
gold synthetic-clip $G/synthetic-vta.hdr -d -m 1e6 5e4 $SCR/m.out.hdr
gold synthetic-scale-to-ev $G/synthetic-vta.hdr -d -M 1e6 60000 $SCR/M.out.hdr
gold synthetic-disk-to-ev $G/synthetic-vta.hdr -d -N 205 130 0.05 60000 $SCR/N.out.hdr
gold synthetic-disk-luminance $G/synthetic-vta.hdr -d -O 205 130 0.05 1e5 $SCR/O.out.hdr
gold synthetic-guth1 $G/synthetic-vta.hdr -d -G 1
gold synthetic-guth3 $G/synthetic-vta.hdr -d -G 3
gold synthetic-posindex-picture $G/synthetic-vta.hdr -p -c CHECK
gold synthetic-guth-cut-picture $G/synthetic-vta.hdr -g 2 -c CHECK
gold measured-fill $MEASURED -d -I 6000 700 50
gold measured-lveil-threshold $MEASURED -d -k 10
rm -rf "$SCR"
# Patch mode (-z angle 1): fixed patches of the fisheye as glare sources.
gold measured-patches $MEASURED -d -z 25 1
gold synthetic-patches $G/synthetic-vta.hdr -d -z 20 1
