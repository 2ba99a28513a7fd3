//! Sampling against lookups: for each non-diffuse component of the lobed fixture glazings
//! (Klems quarter basis, isotropic and anisotropic tensor trees), the directional
//! hemispherical value the sampler reports must equal the integral of the looked-up values
//! over the exiting hemisphere, and the mean of the exiting z (and x) over samples must equal
//! the value-weighted mean of the same integral.

use glam::DVec3;
use rad_bsdf::{geom, Bsdf, Df};
use std::path::Path;

fn load(name: &str) -> Bsdf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/bsdf")
        .join(name);
    Bsdf::load(&p, name).unwrap()
}

/// (integral of f cos, of f cos z, of f cos x) over the hemisphere `front`, by a stratified
/// grid uniform in projected solid angle.
fn integrate(df: &Df, inv: DVec3, front: bool) -> [f64; 3] {
    let n = 300;
    let mut s = [0.0; 3];
    for i in 0..n {
        for j in 0..n {
            let sq = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
            let o = geom::square_to_hemisphere(sq, front);
            let f = df.value(inv, o).unwrap_or(0.0);
            s[0] += f;
            s[1] += f * o.z.abs();
            s[2] += f * o.x;
        }
    }
    let w = std::f64::consts::PI / (n * n) as f64;
    s.map(|v| v * w)
}

fn check(file: &str, df: &Df, inv: DVec3, front_out: bool) {
    let [hemi, hz, hx] = integrate(df, inv, front_out);
    // a deterministic uniform stream (64-bit LCG, top 53 bits)
    let mut rng = rad_testkit::Lcg(12345);
    let nsamp = 40000;
    let (mut total, mut mz, mut mx) = (0.0, 0.0, 0.0);
    for k in 0..nsamp {
        let x = (k as f64 + rng.unit()) / nsamp as f64;
        let (t, o) = df.sample(inv, x, &mut || rng.unit()).unwrap();
        assert!(
            o.z == 0.0 || (o.z > 0.0) == front_out,
            "{file}: sample on the wrong side"
        );
        total = t;
        mz += o.z.abs();
        mx += o.x;
    }
    mz /= nsamp as f64;
    mx /= nsamp as f64;
    // the grid resolves the data's cells to well under 2 %; the stratified samples'
    // means are good to a few 1e-3
    assert!(
        (total - hemi).abs() <= 0.02 * hemi,
        "{file}: sampler total {total}, integral {hemi}"
    );
    assert!(
        (mz - hz / hemi).abs() <= 0.02,
        "{file}: mean z {mz}, integral {}",
        hz / hemi
    );
    assert!(
        (mx - hx / hemi).abs() <= 0.02,
        "{file}: mean x {mx}, integral {}",
        hx / hemi
    );
}

#[test]
fn samples_follow_the_looked_up_values() {
    let inv = DVec3::new(0.3, 0.2, 0.93).normalize();
    for file in ["lobed_klemsq.xml", "lobed_tt3.xml", "lobed_tt4.xml"] {
        let b = load(file);
        check(file, b.rf.as_ref().unwrap(), inv, true);
        check(file, b.transmission(true).unwrap(), inv, false);
    }
}
