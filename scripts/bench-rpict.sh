#!/bin/bash
# Wall-clock of our rpict against the reference rpict on the exterior PV scene, 1024 x 1024
# fisheye (-vta), at -ab 0 and at -ab 2 -aa 0.1 -ad 1024, in one run on this machine, and
# the error of each against a converged reference render (all reduced to 128 x 128 by
# pfilt's Gaussian, see tests/rpict_bench.rs; pixels over 30,000 cd/m2 are judged by
# their solid angle instead of the per-pixel error).
# Usage: scripts/bench-rpict.sh [pv|pv_u]   (pv: gensky sky; pv_u: same sun, uniform sky)
# RUNS=n runs each case n times, ours and the reference alternating, and prints the median
# of the per-run wall ratios (the machine is shared: one run is noise); CASES="ab0 ab2
# ab0_ps1" picks the cases.
# OUT=dir keeps the pictures there; converged references already in OUT (converged_ab0.hdr,
# converged_ab2.hdr, made by an earlier run for the same scene) are reused, since the -ab 2
# one costs the reference minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
eval "$(../shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
export RADIANCE_RS_LIB=$ROOT/lib
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/work/target-rpict}
SCENE=${1:-pv}
RES=${RES:-1024}
cargo build -q -p rtrace-rs --release --bin rpict || echo "warning: cargo build failed; using the existing binary" >&2
O=$CARGO_TARGET_DIR/release/rpict
OUT=${OUT:-$(mktemp -d)}
cd fixtures/scenes-rpict
case $SCENE in
  pv) FILES="sky_jun21_10h.rad skyenv.rad pv_array.rad" ;;
  pv_u) FILES="sun_jun21_10h.rad skyenv_uniform.rad pv_array.rad" ;;
  *) echo "unknown scene $SCENE" >&2; exit 1 ;;
esac
# shellcheck disable=SC2086
"$R/oconv" $FILES > "$OUT/scene.oct"
V="-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180"
# t OUTFILE CMD...: run CMD with stdout to OUTFILE; prints "wall cpu" seconds (ms
# resolution: bash's time; user + system cpu)
t() {
  local o=$1; shift
  local TIMEFORMAT='%3R %3U %3S'
  { time "$@" > "$o" 2>/dev/null; } 2> "$OUT/time.txt"
  awk '{printf "%s %.3f\n", $1, $2 + $3}' "$OUT/time.txt"
}
echo "scene $SCENE, $RES x $RES, load: $(cut -d' ' -f1-3 /proc/loadavg)"
# ab0 and ab2 are the issue's cases (rpict's default -ps 4); ab0_ps1 traces every pixel,
# a heavier -ab 0 load where the per-ray speed and the two threads show.
RUNS=${RUNS:-1}
for case in ${CASES:-ab0 ab2 ab0_ps1}; do
  case $case in
    ab0) A="" ;;
    ab2) A="-ab 2 -aa 0.1 -ad 1024" ;;
    ab0_ps1) A="-ps 1" ;;
  esac
  ratios=""
  for _ in $(seq "$RUNS"); do
    # shellcheck disable=SC2086
    read -r rw ru < <(t "$OUT/ref_$case.hdr" "$R/rpict" $V -x $RES -y $RES $A "$OUT/scene.oct")
    # shellcheck disable=SC2086
    read -r ow ou < <(t "$OUT/ours_$case.hdr" "$O" $V -x $RES -y $RES $A "$OUT/scene.oct")
    echo "$case: reference ${rw}s wall (${ru}s cpu), ours ${ow}s wall (${ou}s cpu): wall ratio $(echo "$rw / $ow" | bc -l | cut -c1-5)x, cpu ratio $(echo "$ru / $ou" | bc -l | cut -c1-5)x"
    ratios="$ratios $(echo "$rw / $ow" | bc -l)"
  done
  if [ "$RUNS" -gt 1 ]; then
    # shellcheck disable=SC2086
    echo "$case: median wall ratio of $RUNS runs $(printf '%s\n' $ratios | sort -g | awk '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; printf "%.2f", m}')x (load $(cut -d' ' -f1-3 /proc/loadavg))"
  fi
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
# Converged references, reduced to 128 x 128 by the reference pfilt: -ab 0 with every
# pixel traced (-ps 1) at full resolution; -ab 2 with the issue's converged settings
# (-ab 2 -ad 8192 -as 4096 -aa 0.05, -ps 1) at CONVRES (default 256).
CONVRES=${CONVRES:-256}
if [ ! -s "$OUT/converged_ab0.hdr" ]; then
  # shellcheck disable=SC2086
  "$R/rpict" $V -x $RES -y $RES -ps 1 "$OUT/scene.oct" 2>/dev/null | "$R/pfilt" -1 -r 1 -x 128 -y 128 -pa 1 > "$OUT/converged_ab0.hdr"
fi
if [ ! -s "$OUT/converged_ab2.hdr" ]; then
  # shellcheck disable=SC2086
  read -r cw cu < <(t "$OUT/converged_ab2_full.hdr" "$R/rpict" $V -x $CONVRES -y $CONVRES -ps 1 -ab 2 -ad 8192 -as 4096 -aa 0.05 "$OUT/scene.oct")
  "$R/pfilt" -1 -r 1 -x 128 -y 128 -pa 1 "$OUT/converged_ab2_full.hdr" > "$OUT/converged_ab2.hdr"
  echo "converged -ab 2 reference at $CONVRES x $CONVRES: ${cw}s wall (${cu}s cpu)"
else
  echo "converged references reused from $OUT"
fi
cd "$ROOT"
RPICT_BENCH_DIR=$OUT cargo test -q -p rtrace-rs --release --test rpict_bench -- --ignored --nocapture 2>/dev/null | grep -E "^ab[02]" || echo "error step failed: rerun with RPICT_BENCH_DIR=$OUT cargo test -p rtrace-rs --release --test rpict_bench -- --ignored --nocapture" >&2
echo "pictures in $OUT"
