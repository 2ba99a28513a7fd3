#!/bin/bash
# Regenerate the rtrace-rs golden files from the reference Radiance rtrace.
# Each golden fixtures/golden/rtrace-rs/<name>.out has a <name>.cmd with the exact command.
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=.:fixtures/scenes:$RADIANCE_REF_LIB
S=fixtures/scenes
G=fixtures/golden/rtrace-rs
mkdir -p "$G"
DET="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0 -lr 8"


rtrace_golden prims_det "$S/prims.rad" $S/prims.rays "$DET -av 0.05 0.05 0.05 -ov"
rtrace_golden prims_geom "$S/prims.rad" $S/prims.rays "$DET -oLpNnsmMcw"
rtrace_golden prims_irrad "$S/prims.rad" $S/prims.rays "$DET -I+ -ov"
rtrace_golden prims_i "$S/prims.rad" $S/prims.rays "$DET -i+ -ov"
rtrace_golden mats_det "$S/mats.rad" $S/mats.rays "$DET -dr 0 -av 0.02 0.02 0.02 -ovrx"
rtrace_golden mats_ds "$S/mats.rad" $S/mats.rays "-ab 0 -dj 0 -ds 0.2 -dt 0 -dc 1 -ss 0 -lr 8 -dr 0 -ov"
rtrace_golden mats_dist "$S/mats.rad" $S/mats.rays "$DET -dr 0 -olRX"
rtrace_golden pv_det "$S/pv_panel.rad $S/gensky_0621_1030.rad" $S/pv_panel.rays "$DET -av 1000 1000 1000 -ov"
# virtual sources in mirrors: -dr 1 to 3, pretest off, source subdivision, and the
# materials scene with its mirror now relaying (rtrace's default -dr 2)
rtrace_golden virt_dr1_I "$S/mirrors.rad" $S/mirrors.rays "$DET -dr 1 -I -ov"
rtrace_golden virt_dr2 "$S/mirrors.rad" $S/mirrors.rays "$DET -ov"
rtrace_golden virt_dr3_I "$S/mirrors.rad" $S/mirrors.rays "$DET -dr 3 -I -ov"
rtrace_golden virt_dp0_I "$S/mirrors.rad" $S/mirrors.rays "$DET -dp 0 -I -ov"
rtrace_golden virt_ds_I "$S/mirrors.rad" $S/mirrors.rays "-ab 0 -dj 0 -ds 0.1 -dt 0 -dc 1 -ss 0 -lr 8 -I -ov"
rtrace_golden mats_relay "$S/mats.rad" $S/mats.rays "$DET -av 0.02 0.02 0.02 -ov"
# light-redirecting prism1/prism2 panels and their virtual sources (m_direct.c), and a
# floor mirror relaying a prism's sun (two relays): -dr 1 and 2, radiance (with the
# mirrored and unmirrored parts) and irradiance, pretest off, source subdivision. The
# scene has no small occluders in the relayed light, so the pretest's random samples
# cannot decide a source either way (the reference gives the same at -dp 32 to 1024)
rtrace_golden prism_dr1_I "$S/prisms.rad" $S/prisms.rays "$DET -dr 1 -I -ov"
rtrace_golden prism_dr2 "$S/prisms.rad" $S/prisms.rays "$DET -ovrx"
rtrace_golden prism_dr2_I "$S/prisms.rad" $S/prisms.rays "$DET -I -ov"
rtrace_golden prism_dp0_I "$S/prisms.rad" $S/prisms.rays "$DET -dp 0 -I -ov"
rtrace_golden prism_ds_I "$S/prisms.rad" $S/prisms.rays "-ab 0 -dj 0 -ds 0.1 -dt 0 -dc 1 -ss 0 -lr 8 -I -ov"
# a pass-through prism1 (no-op projection): Radiance adds source 0's images again
rtrace_golden prism_pass_dr1_I "$S/prisms.pass.rad" $S/prisms.pass.rays "$DET -dr 1 -I -ov"
rtrace_golden prism_pass_dr2_I "$S/prisms.pass.rad" $S/prisms.pass.rays "$DET -I -ov"
# rpict (default -dr 1) on the mirror scene, every pixel traced without jitter
VIRT_VIEW="-vp 0 -8 6 -vd 0 1 -0.7 -vh 70 -vv 60 -x 200 -y 160 -ps 1 -pj 0 -dj 0"
"$RADIANCE_REF_BIN/oconv" $S/mirrors.rad > "$tmp/mirrors.oct"
echo "oconv $S/mirrors.rad > mirrors.oct; rpict $VIRT_VIEW mirrors.oct" > "$G/virt_rpict.cmd"
"$RADIANCE_REF_BIN/rpict" $VIRT_VIEW "$tmp/mirrors.oct" > "$G/virt_rpict.hdr"
"$RADIANCE_REF_BIN/rpict" $VIRT_VIEW -dr 0 "$tmp/mirrors.oct" > "$G/virt_rpict_dr0.hdr"

# jittered sources: 24 rays repeated 400 times each; tests compare per-ray means
python3 - "$S/mats.rays" > "$S/jitter.rays" <<'PY'
import sys
rays = [l for l in open(sys.argv[1]) if l.strip()]
pick = rays[::13][:24]
for r in pick:
    sys.stdout.write(r * 400)
PY
rtrace_golden mats_jitter "$S/mats.rad" $S/jitter.rays "-ab 0 -dj 0.7 -ds 0.1 -dt 0 -dc 1 -ss 0 -dr 0 -ov"

# a reference octree (its header names the scene file) and a full -h+ header from it
"$RADIANCE_REF_BIN/oconv" $S/prims.rad > "$G/prims.oct"
echo "oconv $S/prims.rad > $G/prims.oct" > "$G/prims.oct.cmd"
head -5 $S/prims.rays > "$tmp/five.rays"
echo "rtrace -h+ -ab 0 -ov $G/prims.oct < (first 5 rays of $S/prims.rays)" > "$G/header_ov.cmd"
"$RADIANCE_REF_BIN/rtrace" -h+ -ab 0 -ov "$G/prims.oct" < "$tmp/five.rays" > "$G/header_ov.out"
echo "rtrace -h+ -ab 0 -faf -oodL $G/prims.oct < (first 5 rays of $S/prims.rays)" > "$G/header_ff.cmd"
"$RADIANCE_REF_BIN/rtrace" -h+ -ab 0 -faf -oodL "$G/prims.oct" < "$tmp/five.rays" > "$G/header_ff.out" 2>/dev/null || true
# zero-direction rays are flush requests printed as empty records (with -x 3 -y 2 counting)
printf '0 0 1 0 0 -1\n1 2 3 0 0 0\n0 0 1 0.1 0 -1\n4 4 4 0.1 0.1 -1\n' > "$G/zero_dir.rays"
echo "rtrace -h- -x 3 -y 2 -oodvL $G/prims.oct < $G/zero_dir.rays" > "$G/zero_dir.cmd"
"$RADIANCE_REF_BIN/rtrace" -h- -x 3 -y 2 -oodvL "$G/prims.oct" < "$G/zero_dir.rays" > "$G/zero_dir.out" 2>/dev/null
# the option defaults listing
echo "rtrace -defaults" > "$G/defaults.cmd"
"$RADIANCE_REF_BIN/rtrace" -defaults > "$G/defaults.out"
echo "rtrace -ab 2 -av .5 .5 .5 -dj .7 -I+ -n 3 -defaults" > "$G/defaults_set.cmd"
"$RADIANCE_REF_BIN/rtrace" -ab 2 -av .5 .5 .5 -dj .7 -I+ -n 3 -defaults > "$G/defaults_set.out"
