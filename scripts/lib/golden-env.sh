# Sourced by the scripts/golden-*.sh that run the reference Radiance: the repository root as
# the working directory, the reference 6.0a on $RADIANCE_REF_BIN (its lib on
# $RADIANCE_REF_LIB), a scratch directory $tmp removed on exit, and rtrace_golden.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[1]}")/.."
eval "$(../shared/tools/radiance-ref)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# rtrace_golden NAME "SCENE FILES" RAYS "RTRACE OPTIONS": the reference oconv of the scene
# files, then rtrace -h- of the rays, into $G/NAME.out, with the command in $G/NAME.cmd and
# the reference's distinct warnings on stderr.
rtrace_golden() {
    local name=$1 scene=$2 rays=$3 opts=$4
    # shellcheck disable=SC2086
    "$RADIANCE_REF_BIN/oconv" $scene > "$tmp/$name.oct"
    echo "oconv $scene > $name.oct; rtrace -h- $opts $name.oct < $rays" > "$G/$name.cmd"
    # shellcheck disable=SC2086
    "$RADIANCE_REF_BIN/rtrace" -h- $opts "$tmp/$name.oct" < "$rays" > "$G/$name.out" 2> "$tmp/err"
    sort -u "$tmp/err" >&2
    echo "$name: $(wc -l < "$G/$name.out") records"
}
