#!/usr/bin/env bash
# Golden outputs of the reference genbox (Radiance 6.0a) for rad-parse's tests:
# fixtures/golden/genbox/ (see scripts/lib/golden-tool.sh for the files kept).
source "$(dirname "$0")/lib/golden-env.sh"
G=fixtures/golden/genbox
source scripts/lib/golden-tool.sh
g() { golden "$@"; }
g plain file - genbox wood box 1 2 3
g inward file - genbox wood box 1 2 3 -i
g bevel file - genbox wood box 1 2 3 -b .1
g bevel-inward file - genbox wood box 1 2 3 -b .1 -i
g round file - genbox wood box1 5 8 3 -r .5
g round-smooth file - genbox wood box1 5 8 3 -r .5 -s
g quoted-name file - genbox m 'my box' 1e-3 2.5e7 3 -b .0001
g last-wins file - genbox m b 1 2 3 -r .1 -r .2 -b .3
g odd-sizes file - genbox glass pane 0.123456789012345 7e-9 1234567.5 -i
g nan-size file - genbox m b nan 2 3
g one-segment file - genbox m b 1 2 3 -r .25 -n 1
# rounded boxes made of polygons (genbox's .OBJ scene path): -i defaults to 32 segments
g round-inward file - genbox wood box 1 2 3 -r .2 -i
g round-segments file - genbox wood box1 5 8 3 -r .5 -n 4
g round-segments-inward file - genbox m b 1 2 3 -r .25 -n 3 -i
g round-two-segments-inward file - genbox m b 1 2 3 -r .1 -i -n 2
g round-eight-segments file - genbox m b 0.3 0.7 1.1 -r 0.05 -n 8
g round-tiny-inward file - genbox m b 1e-3 2e-3 3e-3 -r 1e-4 -i
g round-then-bevel-segments file - genbox m b 1 2 3 -r .1 -b .3 -n 5
# smoothed rounded boxes made of polygons (-s: Phong texfunc triangles, tmesh.cal)
g smooth-segments file - genbox m b 1 2 3 -r .2 -n 4 -s
g smooth-inward hash - genbox m b 1 2 3 -r .2 -i -s
g smooth-three-inward file - genbox m b 1 2 3 -r .2 -n 3 -s -i
g smooth-half file - genbox m b 1 1 1 -r .5 -n 4 -s
g smooth-tiny hash - genbox m b 1e-3 2e-3 3e-3 -r 1e-4 -i -s
g smooth-eight hash - genbox wood box1 5 8 3 -r .5 -n 8 -s
# .OBJ output (-o; 32 segments an edge by default, the corners joined to the edges)
g obj-plain file - genbox m b 1 2 3 -o
g obj-inward file - genbox wood box 1 2 3 -o -i
g obj-bevel file - genbox m b 1 2 3 -b .1 -o
g obj-bevel-inward-smooth file - genbox m b 1 2 3 -b .1 -o -i -s
g obj-round-two file - genbox m b 1 2 3 -r .2 -n 2 -o
g obj-round hash - genbox m b 1 2 3 -r .2 -o
g obj-round-inward hash - genbox m b 1 2 3 -r .2 -o -i
g obj-round-smooth file - genbox m b 1 2 3 -r .2 -n 4 -o -s
g obj-round-smooth-inward hash - genbox m b 1 2 3 -r .2 -o -s -i
g obj-default-group file - genbox m DEFAULT_GROUP 1 2 3 -o
g obj-round-eight file - genbox m b 1 2 3 -r .5 -n 8 -o -s
g obj-round-tiny hash - genbox m b 1e-3 2e-3 3e-3 -r 1e-4 -o
g obj-round-half file - genbox m b 1 1 1 -r .5 -n 4 -o
g obj-one-segment file - genbox m b 1 2 3 -r .25 -n 1 -o
# bad input
g bad-few file - genbox m b 1 2
g bad-zero file - genbox m b 1 0 3
g bad-negative file - genbox m b -1 2 3
g bad-option file - genbox m b 1 2 3 -x
g bad-bevel file - genbox m b 1 2 3 -b -1
g bad-nsegs file - genbox m b 1 2 3 -n 0
g bad-extra file - genbox m b 1 2 3 extra
echo "genbox: $(wc -l < "$G/manifest.tsv") goldens"
