#!/usr/bin/env bash
# Golden outputs of the reference pfilt -t / -f (Radiance 6.0a: colour balance for a lamp
# from lamp.tab, src/common/lamps.c and the pattern matcher of src/common/rexpr.c) for
# rad-pictools' tests: fixtures/golden/pfilt-lamps/ (see scripts/lib/golden-tool.sh for
# the files kept). The tables in fixtures/golden/pfilt-lamps/tables/ are ours (SOURCES.md
# there); the default table is the reference's lib/lamp.tab, which lib/lamp.tab copies.
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/pfilt-lamps
source scripts/lib/golden-tool.sh
export RAYPATH=.:$RADIANCE_REF_LIB
cmp -s lib/lamp.tab "$RADIANCE_REF_LIB/lamp.tab" || { echo "lib/lamp.tab differs from the reference's" >&2; exit 1; }
P=fixtures/golden/pfilt/pictures
T=$G/tables
g() { golden "$@"; }
# every entry of lamp.tab, through the words a user would give (aliases included)
n=0
for t in "deluxe warm white" "Cool White Deluxe" "F40WW warm-white" "COOL WHITE" "white 40W fluor" \
    "daylight fluorescent" "clear mercury" "phosphor coated mercury" "mercury phosphor" "mercury vapor" \
    "clear metal halide" "400W metal halide" xenon "high-pressure sodium" "low pressure sodium" \
    "SOX sodium" halogen "quartz 500W" "60W incandescent" "incand A19" "F32T8 fluorescent" "the fluor" \
    "PAR38 spot" "flood" "headlamp" "car headlight" "phosphor-coated HID" "diffuse HID lamp" \
    "frosted HID" "250W HPS" "35W LPS" "PAR 30" "ER30" "D65WHITE" "WHITE" "spotlight" "hotspot"; do
    n=$((n+1))
    g "tab-$n" file - pfilt -1 -t "$t" $P/odd.hdr
done
# with the two passes, exposures and filters
g tab-two-pass file - pfilt -t "cool white" $P/odd.hdr
g tab-exposure file - pfilt -1 -e 2 -t halogen $P/odd.hdr
g tab-exposure-after file - pfilt -1 -t "high pressure sodium" -er .5 $P/odd.hdr
g tab-gauss file - pfilt -x /2 -y /2 -r .6 -t "metal halide" $P/sun.hdr
g tab-stars file - pfilt -n 8 -t incandescent $P/sun.hdr
g tab-last-t file - pfilt -1 -t xenon -t sodium $P/odd.hdr
g tab-f-after-t file - pfilt -1 -t red -f $T/custom.tab $P/odd.hdr
g tab-stdin file $P/odd.hdr pfilt -1 -t "warm white"
# our tables: out-of-gamut colours (desaturated by cie_rgb), a dim lamp (channels under
# 1e-4 left alone), negative, hexadecimal, inf and nan data, quoting, aliases, and the
# matcher's \< \> ^ $ * [] and case rules
for t in green blue red dim neg hex inf nan e 'q"t' bar 'al)x' open 'a word here' awordy anchor \
    'no anch' xxxy y 'the end' 'end here' 60W starz 'star z' c; do
    n=$((n+1))
    g "custom-$n" file - pfilt -1 -f $T/custom.tab -t "$t" $P/odd.hdr
done
g empty-alias file - pfilt -1 -f $T/emptyalias.tab -t e $P/odd.hdr
# an empty lamp type: 6.0a's matcher reads on into the next argument (the picture's name)
g empty-type file - pfilt -1 -f $T/custom.tab -t "" $P/odd.hdr
# bad input: lamps.c's messages (the line as read, then "file: what"), unknown lamps
for f in unclosed badre nospec nospec2 unalias baddata baddata2 long longpat nul emptyalias2; do
    g "bad-$f" file - pfilt -1 -f $T/$f.tab -t abc $P/odd.hdr
done
g bad-unknown file - pfilt -1 -t "sulphur plasma" $P/odd.hdr
g bad-no-newline file - pfilt -1 -f $T/nonl.tab -t abc $P/odd.hdr
g bad-empty-table file - pfilt -1 -f $T/empty.tab -t x $P/odd.hdr
g bad-no-table file - pfilt -1 -f $T/nonexistent.tab -t x $P/odd.hdr
g bad-table-dir file - pfilt -1 -f $T -t x $P/odd.hdr
g bad-f-missing file - pfilt -1 -t x -f
g bad-t-missing file - pfilt -1 -t
echo "pfilt-lamps: $(wc -l < $G/manifest.tsv) goldens"
