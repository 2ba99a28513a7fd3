#!/usr/bin/env bash
# Golden files for crates/rad-parse (getbbox, xform) from the reference Radiance 6.0a
# (../shared/tools/radiance-ref), written to fixtures/golden/rad-parse/:
#   inputs/random_NN.rad  random scenes of every surface type and the materials xform
#                         rewrites (seed 20261214 + NN), magnitudes 1e-7 .. 1e7
#   inputs/xform_args*.txt argument files for `xform -f`
#   inputs/edge.rad, overflow.rad  hand-made edge cases (written by hand, not by this script)
#   cases.jsonl           one JSON record per reference run:
#                         {"tool": "getbbox"|"xform", "args": [...], "stdin": path or null,
#                          "status": exit status, "stdout": ..., "stderr": ...}
#                         run in fixtures/radiance-test with argv[0] = the tool's bare name
#                         (the reference is reached through a temporary PATH directory of
#                         symlinks, so headers and warnings name "xform"/"getbbox" as ours do),
#                         RAYPATH=. and the reference bin directory last on PATH for the
#                         generators some scenes call.
# Needs python3 (only to drive the runs and write JSON).
source "$(dirname "$0")/lib/golden-env.sh"
out=fixtures/golden/rad-parse
mkdir -p "$out/inputs"
ln -s "$RADIANCE_REF_BIN/xform" "$tmp/xform"
ln -s "$RADIANCE_REF_BIN/getbbox" "$tmp/getbbox"
REFPATH="$tmp:$PATH:$RADIANCE_REF_BIN" OUT="$out" python3 - <<'PY'
import json, os, random, subprocess

out = os.path.abspath(os.environ["OUT"])
inputs = os.path.join(out, "inputs")
cwd = os.path.abspath("fixtures/radiance-test")
env = dict(os.environ, PATH=os.environ["REFPATH"], RAYPATH=".")

def num(rng):
    mag = rng.choice([1e-7, 1e-3, 0.1, 1, 1, 1, 10, 1000, 1e7])
    v = rng.uniform(-1, 1) * mag
    return rng.choice([f"{v:.6g}", f"{v:.12g}", f"{v:g}", f"{v:.3e}", f"{v:.2f}"])

def pos(rng):
    return f"{abs(float(num(rng))) + 1e-3:.6g}"

def scene(seed):
    rng = random.Random(seed)
    lines = [f"# random scene, seed {seed}", "void plastic m 0 0 5 .5 .5 .5 0 0"]
    for i in range(30):
        t = rng.choice(["polygon", "polygon", "sphere", "bubble", "cone", "cup", "cylinder",
                        "tube", "ring", "source", "glow", "spotlight", "dielectric",
                        "interface", "mist", "brightfunc", "colortext", "plastic", "alias"])
        n = f"o{i}"
        if t == "polygon":
            nv = rng.randint(3, 6)
            a = " ".join(num(rng) for _ in range(3 * nv))
            lines.append(f"m polygon {n} 0 0 {3*nv} {a}")
        elif t in ("sphere", "bubble"):
            lines.append(f"m {t} {n} 0 0 4 {num(rng)} {num(rng)} {num(rng)} {pos(rng)}")
        elif t in ("cone", "cup"):
            a = " ".join(num(rng) for _ in range(6))
            lines.append(f"m {t} {n} 0 0 8 {a} {num(rng)} {num(rng)}")
        elif t in ("cylinder", "tube"):
            a = " ".join(num(rng) for _ in range(6))
            lines.append(f"m {t} {n} 0 0 7 {a} {num(rng)}")
        elif t == "ring":
            a = " ".join(num(rng) for _ in range(6))
            r0, r1 = sorted([abs(float(num(rng))), abs(float(num(rng)))])
            lines.append(f"m ring {n} 0 0 8 {a} {r0:.6g} {r1 + 1e-3:.6g}")
        elif t == "source":
            lines.append(f"m source {n} 0 0 4 {num(rng)} {num(rng)} {num(rng)} {pos(rng)}")
        elif t == "glow":
            lines.append(f"void glow {n} 0 0 4 1 2 3 {num(rng)}")
        elif t == "spotlight":
            lines.append(f"void spotlight {n} 0 0 7 10 10 10 {pos(rng)} {num(rng)} {num(rng)} {num(rng)}")
        elif t == "dielectric":
            lines.append(f"void dielectric {n} 0 0 5 .{rng.randint(1,9)} .9 .8 1.5 0")
        elif t == "interface":
            lines.append(f"void interface {n} 0 0 8 .9 .8 .7 1.33 .6 .5 .4 1.5")
        elif t == "mist":
            k = rng.choice([0, 3, 6, 7])
            a = " ".join(f"{rng.uniform(0, 1):.4g}" for _ in range(k))
            lines.append(f"void mist {n} 1 o{max(i-1,0)} 0 {k} {a}")
        elif t == "brightfunc":
            lines.append(f"void brightfunc {n} 4 v f.cal -rz {num(rng)} 0 1 {num(rng)}")
        elif t == "colortext":
            a = " ".join(num(rng) for _ in range(9))
            lines.append(f"void colortext {n} 2 helvet.fnt 'some text' 0 16 {a} 1 1 1 0 0 0 .2")
        elif t == "plastic":
            lines.append(f"void plastic {n} 0 0 5 {rng.random():.3f} .5 .5 0 0")
        else:
            lines.append(f"void alias {n} m")
    return "\n".join(lines) + "\n"

for k in range(12):
    with open(os.path.join(inputs, f"random_{k:02d}.rad"), "w") as f:
        f.write(scene(20261214 + k))
with open(os.path.join(inputs, "xform_args.txt"), "w") as f:
    f.write("# one transform per line\n-t 1 0 0\n!xform -n rot -rz 90\n\nxform -s 2 -mx\n")
with open(os.path.join(inputs, "xform_args_bad.txt"), "w") as f:
    f.write("-rz 90 -n late\n")

rel = lambda p: os.path.relpath(p, cwd)
plain = []   # suite files without !commands (run anywhere)
withcmd = []
for d in ["gen-ref", "gen", "renders", "test-data", "test-data/corner"]:
    for name in sorted(os.listdir(os.path.join(cwd, d))):
        if name.endswith((".rad", ".mat", ".sky")):
            p = os.path.join(d, name)
            text = open(os.path.join(cwd, p)).read()
            (withcmd if "\n!" in "\n" + text else plain).append(p)
# Files that need missing binaries (porsche.octf, *.rtm) fail in the reference too.
missing = {"renders/porsches.rad", "renders/vase.rad", "renders/woman.rad"}
randoms = [rel(os.path.join(inputs, f"random_{k:02d}.rad")) for k in range(12)]
edge = rel(os.path.join(inputs, "edge.rad"))

cases = []
def add(tool, args, stdin=None):
    cases.append((tool, args, stdin))

for i, p in enumerate(plain):
    add("getbbox", (["-h"] if i % 3 == 0 else []) + [p])
for p in randoms:
    add("getbbox", [p])
add("getbbox", [edge])
add("getbbox", ["-w", edge])
add("getbbox", ["-w", rel(os.path.join(inputs, "overflow.rad"))])
add("getbbox", ["-h", "-w", edge, "renders/diorama_walls.rad"])
add("getbbox", ["!xform renders/disks.rad"])          # nested !xform (ours in tests)
add("getbbox", ["-"], "renders/glass_pane.rad")
add("getbbox", ["renders/mirror.rad", "-", "gen-ref/genbox.rad"], "renders/glowbulb.rad")
add("getbbox", ["!xform -s 3 renders/gymbal.rad"])
add("getbbox", [])                                    # empty scene: the FHUGE box
add("getbbox", ["no_such_file.rad"])
add("getbbox", ["renders/porsches.rad"])              # missing octree

rng = random.Random(20261214)
def rand_xf():
    a = []
    for _ in range(rng.randint(1, 4)):
        op = rng.choice(["-t", "-rx", "-ry", "-rz", "-s", "-mx", "-my", "-mz"])
        if op == "-t":
            a += [op, num(rng), num(rng), num(rng)]
        elif op == "-s":
            a += [op, rng.choice(["2", "0.5", "3.7", "1e-3", "1000"])]
        elif op.startswith("-r"):
            a += [op, f"{rng.uniform(-360, 360):.4g}"]
        else:
            a += [op]
    return a

files = [p for p in plain if p not in missing] + randoms + [edge]
for p in files:
    add("xform", rand_xf() + [p])
for p in randoms[:4] + [edge, "renders/spotlights.rad", "renders/patterns.mat"]:
    add("xform", ["-n", "pre", "-m", "newmat", "-I"] + rand_xf() + [p])
    add("xform", ["-n", "a", "-n", "b", "-a", "3"] + rand_xf() + ["-i", "2", "-rz", "15", p])
add("xform", ["-a", "2", "-t", "1", "0", "0", "-a", "3", "-rz", "30", edge])
add("xform", ["-s", "2", "-rx", "45", rel(os.path.join(inputs, "overflow.rad"))])
add("xform", ["-rx", "90", "renders/disks.rad"])
add("xform", ["-e", "-t", "0", "0", "1", "renders/disks.rad"])
for p in withcmd:
    add("xform", ["-c"] + rand_xf() + [p])
add("xform", ["-c", "-n", "x", "renders/combined_scene.rad"])
add("xform", ["-f", rel(os.path.join(inputs, "xform_args.txt")), "renders/glass_pane.rad"])
add("xform", ["-n", "k", "-f", rel(os.path.join(inputs, "xform_args.txt")), "-s", "2", edge])
add("xform", ["-rz", "45"], "renders/gymbal.rad")
add("xform", ["renders/basic.mat", "renders/gold.mat", "renders/basic.mat"])
add("xform", ["-t", "1", "2", "3", "-n"])           # command line error
add("xform", ["-f", rel(os.path.join(inputs, "xform_args_bad.txt")), edge])
add("xform", ["-t", "1", "2", "no_such_file.rad"])
add("xform", ["no_such_file.rad"])

with open(os.path.join(out, "cases.jsonl"), "w") as f:
    for tool, args, stdin in cases:
        fin = open(os.path.join(cwd, stdin), "rb") if stdin else subprocess.DEVNULL
        r = subprocess.run([tool] + args, cwd=cwd, env=env, stdin=fin, capture_output=True)
        rec = {"tool": tool, "args": args, "stdin": stdin, "status": r.returncode,
               "stdout": r.stdout.decode("utf-8", "replace"),
               "stderr": r.stderr.decode("utf-8", "replace")}
        f.write(json.dumps(rec) + "\n")
print(len(cases), "cases")
PY
du -sh "$out"
