//! One gendaylit run as a value: the parameters its command line sets ([`DaylitParams`]),
//! the computation in gendaylit 6.0a's order, warnings and early stops included, and its
//! result ([`Run`]): the Perez sky and sun for a renderer, or the scene text gendaylit
//! prints. The binary and the annual study both call [`DaylitParams::compute`].

use std::f64::consts::PI;

use gensky_rs::solar::{self, Site};
use glam::DVec3;
use rad_cli::cfmt::{fmt_e, fmt_f};

use crate::perez;

/// When the sky is: a date and time (gendaylit's `month day hour [-y year]`, the hour
/// solar time when it was written with a leading `+`), or the sun's angles (`-ang`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum When {
    Date {
        month: i32,
        day: i32,
        hour: f64,
        solar_time: bool,
        /// 0: none (gendaylit's IES formulas); else Michalsky's algorithm for this year.
        year: i32,
    },
    /// Altitude and azimuth (radians; azimuth west of south).
    Angles { altitude: f64, azimuth: f64 },
}

/// Which of gendaylit's input forms sets the sky (its `input` variable).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputForm {
    /// -P epsilon delta
    Perez,
    /// -W direct-normal and diffuse-horizontal irradiance (W/m2)
    NormalIrradiance,
    /// -L direct-normal and diffuse-horizontal illuminance (lux)
    NormalIlluminance,
    /// -G direct-horizontal and diffuse-horizontal irradiance (W/m2)
    HorizontalIrradiance,
    /// -E global-horizontal irradiance (W/m2), split by the Erbs model
    Global,
}

/// gendaylit's Berlin daylight locus (the default of -C), C floats.
pub const LOCUS_BERLIN: [f32; 11] = [
    -4.843e9, 2.5568e6, 0.24282e3, 0.23258, -4.843e9, 2.5568e6, 0.24282e3, 0.23258, -1.2848,
    1.7519, -0.093786,
];
/// The CIE daylight locus (-CIE).
pub const LOCUS_CIE: [f32; 11] = [
    -4.607e9, 2.9678e6, 0.09911e3, 0.244063, -2.0064e9, 1.9018e6, 0.24748e3, 0.23704, -3.0, 2.87,
    -0.275,
];

/// What gendaylit's options set. The input values are kept the way gendaylit keeps them
/// (one variable per quantity, whichever option set it last), since an input form may
/// read a value another option left behind.
#[derive(Debug, Clone, PartialEq)]
pub struct DaylitParams {
    pub when: When,
    pub site: Site,
    pub input: InputForm,
    pub epsilon: f64,
    pub delta: f64,
    pub direct_irradiance: f64,
    pub diffuse_irradiance: f64,
    pub direct_illuminance: f64,
    pub diffuse_illuminance: f64,
    pub global_irradiance: f64,
    /// -O: 0 visible radiance (W/sr/m2), 1 solar radiance, 2 luminance (cd/m2); other
    /// values make gendaylit stop with "Wrong output specification.".
    pub output: i32,
    /// The sun's source is written (-s clears it).
    pub sun: bool,
    /// -c / +c (0 none): only disables the 87 degree altitude limit, as in gendaylit.
    pub cloudy: i32,
    /// -g ground reflectance.
    pub ground_reflectance: f64,
    /// -d dew point, degrees C (precipitable water from it).
    pub dew_point: f64,
    /// -i measurement interval in minutes (C float; 0 none).
    pub time_interval: f32,
    /// -C coloured sky, with its daylight locus (-CIE, -l).
    pub color: bool,
    pub locus: [f32; 11],
    /// -w: no warnings.
    pub quiet: bool,
}

impl Default for DaylitParams {
    /// gendaylit's defaults: -ang 0 0 -P 0 0 (which it clamps to 1 0.01), gensky's site.
    fn default() -> Self {
        DaylitParams {
            when: When::Angles {
                altitude: 0.0,
                azimuth: 0.0,
            },
            site: Site::default(),
            input: InputForm::Perez,
            epsilon: 0.0,
            delta: 0.0,
            direct_irradiance: 0.0,
            diffuse_irradiance: 0.0,
            direct_illuminance: 0.0,
            diffuse_illuminance: 0.0,
            global_irradiance: 0.0,
            output: 0,
            sun: true,
            cloudy: 0,
            ground_reflectance: 0.2,
            dew_point: perez::DEFAULT_DEW_POINT,
            time_interval: 0.0,
            color: false,
            locus: LOCUS_BERLIN,
            quiet: false,
        }
    }
}

impl DaylitParams {
    /// `gendaylit month day hour -W direct diffuse` at a site (standard time).
    pub fn irradiance(
        month: i32,
        day: i32,
        hour: f64,
        site: Site,
        direct: f64,
        diffuse: f64,
    ) -> Self {
        DaylitParams {
            when: When::Date {
                month,
                day,
                hour,
                solar_time: false,
                year: 0,
            },
            site,
            input: InputForm::NormalIrradiance,
            direct_irradiance: direct,
            diffuse_irradiance: diffuse,
            ..DaylitParams::default()
        }
    }
}

/// The Perez sky as perezlum.cal's `skybright` evaluates it: A1 diffuse normalisation,
/// A2 ground brightness, A3..A7 the coefficients, A8..A10 the sun direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerezSkyFunction {
    pub diffuse_normalization: f64,
    pub ground_brightness: f64,
    pub coefficients: [f64; 5],
    pub sun_direction: DVec3,
}

impl PerezSkyFunction {
    /// perezlum.cal's `skybright` for a unit direction (Radiance's Dx Dy Dz): the Perez
    /// sky above, blended into the ground brightness around the horizon.
    pub fn brightness(&self, d: DVec3) -> f64 {
        let c = &self.coefficients;
        let cosgamma = d.dot(self.sun_direction);
        let gamma = cosgamma.clamp(-1.0, 1.0).acos();
        let dz = if d.z - 0.01 > 0.0 { d.z } else { 0.01 };
        let intersky = self.diffuse_normalization
            * (1.0 + c[0] * (c[1] / dz).exp())
            * (1.0 + c[2] * (c[3] * gamma).exp() + c[4] * cosgamma * cosgamma);
        let a = (d.z + 1.01).powi(10);
        let b = (d.z + 1.01).powi(-10);
        (a * intersky + b * self.ground_brightness) / (a + b)
    }
}

/// The sky gendaylit computed (or its "error sky": no sun, a black sky).
#[derive(Debug, Clone, PartialEq)]
pub struct PerezSky {
    /// Solar time (hours; 0 with -ang), altitude and azimuth (radians, azimuth west of
    /// south) as printed.
    pub solar_time: f64,
    pub altitude: f64,
    pub azimuth: f64,
    pub sun_direction: DVec3,
    /// None for gendaylit's error sky.
    pub perez: Option<PerezState>,
}

/// The Perez parameters of a computed sky.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerezState {
    pub epsilon: f64,
    pub delta: f64,
    pub precipitable_water: f64,
    /// Radiance of the solar disc in the output unit; the `solar` light is written only
    /// with the sun on and epsilon > 1 (else a black `solar` when the sun is on).
    pub solar_radiance: f64,
    pub sun: bool,
    pub sky: PerezSkyFunction,
    pub color: Option<[f32; 11]>,
}

/// gendaylit's `skyclearness > 1` test for a lit sun, as its -ffast-math build
/// evaluates it: a NaN epsilon (no light at or below the horizon) counts as lit.
fn beam(epsilon: f64) -> bool {
    !matches!(
        epsilon.partial_cmp(&1.0),
        Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
    )
}

/// The solar disc for a renderer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerezSun {
    pub direction: DVec3,
    pub radiance: f64,
    /// Full angle, degrees (gendaylit: 0.533).
    pub angle_degrees: f64,
}

impl PerezSky {
    /// The sun as gendaylit writes it, if it writes one with light (none for the error
    /// sky, with -s, or when epsilon is 1: no beam).
    pub fn sun_source(&self) -> Option<PerezSun> {
        let p = self.perez.as_ref()?;
        (p.sun && beam(p.epsilon)).then_some(PerezSun {
            direction: self.sun_direction,
            radiance: p.solar_radiance,
            angle_degrees: 2.0 * perez::HALF_SUN_ANGLE,
        })
    }

    /// The sky distribution (all zero for the error sky, as gendaylit's error sky prints).
    pub fn sky_function(&self) -> PerezSkyFunction {
        match &self.perez {
            Some(p) => p.sky,
            None => PerezSkyFunction {
                diffuse_normalization: 0.0,
                ground_brightness: 0.0,
                coefficients: [0.0; 5],
                sun_direction: self.sun_direction,
            },
        }
    }

    /// The scene text gendaylit prints after its command-line header.
    pub fn to_rad_text(&self) -> String {
        let mut s = String::new();
        let line = |s: &mut String, t: &str| {
            s.push_str(t);
            s.push('\n');
        };
        line(
            &mut s,
            &format!("# Local solar time: {}", fmt_f(self.solar_time, 2)),
        );
        line(
            &mut s,
            &format!(
                "# Solar altitude and azimuth: {} {}",
                // Reference order: the -ffast-math build multiplies by 180/PI.
                fmt_f(self.altitude * (180.0 / PI), 1),
                fmt_f(self.azimuth * (180.0 / PI), 1)
            ),
        );
        let d = self.sun_direction;
        let Some(p) = &self.perez else {
            s.push_str("\nvoid brightfunc skyfunc\n2 skybright perezlum.cal\n0\n");
            line(
                &mut s,
                &format!(
                    "10 0.00 0.00  0.000 0.000 0.000 0.000 0.000  {} {} {} ",
                    fmt_f(d.x, 6),
                    fmt_f(d.y, 6),
                    fmt_f(d.z, 6)
                ),
            );
            return s;
        };
        line(
            &mut s,
            &format!(
                "# epsilon, delta, atmospheric precipitable water content : {} {} {} ",
                fmt_f(p.epsilon, 4),
                fmt_f(p.delta, 4),
                fmt_f(p.precipitable_water, 4)
            ),
        );
        if p.sun {
            s.push_str("\nvoid light solar\n0\n0\n");
            if beam(p.epsilon) {
                let r = fmt_e(p.solar_radiance, 3);
                line(&mut s, &format!("3 {r} {r} {r}"));
            } else {
                line(&mut s, "3 0.0 0.0 0.0");
            }
            s.push_str("\nsolar source sun\n0\n0\n");
            line(
                &mut s,
                &format!(
                    "4 {} {} {} {}",
                    fmt_f(d.x, 6),
                    fmt_f(d.y, 6),
                    fmt_f(d.z, 6),
                    fmt_f(2.0 * perez::HALF_SUN_ANGLE, 6)
                ),
            );
        }
        let sky = &p.sky;
        let c = &sky.coefficients;
        let common = format!(
            "{} {} {} {} {} {} {} {} {} {}",
            fmt_e(sky.diffuse_normalization, 3),
            fmt_e(sky.ground_brightness, 3),
            fmt_f(c[0], 6),
            fmt_f(c[1], 6),
            fmt_f(c[2], 6),
            fmt_f(c[3], 6),
            fmt_f(c[4], 6),
            fmt_f(d.x, 6),
            fmt_f(d.y, 6),
            fmt_f(d.z, 6)
        );
        match &p.color {
            Some(locus) => {
                s.push_str("\nvoid colorfunc skyfunc\n");
                s.push_str("4 skybright_r skybright_g skybright_b perezlum_c.cal\n0\n");
                let mut t = format!("22 {common} {}", fmt_f(p.epsilon, 6));
                for l in locus {
                    t.push(' ');
                    t.push_str(&fmt_f(f64::from(*l), 6));
                }
                line(&mut s, &t);
            }
            None => {
                s.push_str("\nvoid brightfunc skyfunc\n2 skybright perezlum.cal\n0\n");
                line(&mut s, &format!("10 {common} "));
            }
        }
        s
    }
}

/// How a gendaylit run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// A sky, printed (exit status 0), possibly gendaylit's error sky.
    Sky(PerezSky),
    /// gendaylit stopped with exit status 1 after printing `stdout` and `stderr` text.
    Fatal { stdout: String, stderr: String },
}

/// Everything a run printed besides the sky: notes written to standard output before the
/// sky (the -E model's two comment lines) and warnings, each a whole line with its
/// newline, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub notes: String,
    pub warnings: String,
    pub end: End,
}

impl Run {
    /// The sky, if the run ended with one (gendaylit's error sky included).
    pub fn sky(&self) -> Option<&PerezSky> {
        match &self.end {
            End::Sky(s) => Some(s),
            End::Fatal { .. } => None,
        }
    }
}

/// An early end inside the computation: gendaylit's `print_error_sky(); exit(0)` or an
/// `exit(1)` with a message.
enum Stop {
    ErrorSky,
    Fatal { stdout: String, stderr: String },
}

/// gendaylit's global state during `computesky`.
struct State<'a> {
    p: &'a DaylitParams,
    progname: &'a str,
    warnings: String,
    notes: String,
    altitude: f64,
    azimuth: f64,
    solar_time: f64,
    sun_zenith: f64,
    day_number: f64,
    epsilon: f64,
    delta: f64,
    water: f64,
    direct_irradiance: f64,
    diffuse_irradiance: f64,
    direct_illuminance: f64,
    diffuse_illuminance: f64,
    global_irradiance: f64,
}

impl State<'_> {
    fn warn(&mut self, line: &str) {
        if !self.p.quiet {
            self.warnings.push_str(line);
            self.warnings.push('\n');
        }
    }

    fn air_mass(&mut self) -> f64 {
        if self.sun_zenith > 90.0 {
            self.warn("Warning: air mass has reached the maximal value");
            self.sun_zenith = 90.0;
        }
        perez::air_mass(self.sun_zenith)
    }

    fn extraterrestrial(&self) -> f64 {
        perez::SOLAR_CONSTANT_E * perez::eccentricity(self.day_number)
    }

    fn sky_brightness(&mut self) -> f64 {
        let m = self.air_mass();
        self.diffuse_irradiance * m / self.extraterrestrial()
    }

    fn sky_clearness(&self) -> f64 {
        perez::sky_clearness(
            self.direct_irradiance,
            self.diffuse_irradiance,
            self.sun_zenith,
        )
    }

    fn diffuse_from_brightness(&mut self) -> f64 {
        let m = self.air_mass();
        self.delta / m * self.extraterrestrial()
    }

    fn direct_from_clearness(&mut self) -> f64 {
        let v = self.diffuse_from_brightness();
        let z = self.sun_zenith;
        v * ((self.epsilon - 1.0)
            * (1.0 + 1.041 * z * PI / 180.0 * z * PI / 180.0 * z * PI / 180.0))
    }

    /// gendaylit's `check_parametrization`: clamp epsilon and delta to the model's range.
    fn clamp_parameters(&mut self) {
        if self.epsilon < perez::CLEARNESS_MIN {
            self.epsilon = perez::CLEARNESS_MIN;
        }
        if self.epsilon > perez::CLEARNESS_MAX {
            self.epsilon = perez::CLEARNESS_MAX - 0.001;
        }
        self.delta = self
            .delta
            .clamp(perez::BRIGHTNESS_MIN, perez::BRIGHTNESS_MAX);
    }

    fn diffuse_efficacy(&mut self) -> Result<f64, Stop> {
        self.clamp_parameters();
        match perez::diffuse_efficacy(self.epsilon, self.delta, self.water, self.sun_zenith) {
            Some(v) => Ok(v),
            None => {
                let e = fmt_f(self.epsilon, 3);
                self.warn(&format!(
                    "Warning: sky clearness (= {e}) too high, printing error sky"
                ));
                Err(Stop::ErrorSky)
            }
        }
    }

    fn direct_efficacy(&self) -> f64 {
        perez::direct_efficacy(self.epsilon, self.delta, self.water, self.sun_zenith)
    }

    fn check_illuminances(&mut self) -> Result<(), Stop> {
        if self.direct_illuminance < 0.0 {
            self.warn("Warning: direct illuminance < 0. Using 0.0");
            self.direct_illuminance = 0.0;
        }
        if self.diffuse_illuminance < 0.0 {
            self.warn("Warning: diffuse illuminance < 0. Using 0.0");
            self.diffuse_illuminance = 0.0;
        }
        if self.direct_illuminance + self.diffuse_illuminance == 0.0 && self.altitude > 0.0 {
            self.warn("Warning: zero illuminance at sun altitude > 0, printing error sky");
            return Err(Stop::ErrorSky);
        }
        if self.direct_illuminance > perez::SOLAR_CONSTANT_L {
            self.warn("Warning: direct illuminance exceeds solar constant");
            return Err(Stop::ErrorSky);
        }
        Ok(())
    }

    fn check_irradiances(&mut self) -> Result<(), Stop> {
        if self.direct_irradiance < 0.0 {
            self.warn("Warning: direct irradiance < 0. Using 0.0");
            self.direct_irradiance = 0.0;
        }
        if self.diffuse_irradiance < 0.0 {
            self.warn("Warning: diffuse irradiance < 0. Using 0.0");
            self.diffuse_irradiance = 0.0;
        }
        if self.direct_irradiance + self.diffuse_irradiance == 0.0 && self.altitude > 0.0 {
            self.warn("Warning: zero irradiance at sun altitude > 0, printing error sky");
            return Err(Stop::ErrorSky);
        }
        if self.direct_irradiance > perez::SOLAR_CONSTANT_E {
            self.warn("Warning: direct irradiance exceeds solar constant");
            return Err(Stop::ErrorSky);
        }
        Ok(())
    }

    /// The illuminances of the -W, -G, -E and -P forms, for the visible and luminance
    /// outputs.
    fn illuminances_from_irradiances(&mut self) -> Result<(), Stop> {
        if self.p.output == 0 || self.p.output == 2 {
            self.diffuse_illuminance = self.diffuse_irradiance * self.diffuse_efficacy()?;
            self.direct_illuminance = self.direct_irradiance * self.direct_efficacy();
            self.check_illuminances()?;
        }
        Ok(())
    }

    fn brightness_and_clearness(&mut self) {
        self.delta = self.sky_brightness();
        self.epsilon = self.sky_clearness();
    }

    /// gendaylit's `illu_to_irra_index`: irradiances from illuminances by nine rounds of
    /// the efficacy models.
    fn irradiances_from_illuminances(&mut self) -> Result<(), Stop> {
        let (mut test1, mut test2) = (0.1, 0.1);
        let mut counter = 0;
        self.diffuse_irradiance =
            self.diffuse_illuminance * perez::SOLAR_CONSTANT_E / perez::SOLAR_CONSTANT_L;
        self.direct_irradiance =
            self.direct_illuminance * perez::SOLAR_CONSTANT_E / perez::SOLAR_CONSTANT_L;
        self.epsilon = self.sky_clearness();
        self.delta = self.sky_brightness();
        self.clamp_parameters();
        // gendaylit's loop test, NaN included (a NaN counts as inside the range).
        #[allow(clippy::manual_range_contains)]
        let out_of = |e: f64, d: f64| {
            !(e < perez::CLEARNESS_MIN || e > perez::CLEARNESS_MAX)
                || !(d < perez::BRIGHTNESS_MIN || d > perez::BRIGHTNESS_MAX)
        };
        while ((self.diffuse_irradiance - test1).abs() > 10.0
            || (self.direct_irradiance - test2).abs() > 10.0
            || out_of(self.epsilon, self.delta))
            && counter != 9
        {
            test1 = self.diffuse_irradiance;
            test2 = self.direct_irradiance;
            counter += 1;
            self.diffuse_irradiance = self.diffuse_illuminance / self.diffuse_efficacy()?;
            let d_eff = self.direct_efficacy();
            self.direct_irradiance = if d_eff < 0.1 {
                0.0
            } else {
                self.direct_illuminance / d_eff
            };
            self.brightness_and_clearness();
            self.clamp_parameters();
        }
        Ok(())
    }

    fn sun_direction(&self) -> DVec3 {
        DVec3::new(
            -self.azimuth.sin() * self.altitude.cos(),
            -self.azimuth.cos() * self.altitude.cos(),
            self.altitude.sin(),
        )
    }

    fn error_sky(&self) -> PerezSky {
        PerezSky {
            solar_time: self.solar_time,
            altitude: self.altitude,
            azimuth: self.azimuth,
            sun_direction: self.sun_direction(),
            perez: None,
        }
    }

    /// gendaylit's solar_sunrise / solar_sunset less 12 h: minus and plus the half day
    /// length (hours) from the IES declination, through a C float.
    fn half_day(&self, month: i32, day: i32) -> f64 {
        let jd = solar::day_of_year(month, day).unwrap_or(0);
        let w = (-(self.p.site.latitude.tan() * solar::declination(jd).tan())) as f32;
        let a = f64::from(w).atan2(f64::from(1.0f32 - w * w).sqrt());
        (PI / 2.0 - a) * (180.0 / (PI * 15.0))
    }

    /// The sun's position (gendaylit's first part of computesky).
    fn position(&mut self) -> Result<(), Stop> {
        let When::Date {
            month,
            day,
            hour,
            solar_time,
            year,
        } = self.p.when
        else {
            if let When::Angles { altitude, azimuth } = self.p.when {
                self.altitude = altitude;
                self.azimuth = azimuth;
            }
            return Ok(());
        };
        let site = &self.p.site;
        let jd = solar::day_of_year(month, day).unwrap_or(0);
        self.solar_time = hour;
        let declination = if year != 0 {
            let mjd = solar::almanac_date(year, month, day, hour, site.meridian).unwrap_or(0.0);
            if solar_time {
                solar::almanac_position(mjd, None).0
            } else {
                let (d, st) = solar::almanac_position(mjd, Some(site.longitude));
                self.solar_time = st.unwrap_or(hour);
                d
            }
        } else {
            if !solar_time {
                self.solar_time = hour + solar::solar_time_adjustment(jd, site);
            }
            solar::declination(jd)
        };
        let half = self.half_day(month, day);
        let (rise, set) = (-half, half); // sunrise and sunset less 12 h
        let at = format!("{month} {day} {}", fmt_f(hour, 3));
        if self.p.time_interval != 0.0 {
            if self.p.time_interval < 0.0 {
                return Err(Stop::Fatal {
                    stdout: String::new(),
                    stderr: "time interval negative\n".into(),
                });
            }
            // Reference order (gendaylit's -ffast-math build, from its machine code): the
            // half interval is `interval * (1/120)` in float, and the sums below are
            // regrouped around 12 h.
            let h = f64::from(self.p.time_interval * (1.0f32 / 120.0));
            if h >= (rise + (12.0 - self.solar_time)).abs() {
                self.solar_time = ((rise + h) + (self.solar_time + 12.0)) * 0.5;
                self.warn(&format!("Solar position corrected at time step {at}"));
            }
            if (set + (12.0 - self.solar_time)).abs() < h {
                self.solar_time = ((set - h) + (self.solar_time + 12.0)) * 0.5;
                self.warn(&format!("Solar position corrected at time step {at}"));
            }
            if (12.0 - h) + rise > self.solar_time || self.solar_time > (h + 12.0) + set {
                self.warn(&format!(
                    "Warning: sun position too low, printing error sky at {at}"
                ));
                self.set_angles(declination);
                return Err(Stop::ErrorSky);
            }
        } else if self.solar_time < 12.0 + rise || self.solar_time > 12.0 + set {
            self.warn(&format!(
                "Warning: sun altitude below zero at time step {month} {day} {}, printing error sky",
                fmt_f(hour, 2)
            ));
            self.set_angles(declination);
            return Err(Stop::ErrorSky);
        }
        self.set_angles(declination);
        self.day_number = f64::from(jd);
        Ok(())
    }

    fn set_angles(&mut self, declination: f64) {
        let site = &self.p.site;
        self.altitude = solar::altitude(site, declination, self.solar_time);
        self.azimuth = solar::azimuth(site, declination, self.solar_time);
    }

    /// The irradiances, illuminances and Perez parameters of the chosen input form.
    fn inputs(&mut self) -> Result<(), Stop> {
        match self.p.input {
            InputForm::Perez => {
                self.clamp_parameters();
                self.diffuse_irradiance = self.diffuse_from_brightness();
                self.direct_irradiance = self.direct_from_clearness();
                self.check_irradiances()?;
                self.illuminances_from_irradiances()?;
            }
            InputForm::NormalIrradiance => {
                self.check_irradiances()?;
                self.brightness_and_clearness();
                self.clamp_parameters();
                self.illuminances_from_irradiances()?;
            }
            InputForm::NormalIlluminance => {
                self.check_illuminances()?;
                self.irradiances_from_illuminances()?;
                self.clamp_parameters();
            }
            InputForm::HorizontalIrradiance => {
                if self.altitude <= 0.0 {
                    self.warn("Warning: sun altitude < 0, proceed with irradiance values of zero");
                    self.direct_irradiance = 0.0;
                    self.diffuse_irradiance = 0.0;
                } else {
                    self.direct_irradiance /= self.altitude.sin();
                }
                self.check_irradiances()?;
                self.brightness_and_clearness();
                self.clamp_parameters();
                self.illuminances_from_irradiances()?;
            }
            InputForm::Global => {
                self.erbs()?;
                self.check_irradiances()?;
                self.brightness_and_clearness();
                self.clamp_parameters();
                self.illuminances_from_irradiances()?;
            }
        }
        Ok(())
    }

    /// The Erbs, Klein and Duffie (1982) split of global horizontal irradiance (-E).
    fn erbs(&mut self) -> Result<(), Stop> {
        if self.altitude <= 0.0 {
            if self.global_irradiance > 50.0 {
                self.warn("Warning: global irradiance higher than 50 W/m^2 while the sun altitude is lower than zero");
            }
            self.global_irradiance = 0.0;
            self.diffuse_irradiance = 0.0;
            self.direct_irradiance = 0.0;
            return Ok(());
        }
        let s0 =
            perez::SOLAR_CONSTANT_E * perez::eccentricity(self.day_number) * self.altitude.sin();
        if self.global_irradiance > s0 {
            self.warn(
                "Warning: global irradiance is higher than the time-dependent solar constant s0",
            );
            self.global_irradiance = s0 * 0.999;
        }
        let g = self.global_irradiance;
        let kt = g / s0;
        if kt <= 0.22 {
            self.diffuse_irradiance = g * (1.0 - 0.09 * kt);
        } else if kt <= 0.8 {
            self.diffuse_irradiance = g
                * (0.9511 - 0.1604 * kt + 4.388 * kt.powi(2) - 16.638 * kt.powi(3)
                    + 12.336 * kt.powi(4));
        } else if kt < 1.0 {
            self.diffuse_irradiance = g * 0.165;
        }
        self.direct_irradiance = g - self.diffuse_irradiance;
        self.notes.push_str(&format!(
            "# erbs_s0, erbs_kt, irr_dir_h, irr_diff: {} {} {} {}\n",
            fmt_f(s0, 3),
            fmt_f(kt, 3),
            fmt_f(self.direct_irradiance, 3),
            fmt_f(self.diffuse_irradiance, 3)
        ));
        self.notes
            .push_str("# WARNING: the -E option is only recommended for a rough estimation!\n");
        self.direct_irradiance /= self.altitude.sin();
        Ok(())
    }

    fn compute(&mut self) -> Result<PerezSky, Stop> {
        self.position()?;
        if self.p.cloudy == 0 && self.altitude > 87.0 * PI / 180.0 {
            let w = format!(
                "{}: warning - sun too close to zenith, reducing altitude to 87 degrees",
                self.progname
            );
            self.warn(&w);
            self.altitude = 87.0 * PI / 180.0;
        }
        let sun = self.sun_direction();
        // Reference order: the -ffast-math build multiplies by 180/PI.
        self.sun_zenith = 90.0 - self.altitude * (180.0 / PI);
        self.inputs()?;

        let z = self.sun_zenith * (PI / 180.0);
        if self.epsilon < perez::CLEARNESS_MIN || self.epsilon >= perez::CLEARNESS_MAX {
            return Err(Stop::Fatal {
                stdout: String::new(),
                stderr: "Error: epsilon out of range in function coeff_lum_perez!\n".into(),
            });
        }
        let coefficients = perez::sky_coefficients(z, self.epsilon, self.delta);
        let integral =
            perez::patch_integral(&coefficients, z).map_err(|perez::GammaError| Stop::Fatal {
                stdout: "error in calculation of gamma (angle between point and sun".into(),
                stderr: String::new(),
            })?;
        let norm = match self.p.output {
            0 => self.diffuse_illuminance / integral / perez::WHITE_EFFICACY,
            1 => self.diffuse_irradiance / integral,
            2 => self.diffuse_illuminance / integral,
            _ => {
                return Err(Stop::Fatal {
                    stdout: String::new(),
                    stderr: "Wrong output specification.\n".into(),
                })
            }
        };
        let disc = 2.0 * PI * (1.0 - (perez::HALF_SUN_ANGLE * PI / 180.0).cos());
        let solar_radiance = match self.p.output {
            0 => self.direct_illuminance / disc / perez::WHITE_EFFICACY,
            1 => self.direct_irradiance / disc,
            _ => self.direct_illuminance / disc,
        };
        let zenith_brightness = perez::relative_luminance(&coefficients, 0.0, z) * norm;
        // gendaylit leaves its factor unset for a NaN epsilon; 0 is as good as any.
        let mut normfactor = 0.0;
        let alt = self.altitude;
        if self.epsilon == 1.0 {
            normfactor = 0.777778;
        }
        if self.epsilon >= 6.0 {
            let f2 = 0.274 * (0.91 + 10.0 * (-3.0 * (PI / 2.0 - alt)).exp() + 0.45 * sun.z * sun.z);
            normfactor = perez::normsc(alt, false) / f2 / PI;
        }
        if self.epsilon > 1.0 && self.epsilon < 6.0 {
            let f2 = (2.739 + 0.9891 * (0.3119 + 2.6 * alt).sin())
                * (-(PI / 2.0 - alt) * (0.4441 + 1.48 * alt)).exp();
            normfactor = perez::normsc(alt, true) / f2 / PI;
        }
        let mut ground = zenith_brightness * normfactor;
        if self.p.sun && beam(self.epsilon) {
            ground += 6.8e-5 / PI * solar_radiance * sun.z;
        }
        ground *= self.p.ground_reflectance;
        if coefficients[1] > 0.0 {
            let b = fmt_f(coefficients[1], 6);
            self.warn(&format!(
                "Warning: positive Perez parameter B (= {b}), printing error sky"
            ));
            return Err(Stop::ErrorSky);
        }
        let mut color = self.p.color.then_some(self.p.locus);
        if color.is_some() && self.epsilon < 4.5 && self.epsilon > 1.065 {
            // gendaylit prints these even with -w.
            let e = fmt_f(self.epsilon, 6);
            self.warnings.push_str(&format!(
                "\twarning: sky clearness(epsilon)= {e} \n\twarning: intermediate sky!! \n\twarning: color model for intermediate sky pending  \n\twarning: no color output ! \n"
            ));
            color = None;
        }
        Ok(PerezSky {
            solar_time: self.solar_time,
            altitude: self.altitude,
            azimuth: self.azimuth,
            sun_direction: sun,
            perez: Some(PerezState {
                epsilon: self.epsilon,
                delta: self.delta,
                precipitable_water: self.water,
                solar_radiance,
                sun: self.p.sun,
                sky: PerezSkyFunction {
                    diffuse_normalization: norm,
                    ground_brightness: ground,
                    coefficients,
                    sun_direction: sun,
                },
                color,
            }),
        })
    }
}

impl DaylitParams {
    /// Run gendaylit's computation. `progname` is the name its two prefixed warnings
    /// carry (`gendaylit` for the tool).
    pub fn compute(&self, progname: &str) -> Run {
        let mut s = State {
            p: self,
            progname,
            warnings: String::new(),
            notes: String::new(),
            altitude: 0.0,
            azimuth: 0.0,
            solar_time: 0.0,
            sun_zenith: 0.0,
            day_number: 0.0,
            epsilon: self.epsilon,
            delta: self.delta,
            water: perez::precipitable_water(self.dew_point),
            direct_irradiance: self.direct_irradiance,
            diffuse_irradiance: self.diffuse_irradiance,
            direct_illuminance: self.direct_illuminance,
            diffuse_illuminance: self.diffuse_illuminance,
            global_irradiance: self.global_irradiance,
        };
        if let When::Date {
            solar_time: false, ..
        } = self.when
        {
            if (self.site.meridian - self.site.longitude).abs() > 45.0 * PI / 180.0 {
                // gendaylit prints this one even with -w.
                s.warnings.push_str(&format!(
                    "{progname}: warning: {} hours btwn. standard meridian and longitude\n",
                    fmt_f((self.site.longitude - self.site.meridian) * 12.0 / PI, 1)
                ));
            }
        }
        let end = match s.compute() {
            Ok(sky) => End::Sky(sky),
            Err(Stop::ErrorSky) => End::Sky(s.error_sky()),
            Err(Stop::Fatal { stdout, stderr }) => End::Fatal { stdout, stderr },
        };
        Run {
            notes: s.notes,
            warnings: s.warnings,
            end,
        }
    }
}
