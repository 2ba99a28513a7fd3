#!/bin/bash
# Regenerate the rtrace-rs goldens of fixtures/golden/rtrace-tshadow from the reference
# Radiance 6.0a rtrace: its split of shadow and ambient rays into reflected and transmitted
# kinds (RSHADOW/TSHADOW, RAMBIENT/TAMBIENT) and m_mirror's unfound alternate material.
# Each <name>.out has a <name>.cmd with the exact command. The scenes and rays are in
# fixtures/scenes (tshadow_*.rad, tambient.rad, mirror_alt.rad; the rays are made here).
source "$(dirname "$0")/lib/golden-env.sh"
S=fixtures/scenes
G=fixtures/golden/rtrace-tshadow
export RAYPATH=.:$S:$RADIANCE_REF_LIB
mkdir -p "$G"
DET="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"

# Antimatter with a material cutting trans and trans2 slabs: 400 rays from below (at the
# slab bottoms) and above (at the slab tops), seed 23.
python3 - > $S/tshadow_anti.rays <<'PY'
import random
random.seed(23)
for i in range(400):
    x = random.uniform(-5.8, 5.8); y = random.uniform(-2.8, 2.8)
    if i % 4 == 3:
        o = (x + random.uniform(-.3, .3), y + random.uniform(-.3, .3), 4.0); z = 1.0
    else:
        o = (x + random.uniform(-.3, .3), y + random.uniform(-.3, .3), -2.0); z = 0.0
    d = [x - o[0], y - o[1], z - o[2]]
    n = sum(v * v for v in d) ** .5
    print("%.6f %.6f %.6f %.6f %.6f %.6f" % (o + tuple(v / n for v in d)))
PY
rtrace_golden tshadow_anti "$S/tshadow_anti.rad" $S/tshadow_anti.rays "$DET -av .02 .02 .02 -ov"

# -ld: 300 rays at the panels, 2/3 from below, each direction as long as 1.2 to 6 times the
# distance to its panel; kept only where the centre rays to both sources pass 0.5 or more
# from every blocker edge (the reference's shadow cache, see tests/rtrace_tshadow.rs).
python3 - > $S/tshadow_ld.rays <<'PY'
import random
random.seed(11)
sun = (0.25, 0.15, 1.0)
lamp = (2.5, 1.0, 5.5)
blockers = [(2.5, -1.0, 0.6), (1.2, 1.8, 2.6)]  # plane z, y range (x spans -4..4)
def clear_of_edges(p):
    for z, y0, y1 in blockers:
        for d in (sun, tuple(lamp[k] - p[k] for k in range(3))):
            t = (z - p[2]) / d[2]
            x, y = p[0] + t * d[0], p[1] + t * d[1]
            if min(abs(y - y0), abs(y - y1), abs(x - 4), abs(x + 4)) < 0.5:
                return False
    return True
n = 0
while n < 300:
    x = random.uniform(-3.8, 3.8); y = random.uniform(-2.8, 2.8)
    if random.random() < 1 / 3:
        o = (x + random.uniform(-.5, .5), y + random.uniform(-.5, .5), 0.8)
    else:
        o = (x + random.uniform(-.5, .5), y + random.uniform(-.5, .5), -2.0)
    f = random.choice([1.2, 1.6, 2.2, 3.5, 6.0])
    if not clear_of_edges((x, y, 0.0)):
        continue
    d = [x - o[0], y - o[1], 0 - o[2]]
    print("%.6f %.6f %.6f %.6f %.6f %.6f" % (o + tuple(v * f for v in d)))
    n += 1
PY
rtrace_golden tshadow_ld "$S/tshadow_ld.rad" $S/tshadow_ld.rays "$DET -ld+ -av .02 .02 .02 -ov"

# -ld under a spotlight and a proximity source, which the shadow cache leaves out: 300 rays
# as above with no edge filter (seed 13)
python3 - > $S/tshadow_ld_spot.rays <<'PY'
import random
random.seed(13)
for i in range(300):
    x = random.uniform(-3.8, 3.8); y = random.uniform(-2.8, 2.8)
    if i % 3 == 2:
        o = (x + random.uniform(-.5, .5), y + random.uniform(-.5, .5), 0.8)
    else:
        o = (x + random.uniform(-.5, .5), y + random.uniform(-.5, .5), -2.0)
    f = random.choice([1.2, 1.6, 2.2, 3.5, 6.0])
    d = [x - o[0], y - o[1], 0 - o[2]]
    print("%.6f %.6f %.6f %.6f %.6f %.6f" % (o + tuple(v * f for v in d)))
PY
rtrace_golden tshadow_ld_spot "$S/tshadow_ld_spot.rad" $S/tshadow_ld_spot.rays "$DET -ld+ -av .02 .02 .02 -ov"

# Transmitted ambient: 6 panel points (trans, trans2 from below; BRTDfunc from above),
# each ray repeated 200 times (the reference's ambient sampling is random), direction
# lengths for -ld: 1 (or 0.8) beyond the panel.
python3 - > $S/tambient.rays <<'PY'
for x, y in ((0, 0), (1, 0.8), (-3.2, -0.5), (-2.5, 1)):
    for _ in range(200):
        print(x, y, -2, 0, 0, 3)
for x, y in ((3.2, 0), (4, -1)):
    for _ in range(200):
        print(x, y, 0.8, 0, 0, -1.6)
PY
AMB="-ab 1 -aa 0 -ad 512 -as 0 -dr 0 -av 0 0 0"
rtrace_golden tambient_lr1 "$S/tambient.rad" $S/tambient.rays "$AMB -lr 1 -ov"
rtrace_golden tambient_lrneg1 "$S/tambient.rad" $S/tambient.rays "$AMB -lr -1 -ov"
rtrace_golden tambient_ld "$S/tambient.rad" $S/tambient.rays "$AMB -lr 8 -ld+ -ov"

# m_mirror's alternate not found: 24 deterministic rays at the three mirrors from below
# (their fronts) and above, and 9 at floor points under them, lit by the second lamp's
# virtual sources in the mirrors; then floor points under each mirror at -ab 1 (200
# each), whose ambient rays meet the mirror fronts.
python3 - > $S/mirror_alt.rays <<'PY'
for x in (-3, -2, 0, 0.7, 2.2, 3.5):
    for y in (-0.5, 0.6):
        print(x, y, 0.5, 0.05, 0.02, 1)
        print(x, y, 2.5, 0.05, -0.02, -1)
for x in (-2.75, 0, 2.75):
    for y in (-0.4, 0.1, 0.7):
        print(x, y, 0.5, 0, 0, -1)
PY
python3 - > $S/mirror_alt_amb.rays <<'PY'
for x in (-2.75, 0, 2.75):
    for _ in range(200):
        print(x, 0.1, 0.5, 0, 0, -1)
PY
rtrace_golden mirror_alt "$S/mirror_alt.rad" $S/mirror_alt.rays "$DET -av .05 .05 .05 -ov"
rtrace_golden mirror_alt_amb "$S/mirror_alt.rad" $S/mirror_alt_amb.rays "-ab 1 -aa 0 -ad 1024 -as 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8 -av 0 0 0 -ov"
