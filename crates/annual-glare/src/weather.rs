//! Weather-driven skies for the study (`-weather FILE`, or `weather =` in the study file):
//! at each step gendaylit's Perez sky from the file's direct normal and diffuse
//! horizontal irradiance, the sun only where the data has beam light. The clear-sky year
//! tells when glare can happen; this one how often it will under the site's weather.
//!
//! Timing, as gendaymtx reads epw2wea's .wea: an hourly EPW or TMY3 value stands for the
//! hour ending at its time and is placed at the middle of that hour (a .wea's times are
//! taken as written). A study step takes the irradiances interpolated linearly in time
//! between the two records around its instant (the step's start, the instant gensky's
//! clear sky uses), wrapping from 31 December to 1 January; steps finer than the data are
//! interpolated (said once). A step whose neighbouring records are missing, or more than
//! two data steps apart, has no data: it is left out of the weather year and counted,
//! never taken as dark. 29 February's records are left out (the study's year has 365
//! days; said once).

use std::sync::Arc;

use gendaylit_rs::weather::{Record, Weather};
use gendaylit_rs::{DaylitParams, InputForm, When};
use gensky_rs::Site;
use glam::DVec3;
use rtrace_rs::annual::SunSky;

use crate::schedule::TimeStep;

/// One record on the study's 365-day clock.
#[derive(Debug, Clone, Copy)]
struct Sample {
    /// Hours since 1 January 00:00 standard time.
    t: f64,
    direct: Option<f64>,
    diffuse: Option<f64>,
    dew_point: Option<f64>,
}

/// What the weather gives a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepWeather {
    /// No usable data around the step (missing values, a gap, outside the file).
    NoData,
    /// Irradiances interpolated to the step (W/m2): direct normal (or horizontal, for a
    /// .wea with units 2) and diffuse horizontal; dew point if the file has one.
    Measured {
        direct: f64,
        diffuse: f64,
        dew_point: Option<f64>,
    },
}

/// The per-step Perez skies of a weather file at a site.
#[derive(Debug, Clone)]
pub struct WeatherSky {
    pub file: String,
    pub site: Site,
    pub step_minutes: u32,
    direct_is_horizontal: bool,
    samples: Vec<Sample>,
    /// Largest gap (hours) between two records that is still interpolated across.
    max_gap: f64,
    pub sky_glow: [f64; 3],
    pub ground_glow: [f64; 3],
}

const MONTH_START: [u32; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];

fn hours_of(r: &Record) -> Option<f64> {
    if (r.month, r.day) == (2, 29) {
        return None;
    }
    let day = MONTH_START.get(r.month.checked_sub(1)? as usize)? + r.day - 1;
    Some(f64::from(day) * 24.0 + r.hour)
}

impl WeatherSky {
    /// The skies of `w` at `site` (the study's, which may differ from the file's), with
    /// the notes to print once (leap day dropped, interpolation to a finer step).
    pub fn new(
        w: &Weather,
        site: Site,
        study_step_minutes: u32,
        glows: ([f64; 3], [f64; 3]),
    ) -> (WeatherSky, Vec<String>) {
        let mut notes = Vec::new();
        let leap = w
            .records
            .iter()
            .filter(|r| (r.month, r.day) == (2, 29))
            .count();
        if leap > 0 {
            notes.push(format!("{}: the {leap} records of 29 February are left out (the study's year has 365 days)", w.file));
        }
        let samples: Vec<Sample> = w
            .records
            .iter()
            .filter_map(|r| {
                Some(Sample {
                    t: hours_of(r)?,
                    direct: r.direct_normal,
                    diffuse: r.diffuse_horizontal,
                    dew_point: r.dew_point,
                })
            })
            .collect();
        if study_step_minutes < w.step_minutes {
            notes.push(format!(
                "{}: {}-minute data interpolated to {study_step_minutes}-minute steps (linearly between the records' middles, where gendaymtx places them)",
                w.file, w.step_minutes
            ));
        }
        let sky = WeatherSky {
            file: w.file.clone(),
            site,
            step_minutes: w.step_minutes,
            direct_is_horizontal: w.direct_is_horizontal,
            samples,
            max_gap: 2.0 * f64::from(w.step_minutes) / 60.0 + 1e-9,
            sky_glow: glows.0,
            ground_glow: glows.1,
        };
        (sky, notes)
    }

    /// Whether the file's direct values are horizontal (.wea units 2).
    pub fn direct_is_horizontal(&self) -> bool {
        self.direct_is_horizontal
    }

    /// The irradiances at a step's instant.
    pub fn at(&self, step: &TimeStep) -> StepWeather {
        let s = &self.samples;
        if s.is_empty() {
            return StepWeather::NoData;
        }
        let year = 365.0 * 24.0;
        let t = f64::from(step.day_of_year) * 24.0 + step.hour;
        let i = s.partition_point(|x| x.t <= t);
        // the records before and after t, wrapping around the year's end
        let (a, b, ta, tb) = if i == 0 {
            let a = s[s.len() - 1];
            (a, s[0], a.t - year, s[0].t)
        } else if i == s.len() {
            let b = s[0];
            (s[i - 1], b, s[i - 1].t, b.t + year)
        } else {
            (s[i - 1], s[i], s[i - 1].t, s[i].t)
        };
        if tb - ta > self.max_gap {
            return StepWeather::NoData;
        }
        let f = if tb > ta {
            ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let lerp = |x: Option<f64>, y: Option<f64>| Some(x? + (y? - x?) * f);
        match (lerp(a.direct, b.direct), lerp(a.diffuse, b.diffuse)) {
            (Some(direct), Some(diffuse)) => StepWeather::Measured {
                direct,
                diffuse,
                dew_point: lerp(a.dew_point, b.dew_point),
            },
            _ => StepWeather::NoData,
        }
    }

    /// gendaylit's parameters for a step (`gendaylit M D H -a -o -m -W dir dif [-d dew]`).
    pub fn params(
        &self,
        step: &TimeStep,
        direct: f64,
        diffuse: f64,
        dew_point: Option<f64>,
    ) -> DaylitParams {
        let mut p = DaylitParams {
            when: When::Date {
                month: step.month as i32,
                day: step.day as i32,
                hour: step.hour,
                solar_time: false,
                year: 0,
            },
            site: self.site,
            input: if self.direct_is_horizontal {
                InputForm::HorizontalIrradiance
            } else {
                InputForm::NormalIrradiance
            },
            direct_irradiance: direct,
            diffuse_irradiance: diffuse,
            quiet: true,
            ..DaylitParams::default()
        };
        // gendaylit -d: its default outside -40..40 degrees C
        if let Some(d) = dew_point.filter(|d| (-40.0..=40.0).contains(d)) {
            p.dew_point = d;
        }
        p
    }

    /// The renderer's sun and sky at a step: None without data; with data, gendaylit's
    /// sky (its error sky, black, when it gives one), the sun only with beam light.
    /// The second value tells whether the step has beam light, the third bounds the sky's
    /// radiance per channel (for the study's fast path).
    pub fn sun_sky(&self, step: &TimeStep) -> Option<(SunSky, bool, [f64; 3])> {
        let StepWeather::Measured {
            direct,
            diffuse,
            dew_point,
        } = self.at(step)
        else {
            return None;
        };
        let run = self
            .params(step, direct, diffuse, dew_point)
            .compute("annual-glare");
        let sky = run.sky()?;
        let f = sky.sky_function();
        let b = perez_radiance_bound(&f);
        let mut bound = [0.0; 3];
        for (c, o) in bound.iter_mut().enumerate() {
            *o = self.sky_glow[c].abs().max(self.ground_glow[c].abs()) * b;
        }
        let (sg, gg) = (
            DVec3::from_array(self.sky_glow),
            DVec3::from_array(self.ground_glow),
        );
        let skyfn = Arc::new(move |d: DVec3| {
            let b = f.brightness(d);
            if d.z > 0.0 {
                sg * b
            } else {
                gg * b
            }
        });
        let sun = sky.sun_source().filter(|s| s.radiance > 0.0);
        let beam = sun.is_some();
        let (dir, rad, ang) = match sun {
            Some(s) => (s.direction, s.radiance, s.angle_degrees),
            None => (DVec3::NEG_Z, 0.0, 0.5),
        };
        Some((
            SunSky {
                sun_dir: dir,
                sun_radiance: DVec3::splat(rad),
                sun_angle: ang,
                sky: Some(skyfn),
                ambient: None,
            },
            beam,
            bound,
        ))
    }
}

/// An upper bound of perezlum.cal's `skybright` over all directions: it is a weighted
/// mean of the ground brightness and `intersky` = A1 f1(Dz) f2(gamma), with
/// f1 = 1 + A3 exp(A4/Dz) monotonic in Dz on [0.01, 1] (so bounded by its ends) and
/// |f2| = |1 + A5 exp(A6 gamma) + A7 cos^2 gamma| <= 1 + |A5| max(1, exp(A6 pi)) + |A7|.
pub fn perez_radiance_bound(f: &gendaylit_rs::PerezSkyFunction) -> f64 {
    let c = &f.coefficients;
    let f1 = (1.0 + c[0] * c[1].exp())
        .abs()
        .max((1.0 + c[0] * (c[1] / 0.01).exp()).abs());
    let f2 = 1.0 + c[2].abs() * 1f64.max((c[3] * std::f64::consts::PI).exp()) + c[4].abs();
    let b = (f.diffuse_normalization.abs() * f1 * f2).max(f.ground_brightness.abs());
    // a NaN or infinite bound would switch the fast path's skipping off silently
    if b.is_finite() {
        b
    } else {
        f64::MAX
    }
}

/// Whether two sites differ enough to mention (a tenth of a degree).
pub fn site_disagrees(a: f64, b: f64) -> bool {
    (a - b).abs() > 0.1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schedule::Schedule;

    fn weather(text: &str) -> Weather {
        gendaylit_rs::weather::parse("t.wea", text).expect("reads")
    }

    const WEA: &str = "place t\nlatitude 40\nlongitude 105\ntime_zone 105\nsite_elevation 0\nweather_data_file_units 1\n1 1 11.5 100 50\n1 1 12.5 300 70\n1 1 13.5 9999 80\n1 1 14.5 500 90\n";

    #[test]
    fn steps_interpolate_between_the_records_middles() {
        let w = weather(WEA);
        let (ws, notes) = WeatherSky::new(
            &w,
            Site::from_degrees(40.0, 105.0, 105.0),
            10,
            (crate::study::SKY_GLOW, crate::study::GROUND_GLOW),
        );
        assert!(
            notes
                .iter()
                .any(|n| n.contains("interpolated to 10-minute steps")),
            "{notes:?}"
        );
        let s = Schedule::new(10).unwrap();
        // 12:00 lies halfway between 11:30 (100, 50) and 12:30 (300, 70): exact halves
        let noon = s.step(72).unwrap();
        assert_eq!(noon.hour, 12.0);
        assert_eq!(
            ws.at(&noon),
            StepWeather::Measured {
                direct: 200.0,
                diffuse: 60.0,
                dew_point: None
            }
        );
        // 13:00 needs the 13:30 record, whose DNI is missing: no data, not zero
        assert_eq!(ws.at(&s.step(78).unwrap()), StepWeather::NoData);
        // 03:00 is far from any record (a gap of most of a year): no data
        assert_eq!(ws.at(&s.step(18).unwrap()), StepWeather::NoData);
        let (ss, beam, bound) = ws.sun_sky(&noon).expect("a sky");
        assert!(beam && ss.sun_radiance.x > 0.0);
        // the bound holds over a grid of directions (it is derived by hand, above)
        let f = ss.sky.as_ref().unwrap();
        for i in 0..=40 {
            for j in 0..80 {
                let (t, p) = (
                    std::f64::consts::PI * i as f64 / 40.0,
                    std::f64::consts::PI * j as f64 / 40.0,
                );
                let d = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
                let v = f(d);
                assert!(v.x <= bound[0] && v.z <= bound[2], "{v} over {bound:?}");
            }
        }
    }

    #[test]
    fn no_beam_gives_no_sun_but_a_lit_sky() {
        let text = "place t\nlatitude 40\nlongitude 105\ntime_zone 105\nsite_elevation 0\nweather_data_file_units 1\n6 21 11.5 0 200\n6 21 12.5 0 220\n";
        let w = weather(text);
        let (ws, _) = WeatherSky::new(
            &w,
            Site::from_degrees(40.0, 105.0, 105.0),
            60,
            (crate::study::SKY_GLOW, crate::study::GROUND_GLOW),
        );
        let s = Schedule::new(60).unwrap();
        let step = s.step(171 * 24 + 12).unwrap();
        assert_eq!((step.month, step.day, step.hour), (6, 21, 12.0));
        let (ss, beam, _) = ws.sun_sky(&step).expect("a sky");
        assert!(!beam && ss.sun_radiance.x == 0.0);
        let zenith = ss.sky.as_ref().unwrap()(DVec3::Z);
        assert!(zenith.x > 0.0, "overcast sky is lit: {zenith}");
    }
}
