#!/usr/bin/env bash
# Golden files for crates/gendaylit-rs's epw2wea from the reference epw2wea (Radiance 6.0a
# via ../shared/tools/radiance-ref), written to fixtures/golden/epw2wea/cases.jsonl: one JSON
# record per run, {"name", "args" (IN and OUT stand for the input and output files),
# "epw" (the input's text; "@pvgis" = fixtures/weather/pvgis-tmy-45n-8e-2005-2023.epw),
# "status", "stdout", "stderr", "wea" (the output file's text, null if none was written;
# for the whole year, "wea_len" and "wea_fnv64", its length and FNV-1a 64-bit hash)}.
# The inputs: the PVGIS year whole, and damaged 48-hour pieces of it (truncated, 9999 and
# negative values, wrong field counts, garbage, CRLF, sub-hourly, empty fields...), plus the
# command-line refusals. Runs in a temporary directory so the messages carry short names.
source "$(dirname "$0")/lib/golden-env.sh"
EPW2WEA="$RADIANCE_REF_BIN/epw2wea" SRC="fixtures/weather/pvgis-tmy-45n-8e-2005-2023.epw" \
  OUT="fixtures/golden/epw2wea/cases.jsonl" python3 - <<'PY'
import json, os, subprocess, tempfile

exe, src, out = os.environ["EPW2WEA"], os.environ["SRC"], os.environ["OUT"]
whole = open(src, newline="").read()
lines = whole.split("\n")
head, data = lines[:8], lines[8:8 + 48]

def join(h, d, end="\n"):
    return "\n".join(h + d) + end

def field_set(line, k, v):
    f = line.split(",")
    f[k] = v
    return ",".join(f)

piece = join(head, data)
variants = [
    ("piece", piece),
    ("truncated_mid_line", piece[: len(piece) - 250]),
    ("no_final_newline", join(head, data, "")),
    ("missing_9999", join(head, data[:10] + [field_set(field_set(l, 14, "9999"), 15, "9999") for l in data[10:14]] + data[14:])),
    ("missing_minus_9999_9", join(head, data[:10] + [field_set(l, 14, "-9999.9") for l in data[10:12]] + data[12:])),
    ("negative_irradiance", join(head, data[:12] + [field_set(field_set(l, 14, "-3.4"), 15, "-0.6") for l in data[12:14]] + data[14:])),
    ("short_line", join(head, data[:5] + [",".join(data[5].split(",")[:12])] + data[6:])),
    ("long_line", join(head, data[:5] + [data[5] + ",1,2,3"] + data[6:])),
    ("garbage_line", join(head, data[:5] + ["this is not a record"] + data[5:])),
    ("blank_lines", join(head, data[:5] + ["", ""] + data[5:])),
    ("text_in_dni", join(head, data[:12] + [field_set(data[12], 14, "abc")] + data[13:])),
    ("rounding_halves", join(head, [field_set(field_set(l, 14, f"{i}.5"), 15, f"{i + 0.5:.3f}") for i, l in enumerate(data)])),
    ("crlf", join(head, data).replace("\n", "\r\n")),
    ("four_per_hour", join(head[:7] + [head[7].replace("DATA PERIODS,1,1,", "DATA PERIODS,1,4,")], data)),
    ("two_per_hour", join(head[:7] + [head[7].replace("DATA PERIODS,1,1,", "DATA PERIODS,1,2,")], data)),
    ("half_hour_zone", join([head[0].replace(",1,250", ",5.5,250")] + head[1:], data)),
    ("negative_zone", join([head[0].replace(",1,250", ",-8,250")] + head[1:], data)),
    ("empty_city", join([head[0].replace("LOCATION,unknown,", "LOCATION,,")] + head[1:], data)),
    ("empty_elevation", join([head[0].replace(",1,250", ",1,")] + head[1:], data)),
    ("named_site", join(["LOCATION,Greensboro Piedmont,NC,USA,TMY3,723170,36.10,-79.95,-5.0,273.0"] + head[1:], data)),
    ("short_header", join(head[:1] + head[3:], data)),
    ("not_epw", "place x\n" + join(head, data)),
    ("empty", ""),
    ("header_only", join(head, [])),
]
def fnv64(b):
    h = 0xcbf29ce484222325
    for x in b:
        h = ((h ^ x) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"

cases = []
for name, text in variants:
    cases.append((name, ["IN", "OUT"], text))
cases.append(("pvgis_year", ["IN", "OUT"], "@pvgis"))
cases.append(("pvgis_year_aerosol", ["-a", "IN", "OUT"], "@pvgis"))
cases.append(("piece_stdout", ["IN"], piece))
cases.append(("piece_aerosol_stdout", ["-a", "IN"], piece))
cases.append(("aerosol_twice", ["-a", "-a", "IN", "OUT"], piece))
cases.append(("no_args", [], None))
cases.append(("unknown_option", ["-x", "IN", "OUT"], piece))
cases.append(("too_many", ["IN", "OUT", "extra"], piece))
cases.append(("missing_input", ["nosuch.epw", "OUT"], None))
cases.append(("unwritable_output", ["IN", "nodir/out.wea"], piece))

with open(out, "w") as fo, tempfile.TemporaryDirectory() as tmp:
    for name, args, text in cases:
        for f in ("in.epw", "out.wea"):
            p = os.path.join(tmp, f)
            if os.path.exists(p):
                os.remove(p)
        if text is not None:
            body = whole if text == "@pvgis" else text
            with open(os.path.join(tmp, "in.epw"), "w", newline="") as f:
                f.write(body)
        argv = [{"IN": "in.epw", "OUT": "out.wea"}.get(a, a) for a in args]
        p = subprocess.run([exe] + argv, cwd=tmp, capture_output=True)
        wp = os.path.join(tmp, "out.wea")
        wea = open(wp, newline="").read() if os.path.exists(wp) else None
        rec = {"name": name, "args": args, "epw": text, "status": p.returncode,
               "stdout": p.stdout.decode("latin-1"), "stderr": p.stderr.decode("latin-1"),
               "wea": wea}
        if text == "@pvgis":
            # a whole year's .wea is kept as its length and FNV-1a 64 hash
            rec["wea"] = None
            rec["wea_len"] = len(wea.encode("latin-1"))
            rec["wea_fnv64"] = fnv64(wea.encode("latin-1"))
        fo.write(json.dumps(rec) + "\n")
print(len(cases), "epw2wea cases")
PY
