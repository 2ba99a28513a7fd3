//! A sun attenuated by the atmosphere, an addition to gensky (whose solar radiance depends
//! on the altitude alone): the ESRA clear-sky beam model (Rigollier, Bauer & Wald 2000,
//! Solar Energy 68(1) 33-48) applied to illuminance, with the Linke turbidity, the site's
//! pressure (from its elevation) and the Earth-Sun distance of the day.
//!
//! Beam normal illuminance `E = E0 * eps(day) * exp(-0.8662 * TL * m * dR(m))` with
//! `E0 = 133.8 klx` (Darula, Kittler & Gueymard 2005, Solar Energy 79, the luminous solar
//! constant), `eps` the ESRA Earth-Sun distance correction, `m` Kasten & Young's (1989)
//! relative air mass times `exp(-elevation / 8434.5 m)` (ESRA's pressure correction), and
//! `dR` Kasten's Rayleigh optical thickness. The turbidity is thus a luminous-equivalent
//! Linke turbidity (the measured illuminance fixes it). gensky-rs's `-T` and `-E` options
//! select it; without them the sun is gensky's.

use std::f64::consts::PI;

/// The luminous solar constant, lx (Darula, Kittler & Gueymard 2005).
pub const LUMINOUS_SOLAR_CONSTANT: f64 = 133_800.0;
/// Radiance's luminous efficacy of its visible watts (WHTEFFICACY), lm/W.
pub const WHITE_EFFICACY: f64 = 179.0;
/// ESRA's scale height for the pressure correction, m.
pub const SCALE_HEIGHT_M: f64 = 8434.5;

/// The attenuated sun's parameters (gensky-rs -T and -E).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttenuatedSun {
    /// Linke turbidity at air mass 2 (-T), 2 to 7 for clear skies.
    pub turbidity: f64,
    /// Site elevation above sea level, m (-E, default 0).
    pub elevation_m: f64,
}

/// Solid angle of gensky's 0.5 degree sun as the renderer sees a `source` of that angle,
/// 2 pi (1 - cos 0.25 degrees), sr.
pub fn sun_solid_angle() -> f64 {
    2.0 * PI * (1.0 - (0.25f64).to_radians().cos())
}

/// Kasten & Young's (1989) relative optical air mass at a solar altitude (radians),
/// without refraction: 1 / (sin h + 0.50572 (h + 6.07995 deg)^-1.6364), h in degrees.
pub fn relative_air_mass(altitude: f64) -> f64 {
    let h = altitude.to_degrees();
    1.0 / (altitude.sin() + 0.50572 * (h + 6.07995).powf(-1.6364))
}

/// ESRA's pressure correction of the air mass for a site elevation (m).
pub fn pressure_ratio(elevation_m: f64) -> f64 {
    (-elevation_m / SCALE_HEIGHT_M).exp()
}

/// Kasten's Rayleigh optical thickness against the air mass, ESRA's form (eqs. 4-5):
/// 1/(6.6296 + 1.7513 m - 0.1202 m^2 + 0.0065 m^3 - 0.00013 m^4) up to m = 20,
/// 1/(10.4 + 0.718 m) beyond.
pub fn rayleigh_optical_thickness(air_mass: f64) -> f64 {
    let m = air_mass;
    if m <= 20.0 {
        1.0 / (6.6296 + m * (1.7513 + m * (-0.1202 + m * (0.0065 - m * 0.00013))))
    } else {
        1.0 / (10.4 + 0.718 * m)
    }
}

/// The ESRA beam transmittance exp(-0.8662 TL m dR(m)) for a (pressure-corrected) air mass.
pub fn linke_transmittance(air_mass: f64, turbidity: f64) -> f64 {
    (-0.8662 * turbidity * air_mass * rayleigh_optical_thickness(air_mass)).exp()
}

/// ESRA's correction of the solar constant for the Earth-Sun distance on a day of the
/// year: 1 + 0.03344 cos(2 pi day / 365.25 - 0.048869).
pub fn earth_sun_factor(day_of_year: i32) -> f64 {
    1.0 + 0.03344 * (2.0 * PI * f64::from(day_of_year) / 365.25 - 0.048869).cos()
}

impl AttenuatedSun {
    /// Beam normal illuminance (lx) at a solar altitude (radians) on a day of the year
    /// (None: the mean Earth-Sun distance); 0 with the sun below the horizon.
    pub fn beam_illuminance(&self, altitude: f64, day_of_year: Option<i32>) -> f64 {
        if altitude <= 0.0 {
            return 0.0;
        }
        let m = relative_air_mass(altitude) * pressure_ratio(self.elevation_m);
        LUMINOUS_SOLAR_CONSTANT
            * day_of_year.map_or(1.0, earth_sun_factor)
            * linke_transmittance(m, self.turbidity)
    }

    /// The sun's radiance in Radiance's visible watts (W/sr/m2): the beam illuminance over
    /// 179 lm/W and the sun's solid angle.
    pub fn radiance(&self, altitude: f64, day_of_year: Option<i32>) -> f64 {
        self.beam_illuminance(altitude, day_of_year) / WHITE_EFFICACY / sun_solid_angle()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_thickness_at_air_mass_one_and_two() {
        // By hand from the ESRA polynomial: m = 1 -> 1/(6.6296 + 1.7513 - 0.1202 + 0.0065
        // - 0.00013) = 1/8.26707; m = 2 -> 1/(6.6296 + 3.5026 - 0.4808 + 0.052 - 0.00208).
        assert!((rayleigh_optical_thickness(1.0) - 1.0 / 8.26707).abs() < 1e-12);
        assert!((rayleigh_optical_thickness(2.0) - 1.0 / 9.70132).abs() < 1e-12);
    }

    #[test]
    fn hand_derived_beam_at_thirty_degrees() {
        // altitude 30 deg, sea level, TL 3, mean distance; by hand:
        // m = 1/(0.5 + 0.50572 * 36.07995^-1.6364) = 1/(0.5 + 0.50572 * 0.0028294) = 1.99429
        // dR = 1/(6.6296 + 1.7513 m - 0.1202 m^2 + 0.0065 m^3 - 0.00013 m^4) = 1/9.69364
        // E = 133800 exp(-0.8662 * 3 * 1.99428 / 9.69497) = 133800 * 0.585895 = 78393 lx
        // The hand arithmetic carries 6 digits: 1e-4 relative.
        let sun = AttenuatedSun {
            turbidity: 3.0,
            elevation_m: 0.0,
        };
        let m = relative_air_mass(30f64.to_radians());
        assert!((m - 1.99429).abs() < 2e-5, "{m}");
        let e = sun.beam_illuminance(30f64.to_radians(), None);
        assert!((e / 78393.0 - 1.0).abs() < 1e-4, "{e}");
        // Radiance: 78386 / 179 / (2 pi (1 - cos 0.25 deg) = 5.98114e-5) = 7.3222e6.
        let r = sun.radiance(30f64.to_radians(), None);
        assert!((r / 7.3222e6 - 1.0).abs() < 2e-4, "{r}");
    }

    #[test]
    fn elevation_and_distance_raise_the_beam_as_their_formulas_say() {
        // At 1829 m (Golden) the air mass is exp(-1829/8434.5) = 0.80505 of sea level's;
        // on January 3rd the Sun is nearest: 1 + 0.03344 cos(2 pi 3/365.25 - 0.048869)
        // = 1.03344 (by hand, 5 digits).
        assert!((pressure_ratio(1829.0) - 0.80505).abs() < 1e-5);
        assert!((earth_sun_factor(3) - 1.03344).abs() < 1e-5);
        assert!((earth_sun_factor(185) - 0.96656).abs() < 1e-4);
        let low = AttenuatedSun {
            turbidity: 3.0,
            elevation_m: 0.0,
        };
        let high = AttenuatedSun {
            elevation_m: 1829.0,
            ..low
        };
        // At 10 deg altitude, TL 3: m = 5.586, 4.497 at 1829 m, and the beam ratio
        // exp(-0.8662*3*(4.497 dR(4.497) - 5.586 dR(5.586))) = 1.14508 (by hand, 6 digits).
        let h = 10f64.to_radians();
        let ratio = high.beam_illuminance(h, None) / low.beam_illuminance(h, None);
        assert!((ratio - 1.14508).abs() < 1e-5, "{ratio}");
    }
}
