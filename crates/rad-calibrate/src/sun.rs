//! The `sun` front end: a measured irradiance series against gensky-rs's sun and sky at
//! the same times and site. Measured W/m2 become Radiance's visible watts through Perez et
//! al.'s luminous efficacy model (Perez, Ineichen, Seals, Michalsky & Stewart 1990,
//! "Modeling daylight availability and irradiance components from direct and global
//! irradiance", Solar Energy 44(5) 271-289: the direct-normal and diffuse efficacies in
//! the sky clearness, brightness, precipitable water and solar zenith), then over
//! Radiance's 179 lm/W.

use std::f64::consts::PI;

use gensky_rs::attenuation::{
    earth_sun_factor, pressure_ratio, relative_air_mass, sun_solid_angle,
};
use gensky_rs::{AttenuatedSun, SkyParams, SunPosition};
use serde::Serialize;
use thiserror::Error;

use crate::engine::{error_stats, Candidate, Dataset, ErrorStats};
use crate::forms::units_of;
use crate::measured::IrradianceSample;

/// Radiance's efficacy of its visible watts, lm/W.
const WHITE_EFFICACY: f64 = 179.0;
/// Solar constant of the Perez sky brightness, W/m2.
const SOLAR_CONSTANT: f64 = 1367.0;
/// Minutes below this solar altitude (degrees) are left out: refraction and the horizon
/// dominate there.
pub const MIN_ALTITUDE_DEGREES: f64 = 2.0;
/// Precipitable water assumed when the series has no humidity (gendaylit's 2 cm).
pub const DEFAULT_PRECIPITABLE_WATER_CM: f64 = 2.0;

/// Clearness bins of the Perez model (lower bounds of bins 2..8).
const CLEARNESS_BOUNDS: [f64; 7] = [1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200];
/// Direct-normal efficacy coefficients a, b, c, d per clearness bin (Perez 1990, Table 4):
/// K = a + b W + c exp(5.73 Z - 5) + d Delta.
const BEAM: [[f64; 4]; 8] = [
    [57.20, -4.55, -2.98, 117.12],
    [98.99, -3.46, -1.21, 12.38],
    [109.83, -4.90, -1.71, -8.81],
    [110.34, -5.84, -1.99, -4.56],
    [106.36, -3.97, -1.75, -6.16],
    [107.19, -1.25, -1.51, -26.73],
    [105.75, 0.77, -1.26, -34.44],
    [101.18, 1.58, -1.10, -8.29],
];
/// Diffuse efficacy coefficients per clearness bin: K = a + b W + c cos Z + d ln Delta.
const DIFFUSE: [[f64; 4]; 8] = [
    [97.24, -0.46, 12.00, -8.91],
    [107.22, 1.15, 0.59, -3.95],
    [104.97, 2.96, -5.53, -8.77],
    [102.39, 5.59, -13.95, -13.90],
    [100.71, 5.94, -22.75, -23.74],
    [106.42, 3.83, -36.15, -28.83],
    [141.88, 1.90, -53.24, -14.03],
    [152.23, 0.35, -45.27, -7.98],
];

/// Perez's sky clearness from diffuse and direct normal irradiance and the zenith (rad).
pub fn sky_clearness(diffuse: f64, direct_normal: f64, zenith: f64) -> f64 {
    let k = 1.041 * zenith.powi(3);
    ((diffuse + direct_normal) / diffuse + k) / (1.0 + k)
}

fn bin(clearness: f64) -> usize {
    CLEARNESS_BOUNDS.iter().filter(|&&b| clearness >= b).count()
}

/// Perez's direct-normal luminous efficacy (lm/W), never negative.
pub fn beam_efficacy(zenith: f64, clearness: f64, brightness: f64, water_cm: f64) -> f64 {
    let [a, b, c, d] = BEAM[bin(clearness)];
    (a + b * water_cm + c * (5.73 * zenith - 5.0).exp() + d * brightness).max(0.0)
}

/// Perez's diffuse luminous efficacy (lm/W).
pub fn diffuse_efficacy(zenith: f64, clearness: f64, brightness: f64, water_cm: f64) -> f64 {
    let [a, b, c, d] = DIFFUSE[bin(clearness)];
    (a + b * water_cm + c * zenith.cos() + d * brightness.max(1e-6).ln()).max(0.0)
}

/// Precipitable water (cm) from air temperature (deg C) and relative humidity (%): the
/// dew point by the Magnus formula (Alduchov & Eskridge 1996: 17.625, 243.04 deg C), then
/// Perez et al.'s W = exp(0.07 Td - 0.075).
pub fn precipitable_water(temperature: f64, humidity: f64) -> f64 {
    let g = (humidity / 100.0).ln() + 17.625 * temperature / (243.04 + temperature);
    let dew = 243.04 * g / (17.625 - g);
    (0.07 * dew - 0.075).exp()
}

/// The site of the series: degrees north, degrees west (gensky's -o -m), metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunSite {
    pub latitude: f64,
    pub longitude: f64,
    pub meridian: f64,
    pub elevation_m: f64,
}

#[derive(Debug, Error, PartialEq)]
pub enum SunError {
    #[error("--site: expected LAT LON MERIDIAN ELEVATION_M, got {0} values")]
    SiteCount(usize),
    #[error("--site: {what} {value} is outside {range}")]
    Site {
        what: &'static str,
        value: f64,
        range: &'static str,
    },
    #[error("{file}: no daylight minute with a measured direct normal irradiance (solar altitude above {MIN_ALTITUDE_DEGREES} degrees at this site){clear}")]
    NoDaylight { file: String, clear: &'static str },
}

impl SunSite {
    pub fn from_values(v: &[f64]) -> Result<SunSite, SunError> {
        let [latitude, longitude, meridian, elevation_m] = v else {
            return Err(SunError::SiteCount(v.len()));
        };
        let check = |what, value: f64, lo: f64, hi: f64, range| {
            if value.is_finite() && value >= lo && value <= hi {
                Ok(())
            } else {
                Err(SunError::Site { what, value, range })
            }
        };
        check("latitude", *latitude, -90.0, 90.0, "[-90, 90]")?;
        check("longitude", *longitude, -180.0, 360.0, "[-180, 360]")?;
        check("meridian", *meridian, -180.0, 360.0, "[-180, 360]")?;
        check("elevation", *elevation_m, -500.0, 9000.0, "[-500, 9000] m")?;
        Ok(SunSite {
            latitude: *latitude,
            longitude: *longitude,
            meridian: *meridian,
            elevation_m: *elevation_m,
        })
    }
}

/// One daylight minute compared.
#[derive(Debug, Clone, Copy)]
pub struct SunMinute {
    pub day_of_year: i32,
    /// Minutes since the start of the year in the series' time base.
    pub time: f64,
    pub altitude: f64,
    pub air_mass: f64,
    pub clearness: f64,
    pub brightness: f64,
    pub water_cm: f64,
    /// Measured beam normal and diffuse horizontal, Radiance visible W/m2.
    pub beam_measured: f64,
    pub diffuse_measured: f64,
    /// gensky's sun (radiance times its solid angle) and sky (pi times its ground ambient
    /// level, the horizontal diffuse irradiance), visible W/m2.
    pub beam_gensky: f64,
    pub diffuse_gensky: f64,
    /// The gensky parameters of the minute (for the attenuated sun).
    pub params: SkyParams,
}

fn month_day(year: i32, day_of_year: i32) -> (i32, i32) {
    let leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    let lengths = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    let mut d = day_of_year;
    for (m, &len) in lengths.iter().enumerate() {
        if d <= len {
            return (m as i32 + 1, d);
        }
        d -= len;
    }
    (12, 31)
}

/// The daylight minutes of a series compared with gensky's sun and sky. `utc`: the
/// series' times are UTC (SOLRAD), else local standard time at the site's meridian.
pub fn compare(
    samples: &[IrradianceSample],
    site: &SunSite,
    utc: bool,
    clear_only: bool,
    file: &str,
) -> Result<Vec<SunMinute>, SunError> {
    let meridian = if utc { 0.0 } else { site.meridian };
    let gsite = gensky_rs::Site::from_degrees(site.latitude, site.longitude, meridian);
    let omega = sun_solid_angle();
    let mut out = Vec::new();
    for s in samples {
        let dni = s.direct_normal;
        if !dni.is_finite() || s.day_of_year == 0 || s.day_of_year > 366 {
            continue;
        }
        let (month, day) = month_day(s.year, s.day_of_year as i32);
        let params = SkyParams {
            sun_position: SunPosition::Time {
                month,
                day,
                hour: f64::from(s.minute) / 60.0,
                solar_time: false,
            },
            site: gsite,
            ..SkyParams::default()
        };
        let Ok(sky) = params.compute() else { continue };
        if sky.altitude.to_degrees() <= MIN_ALTITUDE_DEGREES {
            continue;
        }
        let zenith = PI / 2.0 - sky.altitude;
        let dhi = if s.diffuse_horizontal.is_finite() {
            s.diffuse_horizontal
        } else {
            s.global_horizontal - dni.max(0.0) * sky.altitude.sin()
        };
        if dhi.is_nan() || dhi <= 0.0 {
            continue;
        }
        let m = relative_air_mass(sky.altitude);
        let clearness = sky_clearness(dhi, dni.max(0.0), zenith);
        let brightness = dhi * m / (SOLAR_CONSTANT * earth_sun_factor(s.day_of_year as i32));
        if clear_only && !(dni > 120.0 && clearness > 4.5) {
            continue;
        }
        let water = if s.air_temperature.is_finite() && s.relative_humidity > 0.0 {
            precipitable_water(s.air_temperature, s.relative_humidity)
        } else {
            DEFAULT_PRECIPITABLE_WATER_CM
        };
        out.push(SunMinute {
            day_of_year: s.day_of_year as i32,
            time: f64::from(s.day_of_year - 1) * 1440.0 + f64::from(s.minute),
            altitude: sky.altitude,
            air_mass: m * pressure_ratio(site.elevation_m),
            clearness,
            brightness,
            water_cm: water,
            beam_measured: dni * beam_efficacy(zenith, clearness, brightness, water)
                / WHITE_EFFICACY,
            diffuse_measured: dhi * diffuse_efficacy(zenith, clearness, brightness, water)
                / WHITE_EFFICACY,
            beam_gensky: sky.sun.unwrap_or(0.0) * omega,
            diffuse_gensky: PI * sky.ground_ambient,
            params,
        });
    }
    if out.is_empty() {
        return Err(SunError::NoDaylight {
            file: file.to_string(),
            clear: if clear_only {
                " and a clear sky (--clear-only)"
            } else {
                ""
            },
        });
    }
    Ok(out)
}

/// The engine's dataset of the beam: measured against gensky's sun, with the candidates
/// air mass (at the site's pressure), solar altitude, time and (where the series has
/// humidity) precipitable water. The sky's clearness and brightness are not candidates:
/// they are made of the measured irradiances themselves.
pub fn beam_dataset(minutes: &[SunMinute]) -> Dataset {
    let col = |name: &str, f: &dyn Fn(&SunMinute) -> f64| {
        let values: Vec<f64> = minutes.iter().map(f).collect();
        Candidate {
            name: name.to_string(),
            units: units_of(name, &values),
            values,
        }
    };
    let mut candidates = vec![
        col("air_mass", &|m| m.air_mass),
        col("solar_altitude", &|m| m.altitude.to_degrees()),
        col("time_min", &|m| m.time),
    ];
    if minutes
        .iter()
        .any(|m| m.water_cm != DEFAULT_PRECIPITABLE_WATER_CM)
    {
        candidates.push(col("precipitable_water", &|m| m.water_cm));
    }
    Dataset {
        observed: minutes.iter().map(|m| m.beam_measured).collect(),
        predicted: minutes.iter().map(|m| m.beam_gensky).collect(),
        candidates,
    }
}

/// The attenuated sun's beam for each minute (gensky-rs -T -E through [`SkyParams`]).
pub fn attenuated_beam(minutes: &[SunMinute], turbidity: f64, elevation_m: f64) -> Vec<f64> {
    let omega = sun_solid_angle();
    minutes
        .iter()
        .map(|m| {
            let p = SkyParams {
                attenuated_sun: Some(AttenuatedSun {
                    turbidity,
                    elevation_m,
                }),
                ..m.params
            };
            p.compute().ok().and_then(|s| s.sun).unwrap_or(0.0) * omega
        })
        .collect()
}

fn rmse_log(observed: &[f64], predicted: &[f64]) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for (o, p) in observed.iter().zip(predicted) {
        if *o > 0.0 && *p > 0.0 {
            s += (o / p).ln().powi(2);
            n += 1;
        }
    }
    (s / n.max(1) as f64).sqrt()
}

/// The Linke turbidity in [1, 12] that minimises the RMS log error of the attenuated sun
/// (golden-section search; the error is unimodal in it).
pub fn fit_turbidity(minutes: &[SunMinute], elevation_m: f64) -> f64 {
    let observed: Vec<f64> = minutes.iter().map(|m| m.beam_measured).collect();
    let f = |t: f64| rmse_log(&observed, &attenuated_beam(minutes, t, elevation_m));
    let (mut a, mut b) = (1.0, 12.0);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > 1e-4 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// The model check the sun report adds: gensky's sun and sky against the measurement,
/// and the attenuated sun with its turbidity.
#[derive(Debug, Clone, Serialize)]
pub struct SunModel {
    pub luminous_efficacy_model: String,
    pub precipitable_water: String,
    pub minutes: usize,
    /// gensky's sun over the measured beam at the highest sun of the series.
    pub gensky_over_measured_at_highest_sun: f64,
    /// The same ratio's range below 15 degrees of solar altitude (null if none).
    pub gensky_over_measured_below_15_degrees: Option<[f64; 2]>,
    pub gensky_sun: ErrorStats,
    pub gensky_sky: ErrorStats,
    pub attenuated_sun: AttenuatedCheck,
}

#[derive(Debug, Clone, Serialize)]
pub struct AttenuatedCheck {
    /// The gensky-rs options that give this sun.
    pub options: String,
    pub turbidity: f64,
    /// Fitted on this series (true) or given (--turbidity).
    pub fitted: bool,
    pub elevation_m: f64,
    pub error: ErrorStats,
}

pub fn model_check(minutes: &[SunMinute], site: &SunSite, turbidity: Option<f64>) -> SunModel {
    let measured: Vec<f64> = minutes.iter().map(|m| m.beam_measured).collect();
    let gensky: Vec<f64> = minutes.iter().map(|m| m.beam_gensky).collect();
    let highest = minutes
        .iter()
        .max_by(|a, b| a.altitude.total_cmp(&b.altitude))
        .map_or(f64::NAN, |m| m.beam_gensky / m.beam_measured);
    let low: Vec<f64> = minutes
        .iter()
        .filter(|m| m.altitude.to_degrees() < 15.0 && m.beam_measured > 0.0)
        .map(|m| m.beam_gensky / m.beam_measured)
        .collect();
    let (tl, fitted) = match turbidity {
        Some(t) => (t, false),
        None => (fit_turbidity(minutes, site.elevation_m), true),
    };
    let attenuated = attenuated_beam(minutes, tl, site.elevation_m);
    let measured_sky: Vec<f64> = minutes.iter().map(|m| m.diffuse_measured).collect();
    let gensky_sky: Vec<f64> = minutes.iter().map(|m| m.diffuse_gensky).collect();
    let has_water = minutes
        .iter()
        .any(|m| m.water_cm != DEFAULT_PRECIPITABLE_WATER_CM);
    SunModel {
        luminous_efficacy_model: "Perez et al. 1990 (Solar Energy 44(5)), direct normal and diffuse, over Radiance's 179 lm/W".to_string(),
        precipitable_water: if has_water {
            "from the series' air temperature and relative humidity".to_string()
        } else {
            format!("{DEFAULT_PRECIPITABLE_WATER_CM} cm assumed (no humidity in the series)")
        },
        minutes: minutes.len(),
        gensky_over_measured_at_highest_sun: highest,
        gensky_over_measured_below_15_degrees: (!low.is_empty()).then(|| {
            [
                low.iter().copied().fold(f64::INFINITY, f64::min),
                low.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ]
        }),
        gensky_sun: error_stats(&measured, &gensky),
        gensky_sky: error_stats(&measured_sky, &gensky_sky),
        attenuated_sun: AttenuatedCheck {
            options: format!("-T {tl:.3} -E {}", site.elevation_m),
            turbidity: tl,
            fitted,
            elevation_m: site.elevation_m,
            error: error_stats(&measured, &attenuated),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perez_efficacies_by_hand() {
        // Clear bin 8 (clearness 7): K = 101.18 + 1.58 * 2 - 1.10 exp(5.73 * 0.5 - 5)
        // - 8.29 * 0.1 = 103.3809 (by hand, Z = 0.5 rad); diffuse bin 8: 152.23 + 0.35*2
        // - 45.27 cos 0.5 - 7.98 ln 0.1 = 131.5765.
        let kb = beam_efficacy(0.5, 7.0, 0.1, 2.0);
        assert!((kb - 103.3809).abs() < 1e-3, "{kb}");
        let kd = diffuse_efficacy(0.5, 7.0, 0.1, 2.0);
        assert!((kd - 131.5765).abs() < 1e-3, "{kd}");
        // The bins: 1.0 -> 1, 1.065 -> 2, 6.2 -> 8.
        assert_eq!((bin(1.0), bin(1.065), bin(6.2)), (0, 1, 7));
    }

    #[test]
    fn precipitable_water_from_a_dew_point_near_zero() {
        // 10 deg C at 50 % has a dew point of 0.0467 deg C (Magnus); W = exp(0.07 *
        // 0.0467 - 0.075) = 0.9308 cm (by hand, 4 digits).
        let w = precipitable_water(10.0, 50.0);
        assert!((w - 0.9308).abs() < 1e-4, "{w}");
    }

    #[test]
    fn sites_outside_the_globe_are_refused() {
        let e = SunSite::from_values(&[95.0, 105.0, 105.0, 1829.0]).unwrap_err();
        assert_eq!(e.to_string(), "--site: latitude 95 is outside [-90, 90]");
        assert!(SunSite::from_values(&[39.7, 105.2, 105.0]).is_err());
    }
}
