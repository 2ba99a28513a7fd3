#!/usr/bin/env bash
# Golden files for crates/gensky-rs from the reference gensky and rcalc (Radiance 6.0a via
# ../shared/tools/radiance-ref), written to fixtures/golden/gensky-rs/:
#   cases.jsonl      one JSON record per gensky run: {"args": [...], "status": exit status
#                    (negative = killed by that signal), "stdout": ..., "stderr": ...};
#                    the command was `gensky ARGS` with argv[0] = "gensky".
#                    2,400 random argument sets (seed 20260214) + hand-picked edge cases
#                    + 50 order-sensitive cases + bad input.
#   skybright.txt    reference skybright.cal values: per line A1..A7 Dx Dy Dz skybr, from
#                    `rcalc -f rayinit.cal -f skybright.cal -od` on the skyfunc arguments
#                    of the first 300 lit clear/intermediate (zenith > 0) and 100 overcast/uniform cases
#                    above, 6 random directions each (seed 20260215).
# Needs python3 (only to drive the runs and write JSON).
# A wider, uncommitted check: GENSKY_GOLDEN_N=20000 GENSKY_GOLDEN_SEED=7 \
#   GENSKY_GOLDEN_OUT=/tmp/gensky-wide bash scripts/golden-gensky-rs.sh
#   GENSKY_GOLDEN_DIR=/tmp/gensky-wide cargo test -p gensky-rs --release --test golden
source "$(dirname "$0")/lib/golden-env.sh"
export RAYPATH=".:$RADIANCE_REF_LIB"
out=${GENSKY_GOLDEN_OUT:-fixtures/golden/gensky-rs}
mkdir -p "$out"
GENSKY="$RADIANCE_REF_BIN/gensky" RCALC="$RADIANCE_REF_BIN/rcalc" OUT="$out" \
  N="${GENSKY_GOLDEN_N:-2400}" SEED="${GENSKY_GOLDEN_SEED:-20260214}" python3 - <<'PY'
import json, math, os, random, struct, subprocess

gensky, rcalc, out = os.environ["GENSKY"], os.environ["RCALC"], os.environ["OUT"]
rng = random.Random(int(os.environ["SEED"]))
ZONES = ["YST", "YDT", "PST", "PDT", "MST", "MDT", "CST", "CDT", "EST", "EDT", "AST",
         "ADT", "NST", "NDT", "GMT", "BST", "CET", "CEST", "EET", "EEST", "GST", "GDT",
         "IST", "IDT", "JST", "NZST", "NZDT"]
DAYS = [31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31]

def num(lo, hi, digits=None):
    d = rng.choice([0, 1, 2, 3, 4]) if digits is None else digits
    return f"{rng.uniform(lo, hi):.{d}f}"

def hour_word():
    h = rng.uniform(0, 24)
    form = rng.random()
    if form < 0.45:
        w = num(0, 24)
    elif form < 0.75:
        w = f"{int(h)}:{rng.randrange(60):02d}"
    else:
        w = str(rng.randrange(25))
    if rng.random() < 0.3:
        return "+" + w, True
    if rng.random() < 0.3:
        z = rng.choice(ZONES)
        return w + (z.lower() if rng.random() < 0.15 else z), False
    return w, False

def random_case():
    args = []
    if rng.random() < 0.12:
        args += ["-ang", num(-20, 95), num(-180, 180)]
    else:
        m = rng.randrange(1, 13)
        d = rng.randrange(1, DAYS[m - 1] + 1)
        h, _ = hour_word()
        args += [str(m), str(d), h]
    opts = []
    opts.append([rng.choice(["+s", "-s", "+i", "-i", "-c", "-u"])])
    lat = num(-66, 66)
    opts.append(["-a", lat])
    lon = rng.uniform(-180, 180)
    opts.append(["-o", f"{lon:.{rng.choice([0, 1, 2, 3])}f}"])
    if rng.random() < 0.8:
        mer = 15 * round(lon / 15) if rng.random() < 0.8 else rng.uniform(-180, 180)
        opts.append(["-m", f"{mer:.{rng.choice([0, 1])}f}"])
    if rng.random() < 0.35:
        opts.append(["-y", str(rng.randrange(1950, 2051))])
    for opt, lo, hi, p in [("-t", 1.0, 8.0, 0.25), ("-g", 0.0, 1.0, 0.25),
                           ("-b", 0.0, 40.0, 0.1), ("-B", 0.0, 400.0, 0.1),
                           ("-r", 0.0, 1e7, 0.1), ("-R", 0.0, 1000.0, 0.1)]:
        if rng.random() < p:
            opts.append([opt, num(lo, hi)])
    rng.shuffle(opts)
    for o in opts:
        args += o
    return args

cases = [random_case() for _ in range(int(os.environ["N"]))]

edge = """3 21 12
3 21 0
3 21 24
3 21 0:00
12 21 0 -a 66 -o 0 -m 0
6 21 12 -a 23.44 -o 0 -m 0
6 21 12 -a 90
6 21 12 -a -90 -o 0 -m 0
12 21 12 -a -89.5
6 21 +12 -a 80
6 21 +0 -a 80
12 21 +12 -a 80
2 29 12 -y 2024
2 29 12 -y 2023
3 1 12 -y 2024
3 1 12 -y 2023
2 29 +12 -y 2000
12 31 23:59 -y 2050
1 1 0:00 -y 1950
7 4 12 -y 1949
7 4 12 -y 2051
7 4 12 -y 3000
7 4 12 -y 0
7 4 12 -y -5
7 4 14:30EDT +s -a 42 -o 89
7 4 14:30edt +s -a 42 -o 89
7 4 14:30EdT
8 30 +7.4 -a 42.9 -o 71.4 -m 75
3 1 12EST -m
3 1 12EST -m 0 -c
3 1 12EST -m -c +i
3 1 12 -m 0 -o 180
3 1 12 -m -90 -o 90
3 1 12AST
3 1 12ADT
3 1 12NDT
3 1 12NZDT
3 1 12GMT
3 1 12IST -a 28.6 -o -77.2
3 1 12JST -a 35.7 -o -139.7
-ang 90 0
-ang 87 0
-ang 88 0 -c
-ang 88 0 -u
-ang 89.9 45 +i
-ang 0 0
-ang -5 0
-ang -5 0 -c
-ang 45 180 -i
-ang 30 0 -R 100
-ang 30 0 -R 0
-ang 30 0 -r 0
-ang 30 0 -r -5
-ang 30 0 -b 0
-ang 30 0 -B 0
-ang 30 0 -B 120 -c
-ang 30 0 -B 120 -u
-ang 30 0 -B 120 +i
-ang 30 0 -t 1
-ang 30 0 -t 0
-ang 30 0 -t -2
-ang 30 0 -g 0
-ang 30 0 -g 1
-ang 10 0 -t 20
-ang 0.5 0 +s
-ang 60 -400
-ang 30 0 +s -s
-ang 30 0 -sxyz
-ang 30 0 +c
-ang 30 0 +u
-ang 30 0 +iq
-ang 30 0 -cloudy
-ang 30 0 +y 2000
-ang 30 0 -abc 10
-ang 30 0 -a 10 -o 20 -m 30
-ang 1e1 0x10
-ang 30 nan
-defaults
3 21 12:30
3 21 12:5
3 21 12.
3 21 .5
3 21 +.5
3 21 +
3 21 12.25PST
3 31 12
2 31 12
4 31 12 -a 40
3.9 21 12
3 21.7 12
+3 +21 12
3 21 12 -a 95
3 21 12 -a -95
3 21 25
3 21 48
3 21 -0
3 21 100 -y 2020
1 1 0 -a 0 -o 0 -m 0
6 21 0 -a 66 -o 0 -m 0 -y 2021
12 21 0 -a -66 -o 0 -m 0 -y 2021
12 21 12 -a -66 -o 0 -m 0
9 23 18 -a 0 -o 0 -m 0
9 23 6 -a 0 -o 0 -m 0 +i""".split("\n")
cases += [e.split(" ") for e in edge]
cases += [["-ang", "30", "0", "-g", "0.2", "-t", "2 ", "-a", "x'y", "-o", 'a"b"', "-m", '"'],
          ["3", "21", "12", "-t", "3.5 "]]

# Argument sets where the C source's order of operations and the reference binary's
# (-ffast-math: reciprocals, regrouped sums) print different digits, found by comparing
# both orders over 2 million random command lines; the reference agrees with its binary.
order_sensitive = """5 25 17:58 +s -a 8.177 -o -126.850 -m -66.1 -g 0.2540
8 25 5:40 -c -a -27.998 -o -88.050 -m 38.7 -y 1975 -g 0.2044 -R 394.3627
6 14 8:12 -c -a -15.226 -o -49.650 -m 107.1 -g 0.3347 -R 780.9669 -r 8247225.2539
1 24 7.028 -u -a 65.779 -o -176.850 -m 47.4 -b 18.0713
7 9 16:45 -s -a -45.654 -o -87.350 -m -157.1
5 28 8:38 +i -a -51.427 -o 114.550 -m -79.7 -y 2014 -t 4.3430
8 23 6.495 +s -a 46.993 -o -127.867 -m -135 -y 1990 -r 1983318.1556
4 19 2.269 -c -a 30.675 -o -155.450 -m -15.2 -t 2.3255 -B 19.4802 -R 365.8245
5 27 21:45 -s -a 47.701 -o 86.950 -m 9.7
12 21 6:58 -u -a 60.360 -o -25.250 -m -102.5 -y 2028 -R 873.2465 -b 18.9210
6 22 7.716 +s -a 11.166 -o 76.150 -m -148.1 -t 5.2085 -g 0.5693 -R 783.9084
1 13 23.168 -i -a 38.928 -o 138.650 -m -139.6 -B 5.7529
1 26 4:53 -c -a -52.601 -o 27.050 -m -29.2 -t 5.5642 -r 7238686.9203
12 15 15.088 +i -a -60.618 -o -168.450 -m 160.8 -B 151.4964 -R 663.8580
7 11 3:39 +i -a -42.023 -o 124.650 -m 45.9
11 17 0:04 +i -a 35.861 -o 6.550 -m 67.3 -y 1974 -t 5.4343 -b 3.8087
1 18 7:09 +i -a 5.359 -o -15.650 -m 75.1 -y 1969 -b 16.7684
6 12 1:51 +i -a -11.846 -o -117.550 -m 175.7 -g 0.2573
1 25 7:54 -u -a 39.225 -o -122.950 -m 86.3 -t 2.9293 -B 50.1736
5 3 10.399 -i -a 6.652 -o 139.450 -m -33.8
3 1 22.521 +i -a -62.978 -o 77.950 -m -78.8 -y 1994 -R 874.0222
7 7 18.718 -s -a -13.822 -o -56.650 -m -3.4 -b 27.5287
3 23 2:57 -i -a -41.675 -o 150.850 -m -173.9 -t 4.9563 -b 1.5137
10 28 14.714 +s -a -6.945 -o -65.750 -m 50.5 -t 7.1806
12 22 7:44 +s -a 51.868 -o -59.150 -m 150.1 -y 2033 -g 0.6557
10 28 3:04 -s -a 17.948 -o 134.550 -m -5.7 -y 1955 -t 5.3092 -R 775.9479 -b 11.8683
1 10 5:06 +i -a 37.242 -o -120.750 -m 31.5 -y 2030 -g 0.6860
3 5 5.891 -s -a -47.580 -o -9.050 -m -77.3 -y 1996
4 10 23:25 -u -a 18.590 -o -62.550 -m -10.8 -b 12.3955
6 27 7.169 +i -a 1.704 -o -53.350 -m 133.4 -b 9.1394
2 21 23.137 -i -a -5.137 -o 138.350 -m -139.9 -g 0.7725
5 26 13:47 +s -a 53.753 -o -160.450 -m 176.3 -t 7.1730 -R 361.9075
12 14 18.345 -c -a 59.724 -o -102.150 -m 114.6 -t 1.4511 -B 17.3255
3 11 13:38 +i -a -5.984 -o -162.850 -m -46.6 -y 2013
3 6 1.752 -u -a -29.983 -o 35.950 -m -81.8
10 13 9.008 -i -a -58.632 -o -115.750 -m -31
4 1 14.773 +s -a -11.697 -o -126.250 -m 102.5 -y 2028
12 3 2:53 +s -a -14.668 -o -144.250 -m 53 -R 362.7915
5 26 20.843 -i -a 46.065 -o 176.150 -m -123.1 -y 1975 -r 6111912.3061
10 2 3:41 -u -a -12.497 -o -136.050 -m 130.2 -y 2039
2 14 14:09 +i -a 2.838 -o 159.750 -m 42 -y 2049
8 13 4.256 -c -a 37.309 -o -101.350 -m 160.4 -t 0.0041
12 26 4:44 -s -a -55.406 -o -108.250 -m -40 -R 661.3990
10 1 2:15 -s -a 46.464 -o -143.850 -m 65.4 -y 2030 -b 0.7005
2 19 10:26 -u -a 35.643 -o 150.750 -m -27 -R 841.2464
9 27 0.694 +i -a 0.513 -o 147.250 -m -6.5 -y 2008 -g 0.7215 -b 10.6375
2 18 10:47 +s -a -16.807 -o -7.450 -m 63.8 -g 0.7850 -B 256.6158
12 28 1:24 -i -a -36.933 -o 105.750 -m -21 -B 268.9031 -r 4865729.5560
9 4 20:02 -s -a 44.356 -o 100.250 -m -94 -g 0.1502 -B 8.2990
1 17 22.101 +i -a -51.512 -o 31.750 -m 80.5 -t 3.7918 -R 364.4432 -r 3450987.6245""".split("\n")
cases += [o.split(" ") for o in order_sensitive]

bad = """13 1 12
0 1 12
-1 1 12
x 1 12
3 0 12
3 32 12
3 -1 12
3 x 12

3
3 21
-ang 30
-defaults x
-defaults
3 21 12XYZ
3 21 12 EST
3 21 +12EST
3 21 12:30:00
3 21 12e3
3 21 abc
3 21 -5
3 21 12.5.3
3 21 12-
3 21 12 -q
3 21 12 -
3 21 12 +
3 21 12 x
3 21 12 5
3 21 12 -5
13 1 12 -q
3 21 12XYZ -q
3 21 12 -q -a
3 21 12 -a
3 21 12 -o
3 21 12 -m
3 21 12 -y
3 21 12 -t
3 21 12 -g
3 21 12 -b
3 21 12 -B
3 21 12 -r
3 21 12 -R
-ang 30 0 -a
-ang 30 0 -m""".split("\n")
cases += [b.split(" ") if b else [] for b in bad]
cases += [["3", "21", "12", ""], ["3", "21", "12", "-a", "40", "", "+s"],
          ["3", "21", "12EST", "-m"]]

def run(args):
    p = subprocess.run(["gensky"] + args, executable=gensky, capture_output=True)
    return {"args": args, "status": p.returncode,
            "stdout": p.stdout.decode(), "stderr": p.stderr.decode()}

records = [run(a) for a in cases]
with open(os.path.join(out, "cases.jsonl"), "w") as f:
    for r in records:
        f.write(json.dumps(r, ensure_ascii=False) + "\n")

# skybright.cal through the reference rcalc, on the printed skyfunc arguments.
rng = random.Random(20260215)
skies = []
sunny = cloudy = 0
for r in records:
    lines = r["stdout"].split("\n")
    for i, l in enumerate(lines):
        if l == "2 skybr skybright.cal" and i + 2 < len(lines):
            a = lines[i + 2].split()[1:]
            if len(a) == 7:
                if sunny >= 300 or float(a[1]) <= 0:
                    continue
                sunny += 1
            else:
                if cloudy >= 100:
                    continue
                cloudy += 1
                a = a + ["0", "0", "0", "1"]
            skies.append(a)
rows = []
for a in skies:
    for k in range(6):
        if k == 0:
            z = rng.uniform(-0.02, 0.03)          # near the horizon, where the blend acts
        elif k == 1:
            z = rng.uniform(-1, 0)                # the ground
        else:
            z = rng.uniform(0, 1)
        phi = rng.uniform(0, 2 * math.pi)
        s = math.sqrt(max(0.0, 1 - z * z))
        rows.append(a + [repr(s * math.cos(phi)), repr(s * math.sin(phi)), repr(z)])
text = "".join(" ".join(r) + "\n" for r in rows)
p = subprocess.run([rcalc, "-od", "-f", "rayinit.cal", "-f", "skybright.cal", "-e",
                    "A1=$1;A2=$2;A3=$3;A4=$4;A5=$5;A6=$6;A7=$7;Dx=$8;Dy=$9;Dz=$10;$1=skybr"],
                   input=text.encode(), capture_output=True, check=True)
values = struct.unpack(f"<{len(rows)}d", p.stdout)
with open(os.path.join(out, "skybright.txt"), "w") as f:
    f.write("# A1 A2 A3 A4 A5 A6 A7 Dx Dy Dz skybr  (reference: rcalc -od -f rayinit.cal "
            "-f skybright.cal -e 'A1=$1;...;A7=$7;Dx=$8;Dy=$9;Dz=$10;$1=skybr')\n")
    for r, v in zip(rows, values):
        f.write(" ".join(r) + " " + repr(v) + "\n")
print(f"{len(records)} gensky cases, {len(rows)} skybright values")
PY
