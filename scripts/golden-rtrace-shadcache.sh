#!/bin/bash
# Regenerate fixtures/golden/rtrace-rs/mats_dc05.out: the reference 6.0a rtrace on the
# materials scene at -dc .5 -dt .03 (its default certainty, a threshold that skips
# tests) and -u- (at -u+ 6.0a orients some sources' sampling at random), where 6.0a's shadow cache (srcobstr.c) decides which shadow rays are tested.
# Ours matches it closer with -dS+ (crates/rtrace-rs/tests/rtrace_reference.rs). Run from
# the repository root.
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=.:fixtures/scenes:$RADIANCE_REF_LIB
S=fixtures/scenes
G=fixtures/golden/rtrace-rs
mkdir -p "$G"
rtrace_golden mats_dc05 "$S/mats.rad" $S/mats.rays "-u- -ab 0 -dj 0 -ds 0 -ss 0 -dc .5 -dt .03 -ov"
