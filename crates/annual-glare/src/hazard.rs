//! The ocular-hazard plot (the one SGHAT and ForgeSolar users read): retinal irradiance
//! against the subtended source angle, log-log, with Ho et al. (2011)'s zones (low
//! potential for after-image, potential for after-image, potential for permanent eye damage)
//! drawn from evalglare-rs's hazard_class, and one point per glare step.

use crate::plot::{Align, Canvas};
use evalglare_rs::reflected::{hazard_class, OcularHazard};

/// Axes: subtended angle 1e-4 .. 1 rad, retinal irradiance 1e-7 .. 1e3 W/cm2.
const X_DEC: (i32, i32) = (-4, 0);
const Y_DEC: (i32, i32) = (-7, 3);

fn zone_colour(h: OcularHazard) -> [u8; 3] {
    match h {
        OcularHazard::LowPotentialForAfterImage => [200, 235, 200],
        OcularHazard::PotentialForAfterImage => [250, 235, 170],
        OcularHazard::PotentialForPermanentEyeDamage => [245, 190, 190],
    }
}

/// The plot; `points` are (subtended angle rad, retinal irradiance W/m2) of the glare steps.
pub fn hazard_png(points: &[(f64, f64)], title: &str) -> Canvas {
    let (pw, ph) = (480i64, 400i64);
    let (left, top) = (80i64, 50i64);
    let mut c = Canvas::new((left + pw + 40) as u32, (top + ph + 70) as u32);
    let xspan = f64::from(X_DEC.1 - X_DEC.0);
    let yspan = f64::from(Y_DEC.1 - Y_DEC.0);
    let to_x = |om: f64| left + ((om.log10() - f64::from(X_DEC.0)) / xspan * pw as f64) as i64;
    let to_y = |er: f64| top + ph - ((er.log10() - f64::from(Y_DEC.0)) / yspan * ph as f64) as i64;
    // the zones, classified pixel by pixel with the very function the study uses
    for py in 0..ph {
        let er_cm2 = 10f64.powf(f64::from(Y_DEC.0) + (ph - py) as f64 / ph as f64 * yspan);
        for px in 0..pw {
            let om = 10f64.powf(f64::from(X_DEC.0) + px as f64 / pw as f64 * xspan);
            let col = zone_colour(hazard_class(om, er_cm2 * 1e4));
            c.put(left + px, top + py, col);
        }
    }
    c.frame(left, top, pw, ph);
    for d in X_DEC.0..=X_DEC.1 {
        let x = to_x(10f64.powi(d));
        c.rect(x, top + ph, 1, 6, [0, 0, 0]);
        c.text(&format!("1e{d}"), x, top + ph + 9, 13, Align::Centre);
    }
    for d in Y_DEC.0..=Y_DEC.1 {
        let y = to_y(10f64.powi(d));
        c.rect(left - 6, y, 6, 1, [0, 0, 0]);
        c.text(&format!("1e{d}"), left - 9, y - 6, 13, Align::Right);
    }
    c.text(
        "subtended source angle (rad)",
        left + pw / 2,
        top + ph + 30,
        15,
        Align::Centre,
    );
    c.text("retinal irradiance (W/cm2)", 8, top - 22, 15, Align::Left);
    c.text(title, left, 6, 17, Align::Left);
    c.text(
        "permanent eye damage",
        left + pw - 8,
        top + 8,
        13,
        Align::Right,
    );
    c.text(
        "after-image",
        left + pw - 8,
        to_y(3e-2) - 6,
        13,
        Align::Right,
    );
    c.text(
        "low potential for after-image",
        left + 8,
        top + ph - 22,
        13,
        Align::Left,
    );
    for &(om, er) in points {
        if om > 0.0 && er > 0.0 {
            let (x, y) = (to_x(om), to_y(er * 1e-4));
            c.rect(x - 2, y - 2, 5, 5, [0, 0, 0]);
            c.rect(x - 1, y - 1, 3, 3, [30, 60, 200]);
        }
    }
    c
}
