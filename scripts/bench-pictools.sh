#!/usr/bin/env bash
# The picture tools against the reference Radiance 6.0a in the same run (best of 3 wall
# and of 3 CPU times, user + system from /usr/bin/time; both cores available to both):
#   pcomb:  a 4096 x 4096 picture through the seed paper's threshold
#           (pixels over 30,000 cd/m2 kept, the rest black)
#   pfilt:  -x /4 -y /4 -r .6 of the same picture
#   vwrays: vwrays -ff | rtrace -ff of 1M rays (1000 x 1000 fisheye) on a small scene
# and whether the outputs are identical (pixels compared without the header's time lines);
# then pfilt's ignored golden test (an output over 2^28 pixels, about 6 s of CPU).
set -euo pipefail
cd "$(dirname "$0")/.."
eval "$(../shared/tools/radiance-ref)"
export RAYPATH=.:$RADIANCE_REF_LIB
R=$RADIANCE_REF_BIN
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}
cargo build -q --release -p rad-pictools -p rad-picture -p rtrace-rs
O=$CARGO_TARGET_DIR/release
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
"$R/pfilt" -1 -x 4096 -y 4096 -r 1 fixtures/pictures/evalglare-fisheye-2003-11-04.hdr > "$W/big.hdr"
# best CMD...: "wall cpu", each the least of 3 runs
best() { local w=1e9 c=1e9; for _ in 1 2 3; do /usr/bin/time -f '%e %U %S' -o "$W/t" "$@";
  read -r e u s < "$W/t"; w=$(awk -v a="$e" -v b="$w" 'BEGIN{print (a<b)?a:b}');
  c=$(awk -v a="$u" -v s="$s" -v b="$c" 'BEGIN{x=a+s; print (x<b)?x:b}'); done; echo "$w $c"; }
# the pixels after the resolution line (headers differ in argv[0] and the time)
pixels() { sed '1,/^-Y /d' "$1" | md5sum | cut -c1-32; }
row() { set -- "$1" $2 $3 "$4"   # name, ref wall, ref cpu, ours wall, ours cpu, same
  printf '%-40s wall ref %6.2f ours %6.2f (%4.2fx)  cpu ref %6.2f ours %6.2f (%4.2fx)  %s\n' "$1" "$2" "$4" \
    "$(echo "$2 / $4" | bc -l)" "$3" "$5" "$(echo "$3 / $5" | bc -l)" "$6"; }
echo "seconds, best of 3; ratio = reference / ours (above 1: ours faster); load: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ -x "$O/pcomb" ]; then
  T='ro=if(li(1)*WE-30000,ri(1),0);go=if(li(1)*WE-30000,gi(1),0);bo=if(li(1)*WE-30000,bi(1),0)'
  r=$(best sh -c "\"$R/pcomb\" -e '$T' \"$W/big.hdr\" > \"$W/ref.hdr\"")
  o=$(best sh -c "\"$O/pcomb\" -e '$T' \"$W/big.hdr\" > \"$W/our.hdr\"")
  same=$([ "$(pixels "$W/ref.hdr")" = "$(pixels "$W/our.hdr")" ] && echo identical || echo DIFFERENT)
  row "pcomb 4096x4096 threshold 30,000 cd/m2" "$r" "$o" "$same"
fi
if [ -x "$O/pfilt" ]; then
  r=$(best sh -c "\"$R/pfilt\" -x /4 -y /4 -r .6 \"$W/big.hdr\" > \"$W/ref.hdr\"")
  o=$(best sh -c "\"$O/pfilt\" -x /4 -y /4 -r .6 \"$W/big.hdr\" > \"$W/our.hdr\"")
  same=$([ "$(pixels "$W/ref.hdr")" = "$(pixels "$W/our.hdr")" ] && echo identical || echo DIFFERENT)
  row "pfilt -x /4 -y /4 -r .6 of 4096x4096" "$r" "$o" "$same"
fi
if [ -x "$O/pfilt" ]; then
  # a hyperspectral picture (16 samples, 1024 x 1024: scripts/spectral-pictures.py's kind)
  python3 - "$W/spec.hdr" <<'PY'
import sys, math
w = h = 1024; nc = 16
out = bytearray(b"#?RADIANCE\nNCOMP=16\nWAVELENGTH_SPLITS= 780 588 480 380\nFORMAT=Radiance_spectra\n\n-Y 1024 +X 1024\n")
row = bytearray()
for y in range(h):
    e = 126 + (y % 3)
    line = bytes(((x * 3 + y + i * 17) % 128 + 128 * (i == (x % nc))) for x in range(w) for i in range(nc + 1))
    b = bytearray(line)
    for x in range(w):
        b[x * (nc + 1) + nc] = e
    out += b
open(sys.argv[1], "wb").write(out)
PY
  r=$(best sh -c "\"$R/pfilt\" -x /4 -y /4 -r .6 \"$W/spec.hdr\" > \"$W/ref.hdr\"")
  o=$(best sh -c "\"$O/pfilt\" -x /4 -y /4 -r .6 \"$W/spec.hdr\" > \"$W/our.hdr\"")
  same=$(cmp -s "$W/ref.hdr" "$W/our.hdr" && echo identical || echo DIFFERENT)
  row "pfilt -x /4 -y /4 -r .6, 1024^2 x 16 samples" "$r" "$o" "$same"
fi
if [ -x "$O/vwrays" ]; then
  "$R/oconv" fixtures/glare/room.rad fixtures/glare/sun-interior.rad > "$W/room.oct" 2>/dev/null || "$R/oconv" fixtures/glare/room.rad > "$W/room.oct"
  V="-vta -vp 2 2 1.2 -vd 1 0 0 -vu 0 0 1 -vh 180 -vv 180"
  P="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0"
  r=$(best sh -c "\"$R/vwrays\" -ff $V -x 1000 -y 1000 | \"$R/rtrace\" -h -ff -ov $P \"$W/room.oct\" > \"$W/ref.f\"")
  o=$(best sh -c "\"$O/vwrays\" -ff $V -x 1000 -y 1000 | \"$O/rtrace\" -h -ff -ov $P \"$W/room.oct\" > \"$W/our.f\"")
  rays=$("$O/vwrays" -ff $V -x 1000 -y 1000 | wc -c)
  same=$(cmp -s <("$R/vwrays" -ff $V -x 1000 -y 1000) <("$O/vwrays" -ff $V -x 1000 -y 1000) && echo "rays identical" || echo "rays DIFFERENT")
  row "vwrays -ff | rtrace -ff, $((rays / 24)) rays" "$r" "$o" "$same"
fi
# pfilt's golden over 2^28 output pixels (ignored in the normal test run: about 6 s of CPU)
cargo test -q --release -p rad-pictools --test golden -- --ignored 2>&1 | grep -E 'test result|FAILED|panicked' || true
