#!/bin/bash
# Run an rtrace binary (default: this workspace's release build) on the goldens of
# fixtures/golden/rtrace-tshadow and print, per golden, how many records differ from the
# reference (0.5 % or 1e-6) or, for the ambient ones (groups of 200 repeats), the group
# means of the reference and of the binary. For before/after counts: build main's rtrace,
# then  RTRACE=/path/to/old/rtrace scripts/compare-rtrace-tshadow.sh
set -euo pipefail
cd "$(dirname "$0")/.."
RTRACE=${RTRACE:-${CARGO_TARGET_DIR:-target}/release/rtrace}
G=fixtures/golden/rtrace-tshadow
export RAYPATH=.:fixtures/scenes
for cmd in "$G"/*.cmd; do
    name=$(basename "$cmd" .cmd)
    # "oconv SCENE > NAME.oct; rtrace -h- OPTS NAME.oct < RAYS"
    line=$(cat "$cmd")
    scene=${line#oconv }; scene=${scene%% >*}
    rt=${line#*; rtrace }; rays=${rt##*< }; opts=${rt% < *}; opts=${opts% *}
    # shellcheck disable=SC2086
    if ! "$RTRACE" $opts "$scene" < "$rays" > /tmp/tshadow.$$.out 2> /tmp/tshadow.$$.err; then
        echo "$name: $(head -1 /tmp/tshadow.$$.err)"
        continue
    fi
    python3 - "$G/$name.out" /tmp/tshadow.$$.out "$name" <<'PY'
import sys
ref, ours, name = sys.argv[1:]
rd = lambda f: [[float(x) for x in l.split()] for l in open(f)]
a, b = rd(ref), rd(ours)
if len(a) % 200 == 0 and len(a) >= 600:
    y = lambda r: 0.265 * r[0] + 0.670 * r[1] + 0.065 * r[2]
    m = lambda v: ["%.4f" % (sum(map(y, v[i:i + 200])) / 200) for i in range(0, len(v), 200)]
    print("%s: means reference %s, this rtrace %s" % (name, " ".join(m(a)), " ".join(m(b))))
else:
    bad = sum(any(abs(u - v) > max(0.005 * abs(u), 1e-6) for u, v in zip(x, z)) for x, z in zip(a, b))
    print("%s: %d of %d records differ" % (name, bad, len(a)))
PY
done
rm -f /tmp/tshadow.$$.out /tmp/tshadow.$$.err
