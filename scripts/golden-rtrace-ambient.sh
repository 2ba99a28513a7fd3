#!/usr/bin/env bash
# Golden for rtrace's indirect calculation (-ab 1, pure Monte Carlo -aa 0): 40 irradiance
# rays (-I) in the daylit room of fixtures/scenes-rpict, from the reference rtrace.
source "$(dirname "$0")/lib/golden-env.sh"
out=fixtures/golden/rtrace-rs
mkdir -p "$out"
python3 - > "$out/ambient_room.rays" <<'PY'
for i in range(20):
    print("%.2f 2.5 0.8 0 0 1" % (1 + i * 0.1))
    print("2 %.2f 1.5 0 0 -1" % (1 + i * 0.15))
PY
cd fixtures/scenes-rpict
export RAYPATH=".:$RADIANCE_REF_LIB"
"$RADIANCE_REF_BIN/oconv" sky_jun21_10h.rad skyenv.rad room.rad > "$tmp/room.oct"
opts="-h -I -ab 1 -aa 0 -ad 4096"
echo "oconv sky_jun21_10h.rad skyenv.rad room.rad > room.oct; rtrace $opts room.oct < ambient_room.rays (in fixtures/scenes-rpict)" > "../../$out/ambient_room.cmd"
# shellcheck disable=SC2086
"$RADIANCE_REF_BIN/rtrace" $opts "$tmp/room.oct" < "../../$out/ambient_room.rays" > "../../$out/ambient_room.out"

# Irradiance-cache goldens on the PV array scene (issue 8: our cache against the
# reference Radiance 6.0a's, whose ambcomp.c is newer than /work/radiance-src).
#  amb_pv.pts: 600 irradiance points (-I) on the ground around and under the array and on
#    the panels, from a fixed generator.
#  amb_pv_indep_as{0,128}_{1,2,3}.amb: values made by three reference runs (-u+ seeds
#    from the clock, one second apart) with -aa 0.005, so nearly every point makes its own
#    value: the statistics of independent values (radii, gradients, irradiance).
#  amb_pv_cache.amb + amb_pv_cache.out: a cache the reference made over the points with
#    -aa 0.1, and the reference's output when it reads that cache back (it then makes no
#    new value: the output is pure lookup and extrapolation, with no sampling noise).
cd ../..
python3 - > "$out/amb_pv.pts" <<'PY'
import random
rnd = random.Random(8)
pts = []
for _ in range(400):  # ground, normal up
    pts.append((rnd.uniform(-6, 7), rnd.uniform(-3, 17), 0.0, 0.0, 0.0, 1.0))
# panel tops: rows at y0 = 0, 4, 8, 12; tilted 30 degrees (rise 0.85 over 1.4722)
nz, ny = 1.4722 / (1.4722**2 + 0.85**2) ** 0.5, -0.85 / (1.4722**2 + 0.85**2) ** 0.5
for _ in range(200):
    row, t = rnd.randrange(4), rnd.uniform(0.02, 0.98)
    x = rnd.uniform(-3.05, 3.1)
    pts.append((x, 4 * row + 1.4722 * t, 0.6 + 0.85 * t, 0.0, ny, nz))
for p in pts:
    print("%.5f %.5f %.5f %.6f %.6f %.6f" % p)
PY
cd fixtures/scenes-rpict
"$RADIANCE_REF_BIN/oconv" sky_jun21_10h.rad skyenv.rad pv_array.rad > "$tmp/pv.oct"
g="../../$out"
for as in 0 128; do
    iopts="-h -I -u+ -ab 1 -aa 0.005 -ad 512 -as $as"
    echo "oconv sky_jun21_10h.rad skyenv.rad pv_array.rad > pv.oct; rtrace $iopts -af amb_pv_indep_as${as}_K.amb pv.oct < amb_pv.pts > /dev/null (in fixtures/scenes-rpict; K = 1, 2, 3: three runs one second apart)" > "$g/amb_pv_indep_as$as.cmd"
    for k in 1 2 3; do
        rm -f "$g/amb_pv_indep_as${as}_$k.amb"
        # shellcheck disable=SC2086
        "$RADIANCE_REF_BIN/rtrace" $iopts -af "$g/amb_pv_indep_as${as}_$k.amb" "$tmp/pv.oct" < "$g/amb_pv.pts" > /dev/null
        sleep 1
    done
done
# Pure Monte Carlo (-aa 0) means over the points repeated ten times (6000 rays, each
# with its own samples): the bias of the hemisphere sampling shows in the mean.
for as in 0 32; do
    mopts="-h -I -ab 1 -aa 0 -ad 64 -as $as"
    echo "rtrace $mopts pv.oct < (amb_pv.pts ten times) > amb_pv_mc_as$as.out (in fixtures/scenes-rpict)" > "$g/amb_pv_mc_as$as.cmd"
    # shellcheck disable=SC2086
    for _ in 1 2 3 4 5 6 7 8 9 10; do cat "$g/amb_pv.pts"; done | "$RADIANCE_REF_BIN/rtrace" $mopts "$tmp/pv.oct" > "$g/amb_pv_mc_as$as.out"
done
copts="-h -I -ab 1 -aa 0.1 -ad 512 -as 128"
rm -f "$g/amb_pv_cache.amb"
echo "rtrace $copts -af amb_pv_cache.amb pv.oct < amb_pv.pts > /dev/null, repeated until a run adds no value; the output of that last run is amb_pv_cache.out (in fixtures/scenes-rpict)" > "$g/amb_pv_cache.cmd"
# shellcheck disable=SC2086
"$RADIANCE_REF_BIN/rtrace" $copts -af "$g/amb_pv_cache.amb" "$tmp/pv.oct" < "$g/amb_pv.pts" > /dev/null
# Re-read until a run adds nothing (a point's own value can miss it after the file's
# rounding; one more run fills such holes), and keep that run's output.
for _ in 1 2 3 4; do
    cp "$g/amb_pv_cache.amb" "$tmp/c.amb"
    # shellcheck disable=SC2086
    "$RADIANCE_REF_BIN/rtrace" $copts -af "$tmp/c.amb" "$tmp/pv.oct" < "$g/amb_pv.pts" > "$g/amb_pv_cache.out"
    cmp -s "$g/amb_pv_cache.amb" "$tmp/c.amb" && exit 0
    cp "$tmp/c.amb" "$g/amb_pv_cache.amb"
done
echo "reference keeps adding values on re-reading its cache" >&2
exit 1
