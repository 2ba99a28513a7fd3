#!/usr/bin/env bash
# Goldens for the cache values made at concave corners (issue 17, item 4: shadowed ground
# beside a PV row's support wall, the foot of a small building): the reference rtrace
# 6.0a makes independent values (-aa 0.005: no point reuses another's) at 300 irradiance
# points on the ground, within 0.6 m of the walls of a 4 x 3 x 3 m building (its sunlit
# west face and shaded east face at the sun of 21 June 15 h) and beside and under a row of
# panels with a support wall (scripts/make-pv-field.py --beam), in six runs one second
# apart (-u+ seeds from the clock). crates/rtrace-rs/tests/ambient_corner.rs compares the
# statistics of our values with them: irradiance, radii, the gradients' direction, corral.
source "$(dirname "$0")/lib/golden-env.sh"
g=fixtures/golden/ambient-corner
mkdir -p "$g"
export PATH="$RADIANCE_REF_BIN:$PATH"
# The scene with the building's genbox expanded, so that the test needs no generator.
python3 scripts/make-pv-field.py --rows 1 --cols 4 --tilt 25 --z0 0.6 --ground 50 --beam \
    --building 19 -9 4 3 3 | grep -v '^!genbox' > "$g/corner.rad"
genbox concrete building 4 3 3 | xform -t 19 -9 0 | grep -v '^#' >> "$g/corner.rad"
python3 - > "$g/corner.pts" <<'PY'
import random
rnd = random.Random(17)
pts = []
for _ in range(100):  # west (sunlit) face x = 19, east (shaded) face x = 23
    pts.append((19 - rnd.uniform(0.02, 0.6), rnd.uniform(-8.8, -6.2)))
for _ in range(100):
    pts.append((23 + rnd.uniform(0.02, 0.6), rnd.uniform(-8.8, -6.2)))
for _ in range(100):  # beside and under the row's support wall at y = -14.5468
    y = -14.5468 + rnd.choice((-1, 1)) * rnd.uniform(0.02, 0.6)
    pts.append((rnd.uniform(0.5, 7.5), y))
for x, y in pts:
    print("%.5f %.5f 0 0 0 1" % (x, y))
PY
cp fixtures/ambient-error/sky_jun21_15h.rad "$tmp/"
cp fixtures/ambient-error/skyenv.rad "$tmp/"
cp "$g/corner.rad" "$tmp/"
cd "$tmp"
export RAYPATH=".:$RADIANCE_REF_LIB"
oconv -f sky_jun21_15h.rad skyenv.rad corner.rad > corner.oct
opts="-h -I -u+ -ab 1 -aa 0.005 -ad 1024 -as 256 -ar 128"
cd - > /dev/null
echo "oconv sky_jun21_15h.rad skyenv.rad corner.rad > corner.oct; rtrace $opts -af corner_K.amb corner.oct < corner.pts > /dev/null (K = 1..6: six runs one second apart; sky files from fixtures/ambient-error)" > "$g/corner.cmd"
for k in 1 2 3 4 5 6; do
    rm -f "$g/corner_$k.amb"
    # shellcheck disable=SC2086
    rtrace $opts -af "$g/corner_$k.amb" "$tmp/corner.oct" < "$g/corner.pts" > /dev/null
    sleep 1
done
ls -l "$g"
