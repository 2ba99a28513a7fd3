#!/usr/bin/env bash
# Regenerate rad-picture's test pictures (fixtures/pictures/) and golden outputs
# (fixtures/golden/rad-picture/) from the reference Radiance 6.0a.
# Every golden NAME has NAME.cmd (the exact reference command) and NAME.out (its
# stdout, or "fnv1a64 <hex> <bytes>" for outputs over 16 kB); manifest.tsv
# lists them for the tests: name, tool, stdin file ("-" none), kind (file|hash), args...
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=.:$RADIANCE_REF_LIB
R=$RADIANCE_REF_BIN
P=fixtures/pictures
G=fixtures/golden/rad-picture
SRC=${RADIANCE_SRC:-/work/radiance-src}
mkdir -p "$P" "$G"
rm -f "$G"/*.out "$G"/*.cmd "$G"/manifest.tsv

# Run a reference tool under its own name (argv[0] goes into headers).
ref() { local t=$1; shift; (exec -a "$t" "$R/$t" "$@"); }

fnv() { python3 -c '
import sys
h = 0xcbf29ce484222325
d = sys.stdin.buffer.read()
for b in d:
    h ^= b
    h = (h * 0x100000001b3) & 0xffffffffffffffff
print("fnv1a64 %016x %d" % (h, len(d)))'; }

# golden NAME KIND STDIN TOOL ARGS... : run the reference with stdout to a file (so
# that FORMAT= padding, which depends on ftell(stdout), is as for a file).
golden() {
  local name=$1 kind=$2 stdin=$3 tool=$4; shift 4
  local in=/dev/null; [ "$stdin" != - ] && in=$stdin
  local tmp; tmp=$(mktemp)
  set +e; ref "$tool" "$@" < "$in" > "$tmp" 2>/dev/null; local rc=$?; set -e
  # Outputs over 16 kB are kept as a hash only (the repository stays small), except
  # "keep" ones, which feed the reverse conversions.
  if [ "$kind" = file ] && [ "$(stat -c %s "$tmp")" -gt 16384 ]; then kind=hash; fi
  [ "$kind" = keep ] && kind=file
  if [ "$kind" = hash ]; then fnv < "$tmp" > "$G/$name.out"; else cp "$tmp" "$G/$name.out"; fi
  rm -f "$tmp"
  { printf '%s' "$tool"; for a in "$@"; do printf ' %q' "$a"; done
    [ "$stdin" != - ] && printf ' < %q' "$stdin"; printf '\n# exit status %d\n' "$rc"; } > "$G/$name.cmd"
  { printf '%s\t%s\t%s\t%s\t%d' "$name" "$tool" "$stdin" "$kind" "$rc"; for a in "$@"; do printf '\t%s' "$a"; done; printf '\n'; } >> "$G/manifest.tsv"
}

# ---- test pictures made by the reference ----
ref pcomb -x 37 -y 23 -e 'ro=exp(x/3-6);go=if(y-11,x*y/100,0);bo=if(x-30,1e-30,.3+.2*sin(x+y))' > "$P/grad.hdr"
ref pcomb -x 5 -y 3 -e 'ro=x;go=y;bo=x*y+.5' > "$P/tiny.hdr"
ref pcomb -x 33000 -y 2 -e 'ro=x/33000;go=y;bo=1' > "$P/wide.hdr"
ref pvalue -h -H -d "$P/grad.hdr" > "$P/grad.txt"
ref pvalue -r -u -h -d -y 23 +x 37 "$P/grad.txt" > "$P/flat.hdr"
i=0
for o in "-y 23 +x 37" "-y 23 -x 37" "+y 23 +x 37" "+y 23 -x 37" "+x 37 -y 23" "-x 37 -y 23" "+x 37 +y 23" "-x 37 +y 23"; do
  # shellcheck disable=SC2086
  ref pvalue -r -h -d $o "$P/grad.txt" > "$P/orient$i.hdr"; i=$((i+1))
done
ref ra_xyze -c "$P/grad.hdr" "$P/xyze.hdr"
ref pfilt -1 -e 2 "$P/grad.hdr" | ref pfilt -1 -e 1.5 > "$P/expo.hdr"
ref oconv "$P/tiny-scene.rad" > "$P/tiny-scene.oct"
ref rpict -vta -vp 0 -4 1.5 -vd 0 1 -0.2 -vh 180 -vv 180 -x 40 -y 40 -ab 0 "$P/tiny-scene.oct" > "$P/render-vta.hdr"
ref rpict -vtv -vp 0 -4 1.5 -vd 0 1 -0.2 -vh 50 -vv 40 -x 48 -y 32 -ab 0 "$P/tiny-scene.oct" > "$P/render-vtv.hdr"
ref rpict -vts -vp 0.1234567891 -3.987654321 1.5 -vd 0.0123456 1 -0.2 -vu 0.01 0.02 1 -vh 123.456789 -vv 98.7654321 \
  -vs 0.0123456 -vl -0.0654321 -vo 0.0314159 -va 50.5 -x 8 -y 8 -ab 0 "$P/tiny-scene.oct" > "$P/render-odd.hdr"
rm -f "$P/grad.txt"
# ---- pictures copied as data (see SOURCES.md) ----
cp ../shared/data/measured/evalglare-fisheye-2003-11-04.hdr "$P/"
if [ -d "$SRC/test" ]; then
  cp "$SRC/test/renders/ref/mirror_fish.hdr" "$P/"
  cp "$SRC/test/test data/Earth128.pic" "$P/"
  cp "$SRC/test/px/ref/test.hdr" "$P/radiance-test.hdr"
fi

# ---- goldens ----
small="grad tiny flat orient0 orient1 orient2 orient3 orient4 orient5 orient6 orient7 xyze expo render-vta render-vtv Earth128"
large="wide evalglare-fisheye-2003-11-04 mirror_fish radiance-test"
all="$small $large"
files=(); for p in $all; do f=$P/$p.hdr; [ -f "$f" ] || f=$P/$p.pic; files+=("$f"); done
golden getinfo-all file - getinfo "${files[@]}"
golden getinfo-d-all file - getinfo -d "${files[@]}" /nonexistent.hdr
golden getinfo+d-all file - getinfo +d "${files[@]}"
golden getinfo-stdin file "$P/grad.hdr" getinfo
golden getinfo-stdin-d file "$P/grad.hdr" getinfo -d
golden getinfo-dash-d file "$P/tiny.hdr" getinfo -d -
golden getinfo-a file "$P/tiny.hdr" getinfo -a "SOFTWARE= test" "EXPOSURE=2"
golden getinfo-r file "$P/expo.hdr" getinfo -r EXPOSURE "VIEW= -vth"
golden getinfo-c file "$P/grad.hdr" getinfo +d -c cat
golden getinfo-octree file - getinfo -d "$P/tiny-scene.oct"
golden getinfo+d-octree file - getinfo +d "$P/tiny-scene.oct"
opts=("" "-h -H -d" "-o" "-O" "-b" "-pg" "-di" "-u" "-e +1" "-R -e 0.3" "-g 2.2" "-h -H -df" "-dd" "-dF"
      "-db" "-dw" "-dW" "-n -df" "-b -df" "+H -h -dd -o" "-H -df" "-b -di" "-pb -db" "-u -o -b" "-b -dw")
feeds=" 0 1 2 6 11 12 13 14 15 "
for p in $small; do
  f=$P/$p.hdr; [ -f "$f" ] || f=$P/$p.pic
  k=0
  for o in "${opts[@]}"; do
    kind=file
    [ "$p" = grad ] && [[ "$feeds" == *" $k "* ]] && kind=keep
    [ "$p" = expo ] && [ $k = 2 ] && kind=keep
    # Every option on the main pictures, a few on the orientation variants.
    if [[ "$p" == orient* || "$p" == flat ]] && [[ " 0 3 11 23 " != *" $k "* ]]; then k=$((k+1)); continue; fi
    # shellcheck disable=SC2086
    golden "pvalue-$p-$k" $kind - pvalue $o "$f"; k=$((k+1))
  done
done
for p in $large; do
  f=$P/$p.hdr
  [ -f "$f" ] || continue
  golden "pvalue-$p-ascii" hash - pvalue "$f"
  golden "pvalue-$p-df" hash - pvalue -h -H -df "$f"
  golden "pvalue-$p-o-b" hash - pvalue -o -b -h -H -d "$f"
done
# reverse conversions, fed by forward goldens
gi=$G/pvalue-grad
golden rev-ascii file "$gi-0.out" pvalue -r
golden rev-data file "$gi-1.out" pvalue -r -h -d -y 23 +x 37
golden rev-float-header file "$gi-12.out" pvalue -r
golden rev-float file "$gi-11.out" pvalue -r -h -df -y 23 +x 37
golden rev-float-swapped file "$gi-13.out" pvalue -r -dF
golden rev-byte file "$gi-14.out" pvalue -r -db
golden rev-word file "$gi-15.out" pvalue -r -dw
golden rev-int file "$gi-6.out" pvalue -r -di
golden rev-flat file "$gi-1.out" pvalue -r -u -h -d -y 23 +x 37
golden rev-expo file "$gi-1.out" pvalue -r -h -d -e +2 -y 23 +x 37
golden rev-gamma file "$gi-1.out" pvalue -r -h -d -g 2.2 -y 23 +x 37
golden rev-xyz file "$gi-1.out" pvalue -r -h -d -pXYZ -y 23 +x 37
golden rev-prims file "$gi-1.out" pvalue -r -h -d -p .64 .33 .3 .6 .15 .06 .3127 .329 -y 23 +x 37
golden rev-order file "$gi-1.out" pvalue -r -h -d -R +y 23 -x 37
golden rev-cols file "$gi-1.out" pvalue -r -h -d -x 37 +y 23
golden rev-short file "$gi-1.out" pvalue -r -h -d -y 40 +x 37
golden rev-short-flat file "$gi-1.out" pvalue -r -u -h -d -y 40 +x 37
golden rev-original file "$G/pvalue-expo-2.out" pvalue -r -o
golden rev-skip-stdin file "$gi-11.out" pvalue -r -h -df -s 12 -y 22 +x 37
golden rev-skip-file file - pvalue -r -h -df -s 24 -y 22 +x 37 "$gi-11.out"
golden fwd-skip file - pvalue -s 11 -h "$P/grad.hdr"
golden rev-three-files file - pvalue -r -h -df -y 23 +x 37 "$gi-11.out" "$gi-11.out" "$gi-11.out"
golden rev-nonint file - pvalue -r -h -n -df -y 11 +x 37 "$gi-11.out"
# ---- pfilt -1 -r 1 reductions (test/renders/Makefile's RDU_PFILT), pictures kept ----
rm -f "$G"/pfilt.tsv "$G"/pfilt-*
k=0
while IFS= read -r line; do
  [ -z "$line" ] && continue
  set -- $line
  src=$1; shift
  ref pfilt "$@" "$P/$src" > "$G/pfilt-$k.hdr"
  printf 'pfilt %s %s\n' "$*" "$P/$src" > "$G/pfilt-$k.cmd"
  printf 'pfilt-%d\t%s\t%s\n' "$k" "$src" "$*" >> "$G/pfilt.tsv"
  k=$((k+1))
done <<'PFILT'
render-vta.hdr -1 -r 1 -x 32 -y 32 -pa 1
render-vtv.hdr -1 -r 1 -x 32 -y 32 -pa 1
grad.hdr -1 -r 1 -x 16 -y 16 -pa 1
grad.hdr -1 -r 0.6 -x 20 -y 11
mirror_fish.hdr -1 -r 1 -x 128 -y 128 -pa 1
evalglare-fisheye-2003-11-04.hdr -1 -r 1 -x 128 -y 128 -pa 1
radiance-test.hdr -1 -r 1 -x 128 -y 128 -pa 1
PFILT

# ---- views: the reference's rays for every pixel (vwrays -fd: origin, direction) ----
rm -f "$G"/views.tsv "$G"/vwrays-*
k=0
while IFS= read -r v; do
  [ -z "$v" ] && continue
  # shellcheck disable=SC2086
  ref vwrays -fd -pa 0 -x 16 -y 12 $v > "$G/vwrays-$k.out"
  printf 'vwrays -fd -pa 0 -x 16 -y 12 %s\n' "$v" > "$G/vwrays-$k.cmd"
  printf 'vwrays-%d\t%s\n' "$k" "$v" >> "$G/views.tsv"
  k=$((k+1))
done <<'VIEWS'
-vtv -vp 1 2 3 -vd 0.3 1 -0.2 -vu 0 0 1 -vh 60 -vv 45
-vtv -vp 0 0 0 -vd 0 2 0 -vh 30 -vv 20 -vs 0.3 -vl -0.2 -vo 0.5 -va 10
-vtl -vp 1 2 3 -vd 1 1 0 -vu 0 0 1 -vh 4 -vv 3 -vo 1
-vtc -vp 1 2 3 -vd 0 1 0.1 -vh 300 -vv 90
-vth -vp 0 0 1 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180
-vth -vp 0 0 1 -vd 1 0 0 -vh 150 -vv 120 -vs 0.1
-vta -vp 0 0 1 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180
-vta -vp 0 -4 1.5 -vd 0 1 -0.2 -vh 360 -vv 360
-vta -vp 0 0 0 -vd 0 1 0 -vh 182 -vv 182 -vl 0.05
-vts -vp 0 0 0 -vd 0 1 0 -vh 200 -vv 200
-vts -vp 0.1 0.2 0.3 -vd 0.0123 1 -0.2 -vu 0.01 0.02 1 -vh 123.456789 -vv 98.7654321 -vs 0.0123 -vl -0.0654
VIEWS
# ---- radcompare: the reference build has none, so Radiance's own radcompare.c is
# compiled from the LBNL source (a git checkout in RADIANCE_GIT, ref RADIANCE_GIT_REF)
# when available; otherwise the committed radcompare goldens are kept.
RADIANCE_GIT=${RADIANCE_GIT:-/work/.mirror/LBNL-ETA+Radiance/repo}
RADIANCE_GIT_REF=${RADIANCE_GIT_REF:-master}
if git -C "$RADIANCE_GIT" rev-parse -q --verify "$RADIANCE_GIT_REF" >/dev/null 2>&1; then
  rm -f "$G"/radcompare.tsv "$G"/radcompare-*
  B=$(mktemp -d)
  git -C "$RADIANCE_GIT" archive "$RADIANCE_GIT_REF" src/common src/util/radcompare.c | tar x -C "$B"
  printf '#include <stdio.h>\n#include <stdlib.h>\nvoid quit(int c){exit(c);}\nvoid eputs(const char *s){fputs(s,stderr);}\n' > "$B/stub.c"
  (cd "$B/src" && gcc -O1 -w -I common -o "$B/radcompare" util/radcompare.c \
    common/{header,resolu,color,lookup,depthcodec,normcodec,words,fixargv0,fputword,image,fvect,dircode,portio,strlcpy,badarg,byteswap,urand}.c \
    "$B/stub.c" -lm)
  rev=$(git -C "$RADIANCE_GIT" rev-parse "$RADIANCE_GIT_REF")
  ref pcomb -s 1.004 "$P/grad.hdr" > "$P/grad-scaled.hdr"
  ref pcomb -e 'ro=ri(1)*(1+.03*sin(x*y));go=gi(1);bo=bi(1)' "$P/grad.hdr" > "$P/grad-wobble.hdr"
  k=0
  while IFS= read -r line; do
    [ -z "$line" ] && continue
    # shellcheck disable=SC2086
    set -- $line
    set +e; (exec -a radcompare "$B/radcompare" "$@") > "$G/radcompare-$k.out" 2>/dev/null; rc=$?; set -e
    printf 'radcompare %s\n# Radiance radcompare.c built from LBNL-ETA/Radiance %s\n# exit status %d\n' "$*" "$rev" "$rc" > "$G/radcompare-$k.cmd"
    printf 'radcompare-%d\t%d\t%s\n' "$k" "$rc" "$*" >> "$G/radcompare.tsv"
    k=$((k+1))
  done <<RC
$P/grad.hdr $P/flat.hdr
-v $P/grad.hdr $P/orient0.hdr
$P/grad.hdr $P/orient1.hdr
$P/grad.hdr $P/expo.hdr
-h $P/grad.hdr $P/expo.hdr
-v $P/render-vta.hdr $P/render-vtv.hdr
$P/grad.hdr $P/xyze.hdr
-v $P/grad.hdr $P/grad-scaled.hdr
-v -rms 1e-4 $P/grad.hdr $P/grad-scaled.hdr
-v -max 1e-3 $P/grad.hdr $P/grad-scaled.hdr
-v $P/grad.hdr $P/grad-wobble.hdr
-v -rel 0.5 -rms 0.02 -max 0.1 $P/grad.hdr $P/grad-wobble.hdr
-w -rel 0.007 -rms 0.1 -max 1.5 $P/grad.hdr $P/grad-wobble.hdr
-s $P/grad.hdr $P/grad-wobble.hdr
-v $G/pfilt-4.hdr $G/pfilt-5.hdr
-v $P/tiny-scene.rad $P/SOURCES.md
-v -c# $P/tiny-scene.rad $P/tiny-scene.rad
-v $G/pvalue-grad-0.out $G/pvalue-grad-2.out
-v $G/pvalue-grad-0.out $G/pvalue-grad-8.out
-v -rel 0 -max 1 $G/pvalue-grad-0.out $G/pvalue-grad-8.out
-v $G/pvalue-grad-12.out $G/pvalue-grad-13.out
-v $G/pvalue-grad-11.out $G/pvalue-grad-12.out
-v $G/vwrays-0.out $G/vwrays-1.out
$P/grad.hdr
RC
  rm -rf "$B"
else
  echo "no Radiance git checkout at $RADIANCE_GIT: radcompare goldens kept" >&2
fi

echo "goldens: $(wc -l < "$G/manifest.tsv") in $G, views: $(wc -l < "$G/views.tsv")"
