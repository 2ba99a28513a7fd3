#!/bin/bash
# The BSDF measurement of issue 19: the room of fixtures/scenes-bsdf/room.rad (two BSDF
# windows, a diffusing Klems half-basis glazing and a glossy anisotropic tensor tree, sun
# and sky outside) rendered by our rpict and by the reference 6.0a in one run, the time of
# each (wall and CPU) and the error of each against a converged render.
# The converged render is the reference's own at the same view and resolution with every
# pixel traced (-ps 1), 16 specular samples per hit (-ss 16) and, at -ab 1, 4096 ambient
# rays without the cache (-aa 0 -ad 2048 -as 0), which leaves its noise about half the
# test renders' (-ad 512); it is kept in OUT and reused.
# Error: per pixel, luminance of the picture minus the converged one, over the converged
# mean: its RMS (noise and bias) and its mean (bias). Also false-colour PNGs with legends.
#   scripts/bench-bsdf.sh          (RES=128 -> 128 x 99; OUT=dir keeps the pictures)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
eval "$(../shared/tools/radiance-ref)"
R=$RADIANCE_REF_BIN
export RAYPATH=.:$ROOT/fixtures/bsdf:$RADIANCE_REF_LIB
cargo build -q -p rtrace-rs -p falsecolor-rs --release || echo "warning: cargo build failed; using the existing binaries" >&2
O=$ROOT/target/release
RES=${RES:-128}
OUT=${OUT:-$ROOT/out/bench-bsdf}
mkdir -p "$OUT"
cd fixtures/scenes-bsdf
"$R/oconv" room.rad > "$OUT/room.oct"
V="-vtv -vp 3.6 2 1.4 -vd -1 0 0.05 -vu 0 0 1 -vh 80 -vv 62"
SZ="-x $RES -y $RES"
t() { # OUTFILE CMD...: run CMD, stdout to OUTFILE; prints "wall cpu" seconds
  local o=$1; shift
  local TIMEFORMAT='%3R %3U %3S'
  { time "$@" > "$o" 2>"$OUT/stderr.txt"; } 2> "$OUT/time.txt"
  awk '{printf "%s %.3f\n", $1, $2 + $3}' "$OUT/time.txt"
}
lum() { "$R/pvalue" -h -H -b -d "$1" | awk '{print $1 * 179}'; }
err() { # PICTURE CONVERGED -> "rms bias" (relative to the converged mean luminance)
  paste <(lum "$1") <(lum "$2") | awk '{d = $1 - $2; s += d * d; b += d; m += $2; n++}
    END {printf "%.4f %+.4f\n", sqrt(s / n) / (m / n), b / m}'
}
echo "room.rad, $RES x $RES view, load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| case | 6.0a wall s | 6.0a cpu s | ours wall s | ours cpu s | cpu ratio | 6.0a rms err | ours rms err | 6.0a bias | ours bias |"
echo "|------|------------:|-----------:|------------:|-----------:|----------:|-------------:|-------------:|----------:|----------:|"
for case in ab0 ab1; do
  case $case in
    ab0) A="-ab 0"; C="-ab 0 -ps 1 -ss 16" ;;
    ab1) A="-ab 1 -aa 0 -ad 512 -as 0 -lr 8"; C="-ab 1 -aa 0 -ad 2048 -as 0 -lr 8 -ps 1 -ss 16" ;;
  esac
  if [ ! -s "$OUT/converged_$case.hdr" ]; then
    # shellcheck disable=SC2086
    read -r cw cu < <(t "$OUT/converged_$case.hdr" "$R/rpict" $V $SZ $C "$OUT/room.oct")
    echo "(converged $case by 6.0a: ${cw}s wall)" >&2
  fi
  # shellcheck disable=SC2086
  read -r rw ru < <(t "$OUT/ref_$case.hdr" "$R/rpict" $V $SZ $A "$OUT/room.oct")
  # shellcheck disable=SC2086
  read -r ow ou < <(t "$OUT/ours_$case.hdr" "$O/rpict" $V $SZ $A "$OUT/room.oct")
  read -r re rb < <(err "$OUT/ref_$case.hdr" "$OUT/converged_$case.hdr")
  read -r oe ob < <(err "$OUT/ours_$case.hdr" "$OUT/converged_$case.hdr")
  echo "| $case | $rw | $ru | $ow | $ou | $(echo "$ru / $ou" | bc -l | cut -c1-5) | $re | $oe | $rb | $ob |"
  for p in ref ours converged; do
    "$O/falsecolor" -i "$OUT/${p}_$case.hdr" -s 2000 -l cd/m2 --png "$OUT/${p}_$case.png" > "$OUT/${p}_${case}_fc.hdr" 2>/dev/null || true
  done
done
echo "pictures and PNGs in $OUT"
