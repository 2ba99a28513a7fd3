#!/bin/bash
# Regenerate the thin-light goldens (fixtures/golden/rtrace-rs/thin_*.out) with the
# reference 6.0a rtrace: a plus-shaped light polygon, crossing thin quads and crossing thin
# cylinders (fixtures/scenes/thin_lights.rad) at -ds .05, .02 and .01, irradiance.
#
# At rtrace's default -u+, 6.0a orients the sampling square of a light polygon that is not
# a parallelogram at random, seeded by the clock (srcsupp.c setflatss() calls
# getperpendicular() with rand_samp), so for the plus-shaped polygon its results change from
# run to run (0.016 to 0.24 at the first point, -ds .02). These goldens use -u-, the
# orientation ours always takes. Run from the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=.:fixtures/scenes:$RADIANCE_REF_LIB
S=fixtures/scenes
G=fixtures/golden/rtrace-rs
mkdir -p "$G"
for ds in 05 02 01; do
    rtrace_golden "thin_ds$ds" "$S/thin_lights.rad" $S/thin_lights.rays \
        "-u- -ab 0 -dj 0 -ds .$ds -dt 0 -dc 1 -ss 0 -I -ov"
done
