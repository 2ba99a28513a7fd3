#!/bin/bash
# The run-to-run scatter of the -ab 2 error of the reference rpict and ours on the PV
# fisheye (scripts/bench-rpict.sh's ab2 case): both with -u+ (uncorrelated random
# sampling, a new seed every run), N times (default 8), each picture's luminance error
# against the converged reference that scripts/bench-rpict.sh made (tests/rpict_bench.rs
# computes it). Both programs are deterministic with the default -u-, so one -u- run
# cannot tell two errors a few hundredths of a percent apart.
# Usage: OUT=dir [N=8] scripts/rpict-error-scatter.sh   (dir: a bench-rpict.sh OUT with
# converged_ab0.hdr, converged_ab2.hdr and scene.oct)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
eval "$(../shared/tools/radiance-ref)"
export RAYPATH=.:$RADIANCE_REF_LIB
export RADIANCE_RS_LIB=$ROOT/lib
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/work/target-rpict}
: "${OUT:?set OUT to a scripts/bench-rpict.sh output directory}"
N=${N:-8}
cargo build -q -p rtrace-rs --release --bin rpict
D=$(mktemp -d)
cp "$OUT"/converged_ab2.hdr "$D"/
V="-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180"
A="-x 1024 -y 1024 -ab 2 -aa 0.1 -ad 1024 -u+"
for _ in $(seq "$N"); do
  # shellcheck disable=SC2086
  (cd fixtures/scenes-rpict && "$RADIANCE_REF_BIN/rpict" $V $A "$OUT/scene.oct" > "$D/ref_ab2.hdr" 2>/dev/null \
    && "$CARGO_TARGET_DIR/release/rpict" $V $A "$OUT/scene.oct" > "$D/ours_ab2.hdr" 2>/dev/null)
  RPICT_BENCH_DIR=$D cargo test -q -p rtrace-rs --release --test rpict_bench -- --ignored --nocapture 2>/dev/null | grep -E "^ab2"
done | tee "$D/errors.txt"
for who in ref ours; do
  grep "^ab2 $who" "$D/errors.txt" | sed 's/.*rms \([0-9.]*\) %, mean.*/\1/' \
    | awk -v w="$who" '{s+=$1; q+=$1*$1; n++; if (n==1||$1<lo) lo=$1; if ($1>hi) hi=$1} END {m=s/n; printf "%-4s: %d runs, rms error mean %.3f %% (standard error %.3f), range %.2f-%.2f %%\n", w, n, m, sqrt((q/n-m*m)/(n-1)), lo, hi}'
done
