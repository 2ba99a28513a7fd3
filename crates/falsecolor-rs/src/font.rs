//! The text pictures psign makes of Radiance's polygonal vector fonts (helvet.fnt, read
//! and spaced by rad-font): the 3x3 super-sampled parity fill, in the integer arithmetic
//! of Radiance's psign.c so the legend's text has the same pixels.

use crate::colr::{setcolr, Colr, ColrImage};
pub use rad_font::{Font, FontError, Glyph};
use std::fmt;
use std::path::{Path, PathBuf};

/// A copy of Radiance's helvet.fnt, used when no helvet.fnt is on RAYPATH.
const EMBEDDED_HELVET: &str = include_str!("../../../lib/helvet.fnt");

/// psign's super-sampling factor (`SSS`).
const SSS: i64 = 3;

/// helvet.fnt from RAYPATH as psign finds it, or the embedded copy if it is not there.
pub fn helvet() -> Result<Font, FontError> {
    match find_on_raypath("helvet.fnt") {
        Some(path) => Font::read(&path),
        None => Font::parse(EMBEDDED_HELVET, "helvet.fnt (built in)"),
    }
}

/// Search RAYPATH (Radiance's default `.:/usr/local/lib/ray` if unset) for a file.
pub fn find_on_raypath(name: &str) -> Option<PathBuf> {
    let raypath = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".into());
    raypath
        .split(':')
        .map(|d| Path::new(if d.is_empty() { "." } else { d }).join(name))
        .find(|p| p.is_file())
}

/// How psign is asked to draw: the options falsecolor passes it.
#[derive(Debug, Clone, Copy)]
pub struct SignStyle {
    /// `-h`: character height in pixels.
    pub height: i64,
    /// `-a`: character height/width aspect (1.67 by default).
    pub aspect: f64,
    /// `-s`: character spacing (negative squeezes; 0 is uniform).
    pub spacing: f64,
    /// `-cf`: foreground colour.
    pub fg: [f32; 3],
    /// `-cb`: background colour.
    pub bg: [f32; 3],
}

impl Default for SignStyle {
    /// psign's defaults: black 32-pixel text on white, aspect 1.67, uniform spacing.
    fn default() -> SignStyle {
        SignStyle {
            height: 32,
            aspect: 1.67,
            spacing: 0.0,
            fg: [0.0; 3],
            bg: [1.0; 3],
        }
    }
}

/// The text picture psign makes of `lines` (top line first), drawn rightwards.
/// Largest text picture made, in (super-sampled) bitmap pixels: a bigger one (a very
/// long label at a huge -lw) is refused before anything is allocated.
pub const MAX_SIGN_BITS: i64 = 1 << 31;

/// A text picture too large to make.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SignTooLarge {
    pub width: i64,
    pub height: i64,
}

impl fmt::Display for SignTooLarge {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "text picture of {} x {} pixels is too large",
            self.width / SSS,
            self.height / SSS
        )
    }
}

impl std::error::Error for SignTooLarge {}

pub fn psign(font: &Font, lines: &[&[u8]], style: &SignStyle) -> Result<ColrImage, SignTooLarge> {
    let cheight = style.height * SSS;
    let spaced: Vec<(Vec<i32>, i32)> = lines
        .iter()
        .map(|l| {
            if style.spacing < -1.0 / 256.0 {
                font.squeezed_spacing(l, (style.spacing * -256.0) as i32)
            } else {
                // Positive spacing (proportional text) is not something falsecolor asks for.
                font.uniform_spacing(l)
            }
        })
        .collect();
    let maxwidth = spaced.iter().map(|s| i64::from(s.1)).max().unwrap_or(0);
    let nlines = lines.len() as i64;
    let cwidth = (cheight as f64 / style.aspect + 0.5) as i64;
    let mut xsiz = (maxwidth * cwidth) >> 8;
    let mut ysiz = nlines * cheight;
    if xsiz % SSS != 0 {
        xsiz += SSS - xsiz % SSS;
    }
    if ysiz % SSS != 0 {
        ysiz += SSS - ysiz % SSS;
    }
    let (xsiz, ysiz) = (xsiz.max(0), ysiz.max(0));
    if xsiz.saturating_mul(ysiz) > MAX_SIGN_BITS {
        return Err(SignTooLarge {
            width: xsiz,
            height: ysiz,
        });
    }
    let mut map = Bitmap::new(xsiz, ysiz);
    // The bottom line is drawn at 0, each line above it 256 font units higher.
    for (l, (line, (sp, _))) in lines.iter().zip(&spaced).rev().enumerate() {
        let ty0 = l as i64 * 256;
        let mut c = 0;
        for (i, &ch) in line.iter().enumerate() {
            c += i64::from(sp[i]);
            if let Some(g) = font.glyph(ch) {
                map.glyph(g, c, ty0, cwidth, cheight);
            }
        }
    }
    Ok(map.to_picture(style))
}

/// psign's super-sampled bit map, bottom row first, with its byte-padded rows.
struct Bitmap {
    xsiz: i64,
    ysiz: i64,
    xdim: i64,
    bits: Vec<u8>,
}

impl Bitmap {
    fn new(xsiz: i64, ysiz: i64) -> Bitmap {
        let xdim = (xsiz + 7) / 8;
        Bitmap {
            xsiz,
            ysiz,
            xdim,
            bits: vec![0; (ysiz * xdim) as usize],
        }
    }

    /// psign's `tglbit`, which does not check bounds within a row; writes past the
    /// whole map (undefined behaviour in C) are dropped here.
    #[inline]
    fn toggle(&mut self, x: i64, y: i64) {
        let idx = y * self.xdim + (x >> 3);
        if x >= 0 && idx >= 0 && (idx as usize) < self.bits.len() {
            self.bits[idx as usize] ^= 1 << (x & 7);
        }
    }

    #[inline]
    fn test(&self, x: i64, y: i64) -> bool {
        self.bits[(y * self.xdim + (x >> 3)) as usize] & (1 << (x & 7)) != 0
    }

    /// psign `mapglyph`: the glyph outline's edges, each toggling one bit per scanline.
    fn glyph(&mut self, g: &Glyph, tx0: i64, ty0: i64, cwidth: i64, cheight: i64) {
        let map = |v: [u8; 2]| {
            (
                ((v[0] as i64 + tx0) * cwidth) >> 8,
                ((v[1] as i64 + ty0) * cheight) >> 8,
            )
        };
        let Some(&last) = g.vertices.last() else {
            return;
        };
        let mut p0 = map(last);
        for &v in &g.vertices {
            let p1 = map(v);
            self.edge(p0.0, p0.1, p1.0 - p0.0, p1.1 - p0.1);
            p0 = p1;
        }
    }

    /// psign `mapedge`: walk the edge upwards, toggling the bit where it enters each row.
    fn edge(&mut self, mut x: i64, mut y: i64, mut run: i64, mut rise: i64) {
        if rise == 0 {
            return;
        }
        if rise < 0 {
            x += run;
            y += rise;
            rise = -rise;
            run = -run;
        }
        let xstep = if run < 0 {
            run = -run;
            -1
        } else {
            1
        };
        let mut n = rise;
        let (mut run2, mut rise2) = (0i64, 0i64);
        while n > 0 {
            if rise2 >= run2 {
                self.toggle(x, y);
                n -= 1;
                y += 1;
                run2 += run;
            } else {
                x += xstep;
                rise2 += rise;
            }
        }
    }

    /// psign `writemap`: parity fill along each sub-row, coverage counted per pixel and
    /// mapped to one of the 10 blends of foreground and background.
    fn to_picture(&self, style: &SignStyle) -> ColrImage {
        let npix = (SSS * SSS) as usize;
        let pixval: Vec<Colr> = (0..=npix)
            .map(|i| {
                let d = i as f64 / npix as f64;
                let e = 1.0 - d;
                let c: Vec<f32> = (0..3)
                    .map(|k| ((style.fg[k] as f64 * d) as f32) + ((style.bg[k] as f64 * e) as f32))
                    .collect();
                setcolr(c[0] as f64, c[1] as f64, c[2] as f64)
            })
            .collect();
        let (w, h) = ((self.xsiz / SSS) as usize, (self.ysiz / SSS) as usize);
        let mut out = ColrImage::filled(w, h, pixval[0]);
        for y in 0..h {
            let mut inglyph = 0u32;
            let row = out.row_up_mut(y);
            for (x, px) in row.iter_mut().enumerate() {
                let mut cnt = 0;
                for j in 0..SSS {
                    for i in 0..SSS {
                        if self.test(x as i64 * SSS + i, y as i64 * SSS + j) {
                            inglyph ^= 1 << j;
                        }
                        if inglyph & (1 << j) != 0 {
                            cnt += 1;
                        }
                    }
                }
                *px = pixval[cnt];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_helvet_has_digits_and_space() {
        let f = Font::parse(EMBEDDED_HELVET, "helvet.fnt").unwrap();
        for c in b"0123456789./" {
            assert!(f.glyph(*c).is_some(), "glyph {}", *c as char);
        }
        // The space has no outline but exists, so it takes the mean width when squeezed.
        assert_eq!(f.glyph(b' ').map(|g| g.vertices.len()), Some(0));
        assert!(f.mwidth > 0 && f.mwidth < 256);
    }
}
