//! Live cross-check of `rad_cli::cnum` against the C library itself: python3's ctypes
//! calls this machine's glibc `strtod`, `strtol` and `atoi` on thousands of random and
//! edge-case words, and every value (to the bit, NaN payloads and signs included) and
//! every consumed length must agree. SKIPs with a notice when python3 with ctypes and a
//! glibc is not there.

use rad_cli::cnum;
use std::io::Write as _;
use std::process::{Command, Stdio};

/// Reads hex-encoded words, one a line; prints for each, space separated: strtod's bits
/// and consumed length, then value and length of strtol in bases 10, 0, 16 and 36, then
/// atoi.
const ORACLE: &str = r#"
import ctypes, struct, sys
libc = ctypes.CDLL(None)
libc.strtod.restype = ctypes.c_double
libc.strtod.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_char_p)]
libc.strtol.restype = ctypes.c_long
libc.strtol.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_char_p), ctypes.c_int]
libc.atoi.restype = ctypes.c_int
libc.atoi.argtypes = [ctypes.c_char_p]
out = []
for line in sys.stdin:
    buf = ctypes.create_string_buffer(bytes.fromhex(line.strip()))
    base = ctypes.addressof(buf)
    end = ctypes.c_char_p()
    fields = []
    d = libc.strtod(buf, ctypes.byref(end))
    used = ctypes.cast(end, ctypes.c_void_p).value - base
    fields.append("%016x %d" % (struct.unpack("<Q", struct.pack("<d", d))[0], used))
    for b in (10, 0, 16, 36):
        v = libc.strtol(buf, ctypes.byref(end), b)
        fields.append("%d %d" % (v, ctypes.cast(end, ctypes.c_void_p).value - base))
    fields.append("%d" % libc.atoi(buf))
    out.append(" ".join(fields))
sys.stdout.write("\n".join(out) + "\n")
"#;

fn oracle_usable() -> bool {
    Command::new("python3")
        .args([
            "-c",
            "import ctypes; l=ctypes.CDLL(None); l.strtod.restype=ctypes.c_double; \
             print(l.strtod(b'0x1.8p1', None))",
        ])
        .output()
        .is_ok_and(|o| o.status.success() && o.stdout == b"3.0\n")
}

/// Words: hand-picked edge cases, random strings over the characters numbers are made
/// of, long and near-tie decimals, exact expansions of random doubles, and random
/// hexadecimal floats around the subnormal and overflow limits.
fn words() -> Vec<Vec<u8>> {
    let mut w: Vec<Vec<u8>> = [
        "",
        " ",
        "0",
        "-0",
        "+",
        "-",
        ".",
        "+.",
        "-.5",
        "+.5",
        "5.",
        "1e",
        "1e+",
        "1e-",
        "1E5",
        "1e 5",
        "e5",
        ".e5",
        "0x",
        "0X",
        "0x.",
        "0x.p1",
        "0x1p",
        "0x1p+",
        "0x1.8p1",
        "-0x1P-3",
        "0xg",
        "0x1g",
        "0x.8",
        "0x1.fffffffffffff8p1023",
        "0x1p-1074",
        "0x1p-1075",
        "0x1.8p-1075",
        "0x0.0000000000001p-1022",
        "inf",
        "-INF",
        "infinity",
        "infinit",
        "Infinityx",
        "nan",
        "-nan",
        "NaN(123)",
        "nan(0x7ff)",
        "nan()",
        "nan(",
        "nan(abc",
        "nan(_a1)",
        "nan(1 )",
        "nan(010)",
        "nan(08)",
        "nan(-1)",
        "nan(99999999999999999999999)",
        "\t\n\x0b\x0c\r 42",
        " +-1",
        "--1",
        "1.2.3",
        "12:30",
        "3.9",
        "007",
        "08",
        "0777",
        "099",
        "-0x",
        "+0x1f",
        "0x7fffffffffffffff",
        "0x8000000000000000",
        "-0x8000000000000000",
        "-0x8000000000000001",
        "zz",
        "ZZZZZZZZZZZZZZ",
        "9223372036854775807",
        "9223372036854775808",
        "-9223372036854775808",
        "-9223372036854775809",
        "99999999999999999999",
        "-99999999999999999999",
        "4294967297",
        "2147483648",
        "-2147483649",
        "1e308",
        "1e309",
        "-1e309",
        "2e-308",
        "1e-320",
        "1e-324",
        "2.4703282292062327e-324",
        "2.4703282292062328e-324",
        "4.9406564584124654e-324",
        "1e999999999999999999999",
        "1e-999999999999999999999",
        "0e999999999999",
        "1.7976931348623157e308",
        "1.7976931348623158e308",
        "1.797693134862315807e308",
        "0.1",
        "9007199254740993",
        "9007199254740993.0000000000000000000001",
        "2.2250738585072011e-308",
        "2.2250738585072012e-308",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    let mut rng = rad_testkit::Xorshift64(0x2545_F491_4F6C_DD1D);
    let mut next = move || rng.next_u64();
    let alphabet =
        b"0123456789012345678901234567890123456789..eE+-+- xXpPabcdfABCDFinfINFtyNA()_\t\x0bz";
    for _ in 0..6000 {
        let len = (next() % 24) as usize;
        let word: Vec<u8> = (0..len)
            .map(|_| alphabet[(next() % alphabet.len() as u64) as usize])
            .collect();
        w.push(word);
    }
    for _ in 0..1500 {
        // A random double's shortest and exact decimal forms, and the exact form cut
        // short or lengthened (near-ties of decimal rounding).
        let v = f64::from_bits(next());
        if !v.is_finite() {
            continue;
        }
        w.push(format!("{v:e}").into_bytes());
        let exact = format!("{v:.40e}");
        w.push(exact.clone().into_bytes());
        let cut = (next() % 30) as usize + 14;
        let (mant, exp) = exact.split_once('e').unwrap_or((&exact, "0"));
        let mant = &mant[..mant.len().min(cut)];
        w.push(format!("{mant}5e{exp}").into_bytes());
        w.push(format!("{mant}49999999999999999999e{exp}").into_bytes());
    }
    for _ in 0..1500 {
        // Hexadecimal floats with 13 to 20 digits, near the edges of the exponent range.
        let digits = (next() % 8) as usize + 13;
        let m: String = (0..digits)
            .map(|_| char::from(b"0123456789abcdef"[(next() % 16) as usize]))
            .collect();
        let e = match next() % 4 {
            0 => -1130 + (next() % 80) as i64,
            1 => 960 + (next() % 80) as i64,
            _ => (next() % 200) as i64 - 100,
        };
        let point = (next() % (digits as u64 + 1)) as usize;
        w.push(format!("0x{}.{}p{e}", &m[..point], &m[point..]).into_bytes());
    }
    for _ in 0..1000 {
        // Exact ties of binary rounding in hexadecimal (half an ulp, then zeros and maybe
        // a last nonzero digit far below), normal and subnormal.
        let m: String = (0..13)
            .map(|_| char::from(b"0123456789abcdef"[(next() % 16) as usize]))
            .collect();
        let zeros = "0".repeat((next() % 12) as usize);
        let last = if next() % 2 == 0 { "" } else { "1" };
        let e = match next() % 3 {
            0 => -1022 - (next() % 60) as i64,
            1 => 1023,
            _ => (next() % 100) as i64 - 50,
        };
        w.push(format!("0x1.{m}8{zeros}{last}p{e}").into_bytes());
    }
    for _ in 0..1000 {
        // Long digit strings (the exact decimal value matters far past 17 digits).
        let n = (next() % 400) as usize + 20;
        let mut s: Vec<u8> = (0..n).map(|_| b'0' + (next() % 10) as u8).collect();
        if next() % 2 == 0 {
            let at = (next() % n as u64) as usize;
            s.insert(at, b'.');
        }
        if next() % 2 == 0 {
            s.extend_from_slice(format!("e-{}", next() % 700).as_bytes());
        }
        w.push(s);
    }
    for _ in 0..1500 {
        // Integers around the limits of int and long, in various bases' spellings.
        let v = next() as i64 >> (next() % 64);
        w.push(
            match next() % 4 {
                0 => format!("{v}"),
                1 => format!("{v}{}", next() % 1000),
                2 => format!("0x{:x}", v.unsigned_abs()),
                _ => format!("-0{:o}", v.unsigned_abs()),
            }
            .into_bytes(),
        );
    }
    w
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn cnum_matches_glibc_on_thousands_of_words() {
    if !oracle_usable() {
        eprintln!("SKIP: python3 with ctypes calling glibc's strtod is not available");
        return;
    }
    let words = words();
    let input: String = words.iter().map(|w| hex(w) + "\n").collect();
    let mut child = Command::new("python3")
        .args(["-c", ORACLE])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 ran a moment ago");
    let mut stdin = child.stdin.take().expect("piped stdin");
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().expect("python3 oracle runs");
    writer
        .join()
        .expect("writer thread")
        .expect("oracle reads its input");
    assert!(out.status.success(), "the python3 oracle failed");
    let text = String::from_utf8(out.stdout).expect("the oracle prints ASCII");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), words.len(), "one oracle line per word");
    for (word, want) in words.iter().zip(&lines) {
        let (d, dn) = cnum::strtod(word);
        let mut got = format!("{:016x} {dn}", d.to_bits());
        for base in [10, 0, 16, 36] {
            let (v, n) = cnum::strtol(word, base);
            got += &format!(" {v} {n}");
        }
        got += &format!(" {}", cnum::atoi(word));
        // The one-pass isflt-and-atof agrees with the two passes (atof being glibc's).
        let two_pass = cnum::isflt(word).then(|| cnum::atof(word).to_bits());
        assert_eq!(
            cnum::flt_value(word).map(f64::to_bits),
            two_pass,
            "{word:?}"
        );
        // Tolerance zero: glibc's bits and lengths exactly.
        assert_eq!(
            &got,
            want,
            "word {:?}: ours (left) vs glibc (right)",
            String::from_utf8_lossy(word)
        );
    }
    eprintln!("cnum: {} words agree with glibc", words.len());
}
