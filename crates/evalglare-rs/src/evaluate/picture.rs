//! Steps that change the picture instead of evaluating it, or before: -g/-G (cutting the
//! view to the Guth field of view), -p (the position-index picture) and -I (filling rows).

use super::*;

/// The Guth field-of-view borders (evalglare `get_upper_cut_2eyes` etc., float arguments).
pub(super) fn upper_cut_2eyes(teta: f32) -> f64 {
    let t = teta as f64;
    (7.7458218 + 0.00057407915 * t - 0.00021746318 * t * t + 8.5572726e-6 * t * t * t).powi(2)
}

pub(super) fn lower_cut_2eyes(teta: f32) -> f64 {
    let t = teta as f64;
    1.0 / (-0.014699242 - 1.5541106e-5 * t + 4.6898068e-6 * t * t - 5.1539687e-8 * t * t * t)
}

pub(super) fn lower_cut_central(teta: f32) -> f64 {
    let t = teta as f64;
    if t > 73.0 {
        return 60.0;
    }
    (68.227109 - 2.9524084 * t + 0.046674262 * t * t)
        / (1.0 - 0.042317294 * t + 0.00075698419 * t * t - 6.5364285e-7 * t * t * t)
}

/// evalglare `cut_view_1/2/3`: black out what lies outside the Guth field of view.
pub(super) fn cut_view(f: &mut Frame, kind: i64, postype: i32) -> Result<(), EvalError> {
    if !(1..=3).contains(&kind) {
        return Err(EvalError::BadCutType);
    }
    if kind == 3 {
        eprint!("warning: pixel luminance is weighted by position index - do not use image for glare evaluations!!");
    }
    let deg = 180.0 / 3.1415927;
    for x in 0..f.nx {
        for y in 0..f.ny {
            let i = f.idx(x, y);
            if !f.ray_ok[i] {
                continue;
            }
            let inside = if kind == 3 {
                dot(&f.dir[i], &f.view.vdir) >= 0.0
            } else {
                f.valid[i]
            };
            if !inside {
                f.color[i] = [0.0; 3];
                continue;
            }
            let a = crate::geometry::angles(&f.view.vdir, &f.view.vup, &f.angle_dir[i]);
            if kind == 3 {
                let lum = f.lum(i);
                let nl = lum / posindex_at(f, i, 0) as f64;
                set_grey(&mut f.color[i], nl / WHTEFFICACY);
            }
            let _ = postype;
            let phi = a.sigma * deg;
            let phi2 = a.phi * deg;
            let mut teta = a.tau * deg;
            if teta < 0.0 {
                teta = -teta;
            }
            let cut = if kind == 1 {
                if phi2 > 0.0 {
                    phi > upper_cut_2eyes(teta as f32)
                } else {
                    -phi < lower_cut_2eyes((180.0 - teta) as f32) && teta > 135.0
                }
            } else if phi2 > 0.0 {
                phi > 60.0
            } else {
                phi > lower_cut_central((180.0 - teta) as f32)
            };
            if cut {
                f.color[i] = [0.0; 3];
            }
        }
    }
    Ok(())
}

/// -p: the picture of each pixel's position index (as luminance) instead of an evaluation.
pub(super) fn posindex_picture(f: &mut Frame, posindex_type: i32) {
    for i in 0..f.nx * f.ny {
        if f.usable(i) {
            let l = posindex_at(f, i, posindex_type) as f64 / WHTEFFICACY;
            set_grey(&mut f.color[i], l);
        }
    }
}

/// -I's fill below: rows from `yfillmin` down to 1 take the luminance of the row above.
pub(super) fn fill_from_above(f: &mut Frame, yfillmin: i64) {
    let ny = f.ny;
    for x in 0..f.nx {
        let mut y = yfillmin;
        while y > 0 {
            let y1 = y + 1;
            if (y1 as usize) < ny && (y as usize) < ny {
                let l = f.lum(f.idx(x, y1 as usize));
                let i = f.idx(x, y as usize);
                set_grey(&mut f.color[i], l / WHTEFFICACY);
            }
            y -= 1;
        }
    }
}
