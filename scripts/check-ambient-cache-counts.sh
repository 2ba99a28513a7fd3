#!/usr/bin/env bash
# How many values the irradiance cache makes, ours against the reference Radiance 6.0a,
# on the PV array scene at 256 x 256 (-vta view of the rpict goldens), issue 8.
#  1. rtrace over the view rays in scan order (rpict -ps 1 -pj 0's order), rpict's
#     ambient/direct defaults: the same process on both sides, so the counts must agree
#     within the reference's own run-to-run scatter (its -u+ seeds come from the clock;
#     ours change with the rays' index, so we prepend k rays that hit nothing).
#  2. rpict itself, both sides (-u-, one run each).
#  3. The reference rtrace over the same rays in the order our rpict traces them (cache
#     seeding grids 32/16/8, then every 16th row, then the strips): the count drops as
#     ours does, i.e. the difference in 2. is the order of the cache's filling.
# Usage: scripts/check-ambient-cache-counts.sh   (ours from $CARGO_TARGET_DIR or target)
set -euo pipefail
cd "$(dirname "$0")/.."
eval "$(../shared/tools/radiance-ref)"
ours="${CARGO_TARGET_DIR:-target}/release"
ours="$(cd "$ours" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd fixtures/scenes-rpict
export RAYPATH=".:$RADIANCE_REF_LIB"
"$RADIANCE_REF_BIN/oconv" sky_jun21_10h.rad skyenv.rad pv_array.rad > "$tmp/pv.oct"
view="-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180"
# shellcheck disable=SC2086
"$RADIANCE_REF_BIN/vwrays" $view -x 256 -y 256 > "$tmp/scan.rays"
python3 - "$tmp" <<'PY'
import sys
d = sys.argv[1]
rays = open(d + "/scan.rays").read().splitlines()
n = 256
order = []
for sp in (32, 16, 8):
    for half in (0, 1):
        for yt in range(sp // 2, n, sp):
            order += [yt * n + x for x in range(sp // 2, n, sp) if (x < n // 2) == (half == 0)]
bounds, y = [], n - 1
while True:
    bounds.append(y)
    if y == 0:
        break
    y = max(y - 16, 0)
for y in bounds:
    order += [(n - 1 - y) * n + x for x in range(n)]
for y in range(n - 1, -1, -1):
    if y not in bounds:
        order += [(n - 1 - y) * n + x for x in range(n)]
open(d + "/rpict_order.rays", "w").write("\n".join(rays[i] for i in order) + "\n")
PY
count() { "$RADIANCE_REF_BIN/lookamb" -h "$1" | grep -c '^Position'; }
opts="-ab 1 -aa 0.1 -ad 512 -as 128 -ar 64 -dr 1 -ds 0.25 -dt 0.05 -dc 0.5 -lr 7"
line() { printf '%-44s' "$1"; shift; echo "$@"; }
r=(); o=(); q=()
for k in 1 2 3 4; do
    rm -f "$tmp/r.amb" "$tmp/o.amb" "$tmp/q.amb"
    # shellcheck disable=SC2086
    "$RADIANCE_REF_BIN/rtrace" -h -u+ $opts -af "$tmp/r.amb" "$tmp/pv.oct" < "$tmp/scan.rays" > /dev/null
    # shellcheck disable=SC2086
    { for _ in $(seq "$k"); do echo "0 0 100 0 0 1"; done; cat "$tmp/scan.rays"; } |
        "$ours/rtrace" -h $opts -af "$tmp/o.amb" "$tmp/pv.oct" > /dev/null
    # shellcheck disable=SC2086
    "$RADIANCE_REF_BIN/rtrace" -h -u+ $opts -af "$tmp/q.amb" "$tmp/pv.oct" < "$tmp/rpict_order.rays" > /dev/null
    r+=("$(count "$tmp/r.amb")"); o+=("$(count "$tmp/o.amb")"); q+=("$(count "$tmp/q.amb")")
    sleep 1
done
line "rtrace, scan order, reference (4 seeds):" "${r[@]}"
line "rtrace, scan order, ours (4 seeds):" "${o[@]}"
line "rtrace, our rpict's order, reference:" "${q[@]}"
popts="-ps 1 -pj 0 -ab 1 -aa 0.1 -ad 512 -as 128"
rm -f "$tmp/rp.amb" "$tmp/op.amb"
# shellcheck disable=SC2086
"$RADIANCE_REF_BIN/rpict" $view -x 256 -y 256 $popts -af "$tmp/rp.amb" "$tmp/pv.oct" > /dev/null
# shellcheck disable=SC2086
"$ours/rpict" $view -x 256 -y 256 $popts -af "$tmp/op.amb" "$tmp/pv.oct" > /dev/null
line "rpict -ps 1 -pj 0, reference:" "$(count "$tmp/rp.amb")"
line "rpict -ps 1 -pj 0, ours:" "$(count "$tmp/op.amb")"
