#!/bin/bash
# Photon map speed (issue 19): our rtrace -ap and the reference 6.0a's on the same rays in
# one run, wall and CPU seconds (user + system) and their ratio. The rays: the 200 of
# fixtures/pmap/rays_<scene>.txt, each repeated N times (N=${N:-50}); the maps: the
# committed ones of fixtures/pmap (8k photons each).
#   lookup:  -ab -1 -ap global 50          (one density estimate per diffuse hit)
#   caustic: -ap caustic 50 -ab 0
#   gather:  -ab 1 -aa 0 -ad 128 -as 0 -ap global 50 -ap caustic 50 (128 lookups a ray)
# Both renderers on the same scene (ours reads the .rad, 6.0a the reference's octree).
#   scripts/bench-pmap.sh
set -euo pipefail
cd "$(dirname "$0")/.."
eval "$(../shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$RADIANCE_REF_LIB
cargo build -q -p rtrace-rs --release --bin rtrace || echo "warning: cargo build failed; using the existing binary" >&2
O=$PWD/target/release
N=${N:-50}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
t() { # OUT CMD...: wall and cpu seconds
  local o=$1; shift
  local TIMEFORMAT='%3R %3U %3S'
  { time "$@" > "$o" 2>"$tmp/err"; } 2> "$tmp/time"
  awk '{printf "%s %.3f", $1, $2 + $3}' "$tmp/time"
}
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); rays: 200 x $N per scene"
echo "| scene | case | 6.0a wall s | 6.0a cpu s | ours wall s | ours cpu s | cpu ratio (6.0a/ours) |"
echo "|---|---|---:|---:|---:|---:|---:|"
for s in room varied; do
    "$R/oconv" fixtures/pmap/$s.rad > "$tmp/$s.oct"
    touch -d 2000-01-01 "$tmp/$s.oct"
    awk -v n="$N" '{for (i = 0; i < n; i++) print}' fixtures/pmap/rays_$s.txt > "$tmp/rays"
    G=fixtures/pmap/$s.gpm C=fixtures/pmap/$s.cpm
    for c in "lookup|-ab -1 -ap $G 50" "caustic|-ap $C 50 -ab 0" \
             "gather|-ab 1 -aa 0 -ad 128 -as 0 -ap $G 50 -ap $C 50"; do
        name=${c%%|*} opts=${c#*|}
        # shellcheck disable=SC2086
        ref=$(t "$tmp/ref.out" "$R/rtrace" -h $opts "$tmp/$s.oct" < "$tmp/rays")
        # shellcheck disable=SC2086
        ours=$(t "$tmp/ours.out" "$O/rtrace" -h $opts fixtures/pmap/$s.rad < "$tmp/rays")
        read -r rw rc <<< "$ref"
        read -r ow oc <<< "$ours"
        echo "| $s | $name | $rw | $rc | $ow | $oc | $(awk -v a="$rc" -v b="$oc" 'BEGIN {printf "%.2f", a / b}') |"
    done
done
