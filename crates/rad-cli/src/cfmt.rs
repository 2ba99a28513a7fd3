//! C `printf` number conversions (`%f %e %g`, upper-case forms, flags `- + space 0 #`,
//! width and precision) exactly as glibc prints them, for every tool whose output must
//! match Radiance's byte for byte; plus the one non-C spelling a Radiance tool shows
//! (Perl's, in the falsecolor script).
//!
//! glibc converts the exact binary value and rounds it to nearest, ties to even; Rust's
//! `{:.N}` and `{:.Ne}` do the same, so the digits come from Rust's formatter (or, for
//! `%g` and `%e` of up to 15 significant digits, from the value scaled by a power of ten
//! when that provably gives the same digits, which is two to three times faster)
//! and only the layout is C's: the exponent as `e+05`, `%g`'s choice of style and its
//! dropped zeros, `inf`/`nan` with the sign bit printed (`-nan`), and the field width.
//!
//! Everything writes into a caller's buffer ([`Sink`]: `String`, `Vec<u8>`, or any
//! `fmt::Write` through [`Spec::show`]) without allocating, up to 96 characters of digits;
//! the `fmt_*` functions return a `String` for convenience.
//!
//! ```
//! use rad_cli::cfmt::{self, Spec};
//! assert_eq!(cfmt::fmt_g(1234567.0, 6), "1.23457e+06");
//! assert_eq!(cfmt::fmt_e(-0.00012345, 3), "-1.234e-04");
//! let mut line = Vec::new();
//! Spec::e(3).width(15).write(&mut line, 0.5);
//! assert_eq!(line, b"      5.000e-01");
//! assert_eq!(format!("[{}]", Spec::parse("%-8.3f").unwrap().show(2.0)), "[2.000   ]");
//! ```

use std::fmt::{self, Write as _};

/// Where formatted numbers go: text appended at the end.
pub trait Sink {
    fn put(&mut self, s: &str);

    /// Append ASCII digits (all this module passes; the default writes any other byte
    /// as `?`).
    fn put_digits(&mut self, digits: &[u8]) {
        for &d in digits {
            self.put(
                DIGIT
                    .get(d.wrapping_sub(b'0') as usize)
                    .copied()
                    .unwrap_or("?"),
            );
        }
    }
}

const DIGIT: [&str; 10] = ["0", "1", "2", "3", "4", "5", "6", "7", "8", "9"];

impl Sink for String {
    fn put(&mut self, s: &str) {
        self.push_str(s);
    }

    fn put_digits(&mut self, digits: &[u8]) {
        self.extend(
            digits
                .iter()
                .map(|&d| if d.is_ascii() { char::from(d) } else { '?' }),
        );
    }
}

impl Sink for Vec<u8> {
    fn put(&mut self, s: &str) {
        self.extend_from_slice(s.as_bytes());
    }

    fn put_digits(&mut self, digits: &[u8]) {
        self.extend_from_slice(digits);
    }
}

/// The conversion letter, without its case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Conv {
    /// `%f`: fixed point.
    Fixed,
    /// `%e`: one digit, point, digits, exponent.
    Exp,
    /// `%g`: `%e` or `%f` by C's rule, trailing zeros dropped.
    General,
}

/// One printf conversion: `%[flags][width][.precision](f|F|e|E|g|G)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spec {
    pub conv: Conv,
    /// `F E G`: `INF`, `NAN`, `E+05`.
    pub upper: bool,
    /// `-`: left-justify in the field.
    pub left: bool,
    /// `+`: a sign even for positive values.
    pub plus: bool,
    /// space: a blank where a positive value has no sign.
    pub space: bool,
    /// `0`: pad with zeros after the sign (not for `inf`/`nan`, nor with `-`).
    pub zero: bool,
    /// `#`: always a point; `%g` keeps its trailing zeros.
    pub alt: bool,
    /// Minimum field width (0: none).
    pub width: usize,
    /// `None`: printf's default of 6.
    pub precision: Option<usize>,
}

impl Spec {
    const fn plain(conv: Conv, precision: usize) -> Spec {
        Spec {
            conv,
            upper: false,
            left: false,
            plus: false,
            space: false,
            zero: false,
            alt: false,
            width: 0,
            precision: Some(precision),
        }
    }

    /// `%.{precision}f`
    pub const fn f(precision: usize) -> Spec {
        Spec::plain(Conv::Fixed, precision)
    }

    /// `%.{precision}e`
    pub const fn e(precision: usize) -> Spec {
        Spec::plain(Conv::Exp, precision)
    }

    /// `%.{precision}g`
    pub const fn g(precision: usize) -> Spec {
        Spec::plain(Conv::General, precision)
    }

    /// The same conversion in a field of `width` characters, right-justified.
    pub const fn width(mut self, width: usize) -> Spec {
        self.width = width;
        self
    }

    /// The same conversion left-justified (`%-...`) when `left` is true.
    pub const fn left(mut self, left: bool) -> Spec {
        self.left = left;
        self
    }

    /// Read a whole printf conversion such as `%-+12.5e` or `%g` (no length modifier,
    /// no `*`); `None` for anything else.
    pub fn parse(s: &str) -> Option<Spec> {
        let b = s.as_bytes();
        let mut spec = Spec::g(6);
        spec.precision = None;
        let mut i = 1;
        if b.first() != Some(&b'%') {
            return None;
        }
        while let Some(&c) = b.get(i) {
            match c {
                b'-' => spec.left = true,
                b'+' => spec.plus = true,
                b' ' => spec.space = true,
                b'0' => spec.zero = true,
                b'#' => spec.alt = true,
                _ => break,
            }
            i += 1;
        }
        // A number of digits (none: 0); `None` if it does not fit.
        let digits = |i: &mut usize| -> Option<usize> {
            let start = *i;
            while b.get(*i).is_some_and(u8::is_ascii_digit) {
                *i += 1;
            }
            if start == *i {
                Some(0)
            } else {
                s[start..*i].parse().ok()
            }
        };
        spec.width = digits(&mut i)?;
        if b.get(i) == Some(&b'.') {
            i += 1;
            // C: a point with no digits is precision 0.
            spec.precision = Some(digits(&mut i)?);
        }
        let (conv, upper) = match b.get(i)? {
            b'f' => (Conv::Fixed, false),
            b'F' => (Conv::Fixed, true),
            b'e' => (Conv::Exp, false),
            b'E' => (Conv::Exp, true),
            b'g' => (Conv::General, false),
            b'G' => (Conv::General, true),
            _ => return None,
        };
        if i + 1 != b.len() {
            return None;
        }
        spec.conv = conv;
        spec.upper = upper;
        Some(spec)
    }

    /// Append `x` converted by this spec to `out`, as glibc's printf prints it.
    pub fn write<S: Sink + ?Sized>(&self, out: &mut S, x: f64) {
        let sign = if x.is_sign_negative() {
            "-"
        } else if self.plus {
            "+"
        } else if self.space {
            " "
        } else {
            ""
        };
        if self.width == 0 {
            out.put(sign);
            self.body(out, x);
            return;
        }
        let mut body = Scratch::new();
        self.body(&mut body, x);
        let text = body.as_str();
        let pad = self.width.saturating_sub(sign.len() + text.len());
        if pad == 0 {
            out.put(sign);
            out.put(text);
        } else if self.left {
            out.put(sign);
            out.put(text);
            put_repeated(out, ' ', pad);
        } else if self.zero && x.is_finite() {
            out.put(sign);
            put_repeated(out, '0', pad);
            out.put(text);
        } else {
            put_repeated(out, ' ', pad);
            out.put(sign);
            out.put(text);
        }
    }

    /// The conversion of `|x|`, without sign and padding.
    fn body<S: Sink + ?Sized>(&self, out: &mut S, x: f64) {
        if !x.is_finite() {
            out.put(match (x.is_nan(), self.upper) {
                (true, false) => "nan",
                (true, true) => "NAN",
                (false, false) => "inf",
                (false, true) => "INF",
            });
            return;
        }
        let a = x.abs();
        let prec = self.precision.unwrap_or(6);
        match self.conv {
            Conv::Fixed => {
                let _ = write!(Through(out), "{a:.prec$}");
                if self.alt && prec == 0 {
                    out.put(".");
                }
            }
            Conv::Exp => {
                let mut fast = [0u8; 17];
                if let Some(x) = fast_digits(a, prec.saturating_add(1), &mut fast) {
                    out.put_digits(&fast[..1]);
                    if prec > 0 || self.alt {
                        out.put(".");
                    }
                    out.put_digits(&fast[1..prec + 1]);
                    push_exponent(out, x, self.upper);
                    return;
                }
                let mut body = Scratch::new();
                let _ = write!(body, "{a:.prec$e}");
                c_exponent(&mut body, self.alt && prec == 0, self.upper);
                out.put(body.as_str());
            }
            Conv::General => general(out, a, prec.max(1), self.alt, self.upper),
        }
    }

    /// `x` converted by this spec, as a new `String`.
    pub fn format(&self, x: f64) -> String {
        let mut s = String::new();
        self.write(&mut s, x);
        s
    }

    /// `x` converted by this spec, for `write!`/`format!` without an intermediate `String`.
    pub fn show(self, x: f64) -> Shown {
        Shown { spec: self, x }
    }
}

/// A [`Sink`] seen as `fmt::Write`, for Rust's own digit conversions.
struct Through<'a, S: Sink + ?Sized>(&'a mut S);

impl<S: Sink + ?Sized> fmt::Write for Through<'_, S> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0.put(s);
        Ok(())
    }
}

/// A number with its conversion, printed by `Display` (see [`Spec::show`]).
#[derive(Debug, Clone, Copy)]
pub struct Shown {
    spec: Spec,
    x: f64,
}

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        struct ToFormatter<'a, 'b> {
            f: &'a mut fmt::Formatter<'b>,
            result: fmt::Result,
        }
        impl Sink for ToFormatter<'_, '_> {
            fn put(&mut self, s: &str) {
                if self.result.is_ok() {
                    self.result = self.f.write_str(s);
                }
            }
        }
        let mut through = ToFormatter { f, result: Ok(()) };
        self.spec.write(&mut through, self.x);
        through.result
    }
}

/// Append `printf("%.{prec}f", x)`.
pub fn write_f<S: Sink + ?Sized>(out: &mut S, x: f64, prec: usize) {
    Spec::f(prec).write(out, x);
}

/// Append `printf("%.{prec}e", x)`.
pub fn write_e<S: Sink + ?Sized>(out: &mut S, x: f64, prec: usize) {
    Spec::e(prec).write(out, x);
}

/// Append `printf("%.{prec}g", x)`.
pub fn write_g<S: Sink + ?Sized>(out: &mut S, x: f64, prec: usize) {
    Spec::g(prec).write(out, x);
}

/// `printf("%.{prec}f", x)`
pub fn fmt_f(x: f64, prec: usize) -> String {
    Spec::f(prec).format(x)
}

/// `printf("%.{prec}e", x)`
pub fn fmt_e(x: f64, prec: usize) -> String {
    Spec::e(prec).format(x)
}

/// `printf("%.{prec}g", x)`
pub fn fmt_g(x: f64, prec: usize) -> String {
    Spec::g(prec).format(x)
}

/// Append Perl's `sprintf("%.{prec}g", x)`: C's digits, but infinities and NaNs spelt
/// `Inf`, `-Inf` and `NaN` (any sign), as Perl 5.22 and later print them. Radiance's
/// falsecolor is a Perl script: this is how it passes numbers between its stages.
pub fn write_perl_g<S: Sink + ?Sized>(out: &mut S, x: f64, prec: usize) {
    if x.is_nan() {
        out.put("NaN");
    } else if x.is_infinite() {
        out.put(if x < 0.0 { "-Inf" } else { "Inf" });
    } else {
        write_g(out, x, prec);
    }
}

/// Perl's stringification of a number (`"$x"`, which is `%.15g` with Perl's spelling of
/// infinities and NaNs; see [`write_perl_g`]), as Radiance's falsecolor script uses it.
pub fn perl_number(x: f64) -> String {
    let mut s = String::new();
    write_perl_g(&mut s, x, 15);
    s
}

fn put_repeated<S: Sink + ?Sized>(out: &mut S, c: char, n: usize) {
    const SPACES: &str = "                                ";
    const ZEROS: &str = "00000000000000000000000000000000";
    let run = if c == '0' { ZEROS } else { SPACES };
    let mut left = n;
    while left > 0 {
        let k = left.min(run.len());
        out.put(&run[..k]);
        left -= k;
    }
}

/// Text built on the stack; only a conversion longer than the inline buffer (a huge
/// precision, or `%f` of a huge value) moves to the heap.
struct Scratch {
    inline: [u8; 96],
    len: usize,
    spill: String,
}

impl Scratch {
    fn new() -> Scratch {
        Scratch {
            inline: [0; 96],
            len: 0,
            spill: String::new(),
        }
    }

    fn push_str(&mut self, s: &str) {
        if self.spill.is_empty() {
            let end = self.len + s.len();
            if end <= self.inline.len() {
                self.inline[self.len..end].copy_from_slice(s.as_bytes());
                self.len = end;
                return;
            }
            let mut spill = String::with_capacity(end.max(2 * self.inline.len()));
            spill.push_str(self.inline_str());
            self.spill = spill;
        }
        self.spill.push_str(s);
    }

    fn inline_str(&self) -> &str {
        // Filled only from `&str`s cut at their ends, so always valid.
        std::str::from_utf8(&self.inline[..self.len]).unwrap_or("")
    }

    fn as_str(&self) -> &str {
        if self.spill.is_empty() {
            self.inline_str()
        } else {
            &self.spill
        }
    }

    fn truncate(&mut self, n: usize) {
        if self.spill.is_empty() {
            self.len = self.len.min(n);
        } else {
            self.spill.truncate(n);
        }
    }
}

impl Sink for Scratch {
    fn put(&mut self, s: &str) {
        self.push_str(s);
    }

    fn put_digits(&mut self, digits: &[u8]) {
        self.push_str(std::str::from_utf8(digits).unwrap_or("?"));
    }
}

impl fmt::Write for Scratch {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.push_str(s);
        Ok(())
    }
}

/// Rewrite Rust's exponent (`1.5e-7`, `1.5e7`) at the end of `s` as C's (`1.5e-07`,
/// `1.5e+07`), with a point before it when `point` (`%#.0e`).
fn c_exponent(s: &mut Scratch, point: bool, upper: bool) {
    let Some(epos) = s.as_str().rfind('e') else {
        return;
    };
    let exp: i32 = s.as_str()[epos + 1..].parse().unwrap_or(0);
    s.truncate(epos);
    if point {
        s.push_str(".");
    }
    push_exponent(s, exp, upper);
}

fn push_exponent<S: Sink + ?Sized>(s: &mut S, exp: i32, upper: bool) {
    s.put(match (upper, exp < 0) {
        (false, false) => "e+",
        (false, true) => "e-",
        (true, false) => "E+",
        (true, true) => "E-",
    });
    let a = exp.unsigned_abs();
    if a < 10 {
        s.put("0");
    }
    let _ = write!(Through(s), "{a}");
}

/// `%.{p}g` of `a >= 0` (finite, `p >= 1`) into `out`: C99's rule on the exponent X of
/// the value rounded to p digits: `%e` style if X < -4 or X >= p, else `%f` style with
/// p - 1 - X decimals; then, without `#`, trailing zeros and a bare point go.
fn general<S: Sink + ?Sized>(out: &mut S, a: f64, p: usize, alt: bool, upper: bool) {
    let mut fast = [0u8; 17];
    if let Some(x) = fast_digits(a, p, &mut fast) {
        return general_layout(out, a, &fast[..p], x, p, alt, upper);
    }
    let mut exact = Scratch::new();
    let _ = write!(exact, "{:.*e}", p - 1, a);
    let s = exact.as_str();
    let epos = s.rfind('e').unwrap_or(s.len());
    let x = s.get(epos + 1..).and_then(|e| e.parse().ok()).unwrap_or(0);
    // "d.ddd" or "d": the digits without the point.
    let m = &s[..epos];
    let mut digits = Scratch::new();
    digits.push_str(&m[..m.len().min(1)]);
    digits.push_str(m.get(2..).unwrap_or(""));
    general_layout(out, a, digits.as_str().as_bytes(), x, p, alt, upper);
}

/// `%g`'s layout of the p `digits` of `a` rounded, whose decimal exponent is `x`.
fn general_layout<S: Sink + ?Sized>(
    out: &mut S,
    a: f64,
    digits: &[u8],
    x: i32,
    p: usize,
    alt: bool,
    upper: bool,
) {
    // Digits kept: all with `#`, else without trailing zeros (at least one).
    let mut keep = digits.len();
    if !alt {
        while keep > 1 && digits[keep - 1] == b'0' {
            keep -= 1;
        }
    } else if x == p as i32 && a < POW10.get(p).copied().unwrap_or(0.0) {
        // glibc's quirk: when rounding carries a value of fixed style (X = p - 1) up to
        // 10^p and so into the exponential style, `%#g` loses its zeros ("1.e+06" for
        // `%#g` of 999999.5, where C99 asks for "1.00000e+06").
        keep = 1;
    }
    if x < -4 || x >= p as i32 {
        out.put_digits(&digits[..1]);
        if keep > 1 || alt {
            out.put(".");
            out.put_digits(&digits[1..keep]);
        }
        push_exponent(out, x, upper);
    } else if x < 0 {
        out.put("0.");
        put_repeated(out, '0', (-x - 1) as usize);
        out.put_digits(&digits[..keep]);
    } else {
        let int_len = x as usize + 1;
        out.put_digits(&digits[..int_len]);
        if keep > int_len || alt {
            out.put(".");
            out.put_digits(&digits[int_len..keep.max(int_len)]);
        }
    }
}

/// The powers of ten that are doubles exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The p significant digits of `a` and its decimal exponent, without the exact
/// conversion, when that is provably right: `a` is an integer with at most p digits, or
/// p <= 15 and `a` scaled by an exact power of ten to t < 10^p. That one correctly
/// rounded operation is monotonic, and every rounding tie k + 1/2 (and 10^p) is itself
/// a double below 2^52, so t lies on the same side of each as the exact product, or on
/// it; on a tie (within 1e-6, to be safe) the exact conversion decides. `None`: use it.
fn fast_digits(a: f64, p: usize, digits: &mut [u8; 17]) -> Option<i32> {
    if p > 17 {
        return None;
    }
    let fill = |digits: &mut [u8; 17], mut d: u64, n: usize| {
        for i in (0..n).rev() {
            digits[i] = b'0' + (d % 10) as u8;
            d /= 10;
        }
    };
    if a == 0.0 {
        digits[..p].fill(b'0');
        return Some(0);
    }
    // Integers that fit the precision print as themselves (common in rcalc's output).
    if a < 1e17 && a == a.trunc() && a < POW10[p] {
        let d = a as u64;
        let n = (d.ilog10() + 1) as usize;
        fill(digits, d, n);
        digits[n..p].fill(b'0');
        return Some(n as i32 - 1);
    }
    if p > 15 || !(1e-12..1e15).contains(&a) {
        return None;
    }
    // Decimal exponent from the binary one (off by at most one, corrected below).
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let mut x = (f64::from(e2) * std::f64::consts::LOG10_2).floor() as i32;
    let lo = POW10[p - 1];
    let mut t = 0.0;
    for _ in 0..3 {
        let k = p as i32 - 1 - x;
        if k.unsigned_abs() as usize >= POW10.len() {
            return None;
        }
        t = if k >= 0 {
            a * POW10[k as usize]
        } else {
            a / POW10[(-k) as usize]
        };
        if t < lo - 0.5 {
            x -= 1;
        } else if t >= lo * 10.0 {
            x += 1;
        } else {
            break;
        }
    }
    if !(lo - 0.5..lo * 10.0).contains(&t) || (t - t.floor() - 0.5).abs() < 1e-6 {
        return None;
    }
    let mut d = t.round() as u64;
    if d as f64 >= lo * 10.0 {
        d /= 10;
        x += 1;
    }
    fill(digits, d, p);
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(s: &str, x: f64) -> String {
        Spec::parse(s)
            .unwrap_or_else(|| panic!("bad spec {s}"))
            .format(x)
    }

    #[test]
    fn e_format_matches_printf() {
        // Expected strings are what printf("%e"/"%.3e") prints (by hand from C99 7.19.6.1,
        // the ties checked with glibc's printf).
        assert_eq!(fmt_e(1.0, 6), "1.000000e+00");
        assert_eq!(fmt_e(1.665, 6), "1.665000e+00");
        assert_eq!(fmt_e(-2.5e-12, 6), "-2.500000e-12");
        assert_eq!(fmt_e(1e100, 2), "1.00e+100");
        assert_eq!(fmt_e(123456.0, 3), "1.235e+05");
        assert_eq!(fmt_e(-0.00012345, 3), "-1.234e-04");
        assert_eq!(fmt_e(1e-300, 2), "1.00e-300");
        assert_eq!(fmt_e(0.0, 3), "0.000e+00");
        assert_eq!(fmt_e(-0.0, 3), "-0.000e+00");
        assert_eq!(fmt_e(0.125, 3), "1.250e-01");
        assert_eq!(fmt_e(9.9995e-5, 3), "9.999e-05");
        assert_eq!(fmt_e(6.919e6, 3), "6.919e+06");
        assert_eq!(fmt_e(5e-324, 3), "4.941e-324");
        assert_eq!(fmt_e(1e300, 3), "1.000e+300");
        assert_eq!(fmt_e(0.0307006835, 2), "3.07e-02");
        assert_eq!(fmt_e(1.2929, 2), "1.29e+00");
        assert_eq!(fmt_e(2.5, 0), "2e+00");
        assert_eq!(fmt_e(f64::INFINITY, 3), "inf");
        for v in [1.0, 123456.0, -0.00012345, 1e-300, 0.0, 9.9995e10, -7.0] {
            let mut b = Vec::new();
            Spec::e(3).width(15).write(&mut b, v);
            let s = fmt_e(v, 3);
            assert_eq!(b, format!("{s:>15}").into_bytes());
        }
    }

    #[test]
    fn f_format_matches_printf() {
        // glibc printf("%.Nf") output for the same values (ties to even on exact values).
        assert_eq!(fmt_f(0.125, 2), "0.12");
        assert_eq!(fmt_f(0.375, 2), "0.38");
        assert_eq!(fmt_f(-0.04, 1), "-0.0");
        assert_eq!(fmt_f(-0.0, 6), "-0.000000");
        assert_eq!(fmt_f(0.15, 1), "0.1");
        assert_eq!(fmt_f(2.5, 0), "2");
        assert_eq!(fmt_f(f64::NAN, 6), "nan");
        assert_eq!(fmt_f(f64::NEG_INFINITY, 1), "-inf");
        assert_eq!(fmt_f(-f64::NAN, 2), "-nan");
    }

    #[test]
    fn g_format_matches_printf() {
        // Expected strings are glibc printf("%.Ng") output, derived by hand from C99's rule
        // and checked with the reference rcalc (%.9g) and getbbox (%g).
        let g6 = [
            (45.0, "45"),
            (0.5, "0.5"),
            (1234567.0, "1.23457e+06"),
            (0.0001, "0.0001"),
            (0.00001, "1e-05"),
            (-2.5e-7, "-2.5e-07"),
            (999999.5, "1e+06"),
            (100000.0, "100000"),
            (1000000.0, "1e+06"),
            (123456.7, "123457"),
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0 / 3.0, "0.333333"),
            (1e10, "1e+10"),
            (-1e10, "-1e+10"),
            (0.00001234, "1.234e-05"),
            (-2.5, "-2.5"),
            (0.1 + 0.2, "0.3"),
        ];
        for (v, s) in g6 {
            assert_eq!(fmt_g(v, 6), s, "{v:e} %g");
        }
        let g9 = [
            (std::f64::consts::PI, "3.14159265"),
            (1e-5, "1e-05"),
            (123456789012.0, "1.23456789e+11"),
            (0.000123456789, "0.000123456789"),
            (1.0 / 3.0, "0.333333333"),
            (123456789.0, "123456789"),
            (1234567890.0, "1.23456789e+09"),
            (999999999.5, "1e+09"),
            (0.0001, "0.0001"),
            (-f64::NAN, "-nan"),
            (f64::INFINITY, "inf"),
        ];
        for (v, s) in g9 {
            assert_eq!(fmt_g(v, 9), s, "{v:e} %.9g");
        }
        assert_eq!(fmt_g(std::f64::consts::PI, 12), "3.14159265359");
        assert_eq!(fmt_g(123456789012.0, 12), "123456789012");
        assert_eq!(fmt_g(-0.000123456789012345, 12), "-0.000123456789012");
        assert_eq!(fmt_g(9.9999999999995e11, 12), "1e+12");
        assert_eq!(fmt_g(1.5e300, 12), "1.5e+300");
        assert_eq!(fmt_g(0.1234567891, 7), "0.1234568");
        assert_eq!(fmt_g(123456789.0, 7), "1.234568e+08");
        assert_eq!(fmt_g(1.5e-7, 5), "1.5e-07");
        assert_eq!(fmt_g(182.0, 5), "182");
        assert_eq!(fmt_g(2.5, 0), "2");
        assert_eq!(fmt_g(1e20, 15), "1e+20");
        assert_eq!(fmt_g(0.1, 20), "0.10000000000000000555");
    }

    #[test]
    fn flags_and_width_match_printf() {
        // GNU printf(1) output for the same conversions (it shares glibc's printf).
        assert_eq!(spec("%#.0e", 2.5), "2.e+00");
        assert_eq!(spec("%+08.3f", -1.5), "-001.500");
        assert_eq!(spec("%+08.3f", 1.5), "+001.500");
        assert_eq!(spec("%-8g", f64::INFINITY), "inf     ");
        assert_eq!(spec("%08g", f64::NEG_INFINITY), "    -inf");
        assert_eq!(spec("% g", 1.0), " 1");
        assert_eq!(spec("%#g", 1.0), "1.00000");
        assert_eq!(spec("%#.3g", 1e-5), "1.00e-05");
        assert_eq!(spec("%#.1g", 1.0), "1.");
        assert_eq!(spec("%#g", 999999.5), "1.e+06");
        assert_eq!(spec("%#g", 9.9999995), "10.0000");
        assert_eq!(spec("%#.3g", 0.0000099996), "1.00e-05");
        assert_eq!(spec("%#.0f", 3.0), "3.");
        assert_eq!(spec("%G", 1e-10), "1E-10");
        assert_eq!(spec("%E", f64::NAN), "NAN");
        assert_eq!(spec("%9g", 1.5), "      1.5");
        assert_eq!(spec("%18.12g", -0.5), "              -0.5");
        assert_eq!(spec("%-+10.2e", 1.0), "+1.00e+00 ");
        assert_eq!(spec("%.f", 2.6), "3");
        assert_eq!(spec("%f", 1e300).len(), 301 + 7);
        assert_eq!(Spec::parse("%5d"), None);
        assert_eq!(Spec::parse("%5gx"), None);
        assert_eq!(Spec::parse("5g"), None);
        assert_eq!(Spec::parse("%.99999999999999999999999g"), None);
        assert_eq!(format!("{}", Spec::g(3).width(6).show(0.25)), "  0.25");
    }

    #[test]
    fn perl_spelling_of_infinities_and_nans() {
        // perl -e 'print 9**9**9, " ", -9**9**9, " ", -sin(9**9**9)' prints "Inf -Inf NaN".
        assert_eq!(perl_number(f64::INFINITY), "Inf");
        assert_eq!(perl_number(f64::NEG_INFINITY), "-Inf");
        assert_eq!(perl_number(-f64::NAN), "NaN");
        // Values printed by `perl -e 'print 1000*10**((7/8-1)*4)'` and friends.
        assert_eq!(
            perl_number(1000.0 * 10f64.powf((7.0 / 8.0 - 1.0) * 4.0)),
            "316.227766016838"
        );
        assert_eq!(perl_number(875.0), "875");
        assert_eq!(perl_number(237.5), "237.5");
        assert_eq!(perl_number(1e20), "1e+20");
        assert_eq!(perl_number(0.00001234), "1.234e-05");
    }

    /// The straightforward %g: C99's rule applied with two std conversions (fixed style
    /// by `{:.N}`, whose rounding is also exact), to check the single-conversion version.
    fn slow_g(v: f64, p: usize) -> String {
        let strip = |s: &str| {
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s.to_string()
            }
        };
        let e_form = format!("{:.*e}", p - 1, v);
        let (m, e) = e_form.split_once('e').unwrap();
        let exp: i32 = e.parse().unwrap();
        if exp < -4 || exp >= p as i32 {
            let sign = if exp < 0 { '-' } else { '+' };
            format!("{}e{sign}{:02}", strip(m), exp.abs())
        } else {
            strip(&format!("{v:.*}", (p as i32 - 1 - exp) as usize))
        }
    }

    /// %e from Rust's exact `{:.Ne}` with only the exponent rewritten.
    fn slow_e(v: f64, prec: usize) -> String {
        let e_form = format!("{v:.prec$e}");
        let (m, e) = e_form.split_once('e').unwrap();
        let exp: i32 = e.parse().unwrap();
        format!("{m}e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs())
    }

    #[test]
    fn g_and_e_agree_with_conversions_from_std_exact_digits() {
        // Both take their digits from the fast path where it applies (p <= 15).
        // Tolerance zero: every printed digit must agree, for random bit patterns, values
        // of ordinary size, and values built to sit next to a rounding tie of the 9th digit.
        let mut rng = rad_testkit::Xorshift64(0x2545_F491_4F6C_DD1D);
        for i in 0..30_000u64 {
            let x = rng.next_u64();
            let bits = f64::from_bits(x);
            let mant = (x >> 11) as f64 / (1u64 << 53) as f64;
            let mut near_tie = (mant * 10.0) * 10f64.powi((i % 40) as i32 - 15);
            near_tie = (near_tie * 1e4).round() / 1e4 + 5e-10;
            let ordinary = (x % 2_000_000) as f64 / 997.0 - 1000.0;
            let vals = [
                bits,
                ordinary,
                ordinary * 1e-5,
                near_tie,
                -near_tie,
                (x >> 40) as f64,
            ];
            for v in vals {
                if !v.is_finite() {
                    continue;
                }
                for p in [1, 6, 9, 12, 15, 17] {
                    assert_eq!(fmt_g(v, p), slow_g(v, p), "{v:e} %.{p}g");
                    assert_eq!(fmt_e(v, p - 1), slow_e(v, p - 1), "{v:e} %.{}e", p - 1);
                }
            }
        }
    }

    #[test]
    fn long_conversions_spill_to_the_heap_intact() {
        // 0.1 is 0x1.999999999999ap-4: its exact expansion has 55 significant digits (GNU
        // printf(1) prints the same for %.60e, %#.60g and %.60g of that hexadecimal value).
        let exact = "1000000000000000055511151231257827021181583404541015625";
        assert_eq!(fmt_g(0.1, 60), format!("0.{exact}"));
        assert_eq!(fmt_e(0.1, 60), format!("1.{}000000e-01", &exact[1..]));
        assert_eq!(spec("%#.60g", 0.1), format!("0.{exact}00000"));
        assert_eq!(fmt_f(1e22, 2), "10000000000000000000000.00");
        assert_eq!(fmt_g(1e22, 100), "10000000000000000000000");
    }
}
