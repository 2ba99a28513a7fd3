#!/usr/bin/env bash
# Golden files for crates/gendaylit-rs from the reference gendaylit (Radiance 6.0a via
# ../shared/tools/radiance-ref), written to fixtures/golden/gendaylit/:
#   cases.jsonl    one JSON array per line: the arguments of one run (argv[0] = "gendaylit")
#   outputs.jsonl  the same line's result: {"status": exit status (negative = killed by
#                  that signal), "header": 1 if stdout began with gendaylit's
#                  "# gendaylit ARGS" line (left out here, the test rebuilds it),
#                  "stdout": the rest, "stderr": ...}
# 2,400 random argument sets (seed 20261225) over every input form, then hand-picked edge
# cases (Perez bin edges, sun near and below the horizon, zero, negative and excessive
# irradiance, -i intervals, -C colours, option order, bad input).
# Needs python3. A wider, uncommitted check:
#   GENDAYLIT_GOLDEN_N=20000 GENDAYLIT_GOLDEN_SEED=7 GENDAYLIT_GOLDEN_OUT=/tmp/gd-wide \
#     bash scripts/golden-gendaylit.sh
#   GENDAYLIT_GOLDEN_DIR=/tmp/gd-wide cargo test -p gendaylit-rs --release --test golden
source "$(dirname "$0")/lib/golden-env.sh"
out=${GENDAYLIT_GOLDEN_OUT:-fixtures/golden/gendaylit}
mkdir -p "$out"
GENDAYLIT="$RADIANCE_REF_BIN/gendaylit" OUT="$out" \
  N="${GENDAYLIT_GOLDEN_N:-2400}" SEED="${GENDAYLIT_GOLDEN_SEED:-20261225}" python3 - <<'PY'
import json, os, random, subprocess

exe, out = os.environ["GENDAYLIT"], os.environ["OUT"]
rng = random.Random(int(os.environ["SEED"]))
DAYS = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31]

def num(lo, hi, digits=None):
    d = rng.choice([0, 1, 2, 3]) if digits is None else digits
    return f"{rng.uniform(lo, hi):.{d}f}"

def input_form():
    f = rng.choice("WWWLLGGEP")
    z = rng.random()
    def pick(lo, hi):
        r = rng.random()
        if r < 0.05:
            return "0"
        if r < 0.08:
            return num(-50, 0)
        return num(lo, hi)
    if f == "W":
        return ["-W", pick(0, 1000), pick(0, 450)]
    if f == "L":
        return ["-L", pick(0, 110000), pick(0, 55000)]
    if f == "G":
        return ["-G", pick(0, 950), pick(0, 450)]
    if f == "E":
        return ["-E", pick(0, 1150)]
    return ["-P", num(0.9, 12.2, rng.choice([1, 2, 3, 4])), num(0.0, 0.65, rng.choice([2, 3, 4]))]

def random_case():
    if rng.random() < 0.15:
        args = ["-ang", num(-10, 95), num(-180, 180)]
    else:
        m = rng.randrange(1, 13)
        d = rng.randrange(1, DAYS[m - 1] + 1)
        h = num(3, 21, rng.choice([0, 1, 2, 3]))
        if rng.random() < 0.25:
            h = "+" + h
        args = [str(m), str(d), h]
    opts = [input_form()]
    lat = rng.uniform(-66, 66)
    opts.append(["-a", f"{lat:.{rng.choice([0, 1, 2, 3])}f}"])
    lon = rng.uniform(-180, 180)
    opts.append(["-o", f"{lon:.{rng.choice([0, 1, 2])}f}"])
    if rng.random() < 0.9:
        mer = 15 * round(lon / 15) if rng.random() < 0.85 else rng.uniform(-180, 180)
        opts.append(["-m", f"{mer:.{rng.choice([0, 1])}f}"])
    if rng.random() < 0.3:
        opts.append(["-y", str(rng.randrange(1950, 2051))])
    if rng.random() < 0.35:
        opts.append(["-O", rng.choice(["0", "1", "2"])])
    for opt, p in [("-s", 0.08), ("+s", 0.03), ("-w", 0.08), ("-C", 0.08), ("-CIE", 0.03),
                   ("-c", 0.03)]:
        if rng.random() < p:
            opts.append([opt])
    for opt, lo, hi, p in [("-g", 0.0, 1.0, 0.2), ("-d", -45.0, 45.0, 0.2),
                           ("-i", 5.0, 120.0, 0.2)]:
        if rng.random() < p:
            opts.append([opt, num(lo, hi)])
    rng.shuffle(opts)
    for o in opts:
        args += o
    return args

cases = [random_case() for _ in range(int(os.environ["N"]))]

site = ["-a", "40", "-o", "105", "-m", "105"]
edges = []
# Perez clearness bins' edges and the clamping limits, each output type
for eps in ["0.5", "1", "1.0001", "1.065", "1.23", "1.5", "1.95", "2.8", "4.5", "6", "6.2",
            "12", "12.009", "12.01", "12.02", "20"]:
    for delta in ["0.005", "0.01", "0.1999", "0.2", "0.35", "0.6", "0.7"]:
        for o in ["0", "1", "2"]:
            edges.append(["-ang", "35", "20", "-P", eps, delta, "-O", o])
# the man page's examples
edges += [["-ang", "60", "0", "-P", "6.3", "0.12"], ["-ang", "60", "0", "-W", "840", "135"],
          ["-ang", "60", "0", "-P", "3.2", "0.24"], ["-ang", "60", "0", "-W", "720", "280"],
          ["-ang", "60", "0", "-P", "1", "0.08"], ["-ang", "60", "0", "-P", "1", "0.35"],
          ["3", "2", "15.25", "-a", "42", "-o", "108", "-m", "110", "-P", "1", "0.35"]]
# sun near, at and below the horizon, and near the zenith
for alt in ["-5", "-0.5", "0", "0.01", "0.5", "1", "3", "86.9", "87", "88", "90", "95"]:
    for form in [["-W", "300", "100"], ["-W", "0", "0"], ["-W", "0", "50"], ["-L", "0", "0"],
                 ["-L", "20000", "8000"], ["-G", "100", "50"], ["-G", "0", "0"], ["-E", "60"],
                 ["-E", "40"], ["-P", "5", "0.2"]]:
        edges.append(["-ang", alt, "-30"] + form)
    edges.append(["-ang", alt, "10", "-c", "-W", "500", "100"])
    edges.append(["-ang", alt, "10", "+c", "-W", "500", "100"])
# hours around sunrise and sunset, with and without -i and -y
for h in ["4.5", "4.9", "5.0", "5.1", "5.2", "5.5", "6", "18", "18.5", "18.8", "19", "19.1",
          "19.3", "19.6", "+4.8", "+5", "+19", "+19.2"]:
    for extra in [[], ["-i", "60"], ["-i", "30"], ["-y", "2018"], ["-i", "60", "-w"]]:
        edges.append(["6", "21", h] + site + ["-W", "50", "30"] + extra)
        edges.append(["12", "21", h] + site + ["-G", "10", "20"] + extra)
# zero, missing, negative and excessive irradiance at a lit hour
for form in [["-W", "0", "0"], ["-W", "0", "120"], ["-W", "600", "0"], ["-W", "-5", "100"],
             ["-W", "500", "-3"], ["-W", "1367", "100"], ["-W", "1368", "100"],
             ["-W", "9999", "9999"], ["-W", "-9999.9", "-9999.9"], ["-L", "0", "0"],
             ["-L", "0", "15000"], ["-L", "90000", "0"], ["-L", "-1", "1000"],
             ["-L", "127500", "10000"], ["-L", "127501", "10000"], ["-G", "0", "0"],
             ["-G", "0", "100"], ["-G", "800", "0"], ["-E", "0"], ["-E", "-10"], ["-E", "5000"],
             ["-E", "100"], ["-E", "400"], ["-E", "700"], ["-E", "900"], ["-P", "1", "0.01"],
             ["-P", "12", "0.01"], ["-P", "12", "0.6"], ["-P", "1", "0.6"]]:
    for o in [[], ["-O", "1"], ["-O", "2"]]:
        edges.append(["6", "21", "12"] + site + form + o)
        edges.append(["6", "21", "8"] + site + form + o)
# colour output: overcast, intermediate, clear; the CIE and a user locus
for form in [["-P", "1.02", "0.2"], ["-P", "3", "0.2"], ["-P", "7", "0.1"], ["-W", "800", "80"]]:
    edges.append(["-ang", "40", "0", "-C"] + form)
    edges.append(["-ang", "40", "0", "-CIE", "-C"] + form)
    edges.append(["-ang", "40", "0", "-C", "-l", "-4e9", "2e6", "200", "0.2", "-1", "1.5",
                  "-0.1"] + form)
# the remaining options and their order
edges += [
    ["6", "21", "12", "-W", "500", "100", "-P", "3", "0.2"],
    ["6", "21", "12", "-P", "3", "0.2", "-W", "500", "100"],
    ["6", "21", "12", "-W", "500", "100", "-E", "600"],
    ["6", "21", "12", "-L", "50000", "10000", "-O", "1"],
    ["6", "21", "12", "-W", "500", "100", "-s", "+s"],
    ["6", "21", "12", "-W", "500", "100", "-c", "-s"],
    ["6", "21", "12", "-W", "500", "100", "-R", "5", "-t", "3", "-b", "20"],
    ["6", "21", "12", "-W", "500", "100", "-d", "-41"], ["6", "21", "12", "-W", "500", "100", "-d", "41"],
    ["6", "21", "12", "-W", "500", "100", "-d", "-40"], ["6", "21", "12", "-W", "500", "100", "-d", "25"],
    ["6", "21", "12", "-W", "500", "100", "-g", "0"], ["6", "21", "12", "-W", "500", "100", "-g", "1"],
    ["6", "21", "12", "-W", "500", "100", "-O", "1.9"], ["6", "21", "12", "-W", "500", "100", "-O", "3"],
    ["6", "21", "12", "-W", "500", "100", "-O", "-1"], ["6", "21", "12", "-W", "500", "100", "-O", "x"],
    ["6", "21", "12", "-W", "500", "100", "-i", "-10"], ["6", "21", "12", "-W", "500", "100", "-i", "0"],
    ["6", "21", "12", "-W", "500", "100", "-y", "0"], ["2", "29", "12", "-W", "500", "100", "-y", "2020"],
    ["2", "31", "12", "-W", "500", "100"], ["6", "21", "12", "-o", "0", "-m", "120", "-W", "500", "100"],
    ["6", "21", "+12", "-o", "0", "-m", "120", "-W", "500", "100"],
    ["6", "21", "12", "-o", "-60", "-m", "0", "-W", "500", "100", "-w"],
    ["6", "21", "12", "-a", "75", "-W", "300", "100"], ["12", "21", "12", "-a", "75", "-W", "0", "10"],
    ["6", "21", "0", "-a", "-80", "-W", "300", "100"], ["6", "21", "23.99", "-W", "300", "100"],
    ["6", "21", "12"], ["6", "21", "12", "-w"],
    ["-defaults"], ["-defaults", "x"], [], ["6"], ["6", "21"], ["0", "21", "12", "-W", "1", "1"],
    ["13", "21", "12"], ["6", "0", "12"], ["6", "32", "12"], ["6", "21", "24"], ["6", "21", "-1"],
    ["6", "21", "12", "W", "500", "100"], ["6", "21", "12", "-x"], ["6", "21", "12", "-"],
    ["6", "21", "12", "-W", "500", "100", "--"], ["x", "y", "z"], ["6.7", "21.9", "12abc", "-W", "5e2", "1e2"],
    ["6", "21", "12", "-W", "500"], ["6", "21", "12", "-a"], ["6", "21", "12", "-l", "1", "2"],
]
cases += edges

with open(os.path.join(out, "cases.jsonl"), "w") as fc, \
     open(os.path.join(out, "outputs.jsonl"), "w") as fo:
    for args in cases:
        p = subprocess.run(["gendaylit"] + args, executable=exe, capture_output=True)
        so, se = p.stdout.decode("latin-1"), p.stderr.decode("latin-1")
        head = "# " + " ".join(["gendaylit"] + args) + "\n"
        h = so.startswith(head)
        rec = {"status": p.returncode, "header": int(h), "stdout": so[len(head):] if h else so,
               "stderr": se}
        fc.write(json.dumps(args) + "\n")
        fo.write(json.dumps(rec) + "\n")
print(len(cases), "cases")
PY
