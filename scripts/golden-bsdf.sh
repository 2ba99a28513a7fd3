#!/bin/bash
# The BSDF goldens, from the reference Radiance 6.0a:
#  1. the test glazings of fixtures/bsdf made from the functions of glazings.cal by
#     bsdf2klems and bsdf2ttree (clear, diffusing, specular-lobed; Klems full, half and
#     quarter bases, isotropic and anisotropic tensor trees), and coloured Klems files and
#     tensor trees from coloured.cal;
#  2. checkBSDF's summary of every fixture file (Lambertian parts, largest directional
#     hemispherical value, resolution) -> fixtures/golden/bsdf/checkBSDF.txt;
#  3. rtrace of the scenes of fixtures/scenes-bsdf with BSDF and aBSDF materials
#     -> fixtures/golden/bsdf/<name>.out with the command in <name>.cmd.
# Set GEN=0 to keep the fixture glazings as they are (they are committed), ONLY=prefix to
# remake only the rtrace goldens whose names start with it.
source "$(dirname "$0")/lib/golden-env.sh"
B=fixtures/bsdf
G=fixtures/golden/bsdf
S=fixtures/scenes-bsdf
mkdir -p "$G"
export RAYPATH=.:$PWD/$B:$PWD/$S:$RADIANCE_REF_LIB
export PATH=$RADIANCE_REF_BIN:$PATH   # bsdf2klems and bsdf2ttree run wrapBSDF, rttree_reduce

if [ "${GEN:-1}" = 1 ]; then
    (cd $B &&
        bsdf2klems -p -n 64 +forward -f glazings.cal clear > clear_klems.xml &&
        bsdf2klems -p -n 64 -h +forward -f glazings.cal diffusing > diffusing_klemsh.xml &&
        bsdf2klems -p -n 64 -q -f glazings.cal lobed > lobed_klemsq.xml &&
        bsdf2ttree -p -t3 -g 6 +forward -f glazings.cal clear > clear_tt3.xml &&
        bsdf2ttree -p -t3 -g 5 +forward -f glazings.cal lobed > lobed_tt3.xml &&
        bsdf2ttree -p -t4 -g 4 -f glazings.cal lobed > lobed_tt4.xml &&
        # coloured Klems files: CIE-X, Y and Z functions made one by one, then spliced
        for c in x y z; do
            bsdf2klems -p -n 64 -q +forward -f coloured.cal tinted_$c > "$tmp/tinted_$c.xml" || exit 1
        done &&
        "$OLDPWD/scripts/bsdf-colour-channels.py" splice "$tmp"/tinted_{y,x,z}.xml > coloured_klemsq.xml &&
        # coloured tensor trees: Y, u' and v' trees made one by one, then spliced
        for c in y u v; do
            bsdf2ttree -t3 -g 5 +forward -f coloured.cal tinted_$c > "$tmp/tt3_$c.xml" &&
                bsdf2ttree -t4 -g 4 -f coloured.cal tinted_$c > "$tmp/tt4_$c.xml" || exit 1
        done &&
        "$OLDPWD/scripts/bsdf-colour-channels.py" splice-uv "$tmp"/tt3_{y,u,v}.xml > coloured_tt3.xml &&
        "$OLDPWD/scripts/bsdf-colour-channels.py" splice-uv "$tmp"/tt4_{y,u,v}.xml > coloured_tt4.xml &&
        bsdf2klems -p -n 64 -q -f coloured.cal lobes_y > "$tmp/lobes_y.xml" &&
        "$OLDPWD/scripts/bsdf-colour-channels.py" lattice "$tmp/lobes_y.xml" > lattice_klemsq.xml) \
        2> "$tmp/gen.err" || { cat "$tmp/gen.err" >&2; exit 1; }
fi

: > $G/checkBSDF.txt
for f in sawtooth testBSDF clear_klems diffusing_klemsh lobed_klemsq clear_tt3 lobed_tt3 lobed_tt4 \
    coloured_klemsq lattice_klemsq coloured_tt3 coloured_tt4; do
    checkBSDF $B/$f.xml >> $G/checkBSDF.txt
done
echo "checkBSDF.txt: $(grep -c '^File' $G/checkBSDF.txt) files"

# 6.0a's message for each bad file of fixtures/bsdf/bad, as rtrace reports it when a ray
# hits a BSDF material that names it ("name.xml: message", one line each)
: > $G/bad.err
for f in $B/bad/*.xml; do
    b=$(basename "$f")
    printf 'void light l 0 0 3 9 9 9\nl sphere s 0 0 4 0 0 5 .5\nvoid BSDF m 6 0 %s 0 1 0 . 0 0\nm polygon p 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n' "$b" > "$tmp/bad.rad"
    oconv "$tmp/bad.rad" > "$tmp/bad.oct"
    (cd $B/bad && echo "0 0 -1 0 0 1" | rtrace -h -ab 0 "$tmp/bad.oct" 2>&1 >/dev/null) |
        sed "s#^#$b: #; s#$PWD/##" >> $G/bad.err || true
done
echo "bad.err: $(wc -l < $G/bad.err) messages"

if [ -d $S ]; then
    # shellcheck source=/dev/null
    source $S/goldens.sh
fi
