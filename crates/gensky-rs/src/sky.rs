//! The CIE sky of gensky as values: parameters in ([`SkyParams`], the meaning of gensky's
//! command line), a computed [`Sky`] out (sun direction and radiance, zenith and ground
//! brightness, the `skyfunc` arguments), and the Radiance scene text gensky prints.

use std::f64::consts::PI;

use glam::DVec3;

use crate::attenuation::AttenuatedSun;
use crate::skybright::SkyFunction;
use crate::solar::{self, Site};
use rad_cli::cfmt::{write_e, write_f};
use rad_cli::cnum::atof;

/// Luminous efficacy gensky assumes for skylight (lm/W): Radiance's D65 value.
pub const SKY_EFFICACY: f64 = 203.0;
/// Luminous efficacy gensky assumes for direct sunlight (lm/W): illuminant B.
pub const SUN_EFFICACY: f64 = 208.0;
/// Apparent diameter of the sun in gensky's `source sun` (degrees).
pub const SUN_ANGLE_DEGREES: f64 = 0.5;

/// gensky's sky distributions, numbered as the first `skyfunc` argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SkyType {
    /// CIE clear sky (`+s`, `-s`).
    Clear = 1,
    /// CIE overcast sky (`-c`).
    Overcast = 2,
    /// Uniform sky (`-u`).
    Uniform = 3,
    /// CIE intermediate sky (`+i`, `-i`).
    Intermediate = 4,
}

impl SkyType {
    /// The number gensky writes as the first `skyfunc` argument.
    pub fn code(self) -> i32 {
        self as i32
    }

    /// The sky type numbered `code` in skybright.cal, if any.
    pub fn from_code(code: i32) -> Option<SkyType> {
        match code {
            1 => Some(SkyType::Clear),
            2 => Some(SkyType::Overcast),
            3 => Some(SkyType::Uniform),
            4 => Some(SkyType::Intermediate),
            _ => None,
        }
    }

    /// Overcast and uniform skies have no sun and no sun-dependent distribution.
    pub fn is_overcast(self) -> bool {
        matches!(self, SkyType::Overcast | SkyType::Uniform)
    }
}

/// When (or where) the sun is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SunPosition {
    /// A date and time: `gensky month day hour`; `solar_time` is gensky's `+` before the
    /// hour (local solar time rather than standard time at the site's meridian).
    Time {
        month: i32,
        day: i32,
        hour: f64,
        solar_time: bool,
    },
    /// Solar angles given directly (`gensky -ang altitude azimuth`), radians; the azimuth
    /// is west of south.
    Angles { altitude: f64, azimuth: f64 },
}

/// A brightness gensky either computes or takes from an option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Brightness {
    /// gensky's own model.
    Computed,
    /// A radiance in W/sr/m2 (`-b` for the zenith, `-r` for the sun).
    Radiance(f64),
    /// A horizontal irradiance in W/m2 (`-B` diffuse, `-R` direct) converted by gensky.
    Irradiance(f64),
}

/// Everything gensky's command line says, with gensky's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkyParams {
    pub sun_position: SunPosition,
    /// `-y`: 0 means no year (the IES formulas); any other year selects Michalsky's.
    pub year: i32,
    /// `-a`, `-o`, `-m` (or the time zone after the hour), in radians.
    pub site: Site,
    pub sky_type: SkyType,
    /// Whether to output the sun (`+s`/`+i` versus `-s`/`-i`).
    pub sun: bool,
    /// `-b` / `-B`.
    pub zenith: Brightness,
    /// `-r` / `-R`.
    pub solar: Brightness,
    /// `-t`, default 2.45.
    pub turbidity: f64,
    /// `-g`, default 0.2.
    pub ground_reflectance: f64,
    /// gensky-rs's addition `-T turbidity` (and `-E elevation`): the computed sun
    /// attenuated by the air mass at the site's pressure, with a Linke turbidity and the
    /// Earth-Sun distance ([`crate::attenuation`]). None (the default) is gensky's sun.
    pub attenuated_sun: Option<AttenuatedSun>,
}

impl Default for SkyParams {
    /// gensky's defaults, at noon standard time on March 21st.
    fn default() -> Self {
        SkyParams {
            sun_position: SunPosition::Time {
                month: 3,
                day: 21,
                hour: 12.0,
                solar_time: false,
            },
            year: 0,
            site: Site::default(),
            sky_type: SkyType::Clear,
            sun: true,
            zenith: Brightness::Computed,
            solar: Brightness::Computed,
            turbidity: 2.45,
            ground_reflectance: 0.2,
            attenuated_sun: None,
        }
    }
}

impl SkyParams {
    /// A sunny sky with sun (`+s`) at a local standard time, gensky's other defaults.
    pub fn at(month: i32, day: i32, hour: f64) -> SkyParams {
        SkyParams {
            sun_position: SunPosition::Time {
                month,
                day,
                hour,
                solar_time: false,
            },
            ..SkyParams::default()
        }
    }

    /// The sky for given solar angles in degrees (`gensky -ang altitude azimuth`).
    pub fn from_angles(altitude_degrees: f64, azimuth_degrees: f64) -> SkyParams {
        SkyParams {
            sun_position: SunPosition::Angles {
                altitude: altitude_degrees * (PI / 180.0),
                azimuth: azimuth_degrees * (PI / 180.0),
            },
            ..SkyParams::default()
        }
    }

    /// gensky's warnings about these parameters, in the order gensky prints them
    /// (without the `gensky: warning - ` prefix).
    fn parameter_warnings(&self) -> Vec<String> {
        let mut warnings = Vec::new();
        if self.year != 0 && (self.year < 1950 || self.year > 2050) {
            warnings.push("year should be in range 1950-2050".to_string());
        }
        if let SunPosition::Time {
            solar_time: false, ..
        } = self.sun_position
        {
            let site = &self.site;
            if (site.meridian - site.longitude).abs() > 45.0 * PI / 180.0 {
                let mut w = String::new();
                // Reference order: times 12/pi (the C source has *12/PI).
                write_f(&mut w, (site.longitude - site.meridian) * (12.0 / PI), 1);
                w.push_str(" hours btwn. standard meridian and longitude");
                warnings.push(w);
            }
        }
        warnings
    }

    /// Compute the sky exactly as gensky does.
    pub fn compute(&self) -> Result<Sky, SkyError> {
        let mut warnings = self.parameter_warnings();
        let site = &self.site;
        let mut solar_time = None;
        let mut day_of_year = None;
        let (mut altitude, azimuth) = match self.sun_position {
            SunPosition::Angles { altitude, azimuth } => (altitude, azimuth),
            SunPosition::Time {
                month,
                day,
                hour,
                solar_time: given_in_solar_time,
            } => {
                if !(1..=12).contains(&month) {
                    return Err(SkyError::BadMonth(month));
                }
                if !(1..=31).contains(&day) {
                    return Err(SkyError::BadDay(day));
                }
                let (declination, time) = if self.year != 0 {
                    let date = solar::almanac_date(self.year, month, day, hour, site.meridian)
                        .ok_or(SkyError::BadMonth(month))?;
                    if given_in_solar_time {
                        (solar::almanac_position(date, None).0, hour)
                    } else {
                        let (d, t) = solar::almanac_position(date, Some(site.longitude));
                        (d, t.unwrap_or(hour))
                    }
                } else {
                    let jd = solar::day_of_year(month, day).ok_or(SkyError::BadMonth(month))?;
                    let time = if given_in_solar_time {
                        hour
                    } else {
                        hour + solar::solar_time_adjustment(jd, site)
                    };
                    (solar::declination(jd), time)
                };
                solar_time = Some(time);
                day_of_year = solar::day_of_year(month, day);
                (
                    solar::altitude(site, declination, time),
                    solar::azimuth(site, declination, time),
                )
            }
        };
        let computed_altitude = altitude;
        let overcast = self.sky_type.is_overcast();
        let max_altitude = 87.0 * PI / 180.0;
        let altitude_limited = !overcast && altitude > max_altitude;
        if altitude_limited {
            warnings.push("sun too close to zenith, reducing altitude to 87 degrees".to_string());
            altitude = max_altitude;
        }
        let sun_direction = DVec3::new(
            -azimuth.sin() * altitude.cos(),
            -azimuth.cos() * altitude.cos(),
            altitude.sin(),
        );
        let sz = sun_direction.z;

        // Ratio of horizontal sky irradiance to zenith radiance (times 1/pi), per sky;
        // the normalization F2 is the clear or intermediate distribution's value at the
        // zenith. Reference order throughout (see solar.rs): the sums regrouped, "/F2/PI"
        // as "* (1/PI) / F2".
        let mut normalization = 0.0;
        let norm_factor = match self.sky_type {
            SkyType::Uniform => 1.0,
            SkyType::Overcast => 0.777778,
            SkyType::Clear => {
                let circumsolar = 10.0 * ((PI / 2.0 - altitude) * -3.0).exp();
                normalization = 0.274 * ((sz * sz * 0.45 + 0.91) + circumsolar);
                horizontal_integral(SkyType::Clear, altitude) * (1.0 / PI) / normalization
            }
            SkyType::Intermediate => {
                normalization = (0.9891 * (2.6 * altitude + 0.3119).sin() + 2.739)
                    * ((1.48 * altitude + 0.4441) * (altitude - PI / 2.0)).exp();
                horizontal_integral(SkyType::Intermediate, altitude) * (1.0 / PI) / normalization
            }
        };

        let zenith_brightness = match self.zenith {
            Brightness::Radiance(v) => v,
            // Reference order: "/= normfactor*PI" as "* (1/PI) / normfactor".
            Brightness::Irradiance(v) => v * (1.0 / PI) / norm_factor,
            Brightness::Computed => {
                // Zenith luminance in kcd/m2 (gensky's fits), then radiance.
                let z = match self.sky_type {
                    SkyType::Overcast | SkyType::Uniform => 8.6 * sz + 0.123,
                    SkyType::Clear => (1.376 * self.turbidity - 1.81) * altitude.tan() + 0.38,
                    // The mean of the clear and overcast fits; reference order, with
                    // 0.38 + 0.123 folded to 0.503.
                    SkyType::Intermediate => {
                        ((1.376 * self.turbidity - 1.81) * altitude.tan() + (8.6 * sz + 0.503))
                            * 0.5
                    }
                };
                if z < 0.0 {
                    0.0
                } else {
                    z * (1000.0 / SKY_EFFICACY)
                }
            }
        };

        let mut ground = zenith_brightness * norm_factor;
        let ground_ambient = ground;
        let mut solar_radiance = match self.solar {
            Brightness::Computed => 0.0,
            Brightness::Radiance(v) | Brightness::Irradiance(v) => v,
        };
        let mut with_sun = self.sun;
        if !overcast && sz > 0.0 && (self.solar == Brightness::Computed || solar_radiance > 0.0) {
            match self.solar {
                // gensky -R: 5.98e-5 sr is the solid angle of its 0.5 degree sun
                // (reference order: times 1/5.98e-5, then divided by sin(altitude)).
                Brightness::Irradiance(_) => {
                    solar_radiance = solar_radiance * (1.0 / 5.98e-5) / sz;
                }
                Brightness::Radiance(_) => {}
                Brightness::Computed => {
                    solar_radiance = match self.attenuated_sun {
                        Some(a) => a.radiance(altitude, day_of_year),
                        None => {
                            1.5e9 / SUN_EFFICACY
                                * (1.147 - 0.147 / (if sz > 0.16 { sz } else { 0.16 }))
                        }
                    };
                    if self.sky_type == SkyType::Intermediate {
                        solar_radiance *= 0.15; // gensky +i: its subdued sun
                    }
                }
            }
            ground += solar_radiance * (sz * (6e-5 / PI)); // reference order
        } else {
            with_sun = false;
        }
        ground *= self.ground_reflectance;

        Ok(Sky {
            sky_type: self.sky_type,
            solar_time,
            altitude: computed_altitude,
            azimuth,
            altitude_limited,
            sun_direction,
            sun: with_sun.then_some(solar_radiance),
            zenith_brightness,
            ground_ambient,
            ground_brightness: ground,
            normalization,
            warnings,
        })
    }

    /// Exactly what `gensky ARGS` prints for ARGS = [`SkyParams::to_gensky_args`]
    /// (the scene text of this sky, with an equivalent command in its first comment).
    pub fn gensky_text(&self) -> Result<String, SkyError> {
        let args = self.to_gensky_args();
        let mut command = vec!["gensky"];
        command.extend(args.iter().map(String::as_str));
        Ok(self.compute()?.to_rad_text(&command))
    }

    /// The gensky arguments (after the program name) that give these parameters:
    /// angles in degrees written in the shortest form that reads back to the same degree
    /// value, so a site given in degrees round-trips exactly.
    pub fn to_gensky_args(&self) -> Vec<String> {
        let deg = |r: f64| format!("{}", r * (180.0 / PI));
        let mut args = Vec::new();
        match self.sun_position {
            SunPosition::Time {
                month,
                day,
                hour,
                solar_time,
            } => {
                args.push(month.to_string());
                args.push(day.to_string());
                args.push(format!("{}{}", if solar_time { "+" } else { "" }, hour));
            }
            SunPosition::Angles { altitude, azimuth } => {
                args.push("-ang".to_string());
                args.push(deg(altitude));
                args.push(deg(azimuth));
            }
        }
        let sign = if self.sun { "+" } else { "-" };
        args.push(match self.sky_type {
            SkyType::Clear => format!("{sign}s"),
            SkyType::Intermediate => format!("{sign}i"),
            SkyType::Overcast => "-c".to_string(),
            SkyType::Uniform => "-u".to_string(),
        });
        if self.year != 0 {
            args.extend(["-y".to_string(), self.year.to_string()]);
        }
        let defaults = Site::default();
        for (opt, v, d) in [
            ("-a", self.site.latitude, defaults.latitude),
            ("-o", self.site.longitude, defaults.longitude),
            ("-m", self.site.meridian, defaults.meridian),
        ] {
            if v != d {
                args.extend([opt.to_string(), deg(v)]);
            }
        }
        for (radiance, irradiance, b) in [("-b", "-B", self.zenith), ("-r", "-R", self.solar)] {
            match b {
                Brightness::Computed => {}
                Brightness::Radiance(v) => args.extend([radiance.to_string(), v.to_string()]),
                Brightness::Irradiance(v) => args.extend([irradiance.to_string(), v.to_string()]),
            }
        }
        if self.turbidity != 2.45 {
            args.extend(["-t".to_string(), self.turbidity.to_string()]);
        }
        if self.ground_reflectance != 0.2 {
            args.extend(["-g".to_string(), self.ground_reflectance.to_string()]);
        }
        if let Some(a) = self.attenuated_sun {
            args.extend(["-T".to_string(), a.turbidity.to_string()]);
            if a.elevation_m != 0.0 {
                args.extend(["-E".to_string(), a.elevation_m.to_string()]);
            }
        }
        args
    }
}

/// gensky's polynomial fit (in the solar altitude) of the horizontal irradiance of the
/// clear or intermediate sky relative to its zenith radiance, times the normalization.
fn horizontal_integral(sky_type: SkyType, altitude: f64) -> f64 {
    const CLEAR: [f64; 5] = [2.766521, 0.547665, -0.369832, 0.009237, 0.059229];
    const INTERMEDIATE: [f64; 5] = [3.5556, -2.7152, -1.3081, 1.0660, 0.60227];
    let c = if sky_type == SkyType::Intermediate {
        &INTERMEDIATE
    } else {
        &CLEAR
    };
    let x = (altitude - PI / 4.0) * (4.0 / PI); // reference order: the reciprocal
    c.iter().rev().skip(1).fold(c[4], |acc, &k| acc * x + k)
}

/// Why a sky cannot be computed (gensky's `Use error` reasons).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkyError {
    #[error("bad month")]
    BadMonth(i32),
    #[error("bad day")]
    BadDay(i32),
}

/// A computed gensky sky.
#[derive(Debug, Clone, PartialEq)]
pub struct Sky {
    pub sky_type: SkyType,
    /// Local solar time in hours, when the sun was placed from a date and time.
    pub solar_time: Option<f64>,
    /// Solar altitude and azimuth (radians; azimuth west of south) as computed, before
    /// gensky's 87 degree limit.
    pub altitude: f64,
    pub azimuth: f64,
    /// The sun was above 87 degrees on a non-overcast sky and was lowered to 87.
    pub altitude_limited: bool,
    /// Unit vector towards the sun (x east, y north, z up), after the 87 degree limit.
    pub sun_direction: DVec3,
    /// Solar radiance (W/sr/m2) when the sun is part of the scene.
    pub sun: Option<f64>,
    /// Zenith radiance, W/sr/m2 (skyfunc A2).
    pub zenith_brightness: f64,
    /// The cosine-weighted sky radiance gensky suggests for -av ("Ground ambient level").
    pub ground_ambient: f64,
    /// Ground plane radiance (skyfunc A3).
    pub ground_brightness: f64,
    /// Sky normalization F2 (skyfunc A4); 0 for overcast and uniform skies.
    pub normalization: f64,
    /// gensky's warnings, in its order, without the `gensky: warning - ` prefix.
    pub warnings: Vec<String>,
}

/// The `source sun` of a gensky sky, with the values as printed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunSource {
    pub direction: DVec3,
    pub radiance: f64,
    pub angle_degrees: f64,
}

fn printed_e3(x: f64) -> f64 {
    let mut s = String::new();
    write_e(&mut s, x, 3);
    atof(&s)
}

fn printed_f6(x: f64) -> f64 {
    let mut s = String::new();
    write_f(&mut s, x, 6);
    atof(&s)
}

impl Sky {
    /// The `skyfunc` real arguments exactly as gensky prints them (rounded to the printed
    /// digits), so that a renderer fed through this API sees the same numbers as one
    /// reading gensky's text: 3 values for overcast and uniform skies, 7 otherwise.
    pub fn skyfunc_args(&self) -> Vec<f64> {
        let mut args = vec![
            f64::from(self.sky_type.code()),
            printed_e3(self.zenith_brightness),
            printed_e3(self.ground_brightness),
        ];
        if !self.sky_type.is_overcast() {
            args.push(printed_e3(self.normalization));
            args.extend(self.sun_direction.to_array().map(printed_f6));
        }
        args
    }

    /// The native evaluation of skybright.cal's `skybr` for this sky (printed values).
    pub fn sky_function(&self) -> SkyFunction {
        // The arguments come from a valid SkyType, so from_args cannot fail; a uniform
        // sky of the same zenith value is the harmless fallback.
        SkyFunction::from_args(&self.skyfunc_args()).unwrap_or_else(|_| {
            SkyFunction::uniform(self.zenith_brightness, self.ground_brightness)
        })
    }

    /// The sun as gensky prints it (`light solar`, `source sun`), if there is one.
    pub fn sun_source(&self) -> Option<SunSource> {
        self.sun.map(|radiance| SunSource {
            direction: DVec3::from_array(self.sun_direction.to_array().map(printed_f6)),
            radiance: printed_e3(radiance),
            angle_degrees: SUN_ANGLE_DEGREES,
        })
    }

    /// The text gensky prints, with `command` as the words of its first comment line
    /// (program name and arguments, quoted as Radiance's printargs quotes them).
    pub fn to_rad_text(&self, command: &[&str]) -> String {
        let words: Vec<&[u8]> = command.iter().map(|w| w.as_bytes()).collect();
        let mut out = Vec::new();
        self.write_rad(&words, &mut out);
        String::from_utf8_lossy(&out).into_owned()
    }

    /// [`Sky::to_rad_text`] on raw argument bytes, appended to `out`.
    pub fn write_rad(&self, command: &[&[u8]], out: &mut Vec<u8>) {
        out.extend_from_slice(b"# ");
        crate::cli::print_args(command, out);
        let mut s = String::with_capacity(512);
        if let Some(st) = self.solar_time {
            s.push_str("# Local solar time: ");
            write_f(&mut s, st, 2);
            s.push_str("\n# Solar altitude and azimuth: ");
            write_f(&mut s, 180.0 / PI * self.altitude, 1);
            s.push(' ');
            write_f(&mut s, 180.0 / PI * self.azimuth, 1);
            s.push('\n');
        }
        if self.altitude_limited {
            s.push_str("# warning - sun too close to zenith, reducing altitude to 87 degrees\n");
        }
        s.push_str("# Ground ambient level: ");
        write_f(&mut s, self.ground_ambient, 1);
        s.push('\n');
        let d = self.sun_direction.to_array();
        let push_direction = |s: &mut String| {
            for (i, c) in d.iter().enumerate() {
                if i > 0 {
                    s.push(' ');
                }
                write_f(s, *c, 6);
            }
        };
        if let Some(radiance) = self.sun {
            s.push_str("\nvoid light solar\n0\n0\n3");
            for _ in 0..3 {
                s.push(' ');
                write_e(&mut s, radiance, 3);
            }
            s.push_str("\n\nsolar source sun\n0\n0\n4 ");
            push_direction(&mut s);
            s.push_str(" 0.5\n");
        }
        s.push_str("\nvoid brightfunc skyfunc\n2 skybr skybright.cal\n0\n");
        if self.sky_type.is_overcast() {
            s.push_str("3 ");
        } else {
            s.push_str("7 ");
        }
        s.push_str(&self.sky_type.code().to_string());
        for v in [self.zenith_brightness, self.ground_brightness] {
            s.push(' ');
            write_e(&mut s, v, 3);
        }
        if !self.sky_type.is_overcast() {
            s.push(' ');
            write_e(&mut s, self.normalization, 3);
            s.push(' ');
            push_direction(&mut s);
        }
        s.push('\n');
        out.extend_from_slice(s.as_bytes());
    }
}
