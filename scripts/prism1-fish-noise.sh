#!/bin/bash
# How often Radiance's own suite target renders/test-prism1-fish passes, for 6.0a against
# itself and for ours against 6.0a: the target's rad commands (RES=128: the ambient
# overture, rpict -x 256 -y 256 -ps 6 -pt .08 with rad's Med/Hi options and render.opt's
# -u+, pfilt /2, the Makefile's pfilt to 128x128) run N times with each renderer, then the
# Makefile's radcompare -rel 0.007 -rms 0.1 -max 1.5 on every pair of pictures.
#
#   scripts/prism1-fish-noise.sh RADIANCE_SOURCE_DIR [N]
#
# Needs the reference (scripts/lib/golden-env.sh), our release rpict, and Radiance's
# radcompare built from the source (as scripts/radiance-test-suite.sh builds it) or given
# as RADCOMPARE. Writes to ${OUT:-/tmp/prism1-noise}.
set -euo pipefail
SRC=${1:?usage: $0 RADIANCE_SOURCE_DIR [N]}
N=${2:-8}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
eval "$(/work/shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
OURS=${SUITE_OURS:-$ROOT/target/release}
OUT=${OUT:-/tmp/prism1-noise}
mkdir -p "$OUT"
cp -r "$SRC/test/renders/." "$OUT/"
cd "$OUT"
export PATH=$R:$PATH RAYPATH=.:$RADIANCE_REF_LIB

if [ -z "${RADCOMPARE:-}" ]; then
    mkdir -p judge
    (cd judge && S=$SRC/src &&
        for f in "$S"/common/*.c; do
            case "$(basename "$f")" in testBSDF.c|loadvars.c) continue ;; esac
            gcc -O2 -w -c -I"$S/common" "$f" -o "$(basename "$f" .c).o" 2>/dev/null || true
        done
        ar rcs librtcommon.a ./*.o &&
        gcc -O2 -w -I"$S/common" "$S/util/radcompare.c" librtcommon.a -lm -o radcompare)
    RADCOMPARE=$OUT/judge/radcompare
fi

# the suite's substitutes for the inputs this mirror lacks (radiance-test-suite.sh)
[ -s sunset.hdr ] || pcomb -x 256 -y 256 -e \
    'r=sqrt((x/xres-.5)^2+(y/yres-.5)^2)*2;h=if(1-r,1-r,0);ro=2*(1-h)+.2;go=1.2*(1-h)+.5*h;bo=.3+1.5*h' \
    2>/dev/null | getinfo -a 'VIEW= -vta -vh 180 -vv 180' > sunset.hdr
if [ ! -s vase.rtm ]; then
    sed -n '/python3 - <<.EOF. > vase.obj/,/^EOF/p' "$ROOT/scripts/radiance-test-suite.sh" |
        sed '1d;$d' | python3 > vase.obj
    obj2mesh vase.obj vase.rtm 2>/dev/null
fi
oconv basic.mat gold.mat diorama_walls.rad rect_opening.rad front_cap.rad \
    "!xform -m gold ./vase.rad" sunset_sky.rad prism1.rad > prism1.oct

V="-vts -vp -4.25514 3.89431 1.97742 -vd -0.700687 -1.28443 -0.21925 -vh 140 -vv 140"
render() { # rpict tag
    local amb=$2.amb
    rm -f "$amb"
    local c="-dp 512 -ar 49 -ms 0.13 -ds .3 -dt .07 -dc .7 -dr 1 -ss 1 -st .1 -ab 1 -af $amb
        -aa .1 -ad 1536 -as 392 -av 0.12 0.12 0.12 -lr 8 -lw 1e-4 -u+ -st .02 -ss 32"
    # shellcheck disable=SC2086
    "$1" $V $c -ps 6 -pt .08 -x 64 -y 64 -ps 1 prism1.oct > /dev/null
    # shellcheck disable=SC2086
    "$1" $V -x 256 -y 256 $c -ps 6 -pt .08 prism1.oct > "$2.unf"
    pfilt -1 -e 1.5 -r .6 -x /2 -y /2 "$2.unf" | pfilt -1 -r 1 -x 128 -y 128 -pa 1 > "$2.hdr"
}
for k in $(seq "$N"); do
    render "$R/rpict" "ref_$k"
    render "$OURS/rpict" "ours_$k"
    echo "run $k of $N" >&2
done
pairs() { # a-prefix b-prefix same -> "passed/total"
    local p=0 n=0
    for i in $(seq "$N"); do
        for j in $(seq "$N"); do
            if [ "$3" = same ] && [ "$i" -ge "$j" ]; then continue; fi
            n=$((n + 1))
            if "$RADCOMPARE" -rel 0.007 -rms 0.1 -max 1.5 "$1_$i.hdr" "$2_$j.hdr" > /dev/null 2>&1; then
                p=$((p + 1))
            fi
        done
    done
    echo "$p/$n"
}
echo "6.0a against 6.0a: $(pairs ref ref same) pairs pass"
echo "6.0a against ours: $(pairs ref ours cross) pairs pass"
echo "ours against ours: $(pairs ours ours same) pairs pass"
