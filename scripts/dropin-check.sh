#!/bin/bash
# The drop-in check: one shell script written for Radiance (gensky, xform, getbbox, oconv,
# getinfo, rtrace | rcalc, rpict, pvalue, evalglare, Radiance's own `rad` driving oconv
# and rpict, and Radiance's mkillum and rcontrib on our octrees) runs twice, once with this
# project's binaries first on PATH and once with the reference Radiance alone, and the
# results are compared:
#   text that must be identical (gensky, xform, getbbox, getinfo -d, picture sizes),
#   numbers within a stated tolerance (illuminances, mean luminance, DGP),
#   pictures by Radiance's own render-test criterion (pfilt -1 -r 1 to 128 pixels, then
#   radcompare -rel 0.007 -rms 0.1 -max 1.5).
# pcomb, pfilt (also the one rad calls), total, vwrays and genbox are ours in our run; the
# reference tools left in it are rad (the driver), and mkillum and rcontrib, which read the
# octrees our oconv made. (The comparison below reduces both runs' pictures with the
# reference pfilt: the judge stays the reference.)
# Exit status 0 when everything agrees. Usage: scripts/dropin-check.sh [workdir]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
eval "$(../shared/tools/radiance-ref)"
REF=$RADIANCE_REF_BIN
OURS=${DROPIN_BIN:-${CARGO_TARGET_DIR:-$root/target}/release}
for b in gensky xform getbbox oconv getinfo rtrace rcalc rpict pvalue evalglare radcompare pcomb pfilt total vwrays genbox; do
  [ -x "$OURS/$b" ] || { echo "dropin-check: $OURS/$b missing (cargo build --release --workspace)" >&2; exit 2; }
done
W=${1:-$(mktemp -d)}
mkdir -p "$W/ours" "$W/ref"

# The user's script, exactly as it would be written for Radiance.
cat > "$W/job.sh" <<'JOB'
set -euo pipefail
gensky 3 21 10 -a 42.93 -o 71.44 -m 75 > sky.rad
cat > skyenv.rad <<'RAD'
skyfunc glow skyglow
0
0
4 1 1 1 0
skyglow source sky
0
0
4 0 0 1 180
void plastic ground_mat
0
0
5 .2 .2 .2 0 0
ground_mat polygon ground
0
0
12 -50 -50 0  50 -50 0  50 50 0  -50 50 0
RAD
cat > panel.rad <<'RAD'
void ashik2 pv_glass 4 1 0 0 . 0 8 .0867 .0867 .0867 .0558 .0558 .0558 3500 175
void plastic frame 0 0 5 .3 .3 .3 0 0
pv_glass polygon panel 0 0 12  -1 0 0.6  1 0 0.6  1 1.47 1.45  -1 1.47 1.45
frame polygon post 0 0 12  -0.05 0.8 0  0.05 0.8 0  0.05 0.8 1.1  -0.05 0.8 1.1
RAD
for a in 0 1 2; do xform -n row$a -t 0 $((a * 4)) 0 -rz $((a * 5)) panel.rad; done > array.rad
getbbox -h sky.rad skyenv.rad array.rad > bbox.txt
oconv sky.rad skyenv.rad array.rad > scene.oct
getinfo -d < scene.oct > cube.txt
printf '%s\n' "0 -3 1.5 0 0 1" "2 6 1.2 0 -1 0" "-4 2 0.5 1 0 0" "0 -8 0.1 0 0 1" > points.txt
rtrace -h -I -ab 0 scene.oct < points.txt | rcalc -e '$1=179*(.265*$1+.670*$2+.065*$3)' > lux.txt
view="-vta -vp -6 -9 3 -vd 0.5 0.8 -0.35 -vu 0 0 1 -vh 180 -vv 180"
rpict $view -x 256 -y 256 -ab 0 scene.oct > fisheye.hdr
getinfo -d < fisheye.hdr > size.txt
pvalue -h -H -d -b fisheye.hdr | total -m > mean.txt
evalglare fisheye.hdr > glare.txt
pcomb -e 'lo=if(li(1)*WE-3000,1,0)' fisheye.hdr > bright.hdr
pvalue -h -H -d -b bright.hdr | total > bright.txt
# pfilt on a picture both runs make identically: two passes, stars, Gaussian, threshold
pcomb -x 80 -y 60 -e 'h=if(2.5-((x-50)^2+(y-40)^2),1,0);ro=if(h,8000,.02+.001*x);go=if(h,7000,.03);bo=.05' > sun.hdr
pfilt -x /2 -y /2 -r .6 -n 8 sun.hdr | pvalue -h -H -d > pfilt-stars.txt
pfilt -1 -e +1 -m .3 -x 30 -y 30 sun.hdr | pvalue -h -H -d > pfilt-thresh.txt
genbox frame box 0.4 0.3 2 -b 0.02 > box.rad
genbox frame post 0.1 0.1 1.1 -r 0.02 > post.rad
vwrays -fa -x 16 -y 16 -vf fisheye.hdr > rays.txt
vwrays -d -x 300 -y 300 $view > dims.txt
cat > room.rad <<'RAD'
void plastic wall 0 0 5 .6 .6 .6 0 0
void plastic floor_m 0 0 5 .3 .25 .2 0 0
void light lamp_m 0 0 3 20 20 20
floor_m polygon floor 0 0 12 0 0 0  0 4 0  5 4 0  5 0 0
wall polygon ceiling 0 0 12 0 0 3  5 0 3  5 4 3  0 4 3
wall polygon w1 0 0 12 0 0 0  5 0 0  5 0 3  0 0 3
wall polygon w2 0 0 12 0 4 0  0 4 3  5 4 3  5 4 0
wall polygon w3 0 0 12 0 0 0  0 0 3  0 4 3  0 4 0
wall polygon w4 0 0 12 5 0 0  5 0 3  5 4 3  5 4 0
lamp_m sphere lamp 0 0 4 2.5 2 2.5 0.15
RAD
cat > room.rif <<'RIF'
ZONE= I 0 5 0 4 0 3
scene= room.rad
EXPOSURE= 1
QUALITY= low
RESOLUTION= 128
view= def -vp 0.5 0.5 1.5 -vd 1 1 0 -vh 60 -vv 45
OCTREE= room.oct
PICTURE= room
RIF
rad -s room.rif
# our oconv's octree read by Radiance tools we do not ship: mkillum and rcontrib
cat > win.rad <<'RAD'
#@mkillum i=room_win c=a d=0 s=16
void glass win_glass 0 0 3 .9 .9 .9
win_glass polygon win 0 0 12 5 1.5 1  5 2.5 1  5 2.5 2  5 1.5 2
RAD
oconv sky.rad skyenv.rad room.rad > illum.oct
mkillum -ab 1 -ad 64 -as 0 -aa 0 illum.oct < win.rad > win_illum.rad
# (rcontrib seeds its sampling from the clock: only its deterministic settings compare)
rcontrib -h -I+ -ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -m solar -m skyglow scene.oct < points.txt > contrib.txt
JOB

run() {
  local dir=$1 path=$2
  (cd "$dir" && PATH="$path" RAYPATH=".:$RADIANCE_REF_LIB" bash ../job.sh > job.out 2> job.err) || {
    echo "dropin-check: the job failed in $dir:" >&2; cat "$dir/job.err" >&2; return 1; }
}
run "$W/ref" "$REF:$PATH"
run "$W/ours" "$OURS:$REF:$PATH"

fail=0
echo "reference tools in our run: rad, mkillum, rcontrib (all else ours, pfilt included)"
same() {  # FILE: identical text
  if cmp -s "$W/ref/$1" "$W/ours/$1"; then echo "same       $1"; else
    echo "DIFFERENT  $1"; diff "$W/ref/$1" "$W/ours/$1" | head -5 || true; fail=1; fi
}
close() {  # FILE REL: every number within REL relative (or 1e-6 absolute)
  if paste "$W/ref/$1" "$W/ours/$1" | awk -v rel="$2" '
      { n = NF / 2; for (i = 1; i <= n; i++) { a = $i; b = $(i + n);
          if (a ~ /^[-+0-9.eE]+$/ && b ~ /^[-+0-9.eE]+$/) {
            d = a - b; if (d < 0) d = -d; m = (a < 0 ? -a : a);
            if (d > 1e-6 && d > rel * m) { print "  line " NR ": " a " vs " b; bad = 1 } }
          else if (a != b) { print "  line " NR ": " a " vs " b; bad = 1 } } }
      END { exit bad }'; then echo "within $2  $1"; else echo "DIFFERENT  $1 (tolerance $2)"; fail=1; fi
}
criterion() {  # PICTURE: Radiance's render-test criterion
  "$REF/pfilt" -1 -r 1 -x 128 -y 128 -pa 1 "$W/ref/$1" > "$W/ref.s.hdr"
  "$REF/pfilt" -1 -r 1 -x 128 -y 128 -pa 1 "$W/ours/$1" > "$W/ours.s.hdr"
  if "$OURS/radcompare" -rel 0.007 -rms 0.1 -max 1.5 "$W/ref.s.hdr" "$W/ours.s.hdr"; then
    echo "criterion  $1"; else echo "DIFFERENT  $1 (Radiance's render-test criterion)"; fail=1; fi
}
same sky.rad
same array.rad
same bbox.txt
same cube.txt
close lux.txt 0.005       # -ab 0 without jitter at these points: issue 7's 0.5 %
same size.txt
same pfilt-stars.txt
same pfilt-thresh.txt
same box.rad
same post.rad
same rays.txt
same dims.txt
close bright.txt 0.05     # the count of pixels over 3000 cd/m2 follows rpict's jitter
close mean.txt 0.02       # rpict's default -pj 0.67 jitter moves samples: 2 %
criterion fisheye.hdr
# evalglare's DGP on the two fisheyes within 2 % (the sun-reflection pixels move with
# rpict's jitter)
# evalglare's first line: "dgp,dgi,ugr,vcp,cgi,Lveil: values"; DGP is the first value
for d in ref ours; do sed -n 's/^dgp[^:]*: *//p' "$W/$d/glare.txt" | cut -d' ' -f1 > "$W/$d/dgp.txt"; done
close dgp.txt 0.02
criterion room_def.hdr
# the same octrees from both oconvs, so the reference mkillum and rcontrib print the same
same win_illum.rad
same contrib.txt
cmp -s "$W/ref/illum.oct" "$W/ours/illum.oct" && cmp -s "$W/ref/scene.oct" "$W/ours/scene.oct" &&
  echo "same       illum.oct scene.oct (byte for byte)" || { echo "DIFFERENT  octrees"; fail=1; }
echo "work files in $W"
exit $fail
