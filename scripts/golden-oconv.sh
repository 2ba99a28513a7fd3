#!/bin/bash
# Regenerate the oconv goldens from the reference Radiance 6.0a: octrees of the NREL test
# suite (test/renders, the octrees its rif files make, with -f, -n, -r, -b and -i variants)
# and of our fixtures, compared byte for byte by crates/rtrace-rs/tests/oconv_golden.rs.
#
# The test suite's scene files run generators (!genbox, !genprism, !xform ...) that CI does
# not have, so the octrees are made from expanded copies: every scene file with a `!` line
# is replaced by the reference xform's expansion of it (renders-extra/), made here; the
# others are fixtures/radiance-test/renders as they are. porsche.octf and woman.rtm are
# committed cut after what oconv reads of an instance or a mesh (readoct/readmesh with
# IO_BOUNDS: the cube, then the octree's file list and object count, or the mesh's uv limits).
# Each case is a line of cases.txt: the fixture folder (. for the repository's root, whose
# scenes name their meshes and instances from there), the output name and oconv's
# arguments; a case may use the octree an earlier one wrote (-i).
#
# Also checks, live, that the reference and our oconv give the same bytes on the original
# (unexpanded) files, and reports the count. Run from anywhere.
source "$(dirname "$0")/lib/golden-env.sh"
root=$PWD
export RAYPATH=.:$RADIANCE_REF_LIB
R=$RADIANCE_REF_BIN
G=fixtures/golden/oconv
SRC=/work/radiance-src/test/renders
mkdir -p "$G/renders-extra"

# expanded copies of the suite's files that run commands
for f in fixtures/radiance-test/renders/*.rad fixtures/radiance-test/renders/*.mat; do
    b=$(basename "$f")
    if grep -q '^[[:space:]]*!' "$f"; then
        (cd fixtures/radiance-test/renders && PATH=$R:$PATH "$R/xform" "$b") > "$G/renders-extra/$b"
    fi
done
# the mesh scene's two !xform arguments, as files
(cd "$SRC" && PATH=$R:$PATH "$R/xform" -n plainclothes -s 1.5 -rx 90 -rz -80 -t 1 0 0 -a 9 \
    -rz 40 -i 1 -t -5 2.5 0 ./woman.rad) > "$G/renders-extra/woman1.rad"
(cd "$SRC" && PATH=$R:$PATH "$R/xform" -m chrome -n shiny -s 1.5 -rx 90 -rz -105 -t 1 0 0 \
    -rz 20 -a 9 -rz 40 -i 1 -t -5 2.5 0 ./woman.rad) > "$G/renders-extra/woman2.rad"
# an instance octree and a mesh cut after their bounds
python3 - "$SRC" "$G/renders-extra" <<'PY'
import sys
src, dst = sys.argv[1:]
for f in ("porsche.octf", "woman.rtm"):
    d = open(f"{src}/{f}", "rb").read()
    p = d.index(b"\n\n") + 2 + 2
    for _ in range(4):
        p = d.index(b"\0", p) + 1
    if f.endswith(".octf"):
        while d[p] != 0:
            p = d.index(b"\0", p) + 1
        p += 1 + 4
    else:
        p += 4 * 5
    open(f"{dst}/{f}", "wb").write(d[:p])
PY

# the cases: suite octrees as its rif files make them, then variants
{
    for r in glass inst mirror mist mixtex patterns tfunc trans trans2; do
        args=$(cd "$SRC" && PATH=$R:$PATH rad -n $r.rif 2>/dev/null | grep -E '^\s*oconv' |
            head -1 | sed 's/^\s*oconv //; s/ > .*//')
        echo "renders $r.oct $args"
    done
    M="basic.mat chrome.mat diorama_walls.rad closed_end.rad front_cap.rad woman1.rad woman2.rad rect_fixture.rad"
    echo "renders mesh.oct $M"
    echo "renders meshf.oct -f $M"
    echo "renders inst_f.oct -f basic.mat diorama_walls.rad closed_end.rad front_cap.rad porsches.rad spotlights.rad"
    echo "renders mist_n3.oct -n 3 -r 4096 basic.mat diorama_walls.rad gymbal.rad mist.rad spotlights.rad spotcones.rad"
    echo "renders patterns_r.oct -r 1024 -n 12 basic.mat patterns.mat disks.rad rect_fixture.rad"
    echo "renders glass_b.oct -b -10 -3 -3 16 basic.mat diorama_walls.rad torus.rad glass_ill.rad"
    echo "renders base.oct basic.mat diorama_walls.rad closed_end.rad front_cap.rad"
    echo "renders base_i.oct -i base.oct mirror.rad bubble_in_cube.rad"
    echo "renders basef.oct -f basic.mat diorama_walls.rad closed_end.rad front_cap.rad"
    echo "renders basef_i.oct -i basef.oct ball_in_cube.rad"
    echo "scenes-rpict room.oct sky_jun21_10h.rad skyenv.rad room.rad"
    echo "scenes-rpict pv.oct sky_jun21_10h.rad skyenv.rad pv_array.rad"
    echo "scenes-rpict pv_uf.oct -f sun_jun21_10h.rad skyenv_uniform.rad pv_array.rad"
    echo "scenes prims.oct prims.rad"
    echo "scenes mats.oct mats.rad"
    echo "scenes pv_panel.oct pv_panel.rad"
    echo ". instance.oct fixtures/scenes-mesh/instance.rad"
    echo ". instance_f.oct -f fixtures/scenes-mesh/instance_nested.rad"
    echo ". flat_xf.oct fixtures/scenes-mesh/flat_xf.rad"
    echo ". meshflip.oct -n 4 fixtures/scenes-audit/meshflip.rad"
} > "$G/cases.txt"

# run them in a scratch copy of each folder (the suite's with the expanded files over it)
prep() {
    local d=$1 w=$tmp/$1
    if [ "$d" = . ]; then
        echo "$root"
        return
    fi
    if [ ! -d "$w" ]; then
        mkdir -p "$w"
        if [ "$d" = renders ]; then
            cp fixtures/radiance-test/renders/* "$w/"
            cp "$G"/renders-extra/* "$w/"
        else
            cp -r fixtures/$d/. "$w/"
        fi
    fi
    echo "$w"
}
n=0
while read -r dir out args; do
    w=$(prep "$dir")
    (cd "$w" && "$R/oconv" $args > "$out")
    if [ "$dir" = . ]; then mv "$w/$out" "$G/$out"; else cp "$w/$out" "$G/$out"; fi
    n=$((n + 1))
done < "$G/cases.txt"
echo "wrote $n reference octrees to $G"

# live: the reference and ours on the suite's original files (commands run by both; the
# dielectric and prism rifs need vase.rtm, which the suite does not ship)
OURS=$root/target/release/oconv
if [ -x "$OURS" ]; then
    cp -r "$SRC" "$tmp/orig"
    same=0 all=0
    for r in glass inst mesh mirror mist mixtex patterns tfunc trans trans2; do
        args=$(cd "$SRC" && PATH=$R:$PATH rad -n $r.rif 2>/dev/null | grep -E '^\s*oconv' |
            head -1 | sed 's/^\s*oconv //; s/ > .*//')
        for opt in "" "-f"; do
            all=$((all + 1))
            (cd "$tmp/orig" && eval "PATH=$R:\$PATH $R/oconv $opt $args" > ref.oct 2>/dev/null &&
                eval "PATH=$R:\$PATH $OURS $opt $args" > ours.oct 2>/dev/null) || true
            if cmp -s "$tmp/orig/ref.oct" "$tmp/orig/ours.oct"; then
                same=$((same + 1))
            else
                echo "differs: oconv $opt $args"
            fi
        done
    done
    cmp -s "$SRC/ref/inst.oct" "$G/inst.oct" && echo "inst.oct is the suite's ref/inst.oct byte for byte"
    echo "live, original files: $same of $all octrees identical to the reference's"
fi
