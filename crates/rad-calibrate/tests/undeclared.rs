//! Data with an effect the tool is not told about, among distractor columns that
//! correlate with it (issue 15, item 5): the tool must name the right variable and form
//! and at least halve the held-out error; on noise alone it must report no effect. Each
//! test prints its numbers (`cargo test --release -p rad-calibrate --test undeclared --
//! --nocapture`), which the README quotes.

use rad_calibrate::engine::{calibrate, Calibration, Candidate, Dataset, Options, SplitMix};
use rad_calibrate::forms::units_of;
use rad_calibrate::image::image_dataset;
use rad_picture::{Picture, View};

fn column(name: &str, values: Vec<f64>) -> Candidate {
    Candidate {
        units: units_of(name, &values),
        name: name.to_string(),
        values,
    }
}

/// The one effect found, its held-out rmse_log before and after, printed.
fn check(case: &str, cal: &Calibration, variable: &str, form: &str) -> (f64, f64) {
    let r = &cal.report;
    let (before, after) = (
        r.holdout.error_before.rmse_log.unwrap(),
        r.holdout.error_after.rmse_log.unwrap(),
    );
    eprintln!(
        "{case}: effects {:?}; held-out rmse_log {before:.4} -> {after:.4}",
        r.effects
            .iter()
            .map(|e| format!("{} {} {:?}", e.variable, e.form, e.parameters))
            .collect::<Vec<_>>()
    );
    assert!(!r.effects.is_empty(), "{case}: no effect found");
    assert_eq!(r.effects[0].variable, variable, "{case}");
    assert_eq!(r.effects[0].form, form, "{case}");
    assert!(after <= 0.5 * before, "{case}: {before} -> {after}");
    (before, after)
}

fn picture(w: usize, h: usize, view: &str, value: impl Fn(usize, usize) -> f64) -> Picture {
    let mut p = Picture::new(w, h);
    let mut v = View::default();
    v.parse_view_line(view).unwrap();
    p.header.view = Some(v);
    for y in 0..h {
        for x in 0..w {
            // A grey pixel of this luminance (179 lm/W, equal RGB).
            let g = (value(x, y) / 179.0) as f32;
            p.set(x, y, [g, g, g]);
        }
    }
    p
}

/// A scene-like luminance field: smooth blobs over four decades.
fn scene(x: usize, y: usize) -> f64 {
    let (u, v) = (x as f64 / 37.0, y as f64 / 23.0);
    10f64.powf(2.0 + 1.5 * (u.sin() * v.cos()) + 0.5 * ((u + v) * 0.7).sin())
}

#[test]
fn vignetting_in_a_photo_is_a_radial_fall_off() {
    // measured = simulated * (1 - 0.2 r^2 - 0.05 r^4) * 2 % noise, r the normalised
    // image radius (up to sqrt 2 in the corners); distractors: the view angle (a monotone
    // function of r in a perspective view), a distance picture that grows with r (plus
    // noise), the azimuth and the luminance.
    let (w, h) = (160, 120);
    let mut rng = SplitMix(11);
    let view = "-vtv -vh 60 -vv 45";
    let sim = picture(w, h, view, scene);
    let radius = |x: usize, y: usize| {
        let (dx, dy) = (
            2.0 * (x as f64 + 0.5) / w as f64 - 1.0,
            2.0 * (y as f64 + 0.5) / h as f64 - 1.0,
        );
        (dx * dx + dy * dy).sqrt()
    };
    let noise: Vec<f64> = (0..w * h).map(|_| 0.02 * rng.normal()).collect();
    let measured = picture(w, h, view, |x, y| {
        let r2 = radius(x, y).powi(2);
        scene(x, y) * (1.0 - 0.2 * r2 - 0.05 * r2 * r2) * noise[y * w + x].exp()
    });
    let distance = picture(w, h, view, |x, y| {
        179.0 * (5.0 + 2.0 * radius(x, y) + 0.4 * noise[(y * w + x + 7) % (w * h)] * 10.0)
    });
    let data = image_dataset(
        (&measured, "photo.hdr"),
        (&sim, "render.hdr"),
        &[(&distance, "distance.hdr")],
        None,
    )
    .unwrap();
    let cal = calibrate(&data, &Options::default()).unwrap();
    check("vignetting", &cal, "image_radius", "radial_polynomial");
}

#[test]
fn clock_offset_in_a_series_is_a_time_offset() {
    // A clear-day-like series every minute from 6:00 to 18:00; the logger's clock is 7
    // minutes behind: observed(t) = model(t + 7) * 1 % noise. Distractors: temperature
    // and solar altitude follow the day (plus noise), a cloud index is random.
    let mut rng = SplitMix(21);
    let model = |t: f64| {
        let s = (std::f64::consts::PI * (t - 360.0) / 720.0).sin().max(0.0);
        900.0 * s.powf(1.3) + 40.0
    };
    let times: Vec<f64> = (360..=1080).map(f64::from).collect();
    let day = |t: f64| (std::f64::consts::PI * (t - 360.0) / 720.0).sin();
    let data = Dataset {
        observed: times
            .iter()
            .map(|&t| model(t + 7.0) * (0.01 * rng.normal()).exp())
            .collect(),
        predicted: times.iter().map(|&t| model(t)).collect(),
        candidates: vec![
            column("time_min", times.clone()),
            column(
                "temperature",
                times
                    .iter()
                    .map(|&t| 5.0 + 12.0 * day(t - 90.0) + rng.normal())
                    .collect(),
            ),
            column(
                "solar_altitude",
                times
                    .iter()
                    .map(|&t| (50.0 * day(t) + rng.normal()).clamp(0.0, 90.0))
                    .collect(),
            ),
            column("cloud_index", times.iter().map(|_| rng.uniform()).collect()),
        ],
    };
    let cal = calibrate(&data, &Options::default()).unwrap();
    check("clock offset", &cal, "time_min", "time_offset");
    // The shift found is the 7 minutes put in, to 0.5 min (the noise moves it by less
    // than 0.2 min at this sample size; the grid step before refinement is 1.8 min).
    let shift = cal.report.effects[0].parameters["shift"];
    assert!((shift - 7.0).abs() < 0.5, "{shift}");
}

#[test]
fn fresnel_rise_at_grazing_angles_is_schlick() {
    // A specular reflection measured against a model without Fresnel: observed =
    // predicted * (F0 + (1 - F0)(1 - cos theta)^5) / F0 with F0 = 0.04 (glass), 3 % noise.
    // Distractors: a noisy cosine of the angle, a view distance growing like 1/cos, and
    // an unrelated ambient level.
    let mut rng = SplitMix(31);
    let n = 3000;
    let theta: Vec<f64> = (0..n).map(|_| 88.0 * rng.uniform()).collect();
    let f0 = 0.04;
    let predicted: Vec<f64> = (0..n).map(|_| 100.0 + 900.0 * rng.uniform()).collect();
    let observed: Vec<f64> = (0..n)
        .map(|i| {
            let u = (1.0 - theta[i].to_radians().cos()).powi(5);
            predicted[i] * (f0 + (1.0 - f0) * u) / f0 * (0.03 * rng.normal()).exp()
        })
        .collect();
    let data = Dataset {
        observed,
        predicted,
        candidates: vec![
            column(
                "cos_view",
                theta
                    .iter()
                    .map(|t| (t.to_radians().cos() + 0.03 * rng.normal()).abs())
                    .collect(),
            ),
            column("incidence_angle", theta.clone()),
            column(
                "view_distance",
                theta
                    .iter()
                    .map(|t| {
                        (20.0 / t.to_radians().cos().max(0.05)) * (1.0 + 0.1 * rng.normal()).abs()
                    })
                    .collect(),
            ),
            column(
                "ambient",
                (0..n).map(|_| 50.0 + 10.0 * rng.uniform()).collect(),
            ),
        ],
    };
    let cal = calibrate(&data, &Options::default()).unwrap();
    check("Fresnel", &cal, "incidence_angle", "fresnel_schlick");
    // F0 within 10 % of 0.04: the 3 % noise on 2,250 training rows pins the grazing
    // rise (a factor 25 at 90 degrees) far tighter.
    let found = cal.report.effects[0].parameters["f0"];
    assert!((found - f0).abs() < 0.1 * f0, "{found}");
}

#[test]
fn camera_response_curve_is_a_power_law_in_luminance() {
    // A camera whose pixel values are k L^gamma (k = 1.3, gamma = 0.85) instead of L,
    // 2 % noise; distractor: a reflectance picture that follows the luminance with 20 %
    // scatter, and the view's own radius, angle and azimuth.
    let (w, h) = (160, 120);
    let mut rng = SplitMix(41);
    let view = "-vtv -vh 60 -vv 45";
    let sim = picture(w, h, view, scene);
    let noise: Vec<f64> = (0..w * h).map(|_| rng.normal()).collect();
    let measured = picture(w, h, view, |x, y| {
        1.3 * scene(x, y).powf(0.85) * (0.02 * noise[y * w + x]).exp()
    });
    let reflectance = picture(w, h, view, |x, y| {
        scene(x, y).sqrt() * (0.2 * noise[(y * w + x + 13) % (w * h)]).exp()
    });
    let data = image_dataset(
        (&measured, "photo.hdr"),
        (&sim, "render.hdr"),
        &[(&reflectance, "reflectance.hdr")],
        None,
    )
    .unwrap();
    let cal = calibrate(&data, &Options::default()).unwrap();
    check("camera response", &cal, "luminance", "power_law");
    // ln(k L^gamma / L) = ln k + (gamma - 1) ln L: the exponent is gamma - 1 = -0.15,
    // to 0.005 (2 % noise over four decades of L).
    let exponent = cal.report.effects[0].parameters["exponent"];
    assert!((exponent + 0.15).abs() < 0.005, "{exponent}");
}

#[test]
fn noise_alone_names_no_effect() {
    // observed = predicted * 5 % noise; candidates of every kind (an angle, a radius, an
    // air mass, a time axis, levels), none related to the noise.
    let mut rng = SplitMix(51);
    let n = 4000;
    let predicted: Vec<f64> = (0..n).map(|_| 10.0 + 100.0 * rng.uniform()).collect();
    let observed: Vec<f64> = predicted
        .iter()
        .map(|p| p * (0.05 * rng.normal()).exp())
        .collect();
    let mut uniform =
        |lo: f64, hi: f64| -> Vec<f64> { (0..n).map(|_| lo + (hi - lo) * rng.uniform()).collect() };
    let data = Dataset {
        candidates: vec![
            column("incidence_angle", uniform(0.0, 89.0)),
            column("image_radius", uniform(0.0, 1.4)),
            column("air_mass", uniform(1.0, 10.0)),
            column("time_min", (0..n).map(f64::from).collect()),
            column("level", predicted.clone()),
            column("other", uniform(-5.0, 5.0)),
        ],
        observed,
        predicted,
    };
    let cal = calibrate(&data, &Options::default()).unwrap();
    let r = &cal.report;
    eprintln!(
        "noise: {} effects; held-out rmse_log {:.4} -> {:.4}",
        r.effects.len(),
        r.holdout.error_before.rmse_log.unwrap(),
        r.holdout.error_after.rmse_log.unwrap()
    );
    assert!(r.effects.is_empty(), "{:?}", r.effects);
}
