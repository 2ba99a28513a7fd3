#!/bin/bash
# The ambient cache's error, ours against the reference rpict 6.0a (issue 17, item 4): each
# view of fixtures/ambient-error/views.txt rendered by both at the issue's ambient options
# (default -ab 1 -ad 1024 -as 256 -aa .1 -ar 128 -ds .2 -ps 1 -pj 0), and a converged
# render made by the REFERENCE rpict (the judge, so that the converged picture owes
# nothing to our code) at -aa 0 with CONV_AD (default 512) hemisphere samples a pixel and
# no super-sampling, the other options the same. All three are reduced to 128 px by the
# reference pfilt (-1 -r 1 -x 128 -y 128 -pa 1); the error of a picture is the rms over
# the reduced pixels of (L - L_conv) / L_conv, pixels over 30,000 cd/m2 skipped
# (crates/rtrace-rs/examples/ambient_error.rs). Prints: view, ours %, 6.0a %, ratio.
# PNGs of every picture and of the reduced differences (red: brighter than converged,
# blue: darker, full colour at 10 %) are written beside the pictures in OUT.
# Usage: [OUT=dir] [VIEWS_FILE=views.txt] [VIEWS="name ..."] [AMB="-ab 1 ..."] [CONV_AD=512] [JOBS=2]
#        [OURS=path/to/rpict] scripts/rpict-ambient-error.sh
# (OURS: another build of ours to judge, e.g. a copy of an earlier one, for before/after)
# Converged pictures already in OUT (made with the same options) are reused: they are
# the slow part (about 1 min of the reference's CPU each at 384 px, CONV_AD=512).
# shellcheck source=scripts/lib/ambient-error-env.sh
source "$(dirname "$0")/lib/ambient-error-env.sh" rpict
O=${OURS:-$CARGO_TARGET_DIR/release/rpict}
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
AMB=${AMB:-"-ab 1 -ad 1024 -as 256 -aa .1 -ar 128 -ds .2 -ps 1 -pj 0"}
CONV_AD=${CONV_AD:-512}
# The converged render: the same options but -aa 0 and the samples.
CONV=$(echo "$AMB" | sed -E 's/-aa [^ ]+/-aa 0/; s/-ad [^ ]+/-ad '"$CONV_AD"'/; s/-as [^ ]+/-as 0/')
JOBS=${JOBS:-2}
cd fixtures/ambient-error
mapfile -t lines < <(grep -v '^#' "${VIEWS_FILE:-views.txt}" | grep -v '^ *$')
names=()
for l in "${lines[@]}"; do
  n=$(echo "$l" | cut -d'|' -f1 | xargs)
  if [ -n "${VIEWS:-}" ] && ! [[ " $VIEWS " == *" $n "* ]]; then continue; fi
  names+=("$n")
  files=$(echo "$l" | cut -d'|' -f2)
  # shellcheck disable=SC2086
  oconv $files > "$OUT/$n.oct"
  echo "$l" | cut -d'|' -f3 > "$OUT/$n.view"
  echo "$l" | cut -d'|' -f4 > "$OUT/$n.res"
done
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); options: $AMB; converged: reference rpict $CONV" >&2
# converged NAME: the reference's converged picture (reused when made with these options)
converged() {
  local n=$1 v r
  v=$(cat "$OUT/$n.view"); r=$(cat "$OUT/$n.res")
  if [ -s "$OUT/${n}_conv.hdr" ] && [ "$(cat "$OUT/${n}_conv.opt" 2>/dev/null)" = "$v $r $CONV" ]; then
    return
  fi
  read -r x y <<< "$r"
  # shellcheck disable=SC2086
  rpict $v -x $x -y $y $CONV "$OUT/$n.oct" > "$OUT/${n}_conv.tmp" 2>/dev/null
  mv "$OUT/${n}_conv.tmp" "$OUT/${n}_conv.hdr"
  echo "$v $r $CONV" > "$OUT/${n}_conv.opt"
}
export -f converged
export OUT CONV
printf '%s\n' "${names[@]}" | xargs -P "$JOBS" -I{} bash -c 'converged {}'
TIMEFORMAT='%3R %3U'
printf '%-16s %8s %8s %6s   %s\n' view "ours %" "6.0a %" ratio "cpu s ours/6.0a"
for n in "${names[@]}"; do
  v=$(cat "$OUT/$n.view"); read -r x y < "$OUT/$n.res"
  # shellcheck disable=SC2086
  tr=$( { time rpict $v -x $x -y $y $AMB "$OUT/$n.oct" > "$OUT/${n}_ref.hdr" 2>/dev/null; } 2>&1 | cut -d' ' -f2)
  # shellcheck disable=SC2086
  to=$( { time "$O" $v -x $x -y $y $AMB "$OUT/$n.oct" > "$OUT/${n}_ours.hdr" 2>/dev/null; } 2>&1 | cut -d' ' -f2)
  for w in conv ours ref; do
    pfilt -1 -r 1 -x 128 -y 128 -pa 1 "$OUT/${n}_$w.hdr" > "$OUT/${n}_${w}_128.hdr"
    "$E" png "$OUT/${n}_$w.hdr" "$OUT/${n}_$w.png"
  done
  for w in ours ref; do
    "$E" png "$OUT/${n}_${w}_128.hdr" "$OUT/${n}_${w}_diff.png" "$OUT/${n}_conv_128.hdr"
  done
  read -r _ eo er ratio < <("$E" error "$n" "$OUT/${n}_conv_128.hdr" "$OUT/${n}_ours_128.hdr" "$OUT/${n}_ref_128.hdr")
  printf '%-16s %8s %8s %6s   %s/%s\n' "$n" "$eo" "$er" "$ratio" "$to" "$tr"
done
echo "pictures in $OUT" >&2
