#!/usr/bin/env bash
# Golden for the cross-crate pipeline test (tests/pipeline.rs): the reference gensky's sky
# for the seed paper's Figure 3 moment (30 August, 7:22 solar time, 42.93 N 71.44 W) plus
# fixtures/scenes-rpict/pv_array.rad, traced by the reference rtrace with no random
# sampling, for rays from a viewpoint in the path of the sun's reflection off the panels.
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=".:$RADIANCE_REF_LIB"
out=fixtures/golden/pipeline
mkdir -p "$out"
"$RADIANCE_REF_BIN/gensky" 8 30 +7.37 -a 42.93 -o 71.44 -m 75 > "$tmp/sky.rad"
cat > "$tmp/skyenv.rad" <<'RAD'
skyfunc glow skyglow
0
0
4 1 1 1 0
skyglow source sky
0
0
4 0 0 1 180
RAD
# Rays: a 24 x 24 grid of directions from the viewpoint towards the array, plus 16 rays to
# the sky and the sun's neighbourhood.
python3 - > "$out/rays.txt" <<'PY'
import math
vp = (-37.0, -3.7, 12.5)
for i in range(24):
    for j in range(24):
        tx = -3.5 + 7.0 * (i + 0.5) / 24
        ty = -1.0 + 16.0 * (j + 0.5) / 24
        d = (tx - vp[0], ty - vp[1], 1.0 - vp[2])
        n = math.sqrt(sum(c * c for c in d))
        print("%.6f %.6f %.6f %.9f %.9f %.9f" % (vp + tuple(c / n for c in d)))
for k in range(16):
    az = 2 * math.pi * k / 16
    alt = math.radians(5 + 5 * k)
    d = (math.cos(alt) * math.cos(az), math.cos(alt) * math.sin(az), math.sin(alt))
    print("%.6f %.6f %.6f %.9f %.9f %.9f" % (vp + d))
PY
opts="-h -ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"
echo "gensky 8 30 +7.37 -a 42.93 -o 71.44 -m 75 > sky.rad; rtrace $opts sky.rad skyenv.rad fixtures/scenes-rpict/pv_array.rad < rays.txt (via oconv)" > "$out/rtrace.cmd"
"$RADIANCE_REF_BIN/oconv" "$tmp/sky.rad" "$tmp/skyenv.rad" fixtures/scenes-rpict/pv_array.rad > "$tmp/scene.oct"
# shellcheck disable=SC2086
"$RADIANCE_REF_BIN/rtrace" $opts "$tmp/scene.oct" < "$out/rays.txt" > "$out/rtrace.out"
wc -l "$out/rtrace.out"
