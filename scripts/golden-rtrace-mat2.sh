#!/bin/bash
# Regenerate the rtrace-rs goldens for the materials, patterns and textures of
# fixtures/scenes-mat2 from the reference Radiance rtrace. Each golden
# fixtures/golden/rtrace-mat2/<name>.out has a <name>.cmd with the exact command; the
# *.err goldens hold the reference's error message for bad input scenes.
source "$(dirname "$0")/lib/golden-env.sh"
S=fixtures/scenes-mat2
G=fixtures/golden/rtrace-mat2
# lib/ for helvet.fnt (the reference install has no fonts)
export RAYPATH=.:$S:$RADIANCE_REF_LIB:lib
mkdir -p "$G"
DET="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"

# the test picture for colorpict (8 x 6, a coloured checker)
[ -f $S/check.hdr ] || "$RADIANCE_REF_BIN/pcomb" -x 8 -y 6 -e 'ro=if(x-4,.9,.2);go=if(y-3,.8,.1)+.01*x;bo=.1+.1*y' > $S/check.hdr
python3 $S/make_rays.py > $S/mat2.rays
python3 $S/make_rays.py aniso > $S/aniso.rays
python3 $S/make_rays.py text > $S/text.rays
python3 $S/make_rays.py mist > $S/mist.rays
python3 $S/make_rays.py anti > $S/anti.rays


rtrace_golden mat2_det "$S/mat2.rad" $S/mat2.rays "$DET -av 0.05 0.05 0.05 -ov"
rtrace_golden mat2_refl "$S/mat2.rad" $S/mat2.rays "$DET -av 0.05 0.05 0.05 -orxRX"
rtrace_golden mat2_back "$S/mat2.rad" $S/mat2.rays "$DET -bv- -av 0.05 0.05 0.05 -ov"
rtrace_golden aniso_det "$S/aniso.rad" $S/aniso.rays "$DET -av 0.05 0.05 0.05 -ov"
rtrace_golden aniso_refl "$S/aniso.rad" $S/aniso.rays "$DET -av 0.05 0.05 0.05 -orxRX"
rtrace_golden text_det "$S/text.rad" $S/text.rays "$DET -av 0.05 0.05 0.05 -ov"
rtrace_golden mist_det "$S/mist.rad" $S/mist.rays "$DET -av 0.05 0.05 0.05 -ov"
rtrace_golden mist_refl "$S/mist.rad" $S/mist.rays "$DET -av 0.05 0.05 0.05 -me .02 .02 .03 -ma .5 .5 .5 -mg .3 -orxRX"
rtrace_golden anti_det "$S/anti.rad" $S/anti.rays "$DET -av 0.05 0.05 0.05 -ovrx"
rtrace_golden anti_first_det "$S/anti_first.rad" $S/anti.rays "$DET -av 0.05 0.05 0.05 -ovrx"

# 6.0a's (1 - -dj) share of the source's solid angle in the flat-surface highlight of
# rough plastic, metal and plastic2 (normal.c, aniso.c): 9 rays at the lamp's mirror
# points, each repeated 800 times since the reference's source jitter is random.
python3 - > $S/srcblur.rays <<'PY'
for xc in (-2.0, 0.0, 2.0):
    for dx in (0.0, 0.05, 0.15):
        o = (2 * xc + 0.1, -1.4, 3.0)
        h = (xc + dx, 0.0, 0.0)
        d = [h[i] - o[i] for i in range(3)]
        n = sum(v * v for v in d) ** 0.5
        for _ in range(800):
            print("%g %g %g %.6f %.6f %.6f" % (o + tuple(v / n for v in d)))
PY
rtrace_golden srcblur_jitter "$S/srcblur.rad" $S/srcblur.rays "-ab 0 -dj 0.5 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8 -av 0 0 0 -ov"

# 6.0a's usesPhongSmoothing() (trans, trans2, glass, BRTDfunc under a texture named
# "Phong" vs one named otherwise: 16 rays each) and no SP_FLAT for perturbed flat
# surfaces (rough plastic and plastic2 under a slight tilt, 9 rays each at the highlight)
python3 - > $S/phong.rays <<'PY'
for x0 in (-6, -4.5, -3, -1.5, 0, 1.5, 3, 4.5):
    for fx in (0.15, 0.4, 0.7, 0.9):
        for fy in (-0.7, -0.2, 0.3, 0.8):
            print("%g %g 3 0.1 -0.05 -1" % (x0 + fx - 0.2, fy + 0.1))
for xc in (-2.0, 2.0):
    for dx in (-0.3, 0.0, 0.2):
        for dy in (-0.3, 0.0, 0.25):
            o = (2 * xc, 0.0, 3.0)
            h = (xc + dx, 3.0 + dy, 0.5)
            d = [h[i] - o[i] for i in range(3)]
            n = sum(v * v for v in d) ** 0.5
            print("%g %g %g %.6f %.6f %.6f" % (o + tuple(v / n for v in d)))
PY
rtrace_golden phong_det "$S/phong.rad" $S/phong.rays "$DET -av 0.05 0.05 0.05 -ov"

# 6.0a's m_light: -bv- lets rays through the back of light, glow and spotlight (black
# before); rays at the backs (from above) and the fronts (from below)
printf '%s\n' "-2.5 0 2 0 0 -1" "-1 0 2 0 0 -1" ".5 0 2 0 0 -1" "2 0 2 0 0 -1" \
    "-2.5 0 -0.5 0 0 1" "-1 0 -0.5 0 0 1" ".5 0 -0.5 0 0 1" "2 0 -0.5 0 0 1" > $S/backlight.rays
rtrace_golden backlight_bvoff "$S/backlight.rad" $S/backlight.rays "$DET -bv- -ov"
rtrace_golden backlight_bvon "$S/backlight.rad" $S/backlight.rays "$DET -bv+ -ov"

# 6.0a's TSPECULAR: transmitted specular rays do not count towards -lr (eight stacked
# trans panes; at -lr 3 the older counting stops every ray early)
rtrace_golden panes_lr3 "$S/panes.rad" $S/panes.rays "-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 3 -ov"
rtrace_golden panes_lrneg5 "$S/panes.rad" $S/panes.rays "-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr -5 -ov"

# 6.0a's m_mirror: ambient rays at the front of a mirror whose alternate material is
# transparent (trans, glass) shade with the alternate, not the mirror; plastic stays mirror
python3 - > $S/mirralt.rays <<'PY'
for x in (-3, 0, 3):
    for y in (1.0, 2.0):
        print("%g %g 2 0 0 -1" % (x, y))
PY
rtrace_golden mirralt_amb "$S/mirralt.rad" $S/mirralt.rays "-ab 1 -aa 0 -ad 4000 -as 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8 -av 0 0 0 -ov"

# the back-side ambient of a textured trans slab at -ab 1 (6.0a's multambient with the
# negated perturbed normal): 3 rays repeated 300 times (random ambient sampling)
python3 - > $S/textrans.rays <<'PY'
for x in (-1, 0.5, 2):
    for _ in range(300):
        print(x, 0.3, 2, 0.05, 0, -1)
PY
rtrace_golden textrans_amb "$S/textrans.rad" $S/textrans.rays "-ab 1 -aa 0 -ad 256 -as 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8 -av 0 0 0 -ov"
