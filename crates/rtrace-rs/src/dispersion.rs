//! Dispersion of light sources seen through a `dielectric` with a Hartmann constant
//! (Radiance dielectric.c `disperse()` and spec_rgb.c `spec_rgb()`), switched on by this
//! project's rtrace/rpict option `-dH+`.
//!
//! Radiance computes it only when compiled with `-DDISPERSE` (its SCons build does so; the
//! CMake build of the 6.0a reference binaries does not, so they never disperse and `-dH`
//! is off by default to match them). The model, to first order: the entry and exit points
//! of a ray through the glass stay fixed while the index follows Hartmann's equation
//! `n(λ) = n0 + hc/λ`; a first-order expansion of the two refractions in `n` gives the
//! direction `dv` in which the exit ray fans out with wavelength. For each light source
//! within `acos(0.997)` of the exit ray, the wavelengths that reach the two sides of the
//! source's disc in that fan bound a band of the spectrum, whose colour (from the CIE 1931
//! tristimulus integrals) replaces the plain refracted ray's value.
//!
//! The cumulative tristimulus table is derived here from the CIE 1931 2 degree observer
//! (data/cie1931_2deg_5nm.tsv): 5 nm samples summed from 360 nm up to each 10 nm step plus
//! 5 nm, normalised to 255 and rounded. Radiance's own table is not a reproducible
//! integration of the CIE data (its ȳ has a heavier blue tail); of the variants tried
//! (1, 5 or 10 nm data, sums or trapezoids, up to w, w + 5 or w + 10 nm, rounded or
//! truncated; the CIE 1964 10 degree observer and the Judd and Judd-Vos ȳ are no closer)
//! this one has the fewest differing entries (53 of 120, by 1 to 11) and the smallest
//! median error on dispersed rays against Radiance's DISPERSE build.

use crate::geometry::FTINY;
pub use crate::ray::RefractionEntry;
use crate::ray::{bright, rtype, Color, Ray};
use crate::renderer::Tracer;
use crate::source::SrcIndex;
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Hartmann's λ for the nominal index `n0 + hc/MEAN_LAMBDA` (dielectric.c MLAMBDA).
pub const MEAN_LAMBDA: f64 = 500.0;
const MAX_LAMBDA: i32 = 779;
const MIN_LAMBDA: i32 = 380;
/// Sources farther than this cosine from the exit ray are not checked (MINCOS).
const MIN_COS: f64 = 0.997;

/// First wavelength of the tristimulus table, its step and its length (nm).
const START_WL: i32 = 380;
const INC_WL: i32 = 10;
const N_INC: usize = 40;

const CIE_DATA: &str = include_str!("../data/cie1931_2deg_5nm.tsv");

/// The cumulative X, Y, Z tristimulus integrals at 380, 390, ... 770 nm, 0..255.
pub fn chroma_table() -> &'static [[u8; N_INC]; 3] {
    static TABLE: OnceLock<[[u8; N_INC]; 3]> = OnceLock::new();
    TABLE.get_or_init(|| derive_chroma(CIE_DATA))
}

/// Cumulative, normalised tristimulus integrals from a table of `nm xbar ybar zbar` lines.
fn derive_chroma(text: &str) -> [[u8; N_INC]; 3] {
    let samples: Vec<(f64, [f64; 3])> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            (v.len() == 4).then(|| (v[0], [v[1], v[2], v[3]]))
        })
        .collect();
    let mut table = [[0u8; N_INC]; 3];
    for (c, row) in table.iter_mut().enumerate() {
        let total: f64 = samples.iter().map(|s| s.1[c]).sum();
        if total <= 0.0 {
            continue;
        }
        for (k, v) in row.iter_mut().enumerate() {
            let upto = (START_WL + INC_WL * k as i32) as f64 + 0.5 * INC_WL as f64;
            let part: f64 = samples
                .iter()
                .filter(|s| s.0 <= upto + 1e-9)
                .map(|s| s.1[c])
                .sum();
            *v = (255.0 * part / total + 0.5).floor().clamp(0.0, 255.0) as u8;
        }
    }
    table
}

/// Table entry `idx` of row `c` as spec_cie() reads it: the rows lie one after another in
/// memory, so an index past a row's end reads the next row (Radiance reads past the last
/// row too, for bands starting above 770 nm; that memory reads as 0 here).
fn chroma_at(t: &[[u8; N_INC]; 3], c: usize, idx: i32) -> i32 {
    let flat = c as i64 * N_INC as i64 + idx as i64;
    if (0..(3 * N_INC) as i64).contains(&flat) {
        t[flat as usize / N_INC][flat as usize % N_INC] as i32
    } else {
        0
    }
}

/// CIE XYZ of the band of an equal-energy spectrum from `s` to `e` nm (Radiance
/// spec_cie()), each coordinate integrating to 1 over the whole spectrum.
pub fn spec_cie(s: i32, e: i32) -> [f64; 3] {
    let t = chroma_table();
    let s = (s - START_WL).max(0);
    let e = e - START_WL;
    if e <= s {
        return [0.0; 3];
    }
    let e = e.min(INC_WL * (N_INC as i32 - 1) - 1);
    let (de, re) = (e / INC_WL, e % INC_WL);
    let (ds, rs) = (s / INC_WL, s % INC_WL);
    let mut col = [0.0f64; 3];
    for (c, v) in col.iter_mut().enumerate() {
        let upper = chroma_at(t, c, de) * (INC_WL - re) + chroma_at(t, c, de + 1) * re;
        // Radiance spec_cie()'s quirk, reproduced on purpose: the lower bound's
        // interpolation subtracts its second term instead of adding it, so a band that
        // starts between two table steps loses twice that term (rtrace with dispersion).
        let lower = chroma_at(t, c, ds) * (INC_WL - rs) - chroma_at(t, c, ds + 1) * rs;
        // the colour is float in Radiance
        *v = ((upper - lower) as f32 as f64 + 0.5) * (1.0 / (256 * INC_WL) as f64);
        *v = *v as f32 as f64;
    }
    col
}

/// Radiance's XYZ to RGB matrix for its standard primaries and equal-energy white
/// (xyz2rgbmat, no white balance), stored as float like Radiance's COLORMAT.
fn xyz_to_rgb_matrix() -> &'static [[f64; 3]; 3] {
    static M: OnceLock<[[f64; 3]; 3]> = OnceLock::new();
    M.get_or_init(|| {
        let p = rad_picture::color::STD_PRIMARIES;
        // primaries' XYZ (columns) scaled so that R = G = B = 1 gives the white point
        let prim = |i: usize| DVec3::new(p[i][0], p[i][1], 1.0 - p[i][0] - p[i][1]);
        let pm = glam::DMat3::from_cols(prim(0), prim(1), prim(2));
        let w = DVec3::new(p[3][0] / p[3][1], 1.0, (1.0 - p[3][0] - p[3][1]) / p[3][1]);
        let scale = pm.inverse() * w;
        let rgb2xyz =
            glam::DMat3::from_cols(prim(0) * scale.x, prim(1) * scale.y, prim(2) * scale.z);
        let inv = rgb2xyz.inverse();
        let mut m = [[0.0; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = inv.col(j)[i] as f32 as f64;
            }
        }
        m
    })
}

/// CIE XYZ to Radiance RGB, clipped to the lower gamut boundary by desaturating towards
/// the grey of the same Y (Radiance cie_rgb() with clipgamut(CGAMUT_LOWER)).
pub fn cie_rgb(xyz: [f64; 3]) -> Color {
    let m = xyz_to_rgb_matrix();
    let mut rgb = [0.0f64; 3];
    for (i, v) in rgb.iter_mut().enumerate() {
        *v = (m[i][0] * xyz[0] + m[i][1] * xyz[1] + m[i][2] * xyz[2]) as f32 as f64;
    }
    let brt = xyz[1];
    if brt < 0.0 {
        return Color::ZERO;
    }
    let mut vv = 1.0f64;
    let mut clipped = false;
    for &c in &rgb {
        if c < 0.0 {
            vv = vv.min((0.0 - brt) / (c - brt));
            clipped = true;
        }
    }
    if clipped {
        for c in &mut rgb {
            *c = vv * *c + (1.0 - vv) * brt;
        }
    }
    Color::new(rgb[0], rgb[1], rgb[2])
}

/// RGB of the spectral band `s`..`e` nm (Radiance spec_rgb()).
pub fn spec_rgb(s: i32, e: i32) -> Color {
    cie_rgb(spec_cie(s, e))
}

/// The wavelength (nm, truncated to an integer) whose exit ray points along `lr` in the
/// dispersion fan of exit ray `v2` and fan direction `dv`, or -1 when there is none
/// (dielectric.c lambda()).
fn lambda(n0: f64, hc: f64, v2: DVec3, dv: DVec3, lr: DVec3) -> i32 {
    let lr_x_dv = lr.cross(dv);
    let Some(i) = (0..3).find(|&i| lr_x_dv[i] > FTINY || lr_x_dv[i] < -FTINY) else {
        return -1;
    };
    let v2_x_lr = v2.cross(lr);
    let d = hc / MEAN_LAMBDA;
    let denom = d + v2_x_lr[i] / lr_x_dv[i] * (n0 + d);
    if denom < FTINY {
        return -1;
    }
    // C's double-to-int conversion truncates (saturating here where C is undefined)
    (hc / denom) as i32
}

/// Add the dispersed light sources seen along exit ray `vt` of ray `r` leaving a
/// dielectric of index `n0` and Hartmann constant `hc` (Radiance disperse()): `tr` is the
/// transmission, `cext`/`albedo` the medium outside. Returns false when no source was
/// dispersed, so the caller traces the refracted ray as usual.
#[allow(clippy::too_many_arguments)]
pub fn disperse(
    t: &mut Tracer,
    r: &mut Ray,
    n0: f64,
    hc: f64,
    vt: DVec3,
    tr: f64,
    cext: Color,
    albedo: Color,
) -> bool {
    let (v1, n1) = if r.crtype & rtype::REFRACTED == 0 {
        // the ray started inside the material
        (r.dir, -r.dir)
    } else {
        match r.refraction_entry {
            // entered through a second refraction: Radiance gives up ("too difficult")
            Some(e) if e.nested => return false,
            Some(e) => (e.dir, e.normal),
            None => return false,
        }
    };
    let (v2, n2) = (vt, r.ron);
    let dv = v1 + v2 - n1 * (1.0 / n1.dot(v1)) - n2 * (1.0 / n2.dot(v2));
    if dv.dot(dv) <= FTINY {
        return false;
    }
    let v2_x_dv = v2.cross(dv);
    let v2_x_dv_sq = v2_x_dv.dot(v2_x_dv);
    let mut added = Color::ZERO;
    let mut success = 0usize;
    let mut si = SrcIndex::new();
    let mut sray = r.clone();
    while t.srcray(&mut sray, r, &mut si) {
        if sray.dir.dot(v2) < MIN_COS {
            continue;
        }
        // the source direction projected into the plane of the fan
        let d = v2_x_dv.dot(sray.dir) / v2_x_dv_sq;
        sray.dir -= v2_x_dv * d;
        let l = lambda(n0, hc, v2, dv, sray.dir);
        if !(MIN_LAMBDA..=MAX_LAMBDA).contains(&l) {
            continue;
        }
        sray.cext = cext;
        sray.albedo = albedo;
        sray.dir = sray.dir.normalize();
        t.rayvalue(&mut sray);
        if bright(sray.rcol) <= FTINY {
            continue;
        }
        // the wavelengths reaching the two sides of the source's disc
        let across = v2_x_dv.cross(sray.dir);
        let radius = (si.dom / v2_x_dv_sq / PI).sqrt();
        let l1 = lambda(n0, hc, v2, dv, sray.dir + across * radius);
        if l1 < 0 {
            continue;
        }
        let l2 = lambda(n0, hc, v2, dv, sray.dir - across * radius);
        if l2 < 0 {
            continue;
        }
        let band = if l1 < l2 {
            spec_rgb(l1, l2)
        } else {
            spec_rgb(l2, l1)
        };
        added += band * sray.rcol * tr;
        success += 1;
    }
    r.rcol += added;
    success > 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chroma_table_is_cumulative_and_normalised() {
        let t = chroma_table();
        for row in t {
            // monotone (a cumulative integral) and reaching the full 255 by 770 nm
            assert!(row.windows(2).all(|w| w[0] <= w[1]), "{row:?}");
            assert_eq!(row[N_INC - 1], 255);
        }
        // the derivation's anchors, by hand from the CIE 1931 table: the ȳ integral is half
        // its total at 555-560 nm (k = 17..18), and z̄ is 99 % done by 530 nm
        assert!(t[1][17] < 128 && t[1][18] > 128, "{:?}", t[1]);
        assert!(t[2][15] >= 253, "{:?}", t[2]);
    }

    #[test]
    fn full_spectrum_is_white() {
        // 380..769 nm of an equal-energy spectrum: X = Y = Z = (2550 + .5)/2560 by the
        // table's normalisation, so R = G = B within the float matrix's rounding (1e-6)
        let c = spec_cie(380, 779);
        for v in c {
            assert!((v - 2550.5 / 2560.0).abs() < 1e-6, "{c:?}");
        }
        let rgb = spec_rgb(380, 779);
        assert!(
            (rgb.x - rgb.y).abs() < 1e-5 && (rgb.y - rgb.z).abs() < 1e-5,
            "{rgb}"
        );
    }

    #[test]
    fn lower_bound_quirk_subtracts_the_second_term() {
        // s = 505 nm: lower = c[12]*5 - c[13]*5 (Radiance's sign), not c[12]*5 + c[13]*5
        let t = chroma_table();
        let c = spec_cie(505, 600);
        let upper = t[1][22] as i32 * 10;
        let lower = t[1][12] as i32 * 5 - t[1][13] as i32 * 5;
        let want = ((upper - lower) as f64 + 0.5) / 2560.0;
        assert!((c[1] - want).abs() < 1e-7, "{} {}", c[1], want);
        assert_eq!(spec_cie(600, 600), [0.0; 3]);
    }

    #[test]
    fn matrix_matches_radiance_brightness_row() {
        // the inverse of the XYZ->RGB matrix has RGB_TO_Y as its Y row (to float precision)
        let m = xyz_to_rgb_matrix();
        let mm = glam::DMat3::from_cols(
            DVec3::new(m[0][0], m[1][0], m[2][0]),
            DVec3::new(m[0][1], m[1][1], m[2][1]),
            DVec3::new(m[0][2], m[1][2], m[2][2]),
        );
        let inv = mm.inverse();
        let y = rad_picture::color::RGB_TO_Y;
        for j in 0..3 {
            assert!((inv.col(j)[1] - y[j]).abs() < 1e-6, "{j}");
        }
    }
}
