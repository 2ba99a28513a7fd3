//! The Perez models as gendaylit 6.0a holds them: the all-weather sky luminance
//! distribution (Solar Energy 50(3), 1993) with its coefficient table, the luminous
//! efficacy models (Solar Energy 44(5), 1990), sky clearness and brightness, and the
//! 145-patch sky gendaylit integrates to normalise the diffuse part.
//!
//! gendaylit keeps its tables in C `float` and its 145 relative luminances in a `float`
//! array; those roundings are kept here (`f32`), since the printed digits depend on them.

use std::f64::consts::PI;

/// gendaylit's solar constant, W/m2 (its `solar_constant_e`).
pub const SOLAR_CONSTANT_E: f64 = 1367.0;
/// gendaylit's solar constant, lux (its `solar_constant_l`).
pub const SOLAR_CONSTANT_L: f64 = 127500.0;
/// Half the angle of gendaylit's solar disc, degrees.
pub const HALF_SUN_ANGLE: f64 = 0.2665;
/// Radiance's white light efficacy, lm/W (color.h's WHTEFFICACY).
pub const WHITE_EFFICACY: f64 = 179.0;
/// Limits gendaylit clamps epsilon (sky clearness) and delta (sky brightness) to.
pub const CLEARNESS_MIN: f64 = 1.0;
pub const CLEARNESS_MAX: f64 = 12.01;
pub const BRIGHTNESS_MIN: f64 = 0.01;
pub const BRIGHTNESS_MAX: f64 = 0.6;
/// Default dew point (degrees C) gendaylit assumes without -d.
pub const DEFAULT_DEW_POINT: f64 = 10.973_531_15;

/// The Perez sky luminance coefficients: 8 clearness bins x 5 parameters (a..e) x 4
/// terms, as in gendaylit's `coeff_perez` (C floats).
#[rustfmt::skip]
pub const COEFF_PEREZ: [f32; 160] = [
    1.3525,-0.2576,-0.2690,-1.4366,-0.7670,0.0007,1.2734,-0.1233,2.8000,0.6004,1.2375,1.000,1.8734,0.6297,
    0.9738,0.2809,0.0356,-0.1246,-0.5718,0.9938,-1.2219,-0.7730,1.4148,1.1016,-0.2054,0.0367,-3.9128,0.9156,
    6.9750,0.1774,6.4477,-0.1239,-1.5798,-0.5081,-1.7812,0.1080,0.2624,0.0672,-0.2190,-0.4285,-1.1000,-0.2515,
    0.8952,0.0156,0.2782,-0.1812,-4.5000,1.1766,24.7219,-13.0812,-37.7000,34.8438,-5.0000,1.5218,3.9229,
    -2.6204,-0.0156,0.1597,0.4199,-0.5562,-0.5484,-0.6654,-0.2672,0.7117,0.7234,-0.6219,-5.6812,2.6297,
    33.3389,-18.3000,-62.2500,52.0781,-3.5000,0.0016,1.1477,0.1062,0.4659,-0.3296,-0.0876,-0.0329,-0.6000,
    -0.3566,-2.5000,2.3250,0.2937,0.0496,-5.6812,1.8415,21.0000,-4.7656,-21.5906,7.2492,-3.5000,-0.1554,
    1.4062,0.3988,0.0032,0.0766,-0.0656,-0.1294,-1.0156,-0.3670,1.0078,1.4051,0.2875,-0.5328,-3.8500,3.3750,
    14.0000,-0.9999,-7.1406,7.5469,-3.4000,-0.1078,-1.0750,1.5702,-0.0672,0.4016,0.3017,-0.4844,-1.0000,
    0.0211,0.5025,-0.5119,-0.3000,0.1922,0.7023,-1.6317,19.0000,-5.0000,1.2438,-1.9094,-4.0000,0.0250,0.3844,
    0.2656,1.0468,-0.3788,-2.4517,1.4656,-1.0500,0.0289,0.4260,0.3590,-0.3250,0.1156,0.7781,0.0025,31.0625,
    -14.5000,-46.1148,55.3750,-7.2312,0.4050,13.3500,0.6234,1.5000,-0.6426,1.8564,0.5636,
];

/// The 145 sky patch centres gendaylit integrates over: zenith angle (degrees) and
/// azimuth (degrees) of each, rings of 30, 30, 24, 24, 18, 12, 6 patches and the zenith.
pub fn patch_angles() -> impl Iterator<Item = (f64, f64)> {
    const RINGS: [(f64, u32); 8] = [
        (84.0, 30),
        (72.0, 30),
        (60.0, 24),
        (48.0, 24),
        (36.0, 18),
        (24.0, 12),
        (12.0, 6),
        (0.0, 1),
    ];
    RINGS.into_iter().flat_map(|(theta, n)| {
        let step = 360 / n;
        (0..n).map(move |k| (theta, f64::from(k * step)))
    })
}

/// The clearness bins' lower edges (epsilon), shared by the efficacy models and the sky
/// coefficients: bin k holds [EDGES[k], EDGES[k+1]).
pub const CLEARNESS_EDGES: [f64; 8] = [1.0, 1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200];

/// gendaylit's `get_numlin`: the coefficient row (0..=7) of a clearness, compared as a
/// C float.
pub fn clearness_bin(epsilon: f64) -> usize {
    // C promotes the float back to double for each comparison.
    let e = f64::from(epsilon as f32);
    CLEARNESS_EDGES[1..]
        .iter()
        .position(|&edge| e < edge)
        .unwrap_or(7)
}

/// The efficacy models' category: the last bin whose [lower, upper) holds epsilon
/// (uppers: the next edge, and `top` for the last bin), None if none does.
fn efficacy_bin(epsilon: f64, top: f64) -> Option<usize> {
    // gendaylit's -ffast-math build (a vectorised search) finds a bin for a NaN epsilon,
    // which only arises with zero irradiance, where the efficacy multiplies a zero.
    if epsilon.is_nan() {
        return Some(7);
    }
    let mut found = None;
    for k in 0..8 {
        let upper = if k == 7 { top } else { CLEARNESS_EDGES[k + 1] };
        if epsilon >= CLEARNESS_EDGES[k] && epsilon < upper {
            found = Some(k);
        }
    }
    found
}

/// Coefficients a, b, c, d of one efficacy model, by clearness bin.
struct Efficacy {
    a: [f64; 8],
    b: [f64; 8],
    c: [f64; 8],
    d: [f64; 8],
}

const DIFFUSE_EFFICACY: Efficacy = Efficacy {
    a: [
        97.24, 107.22, 104.97, 102.39, 100.71, 106.42, 141.88, 152.23,
    ],
    b: [-0.46, 1.15, 2.96, 5.59, 5.94, 3.83, 1.90, 0.35],
    c: [12.00, 0.59, -5.53, -13.95, -22.75, -36.15, -53.24, -45.27],
    d: [-8.91, -3.95, -8.77, -13.90, -23.74, -28.83, -14.03, -7.98],
};

const DIRECT_EFFICACY: Efficacy = Efficacy {
    a: [57.20, 98.99, 109.83, 110.34, 106.36, 107.19, 105.75, 101.18],
    b: [-4.55, -3.46, -4.90, -5.84, -3.97, -1.25, 0.77, 1.58],
    c: [-2.98, -1.21, -1.71, -1.99, -1.75, -1.51, -1.26, -1.10],
    d: [117.12, 12.38, -8.81, -4.56, -6.16, -26.73, -34.44, -8.29],
};

const GLOBAL_EFFICACY: Efficacy = Efficacy {
    a: [96.63, 107.54, 98.73, 92.72, 86.73, 88.34, 78.63, 99.65],
    b: [-0.47, 0.79, 0.70, 0.56, 0.98, 1.39, 1.47, 1.86],
    c: [11.50, 1.79, 4.40, 8.36, 7.10, 6.06, 4.93, -4.46],
    d: [-9.16, -1.19, -6.95, -8.31, -10.94, -7.60, -11.37, -3.15],
};

/// Perez et al. (1990) diffuse horizontal luminous efficacy, lm/W, from clearness,
/// brightness, precipitable water (cm) and solar zenith (degrees). None where gendaylit
/// finds no bin (epsilon >= 12.01 or NaN: it prints its error sky).
pub fn diffuse_efficacy(epsilon: f64, delta: f64, water: f64, zenith_deg: f64) -> Option<f64> {
    let k = efficacy_bin(epsilon, 12.01)?;
    let m = &DIFFUSE_EFFICACY;
    Some(m.a[k] + m.b[k] * water + m.c[k] * (zenith_deg * PI / 180.0).cos() + m.d[k] * delta.ln())
}

/// Perez et al. (1990) global horizontal luminous efficacy, lm/W (the model
/// rad-calibrate also uses to turn measured irradiance into illuminance).
pub fn global_efficacy(epsilon: f64, delta: f64, water: f64, zenith_deg: f64) -> Option<f64> {
    let k = efficacy_bin(epsilon, 12.01)?;
    let m = &GLOBAL_EFFICACY;
    Some(m.a[k] + m.b[k] * water + m.c[k] * (zenith_deg * PI / 180.0).cos() + m.d[k] * delta.ln())
}

/// Perez et al. (1990) direct normal luminous efficacy, lm/W, never below 0. gendaylit's
/// last bin ends at 12.1 here (12.01 in the other two models); where no bin holds epsilon
/// gendaylit reads an uninitialised category, which its clamping never lets happen.
pub fn direct_efficacy(epsilon: f64, delta: f64, water: f64, zenith_deg: f64) -> f64 {
    let k = efficacy_bin(epsilon, 12.1).unwrap_or(7);
    let m = &DIRECT_EFFICACY;
    let v = m.a[k]
        + m.b[k] * water
        + m.c[k] * (5.73 * zenith_deg * PI / 180.0 - 5.0).exp()
        + m.d[k] * delta;
    v.max(0.0)
}

/// Precipitable water (cm) from the dew point (degrees C), Perez et al. 1990, as
/// gendaylit 2.6 computes it.
pub fn precipitable_water(dew_point: f64) -> f64 {
    (0.07 * dew_point - 0.075).exp()
}

/// Eccentricity correction (R0/R)^2 of a day number (Spencer's series), gendaylit's
/// `get_eccentricity`.
pub fn eccentricity(day_number: f64) -> f64 {
    let day_angle = 2.0 * PI * (day_number - 1.0) / 365.0;
    1.00011
        + 0.034221 * day_angle.cos()
        + 0.00128 * day_angle.sin()
        + 0.000719 * (2.0 * day_angle).cos()
        + 0.000077 * (2.0 * day_angle).sin()
}

/// Relative air mass (Kasten) at a zenith angle in degrees (at most 90).
pub fn air_mass(zenith_deg: f64) -> f64 {
    1.0 / ((zenith_deg * PI / 180.0).cos() + 0.15 * ((93.885 - zenith_deg).ln() * -1.253).exp())
}

/// Perez sky clearness epsilon from direct normal and diffuse horizontal irradiance.
pub fn sky_clearness(direct: f64, diffuse: f64, zenith_deg: f64) -> f64 {
    // gendaylit's left-to-right order: 1.041*Z*PI/180*Z*PI/180*Z*PI/180.
    let k = 1.041 * zenith_deg * PI / 180.0 * zenith_deg * PI / 180.0 * zenith_deg * PI / 180.0;
    ((diffuse + direct) / diffuse + k) / (1.0 + k)
}

/// The five Perez sky coefficients (a..e) for a solar zenith (radians), clearness and
/// brightness, with gendaylit's correction (delta at least 0.2 for 1.065 < epsilon < 2.8).
pub fn sky_coefficients(zenith: f64, epsilon: f64, delta: f64) -> [f64; 5] {
    let delta = if epsilon > 1.065 && epsilon < 2.8 && delta < 0.2 {
        0.2
    } else {
        delta
    };
    let row = clearness_bin(epsilon);
    let x = |i: usize, j: usize| f64::from(COEFF_PEREZ[20 * row + 4 * i + j]);
    let linear = |i: usize| x(i, 0) + x(i, 1) * zenith + delta * (x(i, 2) + x(i, 3) * zenith);
    if row > 0 {
        [linear(0), linear(1), linear(2), linear(3), linear(4)]
    } else {
        [
            linear(0),
            linear(1),
            (delta * (x(2, 0) + x(2, 1) * zenith)).powf(x(2, 2)).exp() - x(2, 3),
            -(delta * (x(3, 0) + x(3, 1) * zenith)).exp() + x(3, 2) + delta * x(3, 3),
            linear(4),
        ]
    }
}

/// Relative Perez luminance at zenith angle `dzeta` and angle `gamma` from the sun
/// (radians), from the coefficients.
pub fn relative_luminance(c: &[f64; 5], dzeta: f64, gamma: f64) -> f64 {
    (1.0 + c[0] * (c[1] / dzeta.cos()).exp())
        * (1.0 + c[2] * (c[3] * gamma).exp() + c[4] * gamma.cos() * gamma.cos())
}

/// gendaylit's "error in calculation of gamma": a patch-to-sun cosine above 1.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GammaError;

/// Angle from a patch (zenith angle theta, azimuth phi) to a sun at zenith angle z, as
/// gendaylit's `theta_phi_to_dzeta_gamma`; Err when the cosine exceeds 1.1 (gendaylit
/// stops with "error in calculation of gamma").
pub fn patch_sun_angle(theta: f64, phi: f64, z: f64) -> Result<f64, GammaError> {
    let c = z.cos() * theta.cos() + z.sin() * theta.sin() * phi.cos();
    if c > 1.0 && c < 1.1 {
        Ok(0.0)
    } else if c > 1.1 {
        Err(GammaError)
    } else {
        Ok(c.acos())
    }
}

/// The relative luminances of gendaylit's 145 patches (C floats, as its `lv_mod`) and
/// their cosine-weighted integral (its `integ_lv`), for a sun at zenith `z` (radians).
pub fn patch_integral(c: &[f64; 5], z: f64) -> Result<f64, GammaError> {
    let mut sum = 0.0;
    for (theta_deg, phi_deg) in patch_angles() {
        let theta = theta_deg * (PI / 180.0);
        let gamma = patch_sun_angle(theta, phi_deg * (PI / 180.0), z)?;
        let lv = relative_luminance(c, theta, gamma) as f32;
        sum += f64::from(lv) * theta.cos();
    }
    Ok(sum * (2.0 * PI / 145.0))
}

/// gensky's/gendaylit's ground normalisation polynomial (`normsc`): `intermediate`
/// selects the intermediate-sky fit, else the clear-sky one.
pub fn normsc(altitude: f64, intermediate: bool) -> f64 {
    const NFC: [[f64; 5]; 2] = [
        [2.766521, 0.547665, -0.369832, 0.009237, 0.059229],
        [3.5556, -2.7152, -1.3081, 1.0660, 0.60227],
    ];
    let nf = &NFC[usize::from(intermediate)];
    let x = (altitude - PI / 4.0) / (PI / 4.0);
    let mut nsc = nf[4];
    for i in (0..4).rev() {
        nsc = nsc * x + nf[i];
    }
    nsc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patches_are_145_with_the_zenith_last() {
        let p: Vec<_> = patch_angles().collect();
        assert_eq!(p.len(), 145);
        assert_eq!(p[30], (72.0, 0.0));
        assert_eq!(p[61], (60.0, 15.0));
        assert_eq!(p[144], (0.0, 0.0));
    }

    #[test]
    fn clearness_bins_follow_the_edges() {
        assert_eq!(clearness_bin(1.0), 0);
        assert_eq!(clearness_bin(1.065), 1);
        assert_eq!(clearness_bin(6.19), 6);
        assert_eq!(clearness_bin(12.0), 7);
    }
}
