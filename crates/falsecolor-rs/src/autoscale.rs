//! falsecolor -s a: the top of the scale from the picture's histogram, as the script
//! takes it from phisto. phisto reduces the picture with `pfilt -1 -x 128 -y 128 -p 1`
//! (a box filter), takes the brightness range with `pvalue -o -b`, `total` and rcalc
//! (log10 of the luminance, widened by 0.01), and histo prints 777 bins over it; the
//! script reads the centre of the second-to-last bin (`$histo[-4]`) as log10 of the
//! top of the scale. Only the range matters, so no histogram is counted here; the
//! numbers pass through the same printed forms (%.9g, %g) as between those tools.

use crate::colr::Source;
use crate::colr::{bright, colr_color, setcolr};
use crate::numfmt::atof;
// histo, total and rcalc print with C's %g.
use crate::palette::cal_if;
use rad_cli::cfmt::fmt_g;

/// phisto's reduction: `pfilt -1 -x 128 -y 128 -p 1`, box filtered.
const PHISTO_SIZE: usize = 128;
/// phisto's `histo $Lmin $Lmax 777`.
const HISTO_BINS: f64 = 777.0;

/// The script's automatic scale, `mult/179 * 10^LogLmax`.
pub fn auto_scale(pic: &Source, mult: f64) -> f64 {
    let log_lmax = match brightness_range(pic) {
        Some((lo, hi)) => histo_second_last_bin(&lo, &hi),
        None => 0.0,
    };
    mult / 179.0 * 10f64.powf(log_lmax)
}

/// `histo Lmin Lmax 777` prints each bin's centre with %g; `$histo[-4]` is the centre of
/// the second-to-last one. Nothing (so 0) when histo refuses the range.
fn histo_second_last_bin(lmin: &str, lmax: &str) -> f64 {
    let (minv, maxv) = (atof(lmin), atof(lmax));
    if minv >= maxv {
        return 0.0;
    }
    let i = HISTO_BINS - 2.0;
    atof(&fmt_g(minv + (maxv - minv) * (i + 0.5) / HISTO_BINS, 6))
}

/// The rcalc outputs Lmin and Lmax of phisto as text, from the smallest and largest
/// brightness of the reduced picture.
fn brightness_range(pic: &Source) -> Option<(String, String)> {
    let values = reduced_brightness(pic);
    if values.is_empty() {
        return None;
    }
    let lo = values.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    // total -if -l / -u print %.9g; rcalc reads that and prints its result with %.9g.
    let l = atof(&fmt_g(lo as f64, 9)) * 179.0;
    let lmin = cal_if(l - 1e-7, cal_log10(l) - 0.01, -7.0);
    let lmax = cal_log10(atof(&fmt_g(hi as f64, 9)) * 179.0) + 0.01;
    Some((fmt_g(lmin, 9), fmt_g(lmax, 9)))
}

/// calcomp's log10: a range or domain error gives 0.
fn cal_log10(x: f64) -> f64 {
    let d = x.log10();
    if d.is_finite() {
        d
    } else {
        0.0
    }
}

/// The float brightnesses `pvalue -o -h -H -df -b` prints for the pfilt-reduced picture.
fn reduced_brightness(pic: &Source) -> Vec<f32> {
    let (xres, yres) = (pic.width as i64, pic.height as i64);
    if xres == 0 || yres == 0 {
        return Vec::new();
    }
    // pfilt's output size with -x 128 -y 128 -p 1: keep the picture's aspect.
    let mut inpaspect = 1.0f64;
    let mut expos = [1.0f32; 3];
    for l in &pic.header.lines {
        if let Some(v) = l.strip_prefix("PIXASPECT=") {
            inpaspect *= atof(v);
        } else if let Some(v) = l.strip_prefix("EXPOSURE=") {
            // pvalue -o divides by each EXPOSURE= (pfilt copies the lines through).
            let d = 1.0 / atof(v);
            for e in expos.iter_mut() {
                *e = (*e as f64 * d) as f32;
            }
        } else if let Some(v) = l.strip_prefix("COLORCORR=") {
            let cc: Vec<f32> = v.split_whitespace().map(|w| atof(w) as f32).collect();
            if cc.len() >= 3 {
                for k in 0..3 {
                    expos[k] /= cc[k];
                }
            }
        }
    }
    let (mut ncols, mut nrows) = (PHISTO_SIZE as i64, PHISTO_SIZE as i64);
    let d = inpaspect * yres as f64 / xres as f64;
    if d * ncols as f64 > nrows as f64 {
        ncols = (nrows as f64 / d) as i64;
    } else {
        nrows = (ncols as f64 * d) as i64;
    }
    if ncols <= 0 || nrows <= 0 {
        return Vec::new();
    }
    let x_c = ncols as f64 / xres as f64;
    let y_r = nrows as f64 / yres as f64;
    let xbrad = xres / ncols / 2 + 1;
    let ybrad = yres / nrows / 2 + 1;
    let mut out = Vec::with_capacity((ncols * nrows) as usize);
    for r in 0..nrows {
        let ycent = ((r as f64 + 0.5) * yres as f64 / nrows as f64) as i64;
        for c in 0..ncols {
            let xcent = ((c as f64 + 0.5) * xres as f64 / ncols as f64) as i64;
            // pfilt's dobox: the input pixels whose centres fall in the output pixel.
            let mut sum = [0.0f32; 3];
            let mut wsum = 0i64;
            'rows: for y in (ycent + 1 - ybrad)..=(ycent + ybrad) {
                if y < 0 {
                    continue;
                }
                if y >= yres {
                    break;
                }
                let dy = if y_r < 1.0 {
                    y_r * y as f64 - (r as f64 + 0.5)
                } else {
                    (y - ycent) as f64
                };
                if dy < -0.5 {
                    continue;
                }
                if dy >= 0.5 {
                    break 'rows;
                }
                for x in (xcent + 1 - xbrad)..=(xcent + xbrad) {
                    if x < 0 || x >= xres {
                        continue;
                    }
                    let dx = if x_c < 1.0 {
                        x_c * x as f64 - (c as f64 + 0.5)
                    } else {
                        (x - xcent) as f64
                    };
                    if dx < -0.5 {
                        continue;
                    }
                    if dx >= 0.5 {
                        break;
                    }
                    wsum += 1;
                    let p = pic.color((y * xres + x) as usize);
                    for k in 0..3 {
                        sum[k] += p[k];
                    }
                }
            }
            if wsum > 1 {
                let d = 1.0 / wsum as f64;
                for s in sum.iter_mut() {
                    *s = (*s as f64 * d) as f32;
                }
            }
            // Written by pfilt as RGBE, read back by pvalue.
            let mut col = colr_color(setcolr(sum[0] as f64, sum[1] as f64, sum[2] as f64));
            for k in 0..3 {
                col[k] *= expos[k];
            }
            out.push(bright(col) as f32);
        }
    }
    out
}
