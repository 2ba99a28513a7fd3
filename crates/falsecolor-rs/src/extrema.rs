//! falsecolor -e: the darkest and brightest pixels as pextrem -o finds them, and their
//! values written beside them in black on white (psign -s -.15 -a 2 -h 16), placed
//! at the pixel's corner as the script places them.

use crate::colr::Source;
use crate::colr::{normbright, setcolr, Colr, ColrImage};
use crate::font::{psign, Font, SignStyle, SignTooLarge};
use crate::numfmt::{atof, atoi, truncate_decimals};
use crate::options::Options;
use rad_cli::cfmt::{fmt_e, perl_number};
use rayon::prelude::*;

/// One extremum as pextrem prints it: position (y counted from the bottom) and the
/// three values in `%.2e`, divided by the header exposure (-o).
#[derive(Debug, Clone, PartialEq)]
pub struct Extremum {
    pub x: usize,
    pub y: usize,
    pub rgb: [String; 3],
}

/// pextrem -o: minimum and maximum by exponent, then integer brightness, scanning the
/// file order (top row first, each row right to left) and keeping the first found.
pub fn pextrem(pic: &Source) -> (Extremum, Extremum) {
    let (w, h) = (pic.width, pic.height);
    // pextrem compares (exponent, integer brightness) and keeps the first pixel found
    // in its scan order; rows are searched in parallel and reduced in that order.
    let key = |c: Colr| ((c[3] as u64) << 32) | normbright(c) as u64;
    let cmin0: Colr = setcolr(1e30, 1e30, 1e30);
    let cmax0: Colr = setcolr(0.0, 0.0, 0.0);
    // (key, index in the picture) of the first minimum and maximum of each row.
    let rows: Vec<((u64, usize), (u64, usize))> = pic
        .colrs
        .par_chunks(w.max(1))
        .map(|line| {
            let last = line.len() - 1;
            let k0 = key(line[last]);
            let (mut lo, mut hi) = ((k0, last), (k0, last));
            for x in (0..last).rev() {
                let k = key(line[x]);
                if k > hi.0 {
                    hi = (k, x);
                }
                if k < lo.0 {
                    lo = (k, x);
                }
            }
            (lo, hi)
        })
        .collect();
    let (mut kmin, mut cmin, mut pmin) = (key(cmin0), cmin0, (0usize, 0usize));
    let (mut kmax, mut cmax, mut pmax) = (key(cmax0), cmax0, (0usize, 0usize));
    if w > 0 {
        for (row, (lo, hi)) in rows.into_iter().enumerate() {
            let y = h - 1 - row;
            if hi.0 > kmax {
                (kmax, cmax, pmax) = (hi.0, pic.colrs[row * w + hi.1], (hi.1, y));
            }
            if lo.0 < kmin {
                (kmin, cmin, pmin) = (lo.0, pic.colrs[row * w + lo.1], (lo.1, y));
            }
        }
    }
    let expos = crate::header_exposure(&pic.header.lines);
    let values = |c: Colr| -> [String; 3] {
        [0, 1, 2].map(|k| {
            let v = if c[3] != 0 {
                (c[k] as f64 + 0.5) * 2f64.powi(c[3] as i32 - 136)
            } else {
                0.0
            };
            fmt_e(v / expos[k] as f64, 2)
        })
    };
    (
        Extremum {
            x: pmin.0,
            y: pmin.1,
            rgb: values(cmin),
        },
        Extremum {
            x: pmax.0,
            y: pmax.1,
            rgb: values(cmax),
        },
    )
}

/// The script's number for an extremum: `(r*.27 + g*.67 + b*.06) * mult`, truncated to
/// the legend's digits.
pub fn extremum_text(e: &Extremum, mult: f64, digits: usize) -> String {
    let [r, g, b] = [atof(&e.rgb[0]), atof(&e.rgb[1]), atof(&e.rgb[2])];
    truncate_decimals(
        &perl_number((r * 0.27 + g * 0.67 + b * 0.06) * mult),
        digits,
    )
}

/// The two value labels and where pcompos puts them (lower-left corners).
pub fn extrema_labels(
    pic: &Source,
    opts: &Options,
    legwidth: f64,
    font: &Font,
) -> Result<Vec<(ColrImage, i64, i64)>, SignTooLarge> {
    let (lo, hi) = pextrem(pic);
    let style = SignStyle {
        height: 16,
        aspect: 2.0,
        spacing: -0.15,
        ..SignStyle::default()
    };
    [lo, hi]
        .iter()
        .map(|e| {
            let text = extremum_text(e, opts.mult.value, opts.digits);
            let img = psign(font, &[text.as_bytes()], &style)?;
            Ok((img, atoi(&perl_number(e.x as f64 + legwidth)), e.y as i64))
        })
        .collect()
}
