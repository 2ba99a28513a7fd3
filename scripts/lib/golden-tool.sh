# Sourced by the scripts/golden-<tool>.sh of the picture tools (pcomb, pfilt, total,
# vwrays, genbox): after golden-env.sh, `golden NAME KIND STDIN TOOL ARGS...` runs the
# reference TOOL under its own name (argv[0] goes into headers and messages) in the
# repository root with stdout to a file (FORMAT= padding depends on the position) and
# keeps in $G: NAME.out (stdout without the CAPDATE= and GMT= lines, which hold the time
# of the run; over 16 kB only "fnv1a64 <hex> <bytes>" of it, or always with KIND hash),
# NAME.err (stderr) and a manifest.tsv line: name, tool, stdin ("-" none), kind, exit
# status, args. A STDIN starting with "|" is a shell command whose output is the input.
: "${G:?set G to the golden directory}"
mkdir -p "$G"
rm -f "$G"/*.out "$G"/*.err "$G"/manifest.tsv

ref() { local t=$1; shift; (exec -a "$t" "$RADIANCE_REF_BIN/$t" "$@"); }

fnv() { python3 -c '
import sys
h = 0xcbf29ce484222325
d = sys.stdin.buffer.read()
for b in d:
    h ^= b
    h = (h * 0x100000001b3) & 0xffffffffffffffff
print("fnv1a64 %016x %d" % (h, len(d)))'; }

# Drop the header lines that hold the time of the run (Radiance's fputnow).
untimed() { python3 -c '
import sys, re
d = sys.stdin.buffer.read()
sys.stdout.buffer.write(re.sub(rb"(?m)^\t*(CAPDATE|GMT)= [0-9: ]*\n", b"", d, count=8))'; }

golden() {
    local name=$1 kind=$2 stdin=$3 tool=$4; shift 4
    local out="$tmp/golden.out"
    set +e
    if [ "$stdin" = - ]; then
        PATH="$RADIANCE_REF_BIN:$PATH" ref "$tool" "$@" < /dev/null > "$out" 2> "$G/$name.err"
    elif [ "${stdin:0:1}" = "|" ]; then
        bash -c "${stdin:1}" | PATH="$RADIANCE_REF_BIN:$PATH" ref "$tool" "$@" > "$out" 2> "$G/$name.err"
    else
        PATH="$RADIANCE_REF_BIN:$PATH" ref "$tool" "$@" < "$stdin" > "$out" 2> "$G/$name.err"
    fi
    local rc=$?
    set -e
    untimed < "$out" > "$out.u"
    if [ "$kind" = file ] && [ "$(stat -c %s "$out.u")" -gt 16384 ]; then kind=hash; fi
    if [ "$kind" = hash ]; then fnv < "$out.u" > "$G/$name.out"; else cp "$out.u" "$G/$name.out"; fi
    [ -s "$G/$name.err" ] || rm -f "$G/$name.err"
    { printf '%s\t%s\t%s\t%s\t%d' "$name" "$tool" "$stdin" "$kind" "$rc"
      for a in "$@"; do printf '\t%s' "$a"; done; printf '\n'; } >> "$G/manifest.tsv"
}
