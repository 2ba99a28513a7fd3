#!/bin/bash
# Rays per second of our rtrace against the reference rtrace, both with -n 2 -ab 0, on
# (a) a 10,000-polygon scene with a light source and (b) a ~1,000,000-triangle terrain mesh
# (obj2mesh .rtm) with 1,000,000 coherent camera rays. Each renderer runs on the scene its
# own oconv compiled (the reference its octree; ours our scene file with the mesh BVH
# prebuilt), as a user runs them. Also times a bare obvhs CWBVH traversal of the same rays
# (tests/rtrace_mesh_bench.rs), the floor for ray casting. Prints times and ratios, RUNS
# times (default 2). Usage: scripts/bench-rtrace-rs.sh [tmpdir]
set -euo pipefail
cd "$(dirname "$0")/.."
eval "$(../shared/tools/radiance-ref)"
export RAYPATH=.:$RADIANCE_REF_LIB
OURS=${CARGO_TARGET_DIR:-target}/release/rtrace
OCONV=${CARGO_TARGET_DIR:-target}/release/oconv
[ -x "$OURS" ] && [ -x "$OCONV" ] || cargo build --release -p rtrace-rs --bin rtrace --bin oconv
RUNS=${RUNS:-2}
T=${1:-$(mktemp -d)}
mkdir -p "$T"
# The machine is shared: report wall-clock seconds and CPU seconds (user+sys); the
# ratios of CPU time are the stable measure when other jobs load the cores.
timeit() { /usr/bin/time -f "%e %U %S" -o "$T/time" "$@" > /dev/null; awk '{printf "%s %.2f", $1, $2+$3}' "$T/time"; }
wall() { echo "$1" | cut -d' ' -f1; }
cpu() { echo "$1" | cut -d' ' -f2; }

# (a) 10,000 random quads in a 20 m cube, lit by a sphere light
python3 - "$T/polys.rad" <<'PY'
import random, sys
random.seed(7)
with open(sys.argv[1], "w") as f:
    f.write("void plastic m 0 0 5 .5 .5 .5 0 0\nvoid light l 0 0 3 50 50 50\nl sphere lamp 0 0 4 10 10 25 1\n")
    for i in range(10000):
        x, y, z = (random.uniform(0, 20) for _ in range(3))
        s = random.uniform(0.1, 0.6)
        f.write(f"m polygon p{i} 0 0 12 {x} {y} {z} {x+s} {y} {z} {x+s} {y+s} {z+s*0.3} {x} {y+s} {z+s*0.3}\n")
PY
"$RADIANCE_REF_BIN/oconv" "$T/polys.rad" > "$T/polys.oct"
"$RADIANCE_REF_BIN/vwrays" -ff -x 316 -y 316 -vp 10 -12 10 -vd 0 1 0 -vh 60 -vv 60 > "$T/rays_a.f"
NA=$((316*316))
"$OCONV" "$T/polys.rad" > "$T/polys.ours.oct"
for run in $(seq "$RUNS"); do
ra=$(timeit "$RADIANCE_REF_BIN/rtrace" -n 2 -h- -ab 0 -ff -ov "$T/polys.oct" < "$T/rays_a.f")
oa=$(timeit "$OURS" -n 2 -h- -ab 0 -ff -ov "$T/polys.ours.oct" < "$T/rays_a.f")
echo "(a) 10,000 polygons, $NA rays: reference $(wall "$ra") s wall / $(cpu "$ra") s CPU, ours $(wall "$oa") s / $(cpu "$oa") s CPU"
echo "    speed-up wall $(echo "$(wall "$ra") / $(wall "$oa")" | bc -l | cut -c1-5), CPU $(echo "$(cpu "$ra") / $(cpu "$oa")" | bc -l | cut -c1-5)"
done

# (b) 708 x 708 terrain grid = 999,698 triangles
python3 - "$T/terrain.obj" <<'PY'
import math, sys
n = 708
with open(sys.argv[1], "w") as f:
    w = f.write
    for j in range(n):
        for i in range(n):
            x, y = i * 0.1, j * 0.1
            z = 2*math.sin(x*0.3)*math.cos(y*0.25) + 0.5*math.sin(x*1.7+y*1.3)
            w(f"v {x:.4f} {y:.4f} {z:.4f}\n")
    for j in range(n-1):
        for i in range(n-1):
            a = j*n + i + 1
            w(f"f {a} {a+1} {a+n+1}\nf {a} {a+n+1} {a+n}\n")
PY
"$RADIANCE_REF_BIN/obj2mesh" "$T/terrain.obj" "$T/terrain.rtm"
printf 'void plastic ground 0 0 5 .3 .3 .3 0 0\nground mesh terrain 1 %s 0 0\n' "$T/terrain.rtm" > "$T/terrain.rad"
"$RADIANCE_REF_BIN/oconv" "$T/terrain.rad" > "$T/terrain.oct"
"$RADIANCE_REF_BIN/vwrays" -ff -x 1000 -y 1000 -vp 35 -10 25 -vd 0 1 -0.6 -vh 50 -vv 50 > "$T/rays_b.f"
head -c 24 "$T/rays_b.f" > "$T/one.f"
oc=$(timeit "$OCONV" "$T/terrain.rad")
"$OCONV" "$T/terrain.rad" > "$T/terrain.ours.oct"
echo "(b) our oconv (reads the .rtm, builds and stores the mesh BVH): $(wall "$oc") s wall / $(cpu "$oc") s CPU"
fmt() { echo "$(wall "$1") / $(cpu "$1")"; }
bare() {
    RTRACE_BENCH_RTM="$T/terrain.rtm" RTRACE_BENCH_RAYS="$T/rays_b.f" RAYON_NUM_THREADS=2 \
        cargo test -q --release -p rtrace-rs --test rtrace_mesh_bench -- --ignored --nocapture 2>/dev/null \
        | sed -n 's/.* \([0-9.]*\) s wall.*/\1/p'
}
bare > /dev/null # build it
for run in $(seq "$RUNS"); do
rb=$(timeit "$RADIANCE_REF_BIN/rtrace" -n 2 -h- -ab 0 -ff -ov "$T/terrain.oct" < "$T/rays_b.f")
rb1=$(timeit "$RADIANCE_REF_BIN/rtrace" -n 2 -h- -ab 0 -ff -ov "$T/terrain.oct" < "$T/one.f")
ob=$(timeit "$OURS" -n 2 -h- -ab 0 -ff -ov "$T/terrain.ours.oct" < "$T/rays_b.f")
ob1=$(timeit "$OURS" -n 2 -h- -ab 0 -ff -ov "$T/terrain.ours.oct" < "$T/one.f")
obL=$(timeit "$OURS" -n 2 -h- -ab 0 -ff -oL "$T/terrain.ours.oct" < "$T/rays_b.f")
bt=$(bare)
echo "(b) 999,698-triangle mesh, 1,000,000 rays (wall s / CPU s): reference $(fmt "$rb") (setup: $(fmt "$rb1")); ours $(fmt "$ob") (setup: $(fmt "$ob1")); ours casting only -oL $(fmt "$obL"); bare obvhs traversal $bt s wall (2 threads)"
echo "    speed-up total: wall $(echo "$(wall "$rb") / $(wall "$ob")" | bc -l | cut -c1-5), CPU $(echo "$(cpu "$rb") / $(cpu "$ob")" | bc -l | cut -c1-5)"
echo "    speed-up rays only (minus setup): wall $(echo "($(wall "$rb") - $(wall "$rb1")) / ($(wall "$ob") - $(wall "$ob1"))" | bc -l | cut -c1-5), CPU $(echo "($(cpu "$rb") - $(cpu "$rb1")) / ($(cpu "$ob") - $(cpu "$ob1"))" | bc -l | cut -c1-5)"
echo "    CPU seconds per 1,000,000 rays excluding setup: ours $(echo "$(cpu "$ob") - $(cpu "$ob1")" | bc -l), reference $(echo "$(cpu "$rb") - $(cpu "$rb1")" | bc -l)"
echo "    rays per second (whole run, wall): reference $(echo "1000000 / $(wall "$rb")" | bc), ours $(echo "1000000 / $(wall "$ob")" | bc)"
echo "    ours rays only (minus setup) vs bare traversal, wall: $(echo "$(wall "$ob") - $(wall "$ob1")" | bc -l) s -ov, $(echo "$(wall "$obL") - $(wall "$ob1")" | bc -l) s -oL, bare $bt s"
done
