//! Item 5 of issue 16: the sun of gensky's clear sky and the sun of gendaylit driven by the
//! measured irradiance, against NREL MIDC's Golden (SRRL) series of 2018-10-18, a clear day
//! (fixtures/measured/midc-srrl-golden-2018-10-18.csv, 1-minute DNI, DHI, GHI, MST).
//!
//! Measured illuminance = measured irradiance x the Perez et al. (1990) luminous efficacy
//! (direct normal and global horizontal models, Solar Energy 44(5) 271-289; the models
//! gendaylit holds, gendaylit_rs::perez), with epsilon, delta and the precipitable water
//! (from the dew point, computed from the station's air temperature and humidity by the
//! Magnus formula) of the minute. The gendaylit sun's direct normal illuminance goes through
//! the same direct model, so its direct error is zero by construction (checked); its global
//! illuminance (sun plus the Perez sky integrated over the hemisphere) is a real check of
//! the 145-patch normalisation. gensky's sun (CIE clear sky, default turbidity) is the seed
//! paper's assumption.
//!
//! `cargo test --release -p gendaylit-rs --test midc_golden -- --nocapture` prints the
//! table by solar altitude (scripts/midc-golden-check.sh).

use std::f64::consts::PI;
use std::path::PathBuf;

use gendaylit_rs::{perez, DaylitParams};
use gensky_rs::{Site, SkyParams};
use glam::DVec3;

/// Cosine-weighted integral of a radiance function over the upper hemisphere (W/m2 of
/// visible radiance; x 179 for lux), midpoint rule on 90 x 180 cells.
fn horizontal(f: impl Fn(DVec3) -> f64) -> f64 {
    let (nt, np) = (90, 180);
    let (dt, dp) = (PI / 2.0 / nt as f64, 2.0 * PI / np as f64);
    let mut sum = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) * dt;
        for j in 0..np {
            let p = (j as f64 + 0.5) * dp;
            let d = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
            sum += f(d) * t.cos() * t.sin() * dt * dp;
        }
    }
    sum
}

fn disc(angle_degrees: f64) -> f64 {
    2.0 * PI * (1.0 - (angle_degrees / 2.0 * PI / 180.0).cos())
}

struct Minute {
    altitude_deg: f64,
    measured_dn: f64,
    measured_global: f64,
    gensky_dn: f64,
    gensky_global: f64,
    gendaylit_dn: f64,
    gendaylit_global: f64,
    /// The diffuse horizontal illuminance gendaylit normalises its sky to, and what its
    /// sky function gives integrated over the hemisphere.
    gendaylit_diffuse_target: f64,
    gendaylit_diffuse_integral: f64,
    /// The measurement's own closure: GHI and DNI sin(altitude) + DHI (W/m2).
    ghi: f64,
    dni_h_plus_dhi: f64,
}

fn minutes() -> Vec<Minute> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/measured/midc-srrl-golden-2018-10-18.csv");
    let text = std::fs::read_to_string(&p).expect("MIDC series");
    // MIDC SRRL: 39.742 N, 105.18 W, Mountain Standard Time (105 W)
    let site = Site::from_degrees(39.742, 105.18, 105.0);
    let mut out = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect();
        let (hhmm, dni, dhi, ghi, temp, rh) = (f[3], f[4], f[5], f[7], f[13], f[14]);
        let hour = (hhmm / 100.0).floor() + (hhmm % 100.0) / 60.0;
        let mut clear = SkyParams::at(10, 18, hour);
        clear.site = site;
        let Ok(sky) = clear.compute() else { continue };
        let Some(sun) = sky.sun_source() else {
            continue;
        };
        if sky.altitude <= 0.0 || !(dni > 0.0 && dhi > 0.0 && ghi > 0.0) {
            continue;
        }
        let g = (rh / 100.0).ln() + 17.62 * temp / (243.12 + temp);
        let dew = 243.12 * g / (17.62 - g);
        let mut p = DaylitParams::irradiance(10, 18, hour, site, dni, dhi);
        p.dew_point = dew;
        p.quiet = true;
        let run = p.compute("gendaylit");
        let Some(day) = run.sky() else { continue };
        let (Some(ps), Some(dsun)) = (day.perez, day.sun_source()) else {
            continue;
        };
        let zenith = 90.0 - day.altitude * 180.0 / PI;
        let measured_dn =
            dni * perez::direct_efficacy(ps.epsilon, ps.delta, ps.precipitable_water, zenith);
        let Some(ge) = perez::global_efficacy(ps.epsilon, ps.delta, ps.precipitable_water, zenith)
        else {
            continue;
        };
        let measured_global = ghi * ge;
        let gensky_dn = 179.0 * sun.radiance * disc(sun.angle_degrees);
        let gs = sky.sky_function();
        let gensky_global = gensky_dn * sun.direction.z + 179.0 * horizontal(|d| gs.brightness(d));
        let gendaylit_dn = 179.0 * dsun.radiance * disc(dsun.angle_degrees);
        let ds = day.sky_function();
        let gendaylit_diffuse_integral = 179.0 * horizontal(|d| ds.brightness(d));
        let gendaylit_global = gendaylit_dn * dsun.direction.z + gendaylit_diffuse_integral;
        let Some(de) = perez::diffuse_efficacy(ps.epsilon, ps.delta, ps.precipitable_water, zenith)
        else {
            continue;
        };
        let gendaylit_diffuse_target = dhi * de;
        out.push(Minute {
            altitude_deg: day.altitude * 180.0 / PI,
            measured_dn,
            measured_global,
            gensky_dn,
            gensky_global,
            gendaylit_dn,
            gendaylit_global,
            gendaylit_diffuse_target,
            gendaylit_diffuse_integral,
            ghi,
            dni_h_plus_dhi: dni * day.altitude.sin() + dhi,
        });
    }
    out
}

#[test]
fn gensky_and_gendaylit_suns_against_the_measured_golden_day() {
    let m = minutes();
    assert!(m.len() > 500, "only {} daylight minutes", m.len());
    let bins = [
        (0.0, 5.0),
        (5.0, 10.0),
        (10.0, 15.0),
        (15.0, 25.0),
        (25.0, 35.0),
        (35.0, 45.0),
    ];
    println!("MIDC SRRL Golden 2018-10-18, measured irradiance x Perez (1990) efficacy; ratio simulated / measured (sums over the minutes of each altitude bin)");
    println!("altitude  minutes  DN meas (lx)  gensky DN  gendaylit DN  global meas (lx)  gensky global  gendaylit global  gendaylit sky/target  GHI/(DNI sin a + DHI)");
    let mut low_gensky = Vec::new();
    for (lo, hi) in bins {
        let b: Vec<&Minute> = m
            .iter()
            .filter(|x| x.altitude_deg >= lo && x.altitude_deg < hi)
            .collect();
        if b.is_empty() {
            continue;
        }
        let n = b.len() as f64;
        let sum = |f: &dyn Fn(&Minute) -> f64| b.iter().map(|x| f(x)).sum::<f64>();
        let r_gs = sum(&|x| x.gensky_dn) / sum(&|x| x.measured_dn);
        let r_gd = sum(&|x| x.gendaylit_dn) / sum(&|x| x.measured_dn);
        let g_gs = sum(&|x| x.gensky_global) / sum(&|x| x.measured_global);
        let g_gd = sum(&|x| x.gendaylit_global) / sum(&|x| x.measured_global);
        let sky = sum(&|x| x.gendaylit_diffuse_integral) / sum(&|x| x.gendaylit_diffuse_target);
        let closure = sum(&|x| x.ghi) / sum(&|x| x.dni_h_plus_dhi);
        println!(
            "{lo:>4.0}-{hi:<4.0} {:>7}  {:>12.0}  {r_gs:>9.3}  {r_gd:>12.3}  {:>16.0}  {g_gs:>13.3}  {g_gd:>16.3}  {sky:>20.3}  {closure:>21.3}",
            b.len(),
            sum(&|x| x.measured_dn) / n,
            sum(&|x| x.measured_global) / n
        );
        if lo >= 5.0 && hi <= 15.0 {
            low_gensky.push(r_gs);
        }
    }
    // gendaylit's sun is the measured DNI through the same Perez direct efficacy: equal
    // to rounding (the disc's solid angle in and out), 1e-9 relative.
    for x in &m {
        assert!((x.gendaylit_dn / x.measured_dn - 1.0).abs() < 1e-9);
    }
    // The measurement before filing: gensky's sun gives 0.38 to 0.61 of the
    // measured direct normal illuminance below 15 degrees; a 5-10 or 10-15 degree bin
    // above 0.75 would contradict it (below 5 degrees the measured DNI is itself small and
    // the ratio swings).
    assert!(
        low_gensky.iter().all(|&r| r < 0.75),
        "gensky low-sun ratios {low_gensky:?}"
    );
}
