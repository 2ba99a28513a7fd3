#!/usr/bin/env bash
# Octree to first ray: `rtrace -h- OCTREE < one_ray`, ours against the reference Radiance 6.0a
# in the same run, on the test suite's instanced inst.oct (test/renders: porsches.rad places
# the frozen porsche.octf twice, once through a void-modifier instance), porsche.octf itself
# (a 2.5 MB frozen octree: 10,020 texfuncs of tmesh.cal and their polygons) and the airport's
# frozen octree (oconv -f of fixtures/airport). Each is run N times (default 10) in one
# /usr/bin/time; wall and CPU (user + system, the genbox | xform commands of the suite's scene
# included for both) per run, and the ratio reference / ours (above 1: ours faster).
# Usage: scripts/bench-octree-load.sh [N] [OUR_BIN_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
eval "$(../shared/tools/radiance-ref)"
N=${1:-10}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}
if [ -n "${2:-}" ]; then
    O=$(cd "$2" && pwd)
else
    cargo build -q --release -p rtrace-rs --bin rtrace
    O=$(cd "$CARGO_TARGET_DIR/release" && pwd)
fi
R=$RADIANCE_REF_BIN
ROOT=$PWD
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
cp -r /work/radiance-src/test/renders "$W/renders"
cd "$W/renders"
export RAYPATH=.:$RADIANCE_REF_LIB
# the suite's scene runs genbox and xform: the reference's for both tools
export PATH=$R:$PATH
"$R/oconv" basic.mat diorama_walls.rad closed_end.rad front_cap.rad porsches.rad \
    spotlights.rad rect_fixture.rad glowbulb.rad > inst.oct 2>/dev/null
(cd "$ROOT/fixtures/airport" && "$R/oconv" -f materials.rad pv_material.rad site.rad \
    pv_array.rad) > airport_f.oct
echo "0 0 1.5 1 0 0" > one_ray
run() { # label, rtrace: prints "wall cpu" per run
    /usr/bin/time -f '%e %U %S' -o "$W/t" sh -c \
        "for i in \$(seq $N); do \"$2\" -w -h- \"$1\" < one_ray > /dev/null 2>&1; done"
    awk -v n="$N" '{printf "%.4f %.4f", $1 / n, ($2 + $3) / n}' "$W/t"
}
echo "per run, mean of $N; load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-14s %10s %10s %8s %10s %10s %8s\n' octree "ref wall" "ours wall" ratio "ref cpu" "ours cpu" ratio
for oct in inst.oct porsche.octf airport_f.oct; do
    read -r rw rc <<<"$(run "$oct" "$R/rtrace")"
    read -r ow oc <<<"$(run "$oct" "$O/rtrace")"
    printf '%-14s %10.4f %10.4f %8.2f %10.4f %10.4f %8.2f\n' "$oct" "$rw" "$ow" \
        "$(echo "$rw / $ow" | bc -l)" "$rc" "$oc" "$(echo "$rc / ($oc + 0.00001)" | bc -l)"
done
