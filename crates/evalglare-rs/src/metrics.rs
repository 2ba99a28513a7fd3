//! Glare indices from a list of glare sources, with evalglare 3.06's formulas and its float
//! and double precisions (several indices are single-precision in evalglare; they are
//! rounded to f32 here at the same points so the printed numbers agree).
//!
//! Position index: Guth's (IES handbook form) above the line of sight, Iwata & Osterhaus
//! (CIE 2010, in Kikuchi's coordinates, evalglare 3.02) below it, capped at 16; `-P 1`
//! selects Kim's model.

use crate::frame::{Frame, Source};
use crate::geometry::{angles, sigma_of};

/// Position index of pixel (x, y) (evalglare `get_posindex`, a float).
pub fn posindex_at(frame: &Frame, i: usize, postype: i32) -> f32 {
    let a = angles(&frame.view.vdir, &frame.view.vup, &frame.angle_dir[i]);
    posindex_from(a.phi, a.sigma, a.tau, postype)
}

/// Position index from the angles (radians) of a direction.
pub fn posindex_from(phi: f64, sigma: f64, tau: f64, postype: i32) -> f32 {
    let deg = 180.0 / 3.1415927;
    let mut phi = phi;
    let mut sigma = sigma;
    if phi == 0.0 {
        phi = 0.00001;
    }
    if sigma <= 0.0 {
        sigma = -sigma;
    }
    let tau = tau * deg;
    sigma *= deg;
    let mut p: f32;
    if postype == 1 {
        p = ((sigma - (-0.000009 * tau * tau * tau + 0.0014 * tau * tau + 0.0866 * tau + 21.633))
            / (-0.000009 * tau * tau * tau + 0.0013 * tau * tau + 0.0853 * tau + 8.772))
            .exp() as f32;
    } else {
        p = ((35.2 - 0.31889 * tau - 1.22 * (-2.0 * tau / 9.0).exp()) / 1000.0 * sigma
            + (21.0 + 0.26667 * tau - 0.002963 * tau * tau) / 100000.0 * sigma * sigma)
            .exp() as f32;
        if phi < 0.0 {
            let beta = ((sigma / deg).tan() * (1.0 + 0.3225 * (tau / deg).cos().powi(2)).sqrt())
                .atan()
                * deg;
            p = (6.49 / 1000.0 * beta + 21.0 / 100000.0 * beta * beta).exp() as f32;
        }
        if p > 16.0 {
            p = 16.0;
        }
    }
    p
}

/// Position index of a glare source: evalglare passes the mean position as float and
/// pictool truncates it to a pixel.
pub fn source_posindex(frame: &Frame, s: &Source, postype: i32) -> f32 {
    let x = (s.av_posx as f32) as f64;
    let y = (s.av_posy as f32) as f64;
    posindex_at(frame, frame.pixel_at(x, y), postype)
}

/// The sources that count (npix > 0) with their position indices.
#[derive(Debug, Clone, Copy)]
pub struct Counted {
    pub lum: f64,
    pub omega: f64,
    pub pos: f64,
    /// Angle from the line of sight of the truncated centre pixel (radians).
    pub sigma: f64,
}

pub fn counted_sources(frame: &Frame, postype: i32) -> Vec<Counted> {
    frame
        .src
        .iter()
        .filter(|s| s.npix > 0.0)
        .map(|s| Counted {
            lum: s.av_lum,
            omega: s.av_omega,
            pos: source_posindex(frame, s, postype) as f64,
            sigma: sigma_of(
                &frame.view.vdir,
                &frame.angle_dir[frame.pixel_at(s.av_posx, s.av_posy)],
            ),
        })
        .collect()
}

/// DGP coefficients of `-w`: a1..a5, c1..c3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DgpCoefficients {
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub a4: f64,
    pub a5: f64,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
}

impl Default for DgpCoefficients {
    /// Wienold & Christoffersen 2006.
    fn default() -> Self {
        DgpCoefficients {
            a1: 2.0,
            a2: 1.0,
            a3: 1.87,
            a4: 2.0,
            a5: 1.0,
            c1: 5.87e-05,
            c2: 0.092,
            c3: 0.159,
        }
    }
}

/// Daylight glare probability (evalglare `get_dgp`, no low-light correction), capped at 1.
/// `any_source` is evalglare's `igs > 0` (a source was ever created).
pub fn dgp(src: &[Counted], e_v: f64, any_source: bool, k: &DgpCoefficients) -> f64 {
    let mut d = if any_source {
        let mut sum = 0.0;
        for s in src {
            sum += s.lum.powf(k.a1) / s.pos.powf(k.a4) * s.omega.powf(k.a2);
        }
        k.c1 * e_v.powf(k.a5) + k.c3 + k.c2 * (1.0 + sum / e_v.powf(k.a3)).log10()
    } else {
        k.c3 + k.c1 * e_v.powf(k.a5)
    };
    if d > 1.0 {
        d = 1.0;
    }
    d
}

/// The low-light correction of DGP (Wienold 2009), applied below 1000 lx.
pub fn low_light_factor(e_v: f64) -> f64 {
    if e_v < 1000.0 {
        (0.024 * e_v - 4.0).exp() / (1.0 + (0.024 * e_v - 4.0).exp())
    } else {
        1.0
    }
}

/// Daylight glare index (Hopkinson/Chauvel), float as in evalglare.
pub fn dgi(src: &[Counted], lum_backg: f32) -> f32 {
    let mut sum: f32 = 0.0;
    for s in src {
        let omega_s = (s.omega / s.pos / s.pos) as f32;
        sum = (sum as f64
            + 0.478 * s.lum.powf(1.6) * (omega_s as f64).powf(0.8)
                / (lum_backg as f64 + 0.07 * s.omega.powf(0.5) * s.lum)) as f32;
    }
    (10.0 * (sum as f64).log10()) as f32
}

/// Modified DGI (Fisekis 2003): adaptation luminance Ev/pi instead of the background.
pub fn dgi_mod(src: &[Counted], lum_a: f32) -> f32 {
    let mut sum: f32 = 0.0;
    for s in src {
        let omega_s = (s.omega / s.pos / s.pos) as f32;
        sum = (sum as f64
            + 0.478 * s.lum.powf(1.6) * (omega_s as f64).powf(0.8)
                / ((lum_a as f64).powf(0.85) + 0.07 * s.omega.powf(0.5) * s.lum))
            as f32;
    }
    (10.0 * (sum as f64).log10()) as f32
}

fn sum_l2_omega_p2(src: &[Counted]) -> f64 {
    let mut sum = 0.0;
    for s in src {
        sum += (s.lum / s.pos).powi(2) * s.omega;
    }
    sum
}

/// Unified glare rating (CIE 117): 0 without sources, -99 for a non-positive background.
pub fn ugr(src: &[Counted], lum_backg: f64) -> f32 {
    let sum = sum_l2_omega_p2(src);
    let mut u = (8.0 * (0.25 / lum_backg * sum).log10()) as f32;
    if sum == 0.0 {
        u = 0.0;
    }
    if lum_backg <= 0.0 {
        u = -99.0;
    }
    u
}

/// Experimental UGR (Fisekis 2003).
pub fn ugr_exp(src: &[Counted], lum_backg: f64, lum_a: f64) -> f32 {
    let mut sum = 0.0;
    for s in src {
        sum += (1.0 / s.pos).powi(2) * s.lum * s.omega;
    }
    (8.0 * lum_a.log10() + 8.0 * (sum / lum_backg).log10()) as f32
}

/// Unified glare probability (Hirning 2014).
pub fn ugp(src: &[Counted], lum_backg: f64) -> f32 {
    (0.26 * (0.25 / lum_backg * sum_l2_omega_p2(src)).log10()) as f32
}

/// Updated unified glare probability (Hirning 2016).
pub fn ugp2(src: &[Counted], lum_backg: f64) -> f32 {
    let sum = sum_l2_omega_p2(src);
    (1.0 / (1.0 + 2.0 / 7.0 * (sum / lum_backg).powf(-0.2)).powf(10.0)) as f32
}

/// CIE glare index (Einhorn).
pub fn cgi(src: &[Counted], e_v: f64, e_v_dir: f64) -> f32 {
    let sum = sum_l2_omega_p2(src);
    (8.0 * ((2.0 * (1.0 + e_v_dir / 500.0) / e_v) * sum).log10()) as f32
}

/// Discomfort glare rating, the base of VCP.
pub fn dgr(src: &[Counted], lum_a: f64) -> f32 {
    let mut sum = 0.0;
    for s in src {
        sum += (0.5 * s.lum * (20.4 * s.omega + 1.52 * s.omega.powf(0.2) - 0.075))
            / (s.pos * lum_a.powf(0.44));
    }
    sum.powf((src.len() as f64).powf(-0.0914)) as f32
}

/// Visual comfort probability from DGR.
pub fn vcp(dgr: f32) -> f32 {
    let mut v =
        (50.0 * libm::erf((6.374 - 1.3227 * (dgr as f64).ln()) / 1.414213562373) + 50.0) as f32;
    if dgr > 750.0 {
        v = 0.0;
    }
    if dgr < 20.0 {
        v = 100.0;
    }
    v
}

/// Veiling luminance after Poynter (evalglare `get_disability`).
pub fn lveil_poynter(src: &[Counted]) -> f32 {
    let deg = 180.0 / 3.1415927;
    let mut sum = 0.0;
    for s in src {
        sum += s.lum * (s.sigma + 0.00000000001).cos() * s.omega / (deg * s.sigma + 0.00000000001);
    }
    (5.0 * sum) as f32
}

/// PGSV contrast part (Osterhaus); only meaningful when the mask is the window.
pub fn pgsv_con(omega_mask: f64, lum_mask_av: f64, lavg: f64) -> f32 {
    let lb = (2.0 * 3.14159265359 * lavg - lum_mask_av * omega_mask)
        / (2.0 * 3.14159265359 - omega_mask);
    (3.2 * lum_mask_av.log10() - 0.64 * omega_mask.log10()
        + (0.79 * omega_mask.log10() - 0.61) * lb.log10()
        - 8.2) as f32
}

/// PGSV saturation part.
pub fn pgsv_sat(e_v: f64) -> f32 {
    (3.3 - (0.57 + 3.3) / (1.0 + (e_v / 3.14159265359 / 1250.0).powf(1.7))) as f32
}

/// PGSV: the contrast or the saturation form, whichever applies.
pub fn pgsv(e_v: f64, omega_mask: f64, lum_mask_av: f64, ltask: f64, lavg: f64) -> f32 {
    let lb = (2.0 * 3.14159265359 * lavg - lum_mask_av * omega_mask)
        / (2.0 * 3.14159265359 - omega_mask);
    if lb == 0.0 {
        eprintln!(" warning: Background luminance is 0 or masking area = full image! pgsv cannot be calculated (set to -99)!!");
        -99.0
    } else if (lum_mask_av / lb) > (e_v / (3.14159265359 * ltask)) {
        pgsv_con(omega_mask, lum_mask_av, lavg)
    } else {
        pgsv_sat(e_v)
    }
}
