#!/usr/bin/env bash
# Radiance's own test suite (test/ of the Radiance source: cal, gen, px, util, renders),
# run with this project's binaries first on PATH and with the reference 6.0a alone.
#
#   scripts/radiance-test-suite.sh RADIANCE_SOURCE_DIR [TARGET_REGEX]
#
# Per target it prints the reference's result, ours, and which of our tools the target ran
# (each of our binaries is called through a logging shim). One radcompare judges both runs:
# the reference installation has none, so it is compiled here from RADIANCE_SOURCE_DIR's
# src/util/radcompare.c and src/common (gcc), or given as SUITE_RADCOMPARE; ours is left
# off PATH.
#
# Environment:
#   SUITE_OURS  directory of our binaries (default: target/release of this checkout)
#   SUITE_BEFORE  optional second directory of our binaries (e.g. an older build), run as a
#               fourth run "before" against the same reference results
#   SUITE_RES   rad's RES for the render targets (default 128; the Makefile's pfilt reduces
#               every picture to 128x128 before radcompare, so 128 keeps the judge's input
#               size and makes the suite take minutes instead of hours on 2 cores)
#   SUITE_OUT   scratch and results directory (default out/radiance-test-suite)
#   SUITE_TIMEOUT  seconds per target and run (default 900)
#
# Also changed in every run alike: mixtex.rif's photon maps (PGMAP 1M -> 50k, PCMAP 10M ->
# 200k photons), which would otherwise take most of an hour on 2 cores.
#
# renders and px: because RES is changed and three binary inputs are missing from some
# mirrors (px's test.hdr is made from renders/sunset.hdr), the shipped ref/ files do not
# apply. The reference runs each such target once first (run "ref-make", in which radcompare
# is a recorder that copies the result onto the ref/ file it names), then the reference runs
# again ("ref") and ours runs ("ours"), both judged against the recorded files; a target
# counts only where the second reference run passes against the first (its own noise within
# the Makefile's tolerance). The other targets (renders' xform, rad, oconv, obj2mesh,
# rfluxmtx, and all of cal, gen, util) are judged against the shipped ref/ files.
#
# Missing binary inputs are made with the reference's tools, identically for every run:
#   sunset.hdr    pcomb: a 256x256 sky gradient (orange at the horizon, blue at the zenith)
#                 in the angular fisheye that sunset_sky.rad maps with fisheye.cal, with
#                 the view (VIEW= -vta -vh 180 -vv 180) that px's pinterp needs
#   blinds20c.xml bsdf2klems from a diffusing glazing function (10 % reflection, 50 %
#                 transmission, Klems half basis), with Width 1 m and Height 1.2 m written
#                 into its <Material> so that pkgBSDF -s can package it (blinds.rad)
#   vase.rtm      obj2mesh of a vase of revolution (with u,v) written by this script, placed
#                 where vase.rad's transform puts the original (base at -25 -5 -130, 46 tall)
set -u

SRCROOT=${1:?usage: radiance-test-suite.sh RADIANCE_SOURCE_DIR [TARGET_REGEX]}
PATTERN=${2:-.}
REPO=$(cd "$(dirname "$0")/.." && pwd)
OURS=${SUITE_OURS:-$REPO/target/release}
RES=${SUITE_RES:-128}
OUT=${SUITE_OUT:-$REPO/out/radiance-test-suite}
TMO=${SUITE_TIMEOUT:-900}

if [ -z "${RADIANCE_REF_BIN:-}" ]; then
    if [ -x "$REPO/../shared/tools/radiance-ref" ]; then
        eval "$("$REPO/../shared/tools/radiance-ref")"
    elif [ -x /work/shared/tools/radiance-ref ]; then
        eval "$(/work/shared/tools/radiance-ref)"
    fi
fi
: "${RADIANCE_REF_BIN:?the reference Radiance is needed (RADIANCE_REF_BIN)}"
REFLIB=${RADIANCE_REF_LIB:-}
[ -d "$SRCROOT/test" ] || { echo "no test/ in $SRCROOT" >&2; exit 1; }
[ -x "$OURS/rpict" ] || { echo "no binaries in $OURS (cargo build --release --workspace)" >&2; exit 1; }

BEFORE=${SUITE_BEFORE:-}
rm -rf "$OUT"
mkdir -p "$OUT/subst"
make_shims() { # binaries-dir shim-dir: each binary logs its name, then runs; radcompare
    mkdir -p "$2"  # stays the judge's
    for b in "$1"/*; do
        n=$(basename "$b")
        [ -f "$b" ] && [ -x "$b" ] || continue
        case "$n" in radcompare|*.d|*.so) continue ;; esac
        # exec -a keeps argv[0] the bare name, as a PATH lookup gives it: tools that echo
        # their command line (genbox's "# genbox ..." header) must not see the shim's path.
        printf '#!/bin/bash\n[ -n "${SUITE_LOG:-}" ] && echo %s >> "$SUITE_LOG"\nexec -a %s "%s" "$@"\n' \
            "$n" "$n" "$b" > "$2/$n"
        chmod +x "$2/$n"
    done
}
make_shims "$OURS" "$OUT/shim"
[ -n "$BEFORE" ] && make_shims "$BEFORE" "$OUT/shim-before"

export RAYPATH=.:$REFLIB

# --- the judge: Radiance's radcompare, built from the source given ---
mkdir -p "$OUT/judge"
if [ -n "${SUITE_RADCOMPARE:-}" ]; then
    cp "$SUITE_RADCOMPARE" "$OUT/judge/radcompare"
else
    (cd "$OUT/judge" && S=$SRCROOT/src &&
        for f in "$S"/common/*.c; do
            case "$(basename "$f")" in testBSDF.c|loadvars.c) continue ;; esac
            gcc -O2 -w -c -I"$S/common" "$f" -o "$(basename "$f" .c).o" 2>/dev/null
        done
        ar rcs librtcommon.a ./*.o &&
        gcc -O2 -w -I"$S/common" "$S/util/radcompare.c" librtcommon.a -lm -o radcompare) ||
        { echo "cannot build radcompare from $SRCROOT/src (set SUITE_RADCOMPARE)" >&2; exit 1; }
fi

# --- the recorder that stands in for radcompare in run ref-make ---
mkdir -p "$OUT/recorder"
cat > "$OUT/recorder/radcompare" <<'EOF'
#!/usr/bin/env bash
# record: copy the test result (last argument, - for stdin) onto the ref/ file it names;
# a comparison with anything else (a round trip such as ra_rgbe's) is judged as usual
args=("$@"); n=${#args[@]}
ref=${args[n-2]}; res=${args[n-1]}
case "$ref" in ref/*) ;; *) exec "$(dirname "$0")/../judge/radcompare" "$@" ;; esac
if [ "$res" = - ]; then cat > "$ref"; else cp "$res" "$ref"; fi
EOF
chmod +x "$OUT/recorder/radcompare"

regenerated() { # dir target -> whether its ref/ files are the reference's own, remade here
    case "$1/$2" in
        renders/test-xform|renders/test-rad|renders/test-oconv|renders/test-obj2mesh) return 1 ;;
        renders/test-rfluxmtx) return 1 ;;
        renders/*|px/*) return 0 ;;
    esac
    return 1
}

# --- substitutes for missing binary inputs (made once, by the reference) ---
make_substitutes() {
    local d=$OUT/subst R=$RADIANCE_REF_BIN
    (cd "$d" && export PATH=$R:$PATH &&
        "$R/pcomb" -x 256 -y 256 -e \
            'r=sqrt((x/xres-.5)^2+(y/yres-.5)^2)*2;h=if(1-r,1-r,0);ro=2*(1-h)+.2;go=1.2*(1-h)+.5*h;bo=.3+1.5*h' \
            2> pcomb.err | "$R/getinfo" -a 'VIEW= -vta -vh 180 -vv 180' > sunset.hdr
        cat > glazing.cal <<'EOF'
{ substitute for blinds20c.xml: a diffusing glazing, 10% reflection, 50% transmission }
bsdf(ix,iy,iz,ox,oy,oz) = if(iz*oz, .1/PI, .5/PI);
EOF
        "$R/bsdf2klems" -h -n 64 -f glazing.cal bsdf 2> bsdf2klems.err |
            sed 's#<Thickness></Thickness>#<Thickness unit="Meter">0.02</Thickness>\n\t\t<Width unit="Meter">1</Width>\n\t\t<Height unit="Meter">1.2</Height>#; s#<Name></Name>#<Name>blinds20c substitute</Name>#' \
            > blinds20c.xml
        python3 - <<'EOF' > vase.obj
import math
# a vase of revolution about (-25, -5), base at z=-130, 46 units tall (vase.rad scales by .005)
nu, nv = 48, 24
prof = lambda t: 6 + 10 * math.sin(math.pi * (0.15 + 0.8 * t)) - 4 * t
for j in range(nv + 1):
    t = j / nv
    for i in range(nu + 1):
        a = 2 * math.pi * i / nu
        r = prof(t)
        print("v %.6f %.6f %.6f" % (-25 + r * math.cos(a), -5 + r * math.sin(a), -130 + 46 * t))
        print("vt %.6f %.6f" % (i / nu, t))
w = nu + 1
for j in range(nv):
    for i in range(nu):
        p = j * w + i + 1
        q = p + w
        print("f %d/%d %d/%d %d/%d %d/%d" % (p, p, p + 1, p + 1, q + 1, q + 1, q, q))
EOF
        "$R/obj2mesh" vase.obj vase.rtm 2> obj2mesh.err)
}
make_substitutes

# test-rtrace's picture (vwrays | rtrace -x 2048 -y 1991, the fisheye's own aspect) at
# twice RES; vwrays fits a view's aspect into the size asked for, and rtrace must be told
# the size vwrays makes (2048 x 1991 scaled down is not a whole number of pixels), so the
# size comes from the reference's vwrays -d
RT_RES=$("$RADIANCE_REF_BIN/vwrays" -d -vf "$SRCROOT/test/renders/fish.vf" \
    -x $((2 * RES)) -y $((2 * RES * 1991 / 2048)))

# --- copies of test/, one per run ---
prepare() { # run-name
    local d=$OUT/$1
    mkdir -p "$d"
    cp -r "$SRCROOT/test/." "$d/"
    local r=$d/renders
    for f in sunset.hdr blinds20c.xml vase.rtm; do
        [ -s "$r/$f" ] || cp "$OUT/subst/$f" "$r/$f"
    done
    # rad's RES on its command line for every picture; rtrace's picture scaled alike
    sed -i -E \
        -e 's/^(\trad .*\.rif)$/\1 RES=$(SUITE_RES)/' \
        -e 's/^(\trad .*\.rif) (OPT=.*)$/\1 \2 RES=$(SUITE_RES)/' \
        -e "s/-x 2048 -y 1991/$RT_RES/g" \
        "$r/Makefile"
    # mixtex's photon maps (1M global, 10M caustic photons) take most of an hour on 2
    # cores; fewer photons, the same in every run
    sed -i -E -e 's/^(PGMAP *= *mixtex.gpm) 1M/\1 50k/' -e 's/^(PCMAP *= *mixtex.cpm) 10M/\1 200k/' \
        "$r/mixtex.rif"
}

targets_of() { # Makefile -> the targets of its "all:" rule
    awk '/^all:/{on=1} on{print; if ($0 !~ /\\$/) exit}' "$1" |
        sed -e 's/^all://' -e 's/\\//g' | tr -s ' \t' '\n\n' | grep -v '^$'
}

run_target() { # run-name dir target -> prints PASS/FAIL, logs
    local run=$1 dir=$2 t=$3 d=$OUT/$1/$2 path
    local log=$OUT/logs/$run.$dir.$t
    mkdir -p "$OUT/logs"
    : > "$log.tools"
    if [ "$run" = ours ]; then
        path=$OUT/judge:$OUT/shim:$RADIANCE_REF_BIN:$PATH
    elif [ "$run" = before ]; then
        path=$OUT/judge:$OUT/shim-before:$RADIANCE_REF_BIN:$PATH
    elif [ "$run" = ref-make ]; then
        path=$OUT/recorder:$RADIANCE_REF_BIN:$PATH
    else
        path=$OUT/judge:$RADIANCE_REF_BIN:$PATH
    fi
    if (cd "$d" && SUITE_LOG=$log.tools PATH=$path timeout "$TMO" \
        make -s SUITE_RES="$RES" "$t" > "$log.out" 2> "$log.err"); then
        echo PASS
    else
        echo FAIL
    fi
}

DIRS="cal gen px util renders"
RUNS="ref-make ref ours"
[ -n "$BEFORE" ] && RUNS="$RUNS before"
for run in $RUNS; do prepare "$run"; done

RESULTS=$OUT/results.tsv
printf 'dir\ttarget\tref\tours\tour tools\tbefore\tbefore tools\n' > "$RESULTS"
for dir in $DIRS; do
    for t in $(targets_of "$SRCROOT/test/$dir/Makefile"); do
        echo "$dir/$t" | grep -Eq "$PATTERN" || continue
        if regenerated "$dir" "$t"; then
            run_target ref-make "$dir" "$t" > /dev/null
            for run in $RUNS; do
                [ "$run" = ref-make ] || cp -r "$OUT/ref-make/$dir/ref/." "$OUT/$run/$dir/ref/"
            done
        fi
        ref=$(run_target ref "$dir" "$t")
        ours=$(run_target ours "$dir" "$t")
        tools=$(sort -u "$OUT/logs/ours.$dir.$t.tools" | tr '\n' ' ' | sed 's/ $//')
        before=- btools=-
        if [ -n "$BEFORE" ]; then
            before=$(run_target before "$dir" "$t")
            btools=$(sort -u "$OUT/logs/before.$dir.$t.tools" | tr '\n' ' ' | sed 's/ $//')
        fi
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$dir" "$t" "$ref" "$ours" "${tools:--}" \
            "$before" "${btools:--}" | tee -a "$RESULTS"
    done
done

echo
echo "per directory: targets, passed by 6.0a, passed by ours, of them running our tools" \
    "[, passed by before, of them running its tools]"
awk -F'\t' 'NR > 1 {
    n[$1]++; if ($3 == "PASS") r[$1]++; if ($4 == "PASS") o[$1]++
    if ($4 == "PASS" && $5 != "-") u[$1]++
    if ($6 == "PASS") b[$1]++
    if ($6 == "PASS" && $7 != "-") bu[$1]++
    if ($6 != "-") hasb = 1
    if ($3 == "PASS" && $4 != "PASS") miss = miss "  " $1 "/" $2 " (" $5 ")\n"
} END {
    for (d in n) {
        printf "%-8s %3d %3d %3d %3d", d, n[d], r[d] + 0, o[d] + 0, u[d] + 0
        if (hasb) printf "   %3d %3d", b[d] + 0, bu[d] + 0
        printf "\n"
    }
    if (miss != "") printf "passed by 6.0a, not by ours:\n%s", miss
}' "$RESULTS"
echo "logs: $OUT/logs/<run>.<dir>.<target>.{out,err,tools}"
