//! Radiance's `radcompare` (src/util/radcompare.c): decide whether two Radiance files
//! differ significantly -- header variables, then pictures pixel by pixel (mean and
//! largest primary, relative or absolute, with a per-value and an RMS limit), text
//! files word by word, float/double data value by value, anything else byte by byte.
//! Also the picture reduction test/renders/Makefile applies before comparing renders
//! (`pfilt -1 -r 1 -x 128 -y 128 -pa 1`, [`pfilt_gauss`]).

use crate::color::rgbe_to_float;
use crate::headerio::big_endian_value;
use crate::picture::Picture;
use crate::resolution::Resolution;
use crate::scanline::{decode_scanline_with, Planes};
// radcompare prints its numbers with C's `%.Ng`.
use rad_cli::cfmt::fmt_g as g;
use rad_cli::cnum;

mod files;
mod header;
mod reduce;
mod run;

pub use reduce::{pfilt_gauss, pfilt_output_size, reduce_box};
pub use run::{run, RunResult};

/// How much radcompare says (-s, -w, default, -v).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Report {
    Quiet,
    Errors,
    Warnings,
    Verbose,
}

/// Comparison limits, with radcompare's defaults.
#[derive(Debug, Clone)]
pub struct Limits {
    /// -rel: values below this are compared absolutely; positive means relative
    /// differences (default 1e-5).
    pub rel_min: f64,
    /// -rms: limit on the RMS of all differences (default 0.01).
    pub rms_lim: f64,
    /// -max: limit on any one difference if non-negative (default 0.25).
    pub max_lim: f64,
    pub report: Report,
    /// -h: ignore header differences.
    pub ignore_header: bool,
    /// -n: a backslash before a newline joins text lines.
    pub escape_newlines: bool,
    /// -c#: comment character of text files.
    pub comment: Option<u8>,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            rel_min: 1e-5,
            rms_lim: 0.01,
            max_lim: 0.25,
            report: Report::Warnings,
            ignore_header: false,
            escape_newlines: false,
            comment: None,
        }
    }
}

/// The running state of one comparison: the differences seen and the messages printed.
#[derive(Debug, Clone)]
pub struct Comparer {
    pub limits: Limits,
    pub diff2sum: f64,
    pub nsum: u64,
    /// The largest (relative) difference checked so far, refused or not: with a negative
    /// -max (no limit) and every value checked, radcompare's worst case for a report.
    pub max_diff: f64,
    /// What radcompare prints on standard output, in order.
    pub messages: String,
    progname: String,
}

impl Comparer {
    pub fn new(limits: Limits) -> Comparer {
        Comparer {
            limits,
            diff2sum: 0.0,
            nsum: 0,
            max_diff: 0.0,
            messages: String::new(),
            progname: "radcompare".into(),
        }
    }

    fn say(&mut self, s: &str) {
        if self.limits.report != Report::Quiet {
            self.messages.push_str(s);
        }
    }

    /// radcompare's `real_check`: false if the (relative) difference exceeds -max.
    pub fn real_check(&mut self, r1: f64, r2: f64) -> bool {
        let mut diff2 = (r1 - r2) * (r1 - r2);
        let l = &self.limits;
        if l.rel_min > 0.0 {
            let mut av2 = 0.25 * (r1 * r1 + 2. * (r1 * r2).abs() + r2 * r2);
            if av2 < l.rel_min * l.rel_min {
                av2 = l.rel_min * l.rel_min;
            }
            diff2 /= av2;
        }
        self.max_diff = self.max_diff.max(diff2.sqrt());
        if l.max_lim >= 0.0 && diff2 > l.max_lim * l.max_lim {
            let rel = if l.rel_min > 0.0 { "relative " } else { "" };
            let m = format!(
                "{}: {rel}difference between {} and {} exceeds epsilon of {}\n",
                self.progname,
                g(r1, 8),
                g(r2, 8),
                g(l.max_lim, 8)
            );
            self.say(&m);
            return false;
        }
        self.diff2sum += diff2;
        self.nsum += 1;
        true
    }

    /// radcompare's `color_check`: the mean of the primaries, then the largest primary
    /// of the first colour.
    pub fn color_check(&mut self, c1: [f32; 3], c2: [f32; 3]) -> bool {
        // C sums the float components in float, then scales in double.
        let m1 = (c1[0] + c1[1] + c1[2]) as f64 * (1. / 3.);
        let m2 = (c2[0] + c2[1] + c2[2]) as f64 * (1. / 3.);
        if !self.real_check(m1, m2) {
            return false;
        }
        let mut p = if c1[1] > c1[0] { 1 } else { 0 };
        if c1[2] > c1[p] {
            p = 2;
        }
        self.real_check(c1[p] as f64, c2[p] as f64)
    }

    /// The RMS of the differences accepted so far (0 when none).
    pub fn rms(&self) -> f64 {
        if self.nsum == 0 {
            0.0
        } else {
            (self.diff2sum / self.nsum as f64).sqrt()
        }
    }

    /// radcompare's `good_RMS`, naming the two inputs.
    pub fn good_rms(&mut self, f1: &str, f2: &str) -> bool {
        if self.nsum == 0 {
            return true;
        }
        let rms = (self.diff2sum / self.nsum as f64).sqrt();
        let rel = if self.limits.rel_min > 0.0 {
            "relative "
        } else {
            ""
        };
        if self.diff2sum / self.nsum as f64 > self.limits.rms_lim * self.limits.rms_lim {
            let m = format!(
                "{}: {rel}RMS difference between '{f1}' and '{f2}' of {} exceeds limit of {}\n",
                self.progname,
                g(rms, 5),
                g(self.limits.rms_lim, 5)
            );
            self.say(&m);
            return false;
        }
        if self.limits.report >= Report::Verbose {
            let m = format!(
                "{}: {rel}RMS difference of reals in '{f1}' and '{f2}' is {}\n",
                self.progname,
                g(rms, 5)
            );
            self.say(&m);
        }
        true
    }

    /// Compare two decoded pictures pixel by pixel (top row first) as radcompare's
    /// `compare_hdr` does, including the final RMS check.
    pub fn compare_pictures(&mut self, a: &Picture, b: &Picture, f1: &str, f2: &str) -> bool {
        if (a.width, a.height) != (b.width, b.height) {
            let m = format!(
                "{}: HDR images '{f1}' and '{f2}' are different sizes\n",
                self.progname
            );
            self.say(&m);
            return false;
        }
        for y in 0..a.height {
            for x in 0..a.width {
                let (p, q) = (a.get(x, y), b.get(x, y));
                if !self.color_check(p, q) {
                    self.pixel_differs(y, x, p, q, f1, f2);
                    return false;
                }
            }
        }
        self.good_rms(f1, f2)
    }

    fn pixel_differs(&mut self, y: usize, x: usize, p: [f32; 3], q: [f32; 3], f1: &str, f2: &str) {
        let m = format!(
            "{}: pixels at scanline {y} offset {x} differ\n",
            self.progname
        );
        self.say(&m);
        if self.limits.report >= Report::Verbose {
            let m = format!(
                "{f1}: (R,G,B)=({},{},{})\n{f2}: (R,G,B)=({},{},{})\n",
                g(p[0] as f64, 6),
                g(p[1] as f64, 6),
                g(p[2] as f64, 6),
                g(q[0] as f64, 6),
                g(q[1] as f64, 6),
                g(q[2] as f64, 6)
            );
            self.say(&m);
        }
    }

    /// radcompare's `equiv_string`: words equal, numbers within the limits.
    pub fn equiv_string(&mut self, s1: &[u8], s2: &[u8]) -> bool {
        let ws = |c: u8| c.is_ascii_whitespace();
        let (mut i, mut j) = (0usize, 0usize);
        let at = |s: &[u8], k: usize| s.get(k).copied().unwrap_or(0);
        while ws(at(s1, i)) {
            i += 1;
        }
        while ws(at(s2, j)) {
            j += 1;
        }
        while at(s1, i) != 0 {
            if at(s2, j) == 0 {
                return false;
            }
            let q = at(s1, i);
            if q == b'\'' || q == b'"' {
                if at(s2, j) != q {
                    return false;
                }
                i += 1;
                j += 1;
                while at(s1, i) != q {
                    if at(s1, i) == 0 || at(s1, i) != at(s2, j) {
                        return false;
                    }
                    i += 1;
                    j += 1;
                }
                i += 1;
                if at(s2, j) != q {
                    return false;
                }
                j += 1;
            } else {
                let (s1s, s2s) = (i, j);
                i = sskip(s1, i);
                j = sskip(s2, j);
                // 0 = string, 1 = integer, 2 = real
                let mut cls = 0;
                if cnum::iskip(&s1[s1s..]).map(|e| s1s + e) == Some(i) {
                    if cnum::iskip(&s2[s2s..]).map(|e| s2s + e) == Some(j) {
                        cls = 1;
                    } else if cnum::fskip(&s2[s2s..]).map(|e| s2s + e) == Some(j) {
                        cls = 2;
                    }
                } else if cnum::fskip(&s1[s1s..]).map(|e| s1s + e) == Some(i) {
                    if cnum::fskip(&s2[s2s..]).map(|e| s2s + e) != Some(j) {
                        return false;
                    }
                    cls = 2;
                }
                if cls == 2 {
                    let a = cnum::atof(&s1[s1s..i]);
                    let b = cnum::atof(&s2[s2s..j]);
                    if !self.real_check(a, b) {
                        return false;
                    }
                } else if s1[s1s..i] != s2[s2s..j] {
                    return false;
                }
            }
            while ws(at(s1, i)) {
                i += 1;
            }
            while ws(at(s2, j)) {
                j += 1;
            }
        }
        at(s2, j) == 0
    }
}

fn sskip(s: &[u8], mut i: usize) -> usize {
    while i < s.len() && s[i].is_ascii_whitespace() {
        i += 1;
    }
    while i < s.len() && s[i] != 0 && !s[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_differences_follow_real_check() {
        // By hand: r1=1, r2=1.1: diff2=0.01, av2=.25*(1+2.2+1.21)=1.1025 -> 0.00907 (< .25^2).
        let mut c = Comparer::new(Limits::default());
        assert!(c.real_check(1.0, 1.1));
        assert!((c.diff2sum - 0.01 / 1.1025).abs() < 1e-15);
        // r1=1, r2=2: diff2=1, av2=.25*(1+4+4)=2.25 -> 0.444 > 0.0625: exceeds.
        assert!(!c.real_check(1.0, 2.0));
        assert_eq!(
            c.messages,
            "radcompare: relative difference between 1 and 2 exceeds epsilon of 0.25\n"
        );
    }

    #[test]
    fn numbers_in_words_compare_by_value() {
        let mut c = Comparer::new(Limits::default());
        assert!(c.equiv_string(b"-vp 1.000001 2 3", b"-vp 1.000002 2 3"));
        assert!(!c.equiv_string(b"-vp 1 2 3", b"-vp 1 2 4"));
        assert!(!c.equiv_string(b"abc 1", b"abd 1"));
        assert!(c.equiv_string(b"'a b' 1e3", b"'a b' 1000.0"));
    }
}
