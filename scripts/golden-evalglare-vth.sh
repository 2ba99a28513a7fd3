#!/usr/bin/env bash
# Goldens of evalglare 3.06 on hemispherical (-vth) pictures (fixtures/golden/evalglare-vth/):
#  * caches/: 3.06's per-pixel caches (solid angle and direction of every pixel, pictool's
#    pinfo array, read from the running binary with gdb at the return of
#    pict_update_evalglare_caches) for -vth views of several sizes, offsets and
#    resolutions, and for -vts, -vta, -vtv, -vtc views; NAME.view holds the resolution and
#    the VIEW= line, NAME.fnv one 64-bit FNV-1a hash per picture column of the 32 bytes
#    (omega, dir x, y, z as little-endian doubles) of each pixel, bottom row first. The
#    pictures are blank (reference pcomb, VIEW= added by reference getinfo -a): the caches
#    depend on the view and the resolution only.
#  * NAME.cmd / NAME.txt / NAME.err: 3.06's stdout and stderr on -vth renders, compared byte
#    for byte by crates/evalglare-rs/tests/vth_golden.rs.
# Needs gdb (for the caches) besides the reference Radiance.
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=".:$RADIANCE_REF_LIB"
R=$RADIANCE_REF_BIN
G=fixtures/glare
O=fixtures/golden/evalglare-vth
mkdir -p "$O/caches"
rm -f "$O"/*.cmd "$O"/*.txt "$O"/*.err "$O"/caches/*

# --- caches -------------------------------------------------------------------------------
# pictool's struct pict in 3.06's binary (offsets read from pict_update_evalglare_caches):
# resolution x at 0x10dc, y at 0x10e0, the pinfo pointer at 0x10f8; pinfo records of 40
# bytes (gsn, pgs, omega, dir[3]), index y + x * ysize.
cat > "$tmp/dump.gdb" <<'GDB'
set pagination off
break pict_update_evalglare_caches
run
set $p = $rdi
finish
set $n = *(int*)($p + 0x10dc) * *(int*)($p + 0x10e0)
eval "dump binary memory %s %lu %lu", $dumpfile, *(long*)($p + 0x10f8), *(long*)($p + 0x10f8) + $n * 40
kill
quit
GDB
caches() {
  local name=$1 nx=$2 ny=$3; shift 3
  local view="VIEW= $*"
  $R/pcomb -x "$nx" -y "$ny" -e 'ro=1;go=1;bo=1' | $R/getinfo -a "$view" > "$tmp/$name.hdr"
  gdb -q -batch -ex "set \$dumpfile = \"$tmp/$name.bin\"" -x "$tmp/dump.gdb" \
    --args "$R/evalglare" "$tmp/$name.hdr" > /dev/null 2>&1 || true
  printf '%s %s\n%s\n' "$nx" "$ny" "$view" > "$O/caches/$name.view"
  python3 - "$tmp/$name.bin" "$nx" "$ny" > "$O/caches/$name.fnv" <<'PY'
import struct, sys
data = open(sys.argv[1], 'rb').read()
nx, ny = int(sys.argv[2]), int(sys.argv[3])
assert len(data) == nx * ny * 40, (len(data), nx, ny)
for x in range(nx):
    h = 0xcbf29ce484222325
    for y in range(ny):
        rec = data[(x * ny + y) * 40 + 8:(x * ny + y) * 40 + 40]
        for b in rec:
            h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
    print(f"{h:016x}")
PY
}
caches vth-full 120 120 -vth -vp 0 0 0 -vd 0.3 1 0.6 -vu 0 0 1 -vh 180 -vv 180
caches vth-room 200 200 -vth -vp 3 1 1.2 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180
caches vth-150x120 150 120 -vth -vp 1 2 3 -vd 1 0 0 -vu 0 0 1 -vh 150 -vv 120
caches vth-offset 100 100 -vth -vp 0 0 0 -vd 0 -1 0.2 -vu 0 0 1 -vh 180 -vv 180 -vs 0.1 -vl -0.05
caches vth-wide 140 90 -vth -vp 0 0 0 -vd -0.5 0.7 0.1 -vu 0 0 1 -vh 100 -vv 170
caches vth-narrow 64 64 -vth -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 30 -vv 30
caches vts-full 120 120 -vts -vp 0 0 0 -vd 0 1 0.2 -vu 0 0 1 -vh 180 -vv 180
caches vts-200x150 120 100 -vts -vp 0 0 0 -vd 1 1 0 -vu 0 0 1 -vh 200 -vv 150
caches vta-full 120 120 -vta -vp 0 0 0 -vd 0.3 1 0.6 -vu 0 0 1 -vh 180 -vv 180
caches vtv-60x45 100 80 -vtv -vp 0 0 0 -vd 0 1 0.1 -vu 0 0 1 -vh 60 -vv 45
caches vtc-180x60 120 60 -vtc -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 60
caches vtv-shift 90 70 -vtv -vp 0 0 0 -vd 0.2 1 -0.1 -vu 0 0 1 -vh 70 -vv 50 -vs 0.2 -vl 0.1
caches vta-shift 100 100 -vta -vp 0 0 0 -vd 0 1 0.3 -vu 0 0 1 -vh 180 -vv 180 -vs -0.07 -vl 0.03
caches vtc-shift 100 60 -vtc -vp 0 0 0 -vd 1 0.3 0 -vu 0 0 1 -vh 240 -vv 70 -vs 0.1 -vl -0.2

# --- evalglare runs on -vth renders ---------------------------------------------------------
$R/oconv $G/sky.rad $G/room.rad $G/luminaires.rad > "$tmp/lum.oct"
RP="-ab 0 -av 0.3 0.3 0.3 -ps 1 -dj 0 -ds 0 -dp 0"
$R/rpict $RP -vth -vp 2 2 1.2 -vd 0.5 1 0.4 -vu 0 0 1 -vh 160 -vv 130 -vs 0.05 -vl -0.1 -x 150 -y 120 "$tmp/lum.oct" > $G/lum-vth-part.hdr
gold() {
  local name=$1 pic=$2; shift 2
  echo "evalglare $* $pic" > "$O/$name.cmd"
  $R/evalglare "$@" "$pic" > "$O/$name.txt" 2> "$O/$name.err" || true
}
gold lum-vth $G/lum-vth.hdr -d
gold lum-vth-400 $G/lum-vth.hdr -d -b 400
gold lum-vth-task $G/lum-vth.hdr -d -T 100 60 0.4 -b 4
gold lum-vth-smooth $G/lum-vth.hdr -d -s -b 300
gold lum-vth-zones $G/lum-vth.hdr -d -L 100 100 0.3 0.6 -b 500
gold lum-vth-peak $G/lum-vth.hdr -d -b 200 -y -Y 3000 -r 0.3
gold lum-vth-brief $G/lum-vth.hdr
gold room-vth $G/room-vth.hdr -d
gold room-vth-peak $G/room-vth.hdr -d -Y 1e6
gold room-vth-posindex1 $G/room-vth.hdr -d -b 2000 -P 1
gold room-vth-D $G/room-vth.hdr -D -i 40000
gold lum-vth-part $G/lum-vth-part.hdr -d
gold lum-vth-part-500 $G/lum-vth-part.hdr -d -b 500 -x
gold lum-vth-part-band $G/lum-vth-part.hdr -d -B 0.4 -b 800
echo "evalglare -vth: $(ls "$O"/caches/*.view | wc -l) cache goldens, $(ls "$O"/*.cmd | wc -l) runs"
