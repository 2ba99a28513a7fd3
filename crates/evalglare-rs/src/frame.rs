//! The working picture of an evaluation: pictool's per-pixel caches (direction, solid angle,
//! glare-source number) and the glare-source records, with evalglare's operations on them
//! (adding a pixel to a source, splitting one off, the neighbourhood searches that merge
//! sources). Pixels are indexed `x * ny + y` with `y` counted from the BOTTOM row, the layout
//! and scan order of pictool, because evalglare numbers and merges sources in that order.

use crate::geometry::{dot, EvalView, Grid, ViewKind, V3};
use rad_cli::cfmt::fmt_f;
use rayon::prelude::*;

// Radiance's luminance coefficients and efficacy, defined once in rad-picture (color.h's
// CIE_rf/CIE_gf/CIE_bf and WHTEFFICACY).
pub const CIE_RF: f64 = rad_picture::RGB_TO_Y[0];
pub const CIE_GF: f64 = rad_picture::RGB_TO_Y[1];
pub const CIE_BF: f64 = rad_picture::RGB_TO_Y[2];
pub const WHTEFFICACY: f64 = rad_picture::WHITE_EFFICACY;

/// Radiance's `luminance()` macro on a float colour, in cd/m2.
#[inline]
pub fn luminance(c: &[f32; 3]) -> f64 {
    rad_picture::luminance(*c)
}

/// Radiance's `luminance()` as evalglare 3.06's binary (a `-ffast-math` build) computes it in
/// `add_pixel_to_gs` and `split_pixel_from_gs`: 179 * (green + (red + blue)). The last bit
/// decides on which pixel a source centre on a pixel edge lands (the 3-pixel column source
/// of the photograph at `-b 1500 -L ...`: 510.99999999999994 there, 511.00000000000006 with
/// the plain order).
#[inline]
pub fn source_luminance(c: &[f32; 3]) -> f64 {
    WHTEFFICACY * (CIE_GF * c[1] as f64 + (CIE_RF * c[0] as f64 + CIE_BF * c[2] as f64))
}

/// One glare source record (pictool's `glareinfo` row).
#[derive(Debug, Clone, Copy, Default)]
pub struct Source {
    pub z1_gsn: f64,
    pub z2_gsn: f64,
    pub npix: f64,
    pub av_posx: f64,
    pub av_posy: f64,
    pub av_lum: f64,
    pub av_omega: f64,
    pub dx_max: f64,
    pub dy_max: f64,
    pub lum_min: f64,
    pub lum_max: f64,
    pub eglare: f64,
    pub dglare: f64,
}

/// The working picture.
pub struct Frame {
    pub nx: usize,
    pub ny: usize,
    pub view: EvalView,
    /// Colours (grey after loading, coloured by the checkfile marking), index `x*ny + y`.
    pub color: Vec<[f32; 3]>,
    pub omega: Vec<f64>,
    /// pictool's cached pixel directions (`pict_get_cached_dir`), made with the view as
    /// `setview` left it.
    pub dir: Vec<V3>,
    /// The directions pictool's angle functions compute afresh (`pict_get_dir` inside
    /// `pict_get_sigma`, `pict_get_hangle` ...), with the view's vdir settled by their
    /// normalisations; equal to `dir` unless settling changed vdir's last bits.
    pub angle_dir: Vec<V3>,
    /// The centre ray exists (pictool's angle functions succeed).
    pub ray_ok: Vec<bool>,
    /// pictool `pict_is_validpixel`: in front for angular fisheyes, positive solid angle.
    pub valid: Vec<bool>,
    pub gsn: Vec<i32>,
    pub pgs: Vec<u8>,
    pub src: Vec<Source>,
}

impl Frame {
    /// Build the caches for a view (pictool `pict_update_evalglare_caches`) and turn the
    /// picture grey (each channel = luminance / 179), as pictool does on reading.
    pub fn new(nx: usize, ny: usize, mut view: EvalView, mut color: Vec<[f32; 3]>) -> Frame {
        let grid = Grid {
            view: &view,
            nx,
            ny,
        };
        let n = nx * ny;
        let mut omega = vec![0.0; n];
        let mut dir = vec![[0.0; 3]; n];
        let mut ray_ok = vec![false; n];
        omega
            .par_chunks_mut(ny)
            .zip(dir.par_chunks_mut(ny))
            .zip(ray_ok.par_chunks_mut(ny))
            .enumerate()
            .for_each(|(x, ((om, di), ok))| {
                for y in 0..ny {
                    om[y] = grid.solid_angle(x, y);
                    match grid.dir(x, y) {
                        Some(d) => {
                            di[y] = d;
                            ok[y] = true;
                        }
                        None => ok[y] = false,
                    }
                }
            });
        let angle_dir = if view.settle() {
            let settled = Grid {
                view: &view,
                nx,
                ny,
            };
            (0..n)
                .into_par_iter()
                .map(|i| settled.dir(i / ny, i % ny).unwrap_or([0.0; 3]))
                .collect()
        } else {
            dir.clone()
        };
        let angular = view.kind == ViewKind::Angular;
        let valid: Vec<bool> = (0..n)
            .into_par_iter()
            .map(|i| (!angular || dot(&dir[i], &view.vdir) >= 0.0) && omega[i] > 0.0)
            .collect();
        color.par_iter_mut().for_each(grey);
        Frame {
            nx,
            ny,
            view,
            color,
            omega,
            dir,
            angle_dir,
            ray_ok,
            valid,
            gsn: vec![0; n],
            pgs: vec![0; n],
            src: Vec::new(),
        }
    }

    #[inline]
    pub fn idx(&self, x: usize, y: usize) -> usize {
        x * self.ny + y
    }

    /// The checks evalglare makes before using a pixel: its ray exists and it is valid.
    #[inline]
    pub fn usable(&self, i: usize) -> bool {
        self.ray_ok[i] && self.valid[i]
    }

    #[inline]
    pub fn lum(&self, i: usize) -> f64 {
        luminance(&self.color[i])
    }

    /// pictool `pict_new_gli`: a zeroed source record; returns its number.
    pub fn new_source(&mut self) -> i32 {
        self.src.push(Source::default());
        (self.src.len() - 1) as i32
    }

    /// evalglare `add_pixel_to_gs`: luminance-and-solid-angle weighted running means.
    pub fn add_pixel(&mut self, x: usize, y: usize, gsn: i32) {
        let i = self.idx(x, y);
        let act_omega = self.omega[i];
        // The reference binary (a fast-math build) groups the mean positions here as
        // (pos * lum) * omega and (x * omega) * lum; reproduced with its luminance order
        // (`source_luminance`), since a source centre on a pixel edge truncates to one pixel
        // or the other on the last bit.
        let act_lum = source_luminance(&self.color[i]);
        let s = &mut self.src[gsn as usize];
        s.npix += 1.0;
        let old_posx = s.av_posx;
        let old_posy = s.av_posy;
        let old_lum = s.av_lum;
        let old_omega = s.av_omega;
        let new_omega = old_omega + act_omega;
        s.av_lum = (old_lum * old_omega + act_lum * act_omega) / new_omega;
        let den = old_lum * old_omega + act_lum * act_omega;
        s.av_posx = (old_posx * old_lum * old_omega + x as f64 * act_omega * act_lum) / den;
        s.av_posy = (old_posy * old_lum * old_omega + y as f64 * act_omega * act_lum) / den;
        if s.av_posx.is_nan() {
            eprintln!(
                "error in add_pixel_to_gs {} {} {} {} {} {}",
                x,
                y,
                fmt_f(old_posy, 6),
                fmt_f(old_omega, 6),
                fmt_f(act_omega, 6),
                fmt_f(new_omega, 6)
            );
        }
        s.av_omega = new_omega;
        if act_lum < s.lum_min {
            s.lum_min = act_lum;
        }
        if act_lum > s.lum_max {
            s.lum_max = act_lum;
        }
        self.gsn[i] = gsn;
    }

    /// evalglare `split_pixel_from_gs`: take the pixel out of its source, add it to `new_gsn`.
    pub fn split_pixel(&mut self, x: usize, y: usize, new_gsn: i32) {
        let i = self.idx(x, y);
        let old = self.gsn[i] as usize;
        let act_omega = self.omega[i];
        let act_lum = source_luminance(&self.color[i]);
        let s = &mut self.src[old];
        s.npix -= 1.0;
        let old_posx = s.av_posx;
        let old_posy = s.av_posy;
        let old_omega = s.av_omega;
        let new_omega = old_omega - act_omega;
        s.av_omega = new_omega;
        let old_lum = s.av_lum;
        s.av_lum = (old_lum * old_omega - act_lum * act_omega) / new_omega;
        // evalglare 3.06's binary groups these as (pos * omega) * lum (its machine code of
        // split_pixel_from_gs), not as written in its source.
        let den = old_omega * old_lum - act_omega * act_lum;
        s.av_posx = (old_posx * old_omega * old_lum - x as f64 * act_omega * act_lum) / den;
        s.av_posy = (old_posy * old_omega * old_lum - y as f64 * act_omega * act_lum) / den;
        self.add_pixel(x, y, new_gsn);
    }

    /// evalglare `find_near_pgs`. With `act_gsn == 0` (first scan): the number of a glare
    /// source pixel within the search radius in the columns up to `x`, 0 if none. Otherwise
    /// (merging): if a source of larger solid angle (numbered min..=max) has a pixel within
    /// the radius, the pixel's whole source is moved into it; returns the pixel's source.
    /// `thr` is the cosine form of the radius test (`geometry::cos_threshold`). The walk
    /// (rows down then up, each row from the middle of the last row's span outwards) is
    /// evalglare's, since the first hit decides.
    pub fn find_near(
        &mut self,
        x: usize,
        y: usize,
        thr: f64,
        act_gsn: i32,
        max_gsn: i32,
        min_gsn: i32,
    ) -> i32 {
        let nx = self.nx as i64;
        let ny = self.ny as i64;
        let x_max = if act_gsn == 0 { x as i64 } else { nx - 1 };
        let y_max = ny - 1;
        let here = self.idx(x, y);
        let old_gsn = self.gsn[here];
        if act_gsn > 0 {
            // Merging needs a source (numbered min..=max) of larger solid angle than the
            // pixel's own; without one the walk below cannot change anything.
            let own = self.src[old_gsn as usize].av_omega;
            let lo = min_gsn.max(0) as usize;
            let hi = (max_gsn.max(-1) + 1) as usize;
            let larger = self.src[lo.min(self.src.len())..hi.min(self.src.len())]
                .iter()
                .any(|s| own < s.av_omega);
            if !larger {
                return old_gsn;
            }
        }
        let mut new_gsn = old_gsn;
        let mut change = false;
        let mut i_near = if act_gsn > 0 { old_gsn } else { 0 };
        let d0 = self.dir[here];
        for dy in [-1i64, 1] {
            let mut iy = if dy == -1 { y as i64 } else { y as i64 + 1 };
            let mut ixm = [0i64, x as i64, x as i64];
            let mut stop_y = false;
            while iy <= y_max && iy >= 0 && !stop_y {
                let col_base = iy as usize;
                for iix in 1..=2usize {
                    let dx: i64 = iix as i64 * 2 - 3;
                    let mut ix = (ixm[1] + ixm[2]) / 2;
                    let mut stop_x = false;
                    while ix <= x_max && ix >= 0 && !stop_x && !stop_y {
                        let j = ix as usize * self.ny + col_base;
                        let d = dot(&d0, &self.dir[j]);
                        if d >= thr && d <= 1.0 {
                            let g = self.gsn[j];
                            if g > 0 {
                                if act_gsn == 0 {
                                    i_near = g;
                                    stop_x = true;
                                    stop_y = true;
                                } else {
                                    let om = |k: i32| self.src[k as usize].av_omega;
                                    if om(old_gsn) < om(g)
                                        && om(g) > om(new_gsn)
                                        && g >= min_gsn
                                        && g <= max_gsn
                                    {
                                        new_gsn = g;
                                        change = true;
                                        stop_x = true;
                                        stop_y = true;
                                    }
                                }
                            }
                        } else {
                            ixm[iix] = ix - dx;
                            stop_x = true;
                        }
                        ix += dx;
                    }
                }
                iy += dy;
            }
        }
        if change {
            let s = &mut self.src[old_gsn as usize];
            s.av_lum = 0.0;
            s.av_omega = 0.0;
            s.npix = 0.0;
            s.lum_max = 0.0;
            i_near = new_gsn;
            for xx in 0..self.nx {
                for yy in 0..self.ny {
                    if self.gsn[xx * self.ny + yy] == old_gsn {
                        self.add_pixel(xx, yy, new_gsn);
                    }
                }
            }
        }
        i_near
    }

    /// evalglare `find_split`: the last source numbered start..=end with a pixel within the
    /// peak radius, 0 if none. evalglare bounds x by the picture HEIGHT here; kept, but also
    /// bounded by the width so that a wide picture is not read out of bounds.
    pub fn find_split(&self, x: usize, y: usize, thr: f64, start: i32, end: i32) -> i32 {
        let x_max = (self.ny as i64 - 1).min(self.nx as i64 - 1);
        let y_max = self.ny as i64 - 1;
        let d0 = self.dir[self.idx(x, y)];
        let mut found = 0;
        for dy in [-1i64, 1] {
            let mut iy = if dy == -1 { y as i64 } else { y as i64 + 1 };
            while iy <= y_max && iy >= 0 {
                let mut out_r = false;
                for dx in [-1i64, 1] {
                    let mut ix = if dx == -1 { x as i64 } else { x as i64 + 1 };
                    while ix <= x_max && ix >= 0 {
                        let j = ix as usize * self.ny + iy as usize;
                        let d = dot(&d0, &self.dir[j]);
                        if d >= thr && d <= 1.0 {
                            out_r = true;
                            let g = self.gsn[j];
                            if g >= start && g <= end {
                                found = g;
                            }
                        } else {
                            ix = -99;
                        }
                        ix += dx;
                    }
                }
                if !out_r {
                    iy = -99;
                }
                iy += dy;
            }
        }
        found
    }

    /// Direction of a source's centre pixel as evalglare picks it: the mean position
    /// truncated to a pixel (from double, as `pict_get_sigma` and the output do).
    pub fn pixel_at(&self, px: f64, py: f64) -> usize {
        let x = (px as i64).clamp(0, self.nx as i64 - 1) as usize;
        let y = (py as i64).clamp(0, self.ny as i64 - 1) as usize;
        self.idx(x, y)
    }
}

/// pictool's greying on read: every channel becomes luminance/179, stored as float.
#[inline]
pub fn grey(c: &mut [f32; 3]) {
    let l = (luminance(c) / WHTEFFICACY) as f32;
    *c = [l, l, l];
}
