#!/bin/bash
# Photon map goldens from the reference Radiance 6.0a (issue 19's photon maps):
#  1. mkpmap writes the photon maps of the two scenes of fixtures/pmap (room.rad: a lamp,
#     a glass ball and a chrome panel, global and caustic maps; varied.rad: a sloped
#     ceiling, a luminaire polygon, a box, a trans screen, a glossy metal ramp, global,
#     caustic and precomputed maps), committed beside them (set GEN=0 to keep them);
#  2. rtrace on the rays of fixtures/pmap/rays_<scene>.txt (random, seeded), per map:
#     A = rtrace -ab -1 -ap MAP (global, precomputed: the photon irradiance at the first
#     hit) or -ap MAP -ab 0 (caustic: the caustic irradiance at the first hit), and D = the
#     same with -am 1e-9 (no photon within the radius: the direct part with every photon
#     mapping rule in force); A - D is the photon part. -ff output, written as text with
#     9 significant digits: fixtures/golden/pmap/<scene>_<map>.txt, one line per ray:
#     modifier px py pz nx ny nz Ar Ag Ab Dr Dg Db;
#  3. rtrace -ab 1 -aa 0 with the global and caustic maps (final gathering) on 40 rays,
#     each repeated 20 times (independent samples): <scene>_ab1.txt, one line per sample;
#  4. 6.0a's message and exit status for damaged photon maps: bad.txt.
source "$(dirname "$0")/lib/golden-env.sh"
F=fixtures/pmap
G=fixtures/golden/pmap
mkdir -p "$G"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB

for s in room varied; do "$R/oconv" $F/$s.rad > "$tmp/$s.oct"; done
if [ "${GEN:-1}" = 1 ]; then
    rm -f $F/*.gpm $F/*.cpm $F/*.ppm
    "$R/mkpmap" -apr 11 -apg $F/room.gpm 8k -apc $F/room.cpm 8k "$tmp/room.oct"
    "$R/mkpmap" -apr 12 -apg $F/varied.gpm 8k -apc $F/varied.cpm 8k "$tmp/varied.oct"
    # (a precomputed map cannot be made in the same run as a global one)
    "$R/mkpmap" -apr 13 -app $F/varied.ppm 8k 40 "$tmp/varied.oct"
    python3 - <<'PY'
import random, math
def rays(name, lo, hi, avoid, n, seed):
    rnd = random.Random(seed)
    out = []
    while len(out) < n:
        o = [rnd.uniform(a, b) for a, b in zip(lo, hi)]
        if any(math.dist(o, c) < r for c, r in avoid):
            continue
        z = rnd.uniform(-1, 1); a = rnd.uniform(0, 2 * math.pi); s = math.sqrt(1 - z * z)
        out.append("%.6f %.6f %.6f %.6f %.6f %.6f" % (*o, s * math.cos(a), s * math.sin(a), z))
    open("fixtures/pmap/rays_%s.txt" % name, "w").write("\n".join(out) + "\n")
rays("room", [.3, .3, .2], [3.7, 3.7, 2.8], [((2, 2, 2.6), .25), ((1.2, 2, .9), .5)], 200, 1)
rays("varied", [.4, .4, .9], [5.6, 4.6, 1.9], [], 200, 2)
PY
fi
# the octrees older than any photon map (6.0a refuses a map older than its octree)
for s in room varied; do touch -d '2000-01-01' "$tmp/$s.oct"; done

# golden_exact SCENE MAP "OPTIONS" ["D OPTIONS"]: the A and D runs of item 2 (D: -am 1e-9
# added, or the options given)
golden_exact() {
    local s=$1 m=$2 opts=$3 o=$G/${1}_${2}.txt
    local base="-h- -dt 0 -dj 0 -av 0 0 0 $opts"
    local dopts=${4:-$base -am 1e-9}
    # shellcheck disable=SC2086
    "$R/rtrace" $base -om "$tmp/$s.oct" < $F/rays_$s.txt > "$tmp/mod" 2> "$tmp/err"
    # shellcheck disable=SC2086
    "$R/rtrace" $base -faf -opnv "$tmp/$s.oct" < $F/rays_$s.txt > "$tmp/a" 2>> "$tmp/err"
    # shellcheck disable=SC2086
    "$R/rtrace" $dopts -faf -opnv "$tmp/$s.oct" < $F/rays_$s.txt > "$tmp/d" 2>> "$tmp/err"
    sort -u "$tmp/err" >&2
    { echo "# A: rtrace $base -faf -opnv $s.oct < rays_$s.txt"
      echo "# D: rtrace $dopts -faf -opnv $s.oct < rays_$s.txt"; } > "$o"
    python3 - "$tmp/mod" "$tmp/a" "$tmp/d" >> "$o" <<'PY'
import struct, sys
mods = open(sys.argv[1]).read().split()
a = open(sys.argv[2], "rb").read(); d = open(sys.argv[3], "rb").read()
n = len(a) // 36
assert n == len(mods) and len(d) == len(a), (n, len(mods), len(d))
for i in range(n):
    va = struct.unpack("9f", a[36 * i:36 * i + 36]); vd = struct.unpack("9f", d[36 * i:36 * i + 36])
    assert va[:6] == vd[:6]
    print(mods[i], " ".join("%.9g" % x for x in va + vd[6:]))
PY
    echo "$o: $(grep -vc '^#' "$o") rays"
}
golden_exact room gpm "-ab -1 -ap $F/room.gpm 50"
golden_exact room cpm "-ap $F/room.cpm 50 -ab 0"
golden_exact varied gpm "-ab -1 -ap $F/varied.gpm 50"
golden_exact varied cpm "-ap $F/varied.cpm 30 -ab 0"
# a precomputed map ignores -am (its one-photon lookup is bounded by the mean distance
# to the centre of gravity); D is the direct part without it (the precomputed map turns
# off no direct path: 6.0a's srcRayInPmap asks for a global, caustic or contribution map)
golden_exact varied ppm "-ab -1 -ap $F/varied.ppm 1" "-h- -dt 0 -dj 0 -av 0 0 0 -ab 0"

# item 3: final gathering, 40 rays x 20 samples
for s in room varied; do
    opts="-h- -ab 1 -aa 0 -ad 128 -as 0 -ap $F/$s.gpm 50 -ap $F/$s.cpm 50"
    head -40 $F/rays_$s.txt | awk '{for (i = 0; i < 20; i++) print}' > "$tmp/rays20"
    # shellcheck disable=SC2086
    "$R/rtrace" $opts "$tmp/$s.oct" < "$tmp/rays20" > "$tmp/v" 2> "$tmp/err"
    sort -u "$tmp/err" >&2
    { echo "# rtrace $opts $s.oct < (the first 40 rays of rays_$s.txt, each 20 times)"; cat "$tmp/v"; } \
        > $G/${s}_ab1.txt
    echo "$G/${s}_ab1.txt: $(grep -vc '^#' $G/${s}_ab1.txt) samples"
done

# item 4: damaged photon maps (made here from room.gpm; written beside the message)
B=$tmp/bad
mkdir -p "$B"
python3 - $F/room.gpm "$B" <<'PY'
import sys
d = open(sys.argv[1], "rb").read(); b = sys.argv[2]
i = d.index(b"\n\n") + 2
w = lambda n, x: open("%s/%s" % (b, n), "wb").write(x)
w("text.gpm", b"hello\n")
w("binary.gpm", bytes(range(0, 30)))
w("header_only.gpm", d[:i])
w("cut_in_stats.gpm", d[:i + 20])
w("cut_in_photons.gpm", d[:len(d) // 2])
w("version.gpm", d[:i] + b"3.0k" + d[i + 4:])
w("ooc_version.gpm", d[:i] + b"3.1o" + d[i + 4:])
w("unknown_type.gpm", d.replace(b"Radiance_Global_kdT", b"Radiance_Blobal_kdT"))
w("ooc_format.gpm", d.replace(b"Radiance_Global_kdT", b"Radiance_Global_OOC"))
w("no_format.gpm", d.replace(b"FORMAT=Radiance_Global_kdT_Photon_Map\n", b""))
w("other_format.gpm", d.replace(b"FORMAT=Radiance_Global_kdT_Photon_Map", b"FORMAT=32-bit_rle_rgbe"))
PY
echo "0.5 0.5 1 0 0 -1" > "$tmp/ray1"
: > $G/bad.txt
for f in "$B"/*.gpm missing.gpm; do
    b=$(basename "$f")
    set +e
    "$R/rtrace" -h -ab 1 -ap "$B/$b" 50 "$tmp/room.oct" < "$tmp/ray1" > /dev/null 2> "$tmp/err"
    rc=$?
    set -e
    printf '%s\t%d\t%s\n' "$b" "$rc" "$(head -1 "$tmp/err")" >> $G/bad.txt
done
# a photon map older than the octree
cp $F/room.gpm "$B/stale.gpm"; touch -d '1999-01-01' "$B/stale.gpm"
set +e
"$R/rtrace" -h -ab 1 -ap "$B/stale.gpm" 50 "$tmp/room.oct" < "$tmp/ray1" > /dev/null 2> "$tmp/err"
rc=$?
set -e
printf '%s\t%d\t%s\n' stale.gpm "$rc" "$(head -1 "$tmp/err")" >> $G/bad.txt
sed -i "s#$tmp/##g" $G/bad.txt
cat $G/bad.txt
