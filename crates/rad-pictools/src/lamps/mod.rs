//! Radiance's lamp table (lamp.tab; src/common/lamps.c), which `pfilt -t` reads to
//! balance a picture for the colour of its lamps: each line a pattern between any
//! delimiter (matched without regard to case by [`rexpr`], Radiance's grep-style
//! matcher) and either CIE x, y and a lumen depreciation factor, or `(alias)`, the
//! colour of the first earlier entry whose pattern occurs in the alias.
//!
//! Read as lamps.c reads it, so that a table gives 6.0a's colours and 6.0a's messages:
//! lines through `fgets` into 128 bytes (a longer line is read as several), the numbers
//! with `sscanf("%f %f %f")`, xyY to XYZ in float and double as 6.0a's binary computes
//! it, then Radiance's cie_rgb (its XYZ to RGB matrix in float, colours below the gamut
//! desaturated towards grey).
//!
//! ```
//! use rad_pictools::lamps::LampTable;
//! let t = LampTable::parse(b"/warm[- ]white/ .436 .406 .85\n/ww/ (warm white)\n", "my.tab")
//!     .unwrap();
//! assert_eq!(t.find(b"F40 WW"), t.find(b"Warm-White"));
//! assert!(t.find(b"sodium").is_none());
//! ```

pub mod rexpr;

use std::fmt;
use std::io::Read;

use rad_cli::cnum::{is_c_space, strtod};
use rexpr::Pattern;

/// lamps.c's line buffer (`char buf[128]` read with fgets).
const LINE_BUFFER: usize = 128;

/// One entry: its pattern and its colour (an alias holds its target's colour).
#[derive(Debug, Clone)]
struct Lamp {
    pattern: Pattern,
    rgb: [f32; 3],
}

/// The entries of a lamp table in file order (the first match wins).
#[derive(Debug, Clone, Default)]
pub struct LampTable {
    lamps: Vec<Lamp>,
}

/// A line of a lamp table that lamps.c refuses: 6.0a prints the line as read, then
/// `file: what` (Display gives both lines).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LampError {
    /// The piece of the line fgets read (with its newline, if it had one).
    pub line: Vec<u8>,
    /// The table's name as given (`-f`).
    pub file: String,
    /// lamps.c's words: unclosed pattern, bad regular expression, missing lamp
    /// specification, unmatched alias, bad lamp data.
    pub what: &'static str,
}

impl fmt::Display for LampError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // fputs stops at a NUL
        let end = self
            .line
            .iter()
            .position(|&c| c == 0)
            .unwrap_or(self.line.len());
        write!(
            f,
            "{}{}: {}",
            String::from_utf8_lossy(&self.line[..end]),
            self.file,
            self.what
        )
    }
}

impl std::error::Error for LampError {}

impl LampTable {
    /// loadlamps(file): `file` found as Radiance's frlibopen finds it (taken as it is when
    /// absolute or starting with `.`, else in the directories of RAYPATH, see
    /// [`rad_expr::search_path`]). A table that cannot be opened or read is empty (6.0a
    /// then reports the lamp type as unknown).
    pub fn load(file: &str) -> Result<LampTable, LampError> {
        let Some(bytes) = open_on_raypath(file) else {
            return Ok(LampTable::default());
        };
        LampTable::parse(&bytes, file)
    }

    /// Read a table's bytes (`file` is only its name for messages).
    pub fn parse(data: &[u8], file: &str) -> Result<LampTable, LampError> {
        let mut table = LampTable::default();
        // lamps.c's `str`: strcpy'd from each line, so the bytes after a short line's NUL
        // are those of earlier lines (which an empty alias's search runs into)
        let mut str_buf = [0u8; LINE_BUFFER];
        let mut pos = 0;
        while pos < data.len() {
            // fgets: up to 127 bytes, through a newline
            let n = data[pos..]
                .iter()
                .take(LINE_BUFFER - 1)
                .position(|&c| c == b'\n')
                .map(|i| i + 1)
                .unwrap_or((data.len() - pos).min(LINE_BUFFER - 1));
            let line = &data[pos..pos + n];
            pos += n;
            let text_len = line.iter().position(|&c| c == 0).unwrap_or(line.len());
            str_buf[..text_len].copy_from_slice(&line[..text_len]);
            str_buf[text_len] = 0;
            let fail = |what| LampError {
                line: line.to_vec(),
                file: file.to_string(),
                what,
            };
            if let Some(lamp) = table.read_entry(&mut str_buf, text_len).map_err(fail)? {
                table.lamps.push(lamp);
            }
        }
        Ok(table)
    }

    /// One line in `s` (NUL at `len`): None for a blank or comment line.
    fn read_entry(
        &self,
        s: &mut [u8; LINE_BUFFER],
        len: usize,
    ) -> Result<Option<Lamp>, &'static str> {
        let mut p = 0;
        while p < len && is_c_space(s[p]) {
            p += 1;
        }
        if p == len || s[p] == b'#' {
            return Ok(None);
        }
        let delim = s[p];
        let mut q = p + 1;
        while q < len && !(s[q] == delim && s[q - 1] != b'\\') {
            q += 1;
        }
        if q == len {
            return Err("unclosed pattern");
        }
        // lamps.c ends the pattern in place (the byte stays NUL in later lines' buffer)
        s[q] = 0;
        let pattern = Pattern::compile(&s[p + 1..q], true).map_err(|_| "bad regular expression")?;
        let mut r = q + 1;
        while r < len && is_c_space(s[r]) {
            r += 1;
        }
        let c = if r < len { s[r] } else { 0 };
        if !(c.is_ascii_digit() || c == b'.' || c == b'(') {
            return Err("missing lamp specification");
        }
        let rgb = if c == b'(' {
            let start = r + 1;
            let mut e = start;
            while e < len && !(s[e] == b')' && s[e - 1] != b'\\') {
                e += 1;
            }
            s[e] = 0;
            self.find_in(&s[..], start).ok_or("unmatched alias")?
        } else {
            let xyy = scan_three_floats(&s[r..len]).ok_or("bad lamp data")?;
            xyy_to_rgb(xyy)
        };
        Ok(Some(Lamp { pattern, rgb }))
    }

    /// matchlamp: the colour of the first entry whose pattern occurs in `name`.
    pub fn find(&self, name: &[u8]) -> Option<[f32; 3]> {
        let mut buf = name.to_vec();
        buf.push(0);
        self.find_in(&buf, 0)
    }

    /// matchlamp on the NUL-terminated subject at `buf[start]` (see [`Pattern::find_in`]
    /// for the bytes around it that rexpr.c reads).
    pub fn find_in(&self, buf: &[u8], start: usize) -> Option<[f32; 3]> {
        self.lamps
            .iter()
            .find(|l| l.pattern.find_in(buf, start))
            .map(|l| l.rgb)
    }

    /// The number of entries.
    pub fn len(&self) -> usize {
        self.lamps.len()
    }

    /// No entries (6.0a's loadlamps returns 0 then).
    pub fn is_empty(&self) -> bool {
        self.lamps.is_empty()
    }
}

/// frlibopen: the file's bytes, or None when no candidate opens and reads.
fn open_on_raypath(file: &str) -> Option<Vec<u8>> {
    let read = |p: &std::path::Path| -> Option<Vec<u8>> {
        let mut f = std::fs::File::open(p).ok()?;
        let mut v = Vec::new();
        // a directory opens but does not read: fgets finds no line
        let _ = f.read_to_end(&mut v);
        Some(v)
    };
    if file.starts_with('/') || file.starts_with('.') {
        return read(std::path::Path::new(file));
    }
    rad_expr::search_path().iter().find_map(|d| {
        if d.as_os_str().is_empty() {
            read(std::path::Path::new(file))
        } else {
            read(&d.join(file))
        }
    })
}

/// sscanf(s, "%f %f %f") == 3: each number as glibc's scanf reads a float (the longest
/// number strtod takes, rounded once to float).
fn scan_three_floats(s: &[u8]) -> Option<[f32; 3]> {
    let mut v = [0f32; 3];
    let mut pos = 0;
    for x in &mut v {
        let (d, n) = strtod(&s[pos..]);
        if n == 0 {
            return None;
        }
        let word = &s[pos..pos + n];
        // a decimal number is rounded straight to float (not through double)
        *x = std::str::from_utf8(word)
            .ok()
            .and_then(|w| {
                w.trim_start_matches(|c: char| c.is_ascii_whitespace())
                    .parse()
                    .ok()
            })
            .unwrap_or(d as f32);
        pos += n;
    }
    Some(v)
}

/// Radiance's XYZ to RGB matrix for its standard primaries and equal-energy white
/// (color.h's xyz2rgbmat, computed in double from the chromaticities, stored as float).
pub fn xyz_to_rgb_matrix() -> [[f32; 3]; 3] {
    let (xr, yr, xg, yg, xb, yb) = (0.640f64, 0.330, 0.290, 0.600, 0.150, 0.060);
    let (xw, yw) = (1.0 / 3.0, 1.0 / 3.0);
    let crd = (1.0 / yw) * (xw * (yg - yb) - yw * (xg - xb) + xg * yb - xb * yg);
    let cgd = (1.0 / yw) * (xw * (yb - yr) - yw * (xb - xr) - xr * yb + xb * yr);
    let cbd = (1.0 / yw) * (xw * (yr - yg) - yw * (xr - xg) + xr * yg - xg * yr);
    let m = [
        [
            (yg - yb - xb * yg + yb * xg) / crd,
            (xb - xg - xb * yg + xg * yb) / crd,
            (xg * yb - xb * yg) / crd,
        ],
        [
            (yb - yr - yb * xr + yr * xb) / cgd,
            (xr - xb - xr * yb + xb * yr) / cgd,
            (xb * yr - xr * yb) / cgd,
        ],
        [
            (yr - yg - yr * xg + yg * xr) / cbd,
            (xg - xr - xg * yr + xr * yg) / cbd,
            (xr * yg - xg * yr) / cbd,
        ],
    ];
    m.map(|row| row.map(|v| v as f32))
}

/// lamps.c's conversion of x, y and the depreciation factor (as Y) to RGB: XYZ as 6.0a's
/// binary computes it (X = x/y*Y in float, Z = Y*(1/y - 1) - X in double), then cie_rgb.
pub fn xyy_to_rgb([x, y, m]: [f32; 3]) -> [f32; 3] {
    let cy = m;
    let cx = (x / y) * cy;
    let cz = ((1.0 / y as f64 - 1.0) * cy as f64 - cx as f64) as f32;
    cie_rgb([cx, cy, cz])
}

/// Radiance's cie_rgb: colortrans by [`xyz_to_rgb_matrix`] in float, then clipgamut
/// with the lower bound only (black to white cube): a negative channel desaturates the
/// colour towards the grey of its Y until it is 0, a negative Y gives black.
pub fn cie_rgb(xyz: [f32; 3]) -> [f32; 3] {
    let m = xyz_to_rgb_matrix();
    let mut rgb = m.map(|r| r[0] * xyz[0] + r[1] * xyz[1] + r[2] * xyz[2]);
    let brt = xyz[1] as f64;
    if brt < 0.0 {
        return [0.0; 3];
    }
    // the equivalent grey v*upper + (1-v)*lower with lower 0 and upper 1, as float
    let grey = brt as f32;
    let mut vv = 1.0f64;
    let mut clipped = false;
    for &c in &rgb {
        if c < 0.0 {
            // float operands: C computes the ratio in float, then widens it
            let v = ((0.0f32 - grey) / (c - grey)) as f64;
            if v < vv {
                vv = v;
            }
            clipped = true;
        }
    }
    if clipped {
        for c in &mut rgb {
            *c = (vv * *c as f64 + (1.0 - vv) * grey as f64) as f32;
        }
    }
    rgb
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrix_is_the_one_in_the_reference_binary() {
        // xyz2rgbmat's nine floats as stored in 6.0a's pfilt binary (objdump -s of its
        // .data at the address cie_rgb passes to colortrans)
        let want: [u32; 9] = [
            0x40242e16, 0xbf955b54, 0xbecc035f, 0xbf82d471, 0x3ffd387f, 0x3d337e3b, 0x3d990918,
            0xbe80fe39, 0x3f96aefd,
        ];
        let got: Vec<u32> = xyz_to_rgb_matrix()
            .iter()
            .flatten()
            .map(|v| v.to_bits())
            .collect();
        assert_eq!(got, want);
    }

    #[test]
    fn long_lines_are_read_in_pieces_of_127_bytes() {
        // lamps.c's fgets into 128 bytes: the rest of a long line is another entry
        let mut line = b"/a/ .3 .3 1".to_vec();
        line.resize(127, b' ');
        line.extend_from_slice(b"xyz\n");
        let e = LampTable::parse(&line, "t.tab").unwrap_err();
        assert_eq!(e.what, "unclosed pattern");
        assert_eq!(e.line, b"xyz\n");
    }

    #[test]
    fn messages_are_lamps_c_words() {
        let what = |t: &[u8]| LampTable::parse(t, "t.tab").unwrap_err().what;
        assert_eq!(what(b"/abc .3 .3 1\n"), "unclosed pattern");
        assert_eq!(what(b"/a[bc/ .3 .3 1\n"), "bad regular expression");
        assert_eq!(what(b"/abc/ -.3 .3 1\n"), "missing lamp specification");
        assert_eq!(what(b"/abc/\n"), "missing lamp specification");
        assert_eq!(what(b"/abc/ (nothing)\n"), "unmatched alias");
        assert_eq!(what(b"/abc/ .3 .3\n"), "bad lamp data");
        let e = LampTable::parse(b"# c\n\n/abc/ .3 x 1\n", "t.tab").unwrap_err();
        assert_eq!(e.to_string(), "/abc/ .3 x 1\nt.tab: bad lamp data");
    }
}
