//! The seed paper's reflected-glare metric: the solid angle of the pixels brighter than an
//! absolute luminance (default 30,000 cd/m2), the corneal irradiance they cause, and the
//! retinal irradiance and ocular-hazard class of Ho, Ghanbari & Diver (2011).
//!
//! Ho's equations: the subtended angle of a disc of solid angle Omega is
//! `omega = 2 acos(1 - Omega / (2 pi))`; the retinal image diameter `d_r = 0.017 m * omega`
//! (eye focal length 17 mm); the retinal irradiance `E_r = 0.5 E_c (d_p / d_r)^2` with a
//! pupil diameter d_p = 2 mm and an ocular transmission of 0.5.
//!
//! Hazard thresholds (C. K. Ho, C. M. Ghanbari, R. B. Diver, "Methodology to assess
//! potential glint and glare hazards from concentrating solar power plants: analytical
//! models and experimental validation", J. Sol. Energy Eng. 133 (2011) 031021), retinal
//! irradiance in W/cm2 against the subtended angle omega in rad:
//!  * permanent eye damage (retinal burn): E_r >= 0.118 / omega for omega >= 0.00118 rad,
//!    and E_r >= 100 W/cm2 below that angle;
//!  * potential for after-image (flash blindness, 0.15 s): E_r >= 3.59e-5 / omega;
//!  * below: low potential for after-image.
//!
//! These coefficients could not be checked against the paper's text with the tools of this
//! project; they are the boundaries of Ho et al.'s hazard plot as reproduced in the Solar
//! Glare Hazard Analysis Tool documentation. The seed paper's worked example falls in the
//! after-image band, far (factor 20 and more) from both boundaries.

use crate::frame::luminance;
use crate::geometry::{EvalView, Grid, ViewKind};
use rayon::prelude::*;

/// Ocular-hazard class of Ho et al. (2011).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OcularHazard {
    LowPotentialForAfterImage,
    PotentialForAfterImage,
    PotentialForPermanentEyeDamage,
}

impl std::fmt::Display for OcularHazard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            OcularHazard::LowPotentialForAfterImage => "low potential for after-image",
            OcularHazard::PotentialForAfterImage => "potential for after-image",
            OcularHazard::PotentialForPermanentEyeDamage => "potential for permanent eye damage",
        })
    }
}

/// Ho et al.'s retinal quantities for a source of solid angle `omega_sr` (sr) causing the
/// corneal irradiance `e_c` (W/m2): subtended angle (rad), retinal image diameter (m) and
/// retinal irradiance (W/m2).
pub fn ho_retinal(omega_sr: f64, e_c: f64) -> (f64, f64, f64) {
    let omega = 2.0 * (1.0 - omega_sr / (2.0 * std::f64::consts::PI)).acos();
    let d_r = 0.017 * omega;
    let e_r = if d_r > 0.0 {
        0.5 * e_c * (0.002 * 0.002 / (d_r * d_r))
    } else {
        0.0
    };
    (omega, d_r, e_r)
}

/// Ho et al. 2011's hazard class for retinal irradiance `e_r` (W/m2) and subtended angle
/// `omega` (rad).
pub fn hazard_class(omega: f64, e_r: f64) -> OcularHazard {
    let e_r_cm2 = e_r * 1e-4;
    if omega.is_nan() || e_r_cm2.is_nan() || omega <= 0.0 || e_r_cm2 <= 0.0 {
        return OcularHazard::LowPotentialForAfterImage;
    }
    let burn = if omega >= 0.00118 {
        0.118 / omega
    } else {
        100.0
    };
    if e_r_cm2 >= burn {
        OcularHazard::PotentialForPermanentEyeDamage
    } else if e_r_cm2 >= 3.59e-5 / omega {
        OcularHazard::PotentialForAfterImage
    } else {
        OcularHazard::LowPotentialForAfterImage
    }
}

/// evalglare's -A rule: a mask pixel counts when its luminance exceeds 0.1 cd/m2.
pub const MASK_LUMINANCE: f64 = 0.1;

/// The result for one picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflectedGlare {
    /// Luminance threshold used (cd/m2).
    pub threshold: f64,
    /// Number of pixels over the threshold.
    pub pixels: usize,
    /// Their total solid angle (sr).
    pub solid_angle: f64,
    /// Corneal irradiance from those pixels, eye facing the source (W/m2 at 179 lm/W).
    pub corneal_irradiance: f64,
    /// Same, on a plane facing the view direction (cosine-weighted, W/m2).
    pub corneal_irradiance_view: f64,
    /// Ho's subtended angle (rad), retinal image diameter (m), retinal irradiance (W/m2).
    pub subtended_angle: f64,
    pub retinal_diameter: f64,
    pub retinal_irradiance: f64,
    pub hazard: OcularHazard,
}

/// Per-pixel geometry of a view at one resolution, computed once and reused for every
/// picture of an annual study. Pixels are in rad-picture's order (row 0 = top).
pub struct ReflectedGeometry {
    pub width: usize,
    pub height: usize,
    /// Solid angle of each pixel (0 where evalglare would not count it).
    omega: Vec<f64>,
    /// Cosine to the view direction.
    cosine: Vec<f64>,
}

impl ReflectedGeometry {
    /// Geometry of `view` (set up) at `width` x `height`, counting the pixels evalglare
    /// counts (in front of an angular fisheye, positive solid angle).
    pub fn new(view: &EvalView, width: usize, height: usize) -> ReflectedGeometry {
        let grid = Grid {
            view,
            nx: width,
            ny: height,
        };
        let angular = view.kind == ViewKind::Angular;
        let n = width * height;
        let mut omega = vec![0.0; n];
        let mut cosine = vec![0.0; n];
        omega
            .par_chunks_mut(width.max(1))
            .zip(cosine.par_chunks_mut(width.max(1)))
            .enumerate()
            .for_each(|(r, (om, co))| {
                let y = height - 1 - r;
                for x in 0..width {
                    if let Some(d) = grid.dir(x, y) {
                        let c = crate::geometry::dot(&d, &view.vdir);
                        let o = grid.solid_angle(x, y);
                        if (!angular || c >= 0.0) && o > 0.0 {
                            om[x] = o;
                            co[x] = c;
                        }
                    }
                }
            });
        ReflectedGeometry {
            width,
            height,
            omega,
            cosine,
        }
    }
}

/// The reflected-glare metric of one picture: `pixels` in rad-picture's order (row 0 = top,
/// values as in the file), `exposure` the header's, `mask` (same size, non-zero luminance
/// = counted, like evalglare's -A) optional. Pure function; parallel over rows, with the
/// same result for any thread count and run.
pub fn reflected_glare(
    geom: &ReflectedGeometry,
    pixels: &[[f32; 3]],
    exposure: f64,
    mask: Option<&[[f32; 3]]>,
    threshold: f64,
) -> ReflectedGlare {
    let sf = 1.0 / exposure;
    let w = geom.width.max(1);
    let (count, om, ec, ecv) = pixels
        .par_chunks(w)
        .enumerate()
        .map(|(r, row)| {
            let mut acc = (0usize, 0.0, 0.0, 0.0);
            for (x, p) in row.iter().enumerate() {
                let i = r * w + x;
                let o = geom.omega.get(i).copied().unwrap_or(0.0);
                if o <= 0.0 {
                    continue;
                }
                if let Some(m) = mask {
                    if m.get(i).is_none_or(|c| luminance(c) <= MASK_LUMINANCE) {
                        continue;
                    }
                }
                let l = luminance(p) * sf;
                if l > threshold {
                    acc.0 += 1;
                    acc.1 += o;
                    acc.2 += l * o;
                    acc.3 += l * o * geom.cosine[i];
                }
            }
            acc
        })
        // Rows summed in order after the parallel pass: rayon's reduce() would add in
        // whatever order work was stolen, and the last bit would change from run to run.
        .collect::<Vec<_>>()
        .into_iter()
        .fold((0, 0.0, 0.0, 0.0), |a, b| {
            (a.0 + b.0, a.1 + b.1, a.2 + b.2, a.3 + b.3)
        });
    let e_c = ec / crate::frame::WHTEFFICACY;
    let (omega, d_r, e_r) = ho_retinal(om, e_c);
    ReflectedGlare {
        threshold,
        pixels: count,
        solid_angle: om,
        corneal_irradiance: e_c,
        corneal_irradiance_view: ecv / crate::frame::WHTEFFICACY,
        subtended_angle: omega,
        retinal_diameter: d_r,
        retinal_irradiance: e_r,
        hazard: hazard_class(omega, e_r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_paper_worked_example() {
        // Omega = 9.5e-3 sr, E_c = 940 W/m2. The paper quotes omega ~ 0.11 rad,
        // d_r = 1.9e-3 m (two figures: [1.85, 1.95] mm) and E_r ~ 523 W/m2; E_r follows
        // from d_r, so the two-figure d_r bounds it to [0.5*940*4e-6/1.95e-3^2,
        // 0.5*940*4e-6/1.85e-3^2] = [494, 549] W/m2.
        let (omega, d_r, e_r) = ho_retinal(9.5e-3, 940.0);
        assert!((omega - 0.11).abs() < 0.005, "{omega}");
        assert!((1.85e-3..1.95e-3).contains(&d_r), "{d_r}");
        assert!((494.0..549.0).contains(&e_r), "{e_r}");
        // Exact values by hand: omega = 2 acos(1 - 9.5e-3/(2 pi)) = 0.109985 rad,
        // E_r = 470 * 4e-6 / (0.017 * 0.109985)^2 = 537.8 W/m2 (to 1e-3 relative).
        assert!((omega - 0.109985).abs() < 1e-5);
        assert!((e_r / 537.8 - 1.0).abs() < 1e-3, "{e_r}");
        assert_eq!(
            hazard_class(omega, e_r),
            OcularHazard::PotentialForAfterImage
        );
    }

    #[test]
    fn hazard_classes_at_the_boundaries() {
        // Just above and below each boundary at omega = 0.01 rad (thresholds in W/cm2,
        // E_r in W/m2 = 1e4 W/cm2).
        let w = 0.01;
        assert_eq!(
            hazard_class(w, 1.01e4 * 0.118 / w),
            OcularHazard::PotentialForPermanentEyeDamage
        );
        assert_eq!(
            hazard_class(w, 0.99e4 * 0.118 / w),
            OcularHazard::PotentialForAfterImage
        );
        assert_eq!(
            hazard_class(w, 0.99e4 * 3.59e-5 / w),
            OcularHazard::LowPotentialForAfterImage
        );
        assert_eq!(
            hazard_class(0.0, 0.0),
            OcularHazard::LowPotentialForAfterImage
        );
    }
}
