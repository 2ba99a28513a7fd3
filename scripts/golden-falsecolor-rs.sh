#!/usr/bin/env bash
# Golden pictures for falsecolor-rs from the reference falsecolor: Radiance's Perl script
# src/px/falsecolor.pl (from ../radiance-src) running on the reference 6.0a binaries.
# Inputs are made here too (pfilt-downscaled photo, pcomb ramps, an rpict fisheye render).
# Every case is one line of fixtures/golden/falsecolor-rs/cases.txt: "name|arguments";
# the exact command that made name.hdr is written to name.cmd.
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/falsecolor-rs
SRC=$(cd ../radiance-src && pwd)
PHOTO=$(cd ../shared/data/measured && pwd)/evalglare-fisheye-2003-11-04.hdr
FONTDIR=$(cd ../shared/data/radiance-lib && pwd)
# phisto (used by -s a) is a script of the Radiance source, not among the reference
# binaries: put a wrapper for it on PATH.
BIN=$tmp
printf '#!/bin/sh\nexec perl %s/src/px/phisto.pl "$@"\n' "$SRC" > "$BIN/phisto"
chmod +x "$BIN/phisto"
export PATH="$BIN:$RADIANCE_REF_BIN:$PATH"
export RAYPATH=".:$RADIANCE_REF_LIB:$FONTDIR"
mkdir -p "$G/inputs"
cd "$G"

# --- inputs
pfilt -1 -x 256 -y 256 "$PHOTO" > inputs/photo256.hdr
pcomb -x 300 -y 200 -e 'lo=10^(4*x/xres-1)*(1+y/yres)/179' > inputs/ramp.hdr
pcomb -x 300 -y 200 -e 'ro=x/xres*3;go=y/yres*2;bo=(x+y)/500' > inputs/colours.hdr
pfilt -1 -e 2 inputs/photo256.hdr > inputs/photo256-exposed.hdr
cat > inputs/office.rad <<'SCENE'
# A 6 x 8 x 3 m office (y from 0 to 8) whose south wall (y = 0) is glazed; the sun of a
# June morning shines in.
!gensky 6 21 9.5 +s -a 42 -o 71 -m 75
skyfunc glow skyglow 0 0 4 .9 .9 1.1 0
skyglow source sky 0 0 4 0 0 1 180
skyfunc glow groundglow 0 0 4 1.1 .9 .6 0
groundglow source ground 0 0 4 0 0 -1 180
void plastic wall 0 0 5 .6 .6 .6 0 0
void plastic floor 0 0 5 .3 .25 .2 0 0
void plastic desk 0 0 5 .7 .7 .65 .03 .05
void glass pane 0 0 3 .86 .86 .86
wall polygon ceiling 0 0 12 -3 0 3  3 0 3  3 8 3  -3 8 3
floor polygon floor 0 0 12 -3 0 0  -3 8 0  3 8 0  3 0 0
wall polygon west 0 0 12 -3 0 0  -3 0 3  -3 8 3  -3 8 0
wall polygon east 0 0 12 3 0 0  3 8 0  3 8 3  3 0 3
wall polygon north 0 0 12 -3 8 0  -3 8 3  3 8 3  3 8 0
wall polygon parapet 0 0 12 -3 0 0  3 0 0  3 0 .8  -3 0 .8
pane polygon window 0 0 12 -3 0 .8  3 0 .8  3 0 3  -3 0 3
desk polygon desktop 0 0 12 -1 2 .75  1 2 .75  1 3 .75  -1 3 .75
SCENE
oconv inputs/office.rad > "$BIN/office.oct"
rpict -vta -vp 0 6 1.2 -vd 0 -1 0 -vu 0 0 1 -vh 180 -vv 180 -x 256 -y 256 -ab 1 -ad 256 \
  -as 64 -aa .2 -ar 32 -ps 2 -lw 1e-4 "$BIN/office.oct" > inputs/fisheye-render.hdr

# --- goldens: arguments are split at blanks, never globbed (expressions contain '*').
set -f
while IFS='|' read -r name args; do
  [ -z "$name" ] && continue
  case "$name" in \#*) continue ;; esac
  cmd="perl ../radiance-src/src/px/falsecolor.pl $args"
  echo "$cmd" > "$name.cmd"
  # shellcheck disable=SC2086
  perl "$SRC/src/px/falsecolor.pl" $args > "$name.hdr"
  echo "$name: $(getinfo -d < "$name.hdr")"
done < cases.txt
