#!/bin/bash
# The ambient cache's error with the order of filling taken out (issue 17, item 4): each
# view's rays (vwrays, scan order) through our rtrace and the reference rtrace 6.0a with
# the same options (rpict's direct defaults, -u-, and the ambient options of
# scripts/rpict-ambient-error.sh), judged against that script's converged pictures in OUT
# (run it first with the same OUT and VIEWS_FILE). Prints: view, ours %, 6.0a %, ratio.
# Usage: OUT=dir [VIEWS_FILE=views.txt] [VIEWS="name ..."] scripts/rtrace-ambient-scan-order.sh
# shellcheck source=scripts/lib/ambient-error-env.sh
source "$(dirname "$0")/lib/ambient-error-env.sh" rtrace
O=$CARGO_TARGET_DIR/release/rtrace
OUT=$(cd "${OUT:?OUT: the output directory of scripts/rpict-ambient-error.sh}" && pwd)
AMB=${AMB:-"-ab 1 -ad 1024 -as 256 -aa .1 -ar 128 -ds .2"}
opts="-u- -dt .05 -dc .5 -dj 0 -st .15 -lr 7 -lw 2e-3 $AMB"
cd fixtures/ambient-error
mapfile -t names < <(grep -v '^#' "${VIEWS_FILE:-views.txt}" | grep -v '^ *$' | cut -d'|' -f1 | xargs -n1)
printf '%-16s %8s %8s %6s\n' view "ours %" "6.0a %" ratio
for n in "${names[@]}"; do
  if [ -n "${VIEWS:-}" ] && ! [[ " $VIEWS " == *" $n "* ]]; then continue; fi
  [ -s "$OUT/${n}_conv_128.hdr" ] || { echo "$n: no converged picture in $OUT" >&2; continue; }
  v=$(cat "$OUT/$n.view"); read -r x y < "$OUT/$n.res"
  # shellcheck disable=SC2086
  size=$(vwrays $v -x $x -y $y -d)
  for w in ref ours; do
    b=$R/rtrace; [ $w = ours ] && b=$O
    # shellcheck disable=SC2086
    vwrays -ff $v -x $x -y $y | "$b" -ffc $opts $size "$OUT/$n.oct" > "$OUT/${n}_rt$w.hdr" 2>/dev/null
    pfilt -1 -r 1 -x 128 -y 128 -pa 1 "$OUT/${n}_rt$w.hdr" > "$OUT/${n}_rt${w}_128.hdr"
  done
  read -r _ eo er ratio < <("$E" error "$n" "$OUT/${n}_conv_128.hdr" "$OUT/${n}_rtours_128.hdr" "$OUT/${n}_rtref_128.hdr")
  printf '%-16s %8s %8s %6s\n' "$n" "$eo" "$er" "$ratio"
done
