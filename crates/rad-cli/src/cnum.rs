//! C's number reading as glibc does it in the "C" locale (`strtod`, `atof`, `strtol`,
//! `atol`, `atoi`) and Radiance's word tests built on it (`iskip`, `fskip`, `isint`,
//! `isflt`, `isintd`, `isfltd` of common/words.c, and `isflt` with `atof` in one pass),
//! for every tool that must read a number the way Radiance's C code does: the longest
//! numeric prefix counts, the rest of the word is ignored, and a word that is no number
//! at all reads as 0 instead of being refused.
//!
//! Where each is relied on: gensky reads every argument with `atof`/`atoi` (`gensky 3 21
//! 12:30` reads the hour 12 and then the minutes after the colon); rcalc reads its input
//! fields with `atof`, `-in`/`-on` with `atol` and the `-id3` column counts with `atoi`;
//! the picture header's `EXPOSURE=`, `PIXASPECT=`, `PRIMARIES=` and `COLORCORR=` (getinfo,
//! pvalue, falsecolor) are read with `atof` and the resolution line (`str2resolu`) with
//! `atoi`; pvalue's options with `atof`/`atoi`/`atol`; radcompare tells integers from
//! reals with `iskip`/`fskip` and reads them with `atof`; the scene reader's counts and
//! reals must pass `isint`/`isflt`; xform's `-a` count is an `atoi`; octree and mesh
//! bounds (readoct) are `atof`; falsecolor's stages pass numbers between them as text
//! that pcompos and pcomb read back with `atoi`/`atof`; view options (rad-picture,
//! evalglare) and transform options are checked with `isfltd`/`isintd` (Radiance's
//! `badarg`) and then read with `atof`/`atoi`.
//!
//! Every function takes anything that is bytes (`&str`, `&[u8]`, `&String`), because the
//! callers hold words of both kinds; nothing allocates.
//!
//! ```
//! use rad_cli::cnum;
//! assert_eq!(cnum::atof("  -3e2xyz"), -300.0);
//! assert_eq!(cnum::strtod("1e+"), (1.0, 1));
//! assert_eq!(cnum::strtod(b"0x1.8p1 rest"), (3.0, 7));
//! assert_eq!(cnum::atoi("12:30"), 12);
//! assert_eq!(cnum::strtol("0x1f", 0), (31, 4));
//! assert!(cnum::isflt("5.") && !cnum::isflt("1e") && !cnum::isflt("inf"));
//! assert_eq!(cnum::flt_value("-.5e1"), Some(-5.0));
//! ```

/// C `isspace` in the "C" locale: space, `\t`, `\n`, `\v`, `\f`, `\r`.
pub fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

#[inline]
fn skip_space(s: &[u8], mut i: usize) -> usize {
    while i < s.len() && is_c_space(s[i]) {
        i += 1;
    }
    i
}

/// The sign at `i`, if any: (negative, index after it).
#[inline]
fn sign(s: &[u8], i: usize) -> (bool, usize) {
    match s.get(i) {
        Some(b'-') => (true, i + 1),
        Some(b'+') => (false, i + 1),
        _ => (false, i),
    }
}

fn starts_with_ignore_case(s: &[u8], word: &[u8]) -> bool {
    s.len() >= word.len() && s[..word.len()].eq_ignore_ascii_case(word)
}

#[inline]
fn digits_from(s: &[u8], i: usize) -> usize {
    s[i.min(s.len())..]
        .iter()
        .take_while(|c| c.is_ascii_digit())
        .count()
}

/// glibc `strtod(s, &end)`: the value and how many bytes of `s` it read (0 when there
/// is no number, as glibc leaves `end` at `s` then).
///
/// Read are: optional white space and sign, then a decimal number (`digits [. digits]`
/// with at least one digit, then an exponent `e [sign] digits` only if it has digits), a
/// hexadecimal number (`0x` hexdigits `[. hexdigits] [p [sign] digits]`; a bare `0x`
/// reads as the `0`), `inf` or `infinity`, or `nan` with an optional `(n-char-sequence)`
/// whose number becomes the NaN's payload, all without regard to case. Decimal values
/// are correctly rounded (to nearest, ties to even) including overflow to infinity and
/// gradual underflow, as glibc rounds them; hexadecimal ones too, but for glibc's double
/// rounding of subnormal results (the bit below the 53 kept is dropped, as in glibc 2.36).
pub fn strtod(s: &(impl AsRef<[u8]> + ?Sized)) -> (f64, usize) {
    let s = s.as_ref();
    let (negative, body) = sign(s, skip_space(s, 0));
    let (magnitude, end) = unsigned_float(s, body);
    if end == body {
        return (0.0, 0);
    }
    (if negative { -magnitude } else { magnitude }, end)
}

/// glibc `atof(s)`, which is `strtod(s, NULL)`: the longest numeric prefix, 0 if none.
pub fn atof(s: &(impl AsRef<[u8]> + ?Sized)) -> f64 {
    strtod(s).0
}

/// The unsigned number at `i` (after any sign): value and end index (`i` if none).
#[inline]
fn unsigned_float(s: &[u8], i: usize) -> (f64, usize) {
    let rest = &s[i..];
    match rest.first() {
        Some(b'0')
            if rest.len() >= 3
                && (rest[1] | 0x20) == b'x'
                && (rest[2].is_ascii_hexdigit()
                    || (rest[2] == b'.' && rest.get(3).is_some_and(u8::is_ascii_hexdigit))) =>
        {
            hex_float(s, i + 2)
        }
        Some(b'0'..=b'9' | b'.') => decimal_float(s, i),
        Some(b'i' | b'I') if starts_with_ignore_case(rest, b"inf") => {
            let n = if starts_with_ignore_case(rest, b"infinity") {
                8
            } else {
                3
            };
            (f64::INFINITY, i + n)
        }
        Some(b'n' | b'N') if starts_with_ignore_case(rest, b"nan") => nan(s, i + 3),
        _ => (0.0, i),
    }
}

/// The quiet NaN glibc's strtod returns: `nan` alone, or `nan(seq)` where `seq` (letters,
/// digits, `_`) read whole by `strtoull(seq, &end, 0)` gives the low 51 bits of the
/// mantissa; an unclosed parenthesis is not read.
fn nan(s: &[u8], after: usize) -> (f64, usize) {
    const QUIET_NAN: u64 = 0x7ff8_0000_0000_0000;
    if s.get(after) != Some(&b'(') {
        return (f64::from_bits(QUIET_NAN), after);
    }
    let seq_start = after + 1;
    let seq_len = s[seq_start..]
        .iter()
        .take_while(|&&c| c.is_ascii_alphanumeric() || c == b'_')
        .count();
    let close = seq_start + seq_len;
    if s.get(close) != Some(&b')') {
        return (f64::from_bits(QUIET_NAN), after);
    }
    let seq = &s[seq_start..close];
    let parsed = scan_integer(seq, 0);
    let bits = match parsed {
        Some(n) if n.end == seq.len() => {
            let m = if n.overflow {
                u64::MAX
            } else if n.negative {
                n.magnitude.wrapping_neg()
            } else {
                n.magnitude
            };
            QUIET_NAN | (m & ((1u64 << 51) - 1))
        }
        _ => QUIET_NAN,
    };
    (f64::from_bits(bits), close + 1)
}

/// The decimal number at `i`: `digits [. digits] [e [sign] digits]`.
#[inline]
fn decimal_float(s: &[u8], i: usize) -> (f64, usize) {
    match scan_decimal(s, i, false) {
        Some(d) => (d.value(s, i), d.end),
        None => (0.0, i),
    }
}

/// Exact powers of ten in a double (10^0 .. 10^22).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A scanned decimal number: where it ends, and its digits as an integer times a power
/// of ten when that is exact.
struct Decimal {
    end: usize,
    mantissa: u64,
    exp10: i64,
    /// All significant digits are in `mantissa` (at most 19 of them).
    whole: bool,
}

impl Decimal {
    /// The correctly rounded value of `s[start..self.end]` (unsigned): by one IEEE
    /// multiply or divide when the digits fit in 53 bits and the power of ten is exact
    /// (Clinger's fast path, which rounds once and so correctly), else by the standard
    /// library's parser, which rounds correctly as glibc does, saturates huge exponents
    /// and accepts this syntax (`5.`, `.5`).
    #[inline]
    fn value(&self, s: &[u8], start: usize) -> f64 {
        if self.whole && self.mantissa < (1u64 << 53) && (-22..=22).contains(&self.exp10) {
            let m = self.mantissa as f64;
            return if self.exp10 >= 0 {
                m * POW10[self.exp10 as usize]
            } else {
                m / POW10[(-self.exp10) as usize]
            };
        }
        // The text is ASCII digits, point, `e` and sign by construction.
        std::str::from_utf8(&s[start..self.end])
            .ok()
            .and_then(|t| t.parse::<f64>().ok())
            .unwrap_or(0.0)
    }
}

/// The exponent `[sign] digits` at `i` (after the `e` or `p`) and where it ends; `None`
/// without digits.
#[inline]
fn exponent(s: &[u8], i: usize) -> Option<(i64, usize)> {
    let (negative, start) = sign(s, i);
    let n = digits_from(s, start);
    if n == 0 {
        return None;
    }
    // Far beyond any double's range (in decimal or binary) the value is 0 or infinity
    // already; the cap keeps the sum with the digits' own scale from overflowing.
    let e = s[start..start + n]
        .iter()
        .fold(0i64, |v, &c| (v * 10 + i64::from(c - b'0')).min(1 << 20));
    Some((if negative { -e } else { e }, start + n))
}

/// Scan `digits [. digits]` (at least one digit) and an exponent `e [sign] digits` from
/// `i`. An `e` without digits ends the number before it (strtod), or, with `strict`,
/// makes it no number at all (Radiance's `fskip`).
#[inline]
fn scan_decimal(s: &[u8], mut i: usize, strict: bool) -> Option<Decimal> {
    let mut mantissa: u64 = 0;
    let mut significant = 0usize; // digits taken into `mantissa` after leading zeros
    let mut digits = 0usize;
    let mut exp10: i64 = 0;
    let mut whole = true;
    let mut point = false;
    while let Some(&c) = s.get(i) {
        if c.is_ascii_digit() {
            if significant < 19 {
                mantissa = mantissa * 10 + u64::from(c - b'0');
                significant += usize::from(mantissa != 0);
                exp10 -= i64::from(point);
            } else {
                whole &= c == b'0';
                exp10 += i64::from(!point);
            }
            digits += 1;
        } else if c == b'.' && !point {
            point = true;
        } else {
            break;
        }
        i += 1;
    }
    if digits == 0 {
        return None;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        if let Some((e, end)) = exponent(s, i + 1) {
            exp10 += e;
            i = end;
        } else if strict {
            return None;
        }
    }
    Some(Decimal {
        end: i,
        mantissa,
        exp10,
        whole,
    })
}

/// The hexadecimal number whose digits start at `i` (after `0x`).
fn hex_float(s: &[u8], mut i: usize) -> (f64, usize) {
    let mut mantissa: u64 = 0;
    let mut exp2: i64 = 0; // value = mantissa * 2^exp2 (before the `p` exponent)
    let mut sticky = false; // a nonzero digit fell off the end of `mantissa`
    let mut seen_point = false;
    while i < s.len() {
        let c = s[i];
        if c == b'.' && !seen_point {
            seen_point = true;
            i += 1;
            continue;
        }
        let Some(d) = (c as char).to_digit(16) else {
            break;
        };
        if mantissa >> 60 == 0 {
            mantissa = (mantissa << 4) | u64::from(d);
            if seen_point {
                exp2 -= 4;
            }
        } else {
            sticky |= d != 0;
            if !seen_point {
                exp2 += 4;
            }
        }
        i += 1;
    }
    if matches!(s.get(i), Some(b'p' | b'P')) {
        if let Some((p, end)) = exponent(s, i + 1) {
            exp2 += p;
            i = end;
        }
    }
    (compose(mantissa, sticky, exp2), i)
}

/// `(mantissa + a bit less than one if sticky) * 2^exp2` as glibc rounds a hexadecimal
/// number: to nearest, ties to even, with overflow to infinity; but a subnormal result is
/// rounded from the 53-bit truncation with the bit below it dropped and only the bits
/// further below kept as "more bits" (glibc's `round_and_return`), so
/// `0x1.47edb448a46a48p-1025` reads as `0x0.28fdb689148d4p-1022`, not `...d5` as correct
/// rounding (and gcc's literal) gives. Checked against glibc 2.36 by tests/cnum_live.rs.
fn compose(mantissa: u64, sticky: bool, exp2: i64) -> f64 {
    if mantissa == 0 {
        return 0.0;
    }
    let n = i64::from(64 - mantissa.leading_zeros()); // significant bits
                                                      // The top 53 bits, the bit below them and whether anything further below is set.
    let (m53, round, below) = if n > 53 {
        let drop = (n - 53) as u32;
        (
            mantissa >> drop,
            (mantissa >> (drop - 1)) & 1 == 1,
            sticky || mantissa & ((1u64 << (drop - 1)) - 1) != 0,
        )
    } else {
        (mantissa << (53 - n), false, sticky)
    };
    let e = exp2.saturating_add(n - 1); // the value's binary exponent
    if e >= -1022 {
        let (mut q, mut e) = (m53, e);
        if round && (below || q & 1 == 1) {
            q += 1;
        }
        if q == 1u64 << 53 {
            q >>= 1;
            e += 1;
        }
        if e > 1023 {
            return f64::INFINITY;
        }
        return f64::from_bits((((e + 1023) as u64) << 52) | (q & ((1u64 << 52) - 1)));
    }
    let shift = -1022 - e;
    if shift > 53 {
        return 0.0; // below half the smallest subnormal
    }
    let shift = shift as u32;
    let mut q = m53 >> shift;
    let rest = m53 & ((1u64 << shift) - 1);
    let half = 1u64 << (shift - 1);
    if rest & half != 0 && (below || rest & (half - 1) != 0 || q & 1 == 1) {
        q += 1;
    }
    // Rounded up to 2^52 this is the smallest normal, whose bits are the same.
    f64::from_bits(q)
}

/// An integer as strtol/strtoul scan it.
struct Scanned {
    negative: bool,
    magnitude: u64,
    overflow: bool,
    end: usize,
}

/// glibc's common scanner of strtol and strtoul: white space, sign, the `0x` prefix for
/// base 16 (and base 0, which else reads a leading `0` as octal), digits of the base.
/// `None` if there are no digits (or the base is not 0 or 2..=36).
fn scan_integer(s: &[u8], base: u32) -> Option<Scanned> {
    if base == 1 || base > 36 {
        return None;
    }
    let (negative, mut i) = sign(s, skip_space(s, 0));
    let mut base = base;
    let hex_prefix =
        s.get(i) == Some(&b'0') && matches!(s.get(i + 1), Some(b'x' | b'X')) && (base | 16) == 16;
    if hex_prefix && s.get(i + 2).is_some_and(u8::is_ascii_hexdigit) {
        i += 2;
        base = 16;
    } else if base == 0 {
        base = if s.get(i) == Some(&b'0') { 8 } else { 10 };
    }
    let start = i;
    let mut magnitude: u64 = 0;
    let mut overflow = false;
    while let Some(d) = s.get(i).and_then(|&c| (c as char).to_digit(base)) {
        match magnitude
            .checked_mul(u64::from(base))
            .and_then(|m| m.checked_add(u64::from(d)))
        {
            Some(m) => magnitude = m,
            None => overflow = true,
        }
        i += 1;
    }
    if i == start {
        return None;
    }
    Some(Scanned {
        negative,
        magnitude,
        overflow,
        end: i,
    })
}

/// glibc `strtol(s, &end, base)` with a 64-bit `long`: the value and how many bytes it
/// read (0 when there are no digits; of a `0x` without hex digits after it, just the
/// `0`, as glibc reads it). Out of range saturates to `i64::MIN`/`i64::MAX` (where C sets `ERANGE`); a base
/// other than 0 or 2..=36 reads nothing.
pub fn strtol(s: &(impl AsRef<[u8]> + ?Sized), base: u32) -> (i64, usize) {
    let s = s.as_ref();
    let Some(n) = scan_integer(s, base) else {
        return (0, 0);
    };
    let value = match (n.negative, n.overflow) {
        (false, false) if n.magnitude <= i64::MAX as u64 => n.magnitude as i64,
        (true, false) if n.magnitude <= 1u64 << 63 => (n.magnitude as i64).wrapping_neg(),
        (false, _) => i64::MAX,
        (true, _) => i64::MIN,
    };
    (value, n.end)
}

/// glibc `atol(s)`, `strtol(s, NULL, 10)`: a decimal integer prefix, 0 if none,
/// saturating at the range of `long` (rcalc `-in`, `-on`).
pub fn atol(s: &(impl AsRef<[u8]> + ?Sized)) -> i64 {
    strtol(s, 10).0
}

/// glibc `atoi(s)`, `(int) strtol(s, NULL, 10)`: the `long` saturates first, and then
/// the conversion to `int` keeps its low 32 bits, as on x86-64 Linux (so
/// `99999999999999999999` reads as -1 and `4294967297` as 1).
pub fn atoi(s: &(impl AsRef<[u8]> + ?Sized)) -> i32 {
    strtol(s, 10).0 as i32
}

/// Radiance's `iskip`: white space, an optional sign and at least one digit; the index
/// after the digits, or `None` if there are none.
pub fn iskip(s: &(impl AsRef<[u8]> + ?Sized)) -> Option<usize> {
    let s = s.as_ref();
    let (_, i) = sign(s, skip_space(s, 0));
    let n = digits_from(s, i);
    (n > 0).then_some(i + n)
}

/// Radiance's `fskip`: white space, an optional sign, digits with an optional point (at
/// least one digit in all), then an exponent `e [sign] digits` that must be complete
/// (`1e` is no number here, though `atof` reads it as 1); the index after the number.
/// No `inf`, `nan` or hexadecimal.
pub fn fskip(s: &(impl AsRef<[u8]> + ?Sized)) -> Option<usize> {
    let s = s.as_ref();
    let (_, i) = sign(s, skip_space(s, 0));
    // An exponent must have digits right after the `e` and its sign (fskip's `iskip`
    // skips no white space there: it refuses `1e 5`).
    scan_decimal(s, i, true).map(|d| d.end)
}

/// `isflt(s) ? atof(s) : refuse` in one pass: the value of a word that is wholly a
/// number as Radiance's `isflt` defines it (the scene reader's reals, rtrace's input
/// rays, view options).
pub fn flt_value(s: &(impl AsRef<[u8]> + ?Sized)) -> Option<f64> {
    let s = s.as_ref();
    let (negative, i) = sign(s, skip_space(s, 0));
    let d = scan_decimal(s, i, true)?;
    if d.end != s.len() {
        return None;
    }
    let v = d.value(s, i);
    Some(if negative { -v } else { v })
}

/// Radiance's `isint`: the whole word is an integer (leading white space allowed).
pub fn isint(s: &(impl AsRef<[u8]> + ?Sized)) -> bool {
    let s = s.as_ref();
    iskip(s) == Some(s.len())
}

/// Radiance's `isflt`: the whole word is a number as [`fskip`] defines it.
pub fn isflt(s: &(impl AsRef<[u8]> + ?Sized)) -> bool {
    let s = s.as_ref();
    fskip(s) == Some(s.len())
}

/// Radiance's `isintd(s, delims)`: an integer followed by the word's end or one of
/// `delims` (badarg's integer test uses `" \t\r\n"`).
pub fn isintd(s: &(impl AsRef<[u8]> + ?Sized), delims: &[u8]) -> bool {
    let s = s.as_ref();
    iskip(s).is_some_and(|e| s.get(e).is_none_or(|c| delims.contains(c)))
}

/// Radiance's `isfltd(s, delims)`: a number followed by the word's end or one of
/// `delims` (badarg's real test, used by view and transform options, uses `" \t\r\n"`).
pub fn isfltd(s: &(impl AsRef<[u8]> + ?Sized), delims: &[u8]) -> bool {
    let s = s.as_ref();
    fskip(s).is_some_and(|e| s.get(e).is_none_or(|c| delims.contains(c)))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected values below are what glibc 2.36 returns for these words, derived by hand
    // from the C standard's grammar and checked against glibc by tests/cnum_live.rs.
    // Tolerance zero: the same bits.

    #[test]
    fn strtod_reads_the_longest_numeric_prefix() {
        assert_eq!(strtod("12.5"), (12.5, 4));
        assert_eq!(strtod("  -3e2xyz"), (-300.0, 6));
        assert_eq!(strtod("1e"), (1.0, 1));
        assert_eq!(strtod("1e+"), (1.0, 1));
        assert_eq!(strtod("+.5"), (0.5, 3));
        assert_eq!(strtod("5."), (5.0, 2));
        assert_eq!(strtod("."), (0.0, 0));
        assert_eq!(strtod("abc"), (0.0, 0));
        assert_eq!(strtod(" -"), (0.0, 0));
        assert_eq!(strtod("+12EST"), (12.0, 3));
        assert_eq!(strtod("\x0b\x0c5"), (5.0, 3));
        assert_eq!(strtod("0.1").0, 0.1);
        assert_eq!(strtod("1e999999999999"), (f64::INFINITY, 14));
        assert_eq!(strtod("-1e-999999999999"), (-0.0, 16));
        assert!(strtod("-1e-999999999999").0.is_sign_negative());
        // The smallest subnormal, and the value half-way below it (ties to even: 0).
        assert_eq!(strtod("4.9406564584124654e-324").0, 5e-324);
        assert_eq!(strtod("2.4703282292062327e-324").0, 0.0);
    }

    #[test]
    fn strtod_reads_hexadecimal_infinities_and_nans() {
        assert_eq!(strtod("0x1.8p1"), (3.0, 7));
        assert_eq!(strtod("0x1."), (1.0, 4));
        assert_eq!(strtod("0x.8"), (0.5, 4));
        assert_eq!(strtod("0x"), (0.0, 1));
        assert_eq!(strtod("0x."), (0.0, 1));
        assert_eq!(strtod("-0xg"), (-0.0, 2));
        assert_eq!(strtod("0x1p"), (1.0, 3));
        assert_eq!(strtod("0x1p-1074").0, 5e-324);
        assert_eq!(strtod("0x1p-1075").0, 0.0); // a tie, to even
        assert_eq!(strtod("0x1.8p-1075").0, 5e-324); // above the tie
        assert_eq!(strtod("0x1p1024").0, f64::INFINITY);
        // glibc's subnormal double rounding: the 53-bit tie goes to even, then the
        // 3 bits dropped for the subnormal (100 binary) are a tie again, to even.
        assert_eq!(
            strtod("0x1.47edb448a46a48p-1025").0.to_bits(),
            0x2_8fdb_6891_48d4
        );
        assert_eq!(
            strtod("0x1.47edb448a46a4801p-1025").0.to_bits(),
            0x2_8fdb_6891_48d5
        );
        assert_eq!(strtod("0x1.fffffffffffff8p1023").0, f64::INFINITY);
        assert_eq!(strtod("0x1.fffffffffffff7p1023").0, f64::MAX);
        // 2^53 + 1 rounds to even (down), 2^53 + 3 up; 17 hex digits keep a sticky bit.
        assert_eq!(strtod("0x20000000000001").0, 9007199254740992.0);
        assert_eq!(strtod("0x20000000000003").0, 9007199254740996.0);
        // (2^53 + 1) * 2^28 is a tie (to even: 2^81); one more unit far below breaks it.
        assert_eq!(strtod("0x200000000000010000000").0, 2f64.powi(81));
        assert_eq!(
            strtod("0x200000000000010000001").0,
            2f64.powi(81) + 2f64.powi(29)
        );
        assert_eq!(strtod("-inFinity"), (f64::NEG_INFINITY, 9));
        assert_eq!(strtod("infinit"), (f64::INFINITY, 3));
        let (n, k) = strtod("-nan");
        assert_eq!((n.to_bits(), k), (0xfff8_0000_0000_0000, 4));
        let (n, k) = strtod("nan(123)");
        assert_eq!((n.to_bits(), k), (0x7ff8_0000_0000_007b, 8));
        let (n, k) = strtod("nan(0x7)");
        assert_eq!((n.to_bits(), k), (0x7ff8_0000_0000_0007, 8));
        let (n, k) = strtod("nan(abc");
        assert_eq!((n.to_bits(), k), (0x7ff8_0000_0000_0000, 3));
        let (n, k) = strtod("nan(99999999999999999999999)");
        assert_eq!((n.to_bits(), k), (0x7fff_ffff_ffff_ffff, 28));
    }

    #[test]
    fn strtol_bases_prefixes_and_overflow() {
        assert_eq!(strtol("12:30", 10), (12, 2));
        assert_eq!(strtol(" -31x", 10), (-31, 4));
        assert_eq!(strtol("x", 10), (0, 0));
        assert_eq!(strtol("0x1f", 0), (31, 4));
        assert_eq!(strtol("0X1F", 16), (31, 4));
        assert_eq!(strtol("1f", 16), (31, 2));
        assert_eq!(strtol("0x", 0), (0, 1));
        assert_eq!(strtol(" +0xz", 16), (0, 3));
        assert_eq!(strtol("0x1f", 10), (0, 1));
        assert_eq!(strtol("017", 0), (15, 3));
        assert_eq!(strtol("08", 0), (0, 1));
        assert_eq!(strtol("zz", 36), (1295, 2));
        assert_eq!(strtol("12", 1), (0, 0));
        assert_eq!(strtol("12", 37), (0, 0));
        assert_eq!(strtol("9223372036854775807", 10).0, i64::MAX);
        assert_eq!(strtol("9223372036854775808", 10), (i64::MAX, 19));
        assert_eq!(strtol("-9223372036854775808", 10).0, i64::MIN);
        assert_eq!(strtol("-9223372036854775809", 10).0, i64::MIN);
        assert_eq!(strtol("-99999999999999999999999", 10), (i64::MIN, 24));
    }

    #[test]
    fn atoi_saturates_then_keeps_the_low_32_bits() {
        assert_eq!(atoi("+7"), 7);
        assert_eq!(atoi("3.9"), 3);
        assert_eq!(atoi("x"), 0);
        // strtol saturates to LONG_MAX = 0x7fff_ffff_ffff_ffff, whose low 32 bits are -1.
        assert_eq!(atoi("99999999999999999999"), -1);
        assert_eq!(atoi("-99999999999999999999"), 0); // LONG_MIN's low 32 bits
        assert_eq!(atoi("4294967297"), 1); // 2^32 + 1
        assert_eq!(atoi("2147483648"), i32::MIN);
        assert_eq!(atol("2147483648"), 2147483648);
        assert_eq!(atoi("0x10"), 0);
    }

    #[test]
    fn radiance_word_tests_follow_words_c() {
        for w in ["1", "-1", "+.5", "5.", "1e5", "1.e-5", " 2", "00.00E+00"] {
            assert!(isflt(w), "{w:?} is a float to Radiance");
        }
        for w in [
            "", ".", "-", "1e", "1e+", "1e 5", "inf", "nan", "0x1p3", "1.5x", "2 ",
        ] {
            assert!(!isflt(w), "{w:?} is no float to Radiance");
        }
        assert_eq!(fskip("1.5e3x"), Some(5));
        assert_eq!(flt_value(" -2.5e1"), Some(-25.0));
        assert_eq!(flt_value("5."), Some(5.0));
        assert_eq!(flt_value("0.1"), Some(0.1));
        assert_eq!(flt_value("1e"), None);
        assert_eq!(flt_value("2 "), None);
        assert_eq!(flt_value("inf"), None);
        assert_eq!(fskip("1.5ex"), None);
        assert!(isint(" -12") && !isint("12.") && !isint("+"));
        assert_eq!(iskip("12ab"), Some(2));
        assert!(isfltd("2 ", b" \t\r\n") && isfltd("2", b" ") && !isfltd("2,", b" "));
        assert!(isintd("7\t", b" \t") && !isintd("7.", b" \t"));
    }
}
