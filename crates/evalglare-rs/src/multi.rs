//! evalglare's multi-image mode (`-Q`, for annual glare with image-based coefficients):
//! small pictures pasted into the main picture at given offsets, each once as it is and
//! once per scan scaled by a factor, and for every paste one line of glare sources.
//!
//! As 3.06 does it: the main picture gives the view and the pixel geometry; a pasted
//! picture's pixels (greyed on reading, times the scale) replace the main picture's there;
//! sources are found in the pasted area only (the first scan, then peak extraction above
//! -Y, always on in this mode, without the merging scan or smoothing); the line is the
//! number of sources, then per source its mean luminance, solid angle, position index,
//! the direction of its centre pixel and its direct illuminance (counted twice, in the
//! first scan and again after peak extraction, as 3.06 counts it); the area is blanked
//! afterwards. The threshold is -b's value in cd/m2 as given (no task luminance, no
//! factor); without -b, 3.06 compares with an uninitialised variable, which is 0 in its
//! builds, so 0 is used. Source records are reused between pastes with their luminance
//! maxima kept, which decides peak extraction as in 3.06.

use crate::evaluate::EvalError;
use crate::frame::{grey, Frame, Source};
use crate::geometry::{cos_threshold, dot};
use crate::io::read_input;
use crate::metrics::source_posindex;
use crate::options::{MultiImage, Options};
use rad_cli::cfmt::fmt_f;
use std::fmt::Write as _;

/// A new source number as 3.06 makes one in this mode: the counter goes up and a zeroed
/// record is appended, but the record used is the counter's, which after the first paste
/// is an old one (its luminance maximum and minimum are not reset).
fn next_source(f: &mut Frame, igs: &mut i32) -> usize {
    *igs += 1;
    f.src.push(Source::default());
    let s = &mut f.src[*igs as usize];
    s.eglare = 0.0;
    *igs as usize
}

/// Run the multi-image mode on the main picture's frame; returns the text for stdout.
pub fn evaluate_multi(
    f: &mut Frame,
    images: &[MultiImage],
    opts: &Options,
    search_pix: f64,
) -> Result<String, EvalError> {
    let lum_source = if opts.thres_activate {
        opts.lum_thres as f64
    } else {
        0.0
    };
    let limit = opts.limit as f64;
    let near_thr = cos_threshold(opts.max_angle as f32 as f64);
    let split_thr = cos_threshold(opts.max_angle / 2.0);
    let mut out = String::new();
    for img in images {
        let mut tile = read_input(&img.name).map_err(|e| EvalError::Multi(e.to_string()))?;
        tile.color.iter_mut().for_each(grey);
        let (tw, th) = (tile.nx, tile.ny);
        // 3.06 clamps negative positions to 0 but then crashes, and writes beyond the
        // picture for a tile that does not fit: both refused here.
        let map = |x: usize, y: usize| -> (usize, usize) {
            ((img.x + x as i64) as usize, (img.y + y as i64) as usize)
        };
        if img.x < 0 || img.y < 0 {
            return Err(EvalError::Multi(format!(
                "{}: negative position {} {}",
                img.name, img.x, img.y
            )));
        }
        if tw > 0 && th > 0 {
            let (mx, my) = map(tw - 1, th - 1);
            if mx >= f.nx || my >= f.ny {
                return Err(EvalError::Multi(format!(
                    "{}: {tw}x{th} at {} {} does not fit in the {}x{} picture",
                    img.name, img.x, img.y, f.nx, f.ny
                )));
            }
        }
        for &scale in &img.scales {
            for x in 0..tw {
                for y in 0..th {
                    let (xm, ym) = map(x, y);
                    let k = f.idx(xm, ym);
                    let c = tile.color[x * th + y];
                    f.color[k] = [
                        (scale * c[0] as f64) as f32,
                        (scale * c[1] as f64) as f32,
                        (scale * c[2] as f64) as f32,
                    ];
                    f.gsn[k] = 0;
                    f.pgs[k] = 0;
                }
            }
            let mut igs: i32 = 0;
            let mut actual_igs = 0;
            for x in 0..tw {
                let mut last_was_gs = 0;
                for y in 0..th {
                    let (xm, ym) = map(x, y);
                    let k = f.idx(xm, ym);
                    if !f.usable(k) {
                        continue;
                    }
                    let act_lum = f.lum(k);
                    if act_lum > lum_source {
                        if last_was_gs == 0 || search_pix <= 1.0 {
                            actual_igs = f.find_near(xm, ym, near_thr, 0, igs, 1);
                        }
                        if actual_igs == 0 {
                            actual_igs = next_source(f, &mut igs) as i32;
                        }
                        f.gsn[k] = actual_igs;
                        f.pgs[k] = 1;
                        f.add_pixel(xm, ym, actual_igs);
                        last_was_gs = actual_igs;
                        let d_e = dot(&f.view.vdir, &f.dir[k]) * f.omega[k] * f.lum(k);
                        f.src[actual_igs as usize].eglare += d_e;
                    } else {
                        f.pgs[k] = 0;
                        last_was_gs = 0;
                    }
                }
            }
            // Peak extraction (always, in this mode).
            let i_max = igs;
            for i in 0..=i_max {
                if f.src[i as usize].npix <= 0.0 {
                    continue;
                }
                let split_start = igs + 1;
                if f.src[i as usize].lum_max >= limit {
                    for x in 0..tw {
                        for y in 0..th {
                            let (xm, ym) = map(x, y);
                            let k = f.idx(xm, ym);
                            if !(f.usable(k) && f.lum(k) >= limit && f.gsn[k] == i) {
                                continue;
                            }
                            let mut i_split = if split_start == igs + 1 {
                                0
                            } else {
                                f.find_split(xm, ym, split_thr, split_start, igs)
                            };
                            if i_split == 0 {
                                i_split = next_source(f, &mut igs) as i32;
                                let s = &mut f.src[i_split as usize];
                                s.z1_gsn = 0.0;
                                s.z2_gsn = 0.0;
                                s.dglare = 0.0;
                                s.lum_min = 99999999999999.999;
                            }
                            f.split_pixel(xm, ym, i_split);
                        }
                    }
                }
                let mut change = true;
                while change {
                    change = false;
                    for x in 0..tw {
                        for y in 0..th {
                            let (xm, ym) = map(x, y);
                            let k = f.idx(xm, ym);
                            let before = f.gsn[k];
                            if before >= split_start && f.usable(k) && before > 0 {
                                let a = f.find_near(xm, ym, near_thr, before, igs, split_start);
                                if a != before {
                                    change = true;
                                }
                            }
                        }
                    }
                }
            }
            // Direct illuminance of the sources, added to the first scan's.
            for x in 0..tw {
                for y in 0..th {
                    let (xm, ym) = map(x, y);
                    let k = f.idx(xm, ym);
                    if f.usable(k) && f.gsn[k] > 0 {
                        let g = f.gsn[k] as usize;
                        let d_e = dot(&f.view.vdir, &f.dir[k]) * f.omega[k] * f.lum(k);
                        f.src[g].eglare += d_e;
                    }
                }
            }
            let n = (0..=igs as usize).filter(|&g| f.src[g].npix > 0.0).count();
            let _ = write!(out, "{n} ");
            for g in 0..=igs as usize {
                let s = f.src[g];
                if s.npix > 0.0 {
                    let c = f.dir[f.pixel_at(s.av_posx, s.av_posy)];
                    let _ = write!(
                        out,
                        "{} {} {} {} {} {} {} ",
                        fmt_f(s.av_lum, 6),
                        fmt_f(s.av_omega, 10),
                        fmt_f(source_posindex(f, &s, opts.posindex_type) as f64, 6),
                        fmt_f(c[0], 6),
                        fmt_f(c[1], 6),
                        fmt_f(c[2], 6),
                        fmt_f(s.eglare, 6)
                    );
                }
                let s = &mut f.src[g];
                s.npix = 0.0;
                s.av_lum = 0.0;
                s.av_posy = 0.0;
                s.av_posx = 0.0;
                s.av_omega = 0.0;
            }
            out.push('\n');
            // Blank the pasted area.
            for x in 0..tw {
                for y in 0..th {
                    let (xm, ym) = map(x, y);
                    let k = f.idx(xm, ym);
                    f.color[k] = [0.0; 3];
                    f.gsn[k] = 0;
                    f.pgs[k] = 0;
                }
            }
        }
    }
    Ok(out)
}
