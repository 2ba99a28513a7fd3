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

/// Radiance lookup.c's string hash permutation (a fixed permutation of 0..256).
const SHUFFLE: [u8; 256] = [
    0, 157, 58, 215, 116, 17, 174, 75, 232, 133, 34, 191, 92, 249, 150, 51, 208, 109, 10, 167, 68,
    225, 126, 27, 184, 85, 242, 143, 44, 201, 102, 3, 160, 61, 218, 119, 20, 177, 78, 235, 136, 37,
    194, 95, 252, 153, 54, 211, 112, 13, 170, 71, 228, 129, 30, 187, 88, 245, 146, 47, 204, 105, 6,
    163, 64, 221, 122, 23, 180, 81, 238, 139, 40, 197, 98, 255, 156, 57, 214, 115, 16, 173, 74,
    231, 132, 33, 190, 91, 248, 149, 50, 207, 108, 9, 166, 67, 224, 125, 26, 183, 84, 241, 142, 43,
    200, 101, 2, 159, 60, 217, 118, 19, 176, 77, 234, 135, 36, 193, 94, 251, 152, 53, 210, 111, 12,
    169, 70, 227, 128, 29, 186, 87, 244, 145, 46, 203, 104, 5, 162, 63, 220, 121, 22, 179, 80, 237,
    138, 39, 196, 97, 254, 155, 56, 213, 114, 15, 172, 73, 230, 131, 32, 189, 90, 247, 148, 49,
    206, 107, 8, 165, 66, 223, 124, 25, 182, 83, 240, 141, 42, 199, 100, 1, 158, 59, 216, 117, 18,
    175, 76, 233, 134, 35, 192, 93, 250, 151, 52, 209, 110, 11, 168, 69, 226, 127, 28, 185, 86,
    243, 144, 45, 202, 103, 4, 161, 62, 219, 120, 21, 178, 79, 236, 137, 38, 195, 96, 253, 154, 55,
    212, 113, 14, 171, 72, 229, 130, 31, 188, 89, 246, 147, 48, 205, 106, 7, 164, 65, 222, 123, 24,
    181, 82, 239, 140, 41, 198, 99,
];

/// The hash table radcompare keeps header variables in (Radiance's lookup.c): what
/// matters here is its iteration order, which decides which difference is reported.
#[derive(Debug, Clone, Default)]
struct VarTable {
    slots: Vec<Option<(u64, String, String)>>,
}

fn lu_shash(s: &str) -> u64 {
    let mut h: u64 = 0;
    let mut i: u32 = 0;
    for &c in s.as_bytes() {
        i += 11;
        h ^= (SHUFFLE[c as usize] as u64) << (i & 0xf);
    }
    h
}

fn lu_size(nel: usize) -> usize {
    const SIZES: [usize; 19] = [
        31, 61, 127, 251, 509, 1021, 2039, 4093, 8191, 16381, 32749, 65521, 131071, 262139, 524287,
        1048573, 2097143, 4194301, 8388593,
    ];
    let nel = nel + (nel >> 1);
    SIZES
        .iter()
        .copied()
        .find(|&s| s > nel)
        .unwrap_or(nel * 2 + 1)
}

impl VarTable {
    /// lu_find: the slot holding `key`, or the empty slot where it would go.
    fn find(&mut self, key: &str) -> usize {
        if self.slots.is_empty() {
            self.slots = vec![None; lu_size(1)];
        }
        let h = lu_shash(key);
        loop {
            let tsiz = self.slots.len();
            let mut ndx = (h % tsiz as u64) as usize;
            let mut n = 1;
            for _ in 0..tsiz {
                match &self.slots[ndx] {
                    None => return ndx,
                    Some((hv, k, _)) if *hv == h && k == key => return ndx,
                    _ => {}
                }
                ndx += n;
                if ndx >= tsiz {
                    ndx %= tsiz;
                }
                n += 2;
            }
            // Full: grow and re-insert from the last slot down, as lu_find does.
            let old = std::mem::take(&mut self.slots);
            self.slots = vec![None; lu_size(tsiz + 1)];
            for e in old.into_iter().rev().flatten() {
                let k = e.1.clone();
                let i = self.find(&k);
                self.slots[i] = Some(e);
            }
        }
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.slots
            .iter()
            .flatten()
            .find(|(_, k, _)| k == key)
            .map(|(_, _, v)| v.as_str())
    }

    fn set(&mut self, key: &str, f: impl FnOnce(Option<&str>) -> String) {
        let i = self.find(key);
        let v = f(self.slots[i].as_ref().map(|e| e.2.as_str()));
        self.slots[i] = Some((lu_shash(key), key.to_string(), v));
    }

    /// lu_doall order: from the last slot to the first.
    fn in_order(&self) -> Vec<(String, String)> {
        self.slots
            .iter()
            .rev()
            .flatten()
            .map(|(_, k, v)| (k.clone(), v.clone()))
            .collect()
    }

    fn len(&self) -> usize {
        self.slots.iter().flatten().count()
    }
}

/// Header variables ignored by radcompare.
const IGNORED_KEYS: [&str; 5] = ["SOFTWARE", "CAPDATE", "GMT", "FRAME", "TILED"];

/// What radcompare learns from one input's header.
#[derive(Debug, Clone, Default)]
struct HeaderInfo {
    /// Variables as radcompare's lookup table holds them.
    vars: VarTable,
    /// Header lines counted as radcompare counts them (magic and blank line included).
    lines: usize,
    swap: bool,
    has_header: bool,
    /// Offset of the data after the header.
    data_start: usize,
    id_warning: Option<String>,
}

impl HeaderInfo {
    fn get(&self, k: &str) -> Option<&str> {
        self.vars.get(k)
    }

    /// radcompare's `setheadvar` on one line.
    fn take(&mut self, line: &[u8]) {
        self.lines += 1;
        if !line.first().is_some_and(|c| c.is_ascii_alphabetic()) {
            return;
        }
        if let Some(be) = big_endian_value(line) {
            // Little-endian host: big-endian data must be swapped.
            if be {
                self.swap = true;
            }
            return;
        }
        let text = String::from_utf8_lossy(line);
        let kend = text
            .find(|c: char| c.is_ascii_whitespace() || c == '=')
            .unwrap_or(text.len());
        let key = &text[..kend];
        let rest = text[kend..].trim_start_matches(|c: char| c.is_ascii_whitespace());
        let Some(val) = rest.strip_prefix('=') else {
            return;
        };
        let val = val.trim_start_matches(|c: char| c.is_ascii_whitespace());
        if val.is_empty() || IGNORED_KEYS.contains(&key) {
            return;
        }
        let val = val
            .trim_end_matches(|c: char| c.is_ascii_whitespace())
            .to_string();
        self.vars.set(key, |old| match old {
            // radcompare multiplies exposures, printing the product with %.6e.
            Some(o) if key == "EXPOSURE" => {
                rad_cli::cfmt::fmt_e(cnum::atof(o) * cnum::atof(&val), 6)
            }
            _ => val,
        });
    }
}

/// File types radcompare tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FileType {
    Unknown,
    Text,
    Ascii,
    Rgbe,
    Xyze,
    Float,
    Double,
    Binary,
    Other(&'static str),
}

impl FileType {
    fn name(self) -> &'static str {
        match self {
            FileType::Unknown => "Unrecognized",
            FileType::Text => "TEXT_generic",
            FileType::Ascii => "ascii",
            FileType::Rgbe => "32-bit_rle_rgbe",
            FileType::Xyze => "32-bit_rle_xyze",
            FileType::Float => "float",
            FileType::Double => "double",
            FileType::Binary => "BINARY_unknown",
            FileType::Other(n) => n,
        }
    }

    fn from_format(f: Option<&str>) -> FileType {
        match f {
            Some("ascii") => FileType::Ascii,
            Some("32-bit_rle_rgbe") => FileType::Rgbe,
            Some("32-bit_rle_xyze") => FileType::Xyze,
            Some("float") => FileType::Float,
            Some("double") => FileType::Double,
            Some("Radiance_spectra") => FileType::Other("Radiance_spectra"),
            Some("16-bit_encoded_depth") => FileType::Other("16-bit_encoded_depth"),
            Some("32-bit_encoded_normal") => FileType::Other("32-bit_encoded_normal"),
            Some("BSDF_RBFmesh") => FileType::Other("BSDF_RBFmesh"),
            Some("Radiance_octree") => FileType::Other("Radiance_octree"),
            Some("Radiance_tmesh") => FileType::Other("Radiance_tmesh"),
            Some("8-bit_indexed_name") => FileType::Other("8-bit_indexed_name"),
            Some("16-bit_indexed_name") => FileType::Other("16-bit_indexed_name"),
            Some("24-bit_indexed_name") => FileType::Other("24-bit_indexed_name"),
            _ => FileType::Unknown,
        }
    }
}

/// Outcome of a whole radcompare run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunResult {
    /// 0 no significant difference, 1 different, 2 trouble.
    pub status: u8,
    pub stdout: String,
    pub stderr: String,
}

fn identify(
    name: &str,
    data: &[u8],
    h: &mut HeaderInfo,
    out: &mut String,
    report: Report,
) -> Result<FileType, String> {
    if data.is_empty() {
        if report != Report::Quiet {
            out.push_str(&format!("{name}: unexpected end-of-file\n"));
        }
        return Err(String::new());
    }
    if data.starts_with(b"#?") {
        h.has_header = true;
        let nl = data
            .iter()
            .position(|&c| c == b'\n')
            .map(|p| p + 1)
            .unwrap_or(data.len());
        let id = &data[2..nl.min(2 + 31)];
        h.lines += 1;
        if report >= Report::Warnings && !id.starts_with(b"RADIANCE") {
            h.id_warning = Some(format!(
                "{name}: warning - unexpected header ID: {}",
                String::from_utf8_lossy(id)
            ));
        }
        let mut pos = nl;
        loop {
            let rest = &data[pos..];
            let Some(e) = rest.iter().position(|&c| c == b'\n') else {
                return Err(format!("{name}: unknown error reading header\n"));
            };
            let line = &rest[..=e];
            pos += e + 1;
            if line == b"\n" || line == b"\r\n" {
                break;
            }
            h.take(line);
        }
        h.lines += 1;
        h.data_start = pos;
        return Ok(FileType::from_format(h.get("FORMAT")));
    }
    let probe = &data[..data.len().min(10240)];
    let binary = probe.iter().any(|&c| c == 0 || c > 127);
    Ok(if binary {
        FileType::Binary
    } else {
        FileType::Text
    })
}

/// Decode a picture's scanlines in file order (radcompare compares in file order).
fn file_order_pixels(
    data: &[u8],
    start: usize,
    name: &str,
) -> Result<(Resolution, Vec<[f32; 3]>), String> {
    let (res, mut pos) =
        crate::picture::parse_resolution(data, start, name).map_err(|e| e.to_string())?;
    let mut colrs = Vec::with_capacity((res.xres * res.yres).min(data.len()));
    let mut planes = Planes::default();
    for _ in 0..res.numscans() {
        if decode_scanline_with(data, &mut pos, res.scanlen(), &mut colrs, &mut planes).is_err() {
            break;
        }
    }
    Ok((res, colrs.into_iter().map(rgbe_to_float).collect()))
}

/// Text lines as radcompare's `read_line` returns them.
fn text_lines(data: &[u8], escape_newlines: bool, comment: Option<u8>) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    let mut pos = 0;
    while pos < data.len() {
        let mut line = Vec::new();
        loop {
            let rest = &data[pos..];
            let e = rest
                .iter()
                .position(|&c| c == b'\n')
                .map(|p| p + 1)
                .unwrap_or(rest.len());
            line.extend_from_slice(&rest[..e]);
            pos += e;
            if line.ends_with(b"\r\n") {
                line.truncate(line.len() - 2);
                line.push(b'\n');
            }
            if escape_newlines && line.len() > 1 && line.ends_with(b"\\\n") {
                line.truncate(line.len() - 2);
                line.push(b' ');
                if pos < data.len() {
                    continue;
                }
            }
            break;
        }
        if let Some(cc) = comment {
            let k = line
                .iter()
                .position(|c| !c.is_ascii_whitespace())
                .unwrap_or(line.len());
            if line.get(k) == Some(&cc) {
                line.truncate(k);
                line.push(b'\n');
            }
        }
        out.push(line);
    }
    out
}

fn is_blank(l: &[u8]) -> bool {
    l.iter().all(|c| c.is_ascii_whitespace())
}

/// Run radcompare with `args` (without the program name). Files are read whole ("-"
/// for stdin as the second input, or a lone "-" option for the first).
pub fn run(args: &[String]) -> RunResult {
    let mut lim = Limits::default();
    let usage = || {
        RunResult {
        status: 2,
        stdout: String::new(),
        stderr: "Usage: radcompare [-h][-c#][-s|-w|-v][-rel min_test][-rms epsilon][-max epsilon] reference test\n".into(),
    }
    };
    let mut a = 0;
    let mut first_stdin = false;
    while a < args.len() && args[a].starts_with('-') {
        let b = args[a].as_bytes();
        match b.get(1).copied().unwrap_or(0) {
            b'h' => lim.ignore_header = !lim.ignore_header,
            b'n' => lim.escape_newlines = !lim.escape_newlines,
            b'c' => lim.comment = b.get(2).copied(),
            b's' => lim.report = Report::Quiet,
            b'w' => lim.report = lim.report.min(Report::Errors),
            b'v' => lim.report = Report::Verbose,
            b'm' => {
                a += 1;
                let Some(v) = args.get(a) else { return usage() };
                lim.max_lim = cnum::atof(v);
            }
            b'r' => {
                let which = b.get(2).copied();
                a += 1;
                let Some(v) = args.get(a) else { return usage() };
                match which {
                    Some(b'e') => lim.rel_min = cnum::atof(v),
                    Some(b'm') => lim.rms_lim = cnum::atof(v),
                    _ => return usage(),
                }
            }
            0 => {
                first_stdin = true;
                break;
            }
            _ => return usage(),
        }
        a += 1;
    }
    if a + 2 != args.len() {
        return usage();
    }
    let report = lim.report;
    let mut c = Comparer::new(lim);
    let (n1, n2) = (&args[a], &args[a + 1]);
    if n1 == n2 {
        let mut out = String::new();
        if report >= Report::Warnings {
            out.push_str("radcompare: warning - identical inputs given\n");
        }
        return RunResult {
            status: 0,
            stdout: out,
            stderr: String::new(),
        };
    }
    let read = |n: &str, stdin: bool| -> Result<Vec<u8>, String> {
        if stdin {
            let mut v = Vec::new();
            std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut v)
                .map_err(|_| "<stdin>: cannot open for reading\n".to_string())?;
            Ok(v)
        } else {
            std::fs::read(n).map_err(|_| format!("{n}: cannot open for reading\n"))
        }
    };
    let f1name = if first_stdin {
        "<stdin>".to_string()
    } else {
        n1.clone()
    };
    let second_stdin = n2 == "-";
    let f2name = if second_stdin {
        "<stdin>".to_string()
    } else {
        n2.clone()
    };
    let d1 = match read(n1, first_stdin) {
        Ok(d) => d,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: String::new(),
                stderr: e,
            }
        }
    };
    let d2 = match read(n2, second_stdin) {
        Ok(d) => d,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: String::new(),
                stderr: e,
            }
        }
    };
    let (mut h1, mut h2) = (HeaderInfo::default(), HeaderInfo::default());
    let mut out = String::new();
    let t1 = identify(&f1name, &d1, &mut h1, &mut out, report);
    let t1 = match t1 {
        Ok(t) => t,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: out,
                stderr: e,
            }
        }
    };
    if let Some(w) = h1.id_warning.take() {
        out.push_str(&w);
    }
    let t2 = match identify(&f2name, &d2, &mut h2, &mut out, report) {
        Ok(t) => t,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: out,
                stderr: e,
            }
        }
    };
    if let Some(w) = h2.id_warning.take() {
        out.push_str(&w);
    }
    c.messages = out;
    let done = |c: Comparer, ok: bool| RunResult {
        status: if ok { 0 } else { 1 },
        stdout: c.messages,
        stderr: String::new(),
    };
    if t1 != t2 {
        let m = format!(
            "radcompare: '{f1name}' format is {} and '{f2name}' is {}\n",
            t1.name(),
            t2.name()
        );
        c.say(&m);
        return done(c, false);
    }
    let ignore_header = c.limits.ignore_header || matches!(t1, FileType::Text | FileType::Binary);
    if !ignore_header {
        for (k, v1) in &h1.vars.in_order() {
            match h2.get(k) {
                None => {
                    let m = format!("radcompare: variable '{k}' missing in '{f2name}'\n");
                    c.say(&m);
                    return done(c, false);
                }
                Some(v2) => {
                    if !c.equiv_string(v1.as_bytes(), v2.as_bytes()) {
                        let m = format!("radcompare: header variable '{k}' has different values\n");
                        c.say(&m);
                        if report >= Report::Verbose {
                            let m = format!("{f1name}: {k}={v1}\n{f2name}: {k}={v2}\n");
                            c.say(&m);
                        }
                        return done(c, false);
                    }
                }
            }
        }
        let extra = h2.vars.len().saturating_sub(h1.vars.len());
        if report >= Report::Warnings && extra > 0 {
            let m =
                format!("radcompare: warning - '{f2name}' has {extra} extra header setting(s)\n");
            c.say(&m);
        }
        if report >= Report::Warnings {
            if h1.lines != h2.lines {
                c.say("radcompare: warning - headers are different lengths\n");
            }
            if t1 == FileType::Unknown {
                c.say("radcompare: warning - unrecognized format\n");
            }
        }
    }
    if report >= Report::Verbose {
        let m = format!("radcompare: data format is {}\n", t1.name());
        c.say(&m);
    }
    let ok = match t1 {
        FileType::Rgbe | FileType::Xyze => {
            if report >= Report::Verbose {
                c.say("radcompare: comparing inputs as HDR images\n");
            }
            let p1 = file_order_pixels(&d1, h1.data_start, &f1name);
            let p2 = file_order_pixels(&d2, h2.data_start, &f2name);
            match (p1, p2) {
                (Ok((r1, px1)), Ok((r2, px2))) => {
                    if r1.orient != r2.orient {
                        let m = format!("radcompare: HDR images '{f1name}' and '{f2name}' have different pixel ordering\n");
                        c.say(&m);
                        false
                    } else if (r1.xres, r1.yres) != (r2.xres, r2.yres) {
                        let m = format!("radcompare: HDR images '{f1name}' and '{f2name}' are different sizes\n");
                        c.say(&m);
                        false
                    } else {
                        let len = r1.scanlen();
                        let total = r1.xres * r1.yres;
                        let mut ok = true;
                        for k in 0..total {
                            if k >= px1.len() || k >= px2.len() {
                                c.say("radcompare: unexpected end-of-file\n");
                                ok = false;
                                break;
                            }
                            if !c.color_check(px1[k], px2[k]) {
                                c.pixel_differs(k / len, k % len, px1[k], px2[k], &f1name, &f2name);
                                ok = false;
                                break;
                            }
                        }
                        ok && c.good_rms(&f1name, &f2name)
                    }
                }
                _ => {
                    c.say("radcompare: unexpected end-of-file\n");
                    false
                }
            }
        }
        FileType::Text | FileType::Ascii => {
            if report >= Report::Verbose {
                let mut m = "radcompare: comparing inputs as ASCII text".to_string();
                if c.limits.escape_newlines {
                    m.push_str(", allowing escaped newlines");
                }
                if let Some(cc) = c.limits.comment {
                    m.push_str(&format!(
                        ", ignoring comments starting with '{}'",
                        cc as char
                    ));
                }
                m.push('\n');
                c.say(&m);
            }
            let l1 = text_lines(
                &d1[h1.data_start..],
                c.limits.escape_newlines,
                c.limits.comment,
            );
            let l2 = text_lines(
                &d2[h2.data_start..],
                c.limits.escape_newlines,
                c.limits.comment,
            );
            let (mut n1c, mut n2c) = (h1.lines, h2.lines);
            let mut j = 0;
            let mut ok = true;
            for a1 in &l1 {
                n1c += 1;
                if is_blank(a1) {
                    continue;
                }
                let mut other: Option<&Vec<u8>> = None;
                while j < l2.len() {
                    n2c += 1;
                    j += 1;
                    if !is_blank(&l2[j - 1]) {
                        other = Some(&l2[j - 1]);
                        break;
                    }
                }
                let Some(a2) = other else {
                    let m = format!("{f2name}: unexpected end-of-file\n");
                    c.say(&m);
                    ok = false;
                    break;
                };
                if !c.equiv_string(a1, a2) {
                    let mut m = format!(
                        "radcompare: inputs '{f1name}' and '{f2name}' differ at line {n1c}"
                    );
                    if n1c != n2c {
                        m.push_str(&format!("|{n2c}\n"));
                    } else {
                        m.push('\n');
                    }
                    if report >= Report::Verbose && a1.len() < 256 && a2.len() < 256 {
                        m.push_str("------------- Mismatch -------------\n");
                        m.push_str(&format!("{f1name}@{n1c}:\t{}", String::from_utf8_lossy(a1)));
                        m.push_str(&format!("{f2name}@{n2c}:\t{}", String::from_utf8_lossy(a2)));
                    }
                    c.say(&m);
                    ok = false;
                    break;
                }
            }
            if ok && l2[j..].iter().any(|l| !is_blank(l)) {
                let m = format!("{f1name}: unexpected end-of-file\n");
                c.say(&m);
                ok = false;
            }
            ok && c.good_rms(&f1name, &f2name)
        }
        FileType::Float | FileType::Double => {
            let size = if t1 == FileType::Float { 4 } else { 8 };
            let word = if size == 4 { "float" } else { "double" };
            if report >= Report::Verbose {
                let m = if size == 4 {
                    "radcompare: comparing inputs as 32-bit IEEE floats\n"
                } else {
                    "radcompare: comparing inputs as 64-bit IEEE doubles\n"
                };
                c.say(m);
            }
            let value = |d: &[u8], swap: bool| -> f64 {
                let mut b = d.to_vec();
                if swap {
                    b.reverse();
                }
                if size == 4 {
                    f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64
                } else {
                    let mut a8 = [0u8; 8];
                    a8.copy_from_slice(&b);
                    f64::from_le_bytes(a8)
                }
            };
            let v1: Vec<&[u8]> = d1[h1.data_start..].chunks_exact(size).collect();
            let v2: Vec<&[u8]> = d2[h2.data_start..].chunks_exact(size).collect();
            let mut ok = true;
            for (k, a1) in v1.iter().enumerate() {
                let Some(a2) = v2.get(k) else {
                    c.say("radcompare: unexpected end-of-file\n");
                    ok = false;
                    break;
                };
                if !c.real_check(value(a1, h1.swap), value(a2, h2.swap)) {
                    let n = k + 1;
                    let sfx = ["th", "st", "nd", "rd", "th", "th", "th", "th", "th", "th"][n % 10];
                    let m = format!("radcompare: {n}{sfx} {word} values differ\n");
                    c.say(&m);
                    ok = false;
                    break;
                }
            }
            if ok && v2.len() > v1.len() {
                c.say("radcompare: unexpected end-of-file\n");
                ok = false;
            }
            ok && c.good_rms(&f1name, &f2name)
        }
        FileType::Other(n)
            if n != "Radiance_octree"
                && n != "Radiance_tmesh"
                && n != "BSDF_RBFmesh"
                && !n.contains("indexed") =>
        {
            return RunResult {
                status: 2,
                stdout: c.messages,
                stderr: format!("radcompare: comparison of {n} data is not implemented here\n"),
            };
        }
        _ => {
            if report >= Report::Verbose {
                c.say("radcompare: comparing inputs as binary\n");
            }
            // Byte by byte after the headers; offsets are file positions (ftell).
            let (b1, b2) = (&d1[h1.data_start..], &d2[h2.data_start..]);
            let pos = b1.iter().zip(b2).position(|(x, y)| x != y);
            match pos {
                Some(p) => {
                    let m = format!(
                        "radcompare: binary files '{f1name}' and '{f2name}' differ at byte offset {}|{}\n",
                        h1.data_start + p + 1,
                        h2.data_start + p + 1
                    );
                    c.say(&m);
                    if report >= Report::Verbose {
                        let m = format!(
                            "radcompare: byte in '{f1name}' is 0x{:X}, byte in '{f2name}' is 0x{:X}\n",
                            b1[p], b2[p]
                        );
                        c.say(&m);
                    }
                    false
                }
                None if b1.len() < b2.len() => {
                    let m = format!("{f1name}: unexpected end-of-file\n");
                    c.say(&m);
                    false
                }
                None if b2.len() < b1.len() => {
                    let m = format!("{f2name}: unexpected end-of-file\n");
                    c.say(&m);
                    false
                }
                None => true,
            }
        }
    };
    done(c, ok)
}

/// Shrink a picture to `width` x `height` by averaging the input pixels each output
/// pixel covers (box filter; fractional coverage at the edges is weighted).
pub fn reduce_box(pic: &Picture, width: usize, height: usize) -> Picture {
    let mut out = Picture {
        header: pic.header.clone(),
        width,
        height,
        pixels: vec![[0.0; 3]; width * height],
    };
    if width == 0 || height == 0 || pic.width == 0 || pic.height == 0 {
        return out;
    }
    let sx = pic.width as f64 / width as f64;
    let sy = pic.height as f64 / height as f64;
    for oy in 0..height {
        let (y0, y1) = (oy as f64 * sy, (oy + 1) as f64 * sy);
        for ox in 0..width {
            let (x0, x1) = (ox as f64 * sx, (ox + 1) as f64 * sx);
            let mut acc = [0f64; 3];
            let mut wsum = 0.0;
            let mut y = y0.floor() as usize;
            while (y as f64) < y1 && y < pic.height {
                let wy = (y1.min(y as f64 + 1.0) - y0.max(y as f64)).max(0.0);
                let mut x = x0.floor() as usize;
                while (x as f64) < x1 && x < pic.width {
                    let wx = (x1.min(x as f64 + 1.0) - x0.max(x as f64)).max(0.0);
                    let w = wx * wy;
                    let p = pic.get(x, y);
                    for k in 0..3 {
                        acc[k] += w * p[k] as f64;
                    }
                    wsum += w;
                    x += 1;
                }
                y += 1;
            }
            if wsum > 0.0 {
                out.set(
                    ox,
                    oy,
                    [
                        (acc[0] / wsum) as f32,
                        (acc[1] / wsum) as f32,
                        (acc[2] / wsum) as f32,
                    ],
                );
            }
        }
    }
    out
}

/// Output size of Radiance's `pfilt -x ncols -y nrows [-pa outaspect]` for an input of
/// xres x yres with pixel aspect `inpaspect` (1 for square pixels): the -pa fit of
/// pfilt.c (outaspect <= .01 leaves the size as asked).
pub fn pfilt_output_size(
    xres: usize,
    yres: usize,
    ncols: usize,
    nrows: usize,
    outaspect: f64,
    inpaspect: f64,
) -> (usize, usize) {
    let (mut nc, mut nr) = (ncols as i64, nrows as i64);
    if outaspect > 0.01 {
        let d = inpaspect * yres as f64 / xres as f64 / outaspect;
        if d * nc as f64 > nr as f64 {
            nc = (nr as f64 / d) as i64;
        } else {
            nr = (nc as f64 * d) as i64;
        }
    }
    (nc.max(0) as usize, nr.max(0) as usize)
}

/// Radiance's single-pass Gaussian reduction `pfilt -1 -r rad -x ncols -y nrows`
/// (pf3.c dogauss, float arithmetic as there): each output pixel is the normalised
/// Gaussian-weighted sum of the input pixels within 2 rad output pixels. With
/// `pfilt_output_size(.., 1.0, 1.0)` this is test/renders' `pfilt -1 -r 1 -x 128 -y 128
/// -pa 1` before radcompare. The picture is taken in the standard (-Y +X) order.
pub fn pfilt_gauss(pic: &Picture, ncols: usize, nrows: usize, rad: f64) -> Picture {
    let (xres, yres) = (pic.width, pic.height);
    let mut out = Picture {
        header: pic.header.clone(),
        width: ncols,
        height: nrows,
        pixels: vec![[0.0; 3]; ncols * nrows],
    };
    if ncols == 0 || nrows == 0 || xres == 0 || yres == 0 {
        return out;
    }
    let x_c = ncols as f64 / xres as f64;
    let y_r = nrows as f64 / yres as f64;
    let mut rad = if rad <= 1e-6 { 0.6 } else { rad };
    if nrows >= yres && ncols >= xres {
        rad *= (y_r + x_c) / 2.0;
    }
    const CHECKRAD: f64 = 2.0;
    let xrad = (CHECKRAD * rad / x_c + 1.0) as i64;
    let yrad = (CHECKRAD * rad / y_r + 1.0) as i64;
    // initmask(): the lookup table of exp(-r^2) in steps of 0.05, flat inside d.
    let gtabsiz = (444.0 * CHECKRAD * CHECKRAD) as usize;
    let d = x_c * y_r * 0.25 / (rad * rad);
    let mut table = vec![0f32; gtabsiz];
    table[0] = (-d).exp() as f32;
    for (x, t) in table.iter_mut().enumerate().skip(1) {
        *t = if x as f64 * 0.05 <= d {
            (-d).exp() as f32
        } else {
            (-(x as f64) * 0.05).exp() as f32
        };
    }
    let look = |v: f64| -> f32 {
        let i = (20. * v + 0.5) as usize;
        table.get(i).copied().unwrap_or(0.0)
    };
    // Radiance 6's scalescolor converts the factor to float first.
    for r in 0..nrows {
        let ycent = ((r as f64 + 0.5) * yres as f64 / nrows as f64) as i64;
        for c in 0..ncols {
            let xcent = ((c as f64 + 0.5) * xres as f64 / ncols as f64) as i64;
            let mut wsum = 1e-6f64;
            let mut csum = [0f32; 3];
            for y in (ycent - yrad)..=(ycent + yrad) {
                if y < 0 {
                    continue;
                }
                if y >= yres as i64 {
                    break;
                }
                let dy = (y_r * (y as f64 + 0.5) - (r as f64 + 0.5)) / rad;
                for x in (xcent - xrad)..=(xcent + xrad) {
                    if x < 0 || x >= xres as i64 {
                        continue;
                    }
                    let dx = (x_c * (x as f64 + 0.5) - (c as f64 + 0.5)) / rad;
                    let weight = look(dx * dx + dy * dy);
                    wsum += weight as f64;
                    let p = pic.get(x as usize, y as usize);
                    for k in 0..3 {
                        csum[k] += p[k] * weight;
                    }
                }
            }
            let f = (1.0 / wsum) as f32;
            out.set(c, r, [csum[0] * f, csum[1] * f, csum[2] * f]);
        }
    }
    out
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

    #[test]
    fn box_reduction_averages_covered_pixels() {
        let mut p = Picture::new(4, 2);
        for (i, px) in p.pixels.iter_mut().enumerate() {
            *px = [i as f32; 3];
        }
        // 4x2 -> 2x1: (0+1+4+5)/4 = 2.5 and (2+3+6+7)/4 = 4.5, by hand.
        let r = reduce_box(&p, 2, 1);
        assert_eq!(r.pixels, vec![[2.5; 3], [4.5; 3]]);
        // 4x2 -> 3x1: first pixel covers x in [0, 4/3): (0+4) + (1+5)/3 over 2*(4/3).
        let r = reduce_box(&p, 3, 1);
        assert!((r.pixels[0][0] as f64 - (4.0 + 6.0 / 3.0) / (8.0 / 3.0)).abs() < 1e-6);
    }
}
