#!/usr/bin/env bash
# Regenerate the golden outputs of rcalc (crate rad-expr) from the reference Radiance.
#
# Each case is one line of fixtures/golden/rad-expr/cases.txt:
#   name|input|arg|arg|...
# where input is a file under fixtures/golden/rad-expr/inputs ("-" for none: the reference
# gets /dev/null on stdin). Arguments are passed literally (no shell), with the token
# @CAL@ replaced by fixtures/cal. For each case this writes, under fixtures/golden/rad-expr/:
#   name.cmd  the exact reference command line (shell-quoted), for provenance
#   name.out  its standard output (bytes)
#   name.rc   its exit status
# The tests (crates/rad-expr/tests/rcalc_golden.rs) run our rcalc the same way and compare.
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/rad-expr
export RAYPATH=".:$PWD/fixtures/cal"
while IFS= read -r line; do
    [[ -z "$line" || "$line" == \#* ]] && continue
    IFS='|' read -r -a f <<<"$line"
    name=${f[0]}
    input=${f[1]}
    args=("${f[@]:2}")
    for i in "${!args[@]}"; do args[$i]=${args[$i]//@CAL@/fixtures\/cal}; done
    if [[ "$input" == "-" ]]; then in=/dev/null; else in="$G/inputs/$input"; fi
    set +e
    (cd . && "$RADIANCE_REF_BIN/rcalc" "${args[@]}" <"$in" >"$G/$name.out" 2>/dev/null)
    rc=$?
    set -e
    echo "$rc" >"$G/$name.rc"
    {
        printf 'RAYPATH=.:fixtures/cal rcalc'
        printf ' %q' "${args[@]}"
        printf ' < %q\n' "$in"
    } >"$G/$name.cmd"
done <"$G/cases.txt"
echo "goldens written to $G"

# skybright.cal on gensky skies: the reference rcalc evaluating skybr with the sky's real
# arguments (A1..A7 as gensky writes them), and the reference rtrace looking at the same sky
# as a glow source, for the directions in inputs/dirs.txt.
# Writes sky_<name>.gensky (the gensky command), sky_<name>.args (skyfunc's real arguments),
# sky_<name>.rcalc.out (skybr, %.9g) and sky_<name>.rtrace.out (radiance, rtrace -ov).
SKIES=(
    "clear|6 21 12 -a 40 -o 100 -m 105 +s"
    "overcast|3 1 9 -a 40 -o 100 -m 105 -c"
    "uniform|12 21 15 -a 52 -o -5 -m 0 -u"
    "intermediate|8 5 16 -a 38 -o 122 -m 120 -i"
    "clear_nosun|9 10 8.5 -a 30 -o 80 -m 75 -s"
)
T=$tmp
for s in "${SKIES[@]}"; do
    name=${s%%|*}
    gargs=${s#*|}
    # shellcheck disable=SC2086
    "$RADIANCE_REF_BIN/gensky" $gargs >"$T/sky.rad"
    echo "gensky $gargs" >"$G/sky_$name.gensky"
    awk '/brightfunc skyfunc/{f=1} f&&/^[0-9]+ /&&$1>0&&NR>0{n++; if(n==2){print; exit}}' "$T/sky.rad" |
        cut -d' ' -f2- >"$G/sky_$name.args"
    read -r -a a <"$G/sky_$name.args"
    defs=""
    for i in "${!a[@]}"; do defs+="A$((i + 1))=${a[$i]};"; done
    "$RADIANCE_REF_BIN/rcalc" -f rayinit.cal -f skybright.cal -e "$defs" \
        -e 'Dx=$1;Dy=$2;Dz=$3;$1=skybr' <"$G/inputs/dirs.txt" >"$G/sky_$name.rcalc.out"
    echo "rcalc -f rayinit.cal -f skybright.cal -e '$defs' -e 'Dx=\$1;Dy=\$2;Dz=\$3;\$1=skybr' < inputs/dirs.txt" \
        >"$G/sky_$name.rcalc.cmd"
    cat >>"$T/sky.rad" <<'SKY'
skyfunc glow skyglow 0 0 4 1 1 1 0
skyglow source sky 0 0 4 0 0 1 180
skyglow source ground 0 0 4 0 0 -1 180
SKY
    (cd "$T" && RAYPATH=".:$RADIANCE_REF_LIB" "$RADIANCE_REF_BIN/oconv" sky.rad >sky.oct)
    awk '{print 0, 0, 0, $1, $2, $3}' "$G/inputs/dirs.txt" |
        (cd "$T" && RAYPATH=".:$RADIANCE_REF_LIB" "$RADIANCE_REF_BIN/rtrace" -h -ab 0 -ov sky.oct) \
            >"$G/sky_$name.rtrace.out"
    echo "gensky $gargs + skyfunc glow/source sky+ground; oconv; rtrace -h -ab 0 -ov (rays 0 0 0 dirs.txt)" \
        >"$G/sky_$name.rtrace.cmd"
done
echo "skybright goldens written"

# Every variable defined in every lib .cal file, evaluated by the reference rcalc once, with
# values for the ray-context variables given before the file (so the file's own definitions
# win):  rcalc -w -n -e "$RAYDEFS" -f fixtures/cal/<file> -e '$1=<var>'
# One line per evaluation in cal_eval.txt: file, variable, exit status, stdout (tab-separated).
RAYDEFS='Dx=.1;Dy=.2;Dz=-.97;Nx=0;Ny=.6;Nz=.8;Px=1.5;Py=2.5;Pz=.3;T=1.25;Rdot=.9;S=1;Tx=0;Ty=0;Tz=0;Ix=1;Iy=0;Iz=0;Jx=0;Jy=1;Jz=0;Kx=0;Ky=0;Kz=1;Ts=1;Lu=.3;Lv=.6'
echo "$RAYDEFS" >"$G/cal_eval.raydefs"
: >"$G/cal_eval.txt"
for f in fixtures/cal/*.cal; do
    python3 - "$f" <<'PY' |
import re, sys
text = open(sys.argv[1], encoding="latin-1").read()
# drop {comments}, which nest
out, depth = [], 0
for c in text:
    if c == "{": depth += 1
    elif c == "}" and depth: depth -= 1
    elif not depth: out.append(c)
seen = []
for stmt in "".join(out).split(";"):
    m = re.match(r"\s*([A-Za-z`][A-Za-z0-9_.`]*)\s*[=:]", stmt)
    if m and m.group(1) not in seen:
        seen.append(m.group(1))
print("\n".join(seen))
PY
    while IFS= read -r v; do
        [[ -z "$v" ]] && continue
        set +e
        o=$("$RADIANCE_REF_BIN/rcalc" -w -n -e "$RAYDEFS" -f "$f" -e "\$1=$v" 2>/dev/null </dev/null)
        rc=$?
        set -e
        printf '%s\t%s\t%s\t%s\n' "$(basename "$f")" "$v" "$rc" "$o" >>"$G/cal_eval.txt"
    done
done
echo "cal_eval.txt: $(wc -l <"$G/cal_eval.txt") evaluations"

# The renderer's noise functions (noise3 noise3x noise3y noise3z fnoise3) through the
# reference rtrace: a glow source coloured by inputs/noisetest.cal, seen along dirs.txt.
for set in 1 2; do
    cp "$G/inputs/noisetest.cal" "$T/"
    cat >"$T/noise.rad" <<NZ
void colorfunc nzc 4 n${set}r n${set}g n${set}b noisetest.cal 0 0
nzc glow g 0 0 4 1 1 1 0
g source s 0 0 4 0 0 1 360
NZ
    (cd "$T" && RAYPATH=".:$RADIANCE_REF_LIB" "$RADIANCE_REF_BIN/oconv" noise.rad >noise.oct)
    awk '{print 0, 0, 0, $1, $2, $3}' "$G/inputs/dirs.txt" |
        (cd "$T" && RAYPATH=".:$RADIANCE_REF_LIB" "$RADIANCE_REF_BIN/rtrace" -h -ab 0 -ov noise.oct) \
            >"$G/noise_$set.rtrace.out" 2>/dev/null
    echo "colorfunc nzc 4 n${set}r n${set}g n${set}b noisetest.cal; glow; source 360; oconv; rtrace -h -ab 0 -ov (rays 0 0 0 dirs.txt)" \
        >"$G/noise_$set.rtrace.cmd"
done
echo "noise goldens written"
