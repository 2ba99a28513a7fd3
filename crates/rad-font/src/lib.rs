//! Radiance's polygonal vector fonts (`.fnt` files such as helvet.fnt): reading them as
//! Radiance's font.c getfont() does, and spacing a line of text set in them (font.c's
//! uniftext, squeeztext and proptext), in the same integer arithmetic, so that every tool
//! drawing text with them (rtrace's text patterns, falsecolor's psign legends) places
//! each character where Radiance does.
//!
//! A font file is white-space separated integers, `#` starting a comment to the end of
//! the line: for each glyph its character code (1 to 255), its number of vertices, then
//! that many `x y` pairs in a 0..255 cell, the glyph's closed outline.
//!
//! ```
//! let font = rad_font::Font::parse("65 4  10 10  200 10  200 200  10 200\n", "box.fnt").unwrap();
//! let glyph = font.glyph(b'A').unwrap();
//! assert_eq!((glyph.left, glyph.right), (10, 200));
//! // uniform spacing: every known character one full 255-unit cell
//! let (spacing, width) = font.uniform_spacing(b"AA");
//! assert_eq!((&spacing[..3], width), (&[0, 255, 255][..], 510));
//! ```

use std::path::Path;

/// One glyph: its closed outline in the font's 0..255 cell and its extent.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Glyph {
    /// Outline vertices, `[x, y]`.
    pub vertices: Vec<[u8; 2]>,
    pub left: u8,
    pub right: u8,
    pub top: u8,
    pub bottom: u8,
}

/// A loaded font: glyphs by character code and the mean glyph width.
#[derive(Debug, Clone)]
pub struct Font {
    glyphs: Vec<Option<Glyph>>,
    /// Mean width of the glyphs that have an extent (font.c's `mwidth`).
    pub mwidth: i32,
}

/// A font file that cannot be read or is not what font.c expects. The messages are
/// Radiance's getfont() messages, with the line of the offending word.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FontError {
    #[error("cannot open font file \"{file}\" ({reason})")]
    Open { file: String, reason: String },
    /// `what` is Radiance's wording, e.g. `illegal character (300)`.
    #[error("{what} in font file \"{file}\", line {line}")]
    Syntax {
        file: String,
        line: usize,
        what: String,
    },
}

/// A spacing as font.c stores it: a C `short` (its spacing arrays are `short *`), and its
/// `int` sums wrap as they do in C on the machines Radiance runs on, so that even a huge
/// spacing argument (a text pattern's, times 255) gives Radiance's numbers, not a panic.
#[inline]
fn short(v: i32) -> i32 {
    i32::from(v as i16)
}

/// The longest word fgetval() reads (its 64-byte buffer, terminator included).
const MAX_WORD: usize = 63;

/// Radiance fgetval(fp, 'i', ...) on one word: the integer, or None for a word that is
/// not one (fgetval's 0).
fn int_word(w: &str) -> Option<i32> {
    (w.len() <= MAX_WORD && rad_cli::cnum::isint(w)).then(|| rad_cli::cnum::atoi(w))
}

impl Font {
    /// Read the font file at `path` (found by the caller, e.g. along RAYPATH).
    pub fn read(path: &Path) -> Result<Font, FontError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| FontError::Open {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        Font::parse(&String::from_utf8_lossy(&bytes), &file)
    }

    /// Parse the text of a font file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Font, FontError> {
        let mut words = text.lines().enumerate().flat_map(|(n, l)| {
            let l = l.split('#').next().unwrap_or("");
            l.split_whitespace().map(move |w| (w, n + 1))
        });
        let mut last_line;
        let err = |what: String, line: usize| FontError::Syntax {
            file: file.to_string(),
            line,
            what,
        };
        let mut glyphs: Vec<Option<Glyph>> = vec![None; 256];
        let (mut wsum, mut ngly) = (0i64, 0i64);
        while let Some((w, line)) = words.next() {
            last_line = line;
            let gn = int_word(w).ok_or_else(|| err("non-integer".into(), line))?;
            if !(1..=255).contains(&gn) {
                return Err(err(format!("illegal character ({gn})"), line));
            }
            if glyphs[gn as usize].is_some() {
                return Err(err(format!("duplicate character ({gn})"), line));
            }
            // a missing or non-integer count or vertex is "bad", as fgetval() <= 0 is
            let mut next_int = |what: &str| {
                let wl = words.next();
                if let Some((_, l)) = wl {
                    last_line = l;
                }
                wl.and_then(|(w, _)| int_word(w))
                    .ok_or_else(|| err(format!("{what} character ({gn})"), last_line))
            };
            let nv = next_int("bad # vertices for")?;
            if !(0..=32000).contains(&nv) {
                return Err(err(
                    format!("bad # vertices for character ({gn})"),
                    last_line,
                ));
            }
            let mut g = Glyph {
                vertices: Vec::with_capacity(nv as usize),
                left: 128,
                right: 128,
                top: 128,
                bottom: 128,
            };
            for _ in 0..nv {
                let mut xy = [0u8; 2];
                for c in &mut xy {
                    let v = next_int("bad vertex for")?;
                    if !(0..=255).contains(&v) {
                        return Err(err(format!("bad vertex for character ({gn})"), last_line));
                    }
                    *c = v as u8;
                }
                // font.c follows the limits with if/else-if from 128, so a coordinate
                // below the current minimum is never also compared with the maximum
                if xy[0] < g.left {
                    g.left = xy[0];
                } else if xy[0] > g.right {
                    g.right = xy[0];
                }
                if xy[1] < g.bottom {
                    g.bottom = xy[1];
                } else if xy[1] > g.top {
                    g.top = xy[1];
                }
                g.vertices.push(xy);
            }
            if g.right != g.left && g.top != g.bottom {
                ngly += 1;
                wsum += i64::from(g.right - g.left);
            }
            glyphs[gn as usize] = Some(g);
        }
        let mwidth = if ngly > 0 { (wsum / ngly) as i32 } else { 0 };
        Ok(Font { glyphs, mwidth })
    }

    /// The glyph of character `c`, if the font has one.
    #[inline]
    pub fn glyph(&self, c: u8) -> Option<&Glyph> {
        self.glyphs[c as usize].as_ref()
    }

    /// font.c uniftext(): every character the font has one full cell (255) wide. Returns
    /// the spacing before each character (then after the last, then a spare 0: two more
    /// than characters) and the line width, in font units.
    pub fn uniform_spacing(&self, text: &[u8]) -> (Vec<i32>, i32) {
        let mut sp = vec![0i32; text.len() + 2];
        let mut len = 0i32;
        for (i, &c) in text.iter().enumerate() {
            sp[i + 1] = if self.glyph(c).is_some() { 255 } else { 0 };
            len = len.wrapping_add(sp[i + 1]);
        }
        (sp, len)
    }

    /// font.c squeeztext(): characters packed by their extents with `cis` units between
    /// them (an outline-less glyph, the space, takes the mean width). Returns the spacing
    /// as [`Font::uniform_spacing`] does.
    pub fn squeezed_spacing(&self, text: &[u8], cis: i32) -> (Vec<i32>, i32) {
        let mut sp = vec![0i32; text.len() + 2];
        let len = self.squeeze_into(text, &mut sp, cis);
        (sp, len)
    }

    fn squeeze_into(&self, s: &[u8], sp: &mut [i32], cis: i32) -> i32 {
        let mut len = 0i32;
        let mut k = 0; // index into s
        let mut j = 0; // index into sp
        let next = |k: &mut usize| -> Option<&Glyph> {
            let g = s.get(*k).and_then(|&c| self.glyph(c));
            *k += 1;
            g
        };
        let mut gp = None;
        while k < s.len() {
            gp = next(&mut k);
            if gp.is_some() {
                break;
            }
            sp[j] = 0;
            j += 1;
        }
        let cis = cis / 2;
        sp[j] = short(cis);
        while let Some(g) = gp {
            if !g.vertices.is_empty() {
                sp[j] = short(sp[j].wrapping_add(cis.wrapping_sub(i32::from(g.left))));
                len = len.wrapping_add(sp[j]);
                j += 1;
                sp[j] = short(i32::from(g.right).wrapping_add(cis));
            } else {
                len = len.wrapping_add(sp[j]);
                j += 1;
                sp[j] = self.mwidth;
            }
            gp = None;
            while k < s.len() {
                gp = next(&mut k);
                if gp.is_some() {
                    break;
                }
                len = len.wrapping_add(sp[j]);
                j += 1;
                sp[j] = 0;
            }
        }
        sp[j] = short(sp[j].wrapping_add(cis));
        len.wrapping_add(sp[j])
    }

    /// font.c proptext(): squeezed, then spread so that words align to `mwidth + cis`
    /// per character, tabbing at runs of more than `nsi` spaces. Returns the spacing as
    /// [`Font::uniform_spacing`] does.
    pub fn proportional_spacing(&self, s: &[u8], cis: i32, nsi: usize) -> (Vec<i32>, i32) {
        let mut sp = vec![0i32; s.len() + 2];
        self.squeeze_into(s, &mut sp, cis);
        let mut width = sp[0];
        let mut spi = 1;
        let mut tp = 0;
        let is_glyph = |k: usize| s.get(k).is_some_and(|&c| self.glyph(c).is_some());
        let is_space = |k: usize| {
            s.get(k)
                .and_then(|&c| self.glyph(c))
                .is_some_and(|g| g.vertices.is_empty())
        };
        while tp < s.len() {
            let (mut len, mut alen) = (0i32, 0i32);
            let mut nsp = spi;
            let mut end = tp;
            let mut tab = tp;
            while end < s.len() {
                tab = end + 1;
                alen = alen.wrapping_add(sp[nsp]);
                nsp += 1;
                if is_glyph(end) {
                    while is_space(tab) {
                        alen = alen.wrapping_add(sp[nsp]);
                        nsp += 1;
                        tab += 1;
                    }
                    len = len.wrapping_add((tab - end) as i32);
                }
                if nsi > 0 && tab - end > nsi {
                    break;
                }
                end = tab;
            }
            len = len.wrapping_mul(self.mwidth.wrapping_add(cis));
            width = width.wrapping_add(len);
            len = len.wrapping_sub(alen);
            while spi < nsp {
                // nsp - spi <= s.len() + 1 < 2^31: the line length is bounded by the caller
                let a = len.wrapping_div((nsp - spi) as i32);
                sp[spi] = short(sp[spi].wrapping_add(a));
                spi += 1;
                len = len.wrapping_sub(a);
            }
            tp = tab;
        }
        (sp, width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two glyphs by hand: 'A' a box 10..200 (width 190), ' ' without outline.
    const BOX_AND_SPACE: &str = "# a test font\n65 4 10 10 200 10 200 200 10 200\n32 0\n";

    #[test]
    fn extents_and_mean_width_by_hand() {
        let f = Font::parse(BOX_AND_SPACE, "t.fnt").unwrap();
        let g = f.glyph(b'A').unwrap();
        assert_eq!((g.left, g.right, g.bottom, g.top), (10, 200, 10, 200));
        // the space has no extent, so only the box counts: 190
        assert_eq!(f.mwidth, 190);
        assert_eq!(f.glyph(b' ').map(|g| g.vertices.len()), Some(0));
        assert!(f.glyph(b'B').is_none());
    }

    #[test]
    fn squeezed_spacing_by_hand() {
        let f = Font::parse(BOX_AND_SPACE, "t.fnt").unwrap();
        // cis 20 -> 10 each side: before 'A' 10 + (10 - left 10) = 10; after it right
        // 200 + 10 = 210; the space takes the mean width 190, plus the trailing 10 = 200:
        // 10 + 210 + 200 = 420
        let (sp, len) = f.squeezed_spacing(b"A ", 20);
        assert_eq!(&sp[..3], &[10, 210, 200]);
        assert_eq!(len, 420);
    }

    #[test]
    fn huge_spacings_wrap_as_font_c_shorts_by_hand() {
        let f = Font::parse(BOX_AND_SPACE, "t.fnt").unwrap();
        // cis 80000 -> 40000 each side, stored in font.c's short spacings: 40000 is
        // -25536; -25536 + (40000 - 10) = 14454; right 200 + 40000 = 40200 is -25336, and
        // -25336 + 40000 = 14664; the line is 14454 + 14664 = 29118 (unwrapped it would
        // be 79990 + 80200)
        let (sp, len) = f.squeezed_spacing(b"A", 80000);
        assert_eq!((&sp[..], len), (&[14454, 14664, 0][..], 29118));
        // the largest int (a text pattern's spacing argument 1e10 * 255 does not fit one):
        // cis/2 = 0x3fffffff; low 16 bits: 0xffff = -1, -1 + 0x3fffffff - 10 -> 0xfff4 =
        // -12, 200 + 0x3fffffff -> 0xc7 = 199, 199 + 0x3fffffff -> 0xc6 = 198
        let (sp, len) = f.squeezed_spacing(b"A", i32::MAX);
        assert_eq!((&sp[..], len), (&[-12, 198, 0][..], 186));
        // no panic for the other extremes either (found by fuzz/fuzz_targets/font.rs)
        for cis in [i32::MIN, i32::MAX, -1, 65536 * 3] {
            f.squeezed_spacing(b"A A", cis);
            f.proportional_spacing(b"A    A", cis, 3);
        }
    }

    #[test]
    fn malformed_fonts_name_file_line_and_character() {
        let e = Font::parse("65 2\n10 10\n300 1\n", "t.fnt").unwrap_err();
        // vertex 2 of 'A' is the word "300" on line 3
        assert_eq!(
            e.to_string(),
            "bad vertex for character (65) in font file \"t.fnt\", line 3"
        );
        let e = Font::parse("65 0\n\n300 0\n", "t.fnt").unwrap_err();
        assert_eq!(
            e.to_string(),
            "illegal character (300) in font file \"t.fnt\", line 3"
        );
        let e = Font::parse("65 1 10 10\n65 0\n", "t.fnt").unwrap_err();
        assert!(e.to_string().starts_with("duplicate character (65)"), "{e}");
        let e = Font::parse("x 0\n", "t.fnt").unwrap_err();
        assert!(e.to_string().starts_with("non-integer in font file"), "{e}");
        // a non-integer count is a bad count (fgetval answers 0), as a missing one is
        let e = Font::parse("65 two\n", "t.fnt").unwrap_err();
        assert!(e
            .to_string()
            .starts_with("bad # vertices for character (65)"));
        let e = Font::parse("65", "t.fnt").unwrap_err();
        assert!(e
            .to_string()
            .starts_with("bad # vertices for character (65)"));
        let e = Font::read(Path::new("/nonexistent/x.fnt")).unwrap_err();
        assert!(matches!(e, FontError::Open { .. }), "{e}");
    }
}
