//! The library of physical forms a residual can take along one variable, each a correction
//! `c(x) = offset(x; g) + beta . basis(x; g)` linear in `beta` for a fixed value of at most
//! one non-linear parameter `g` (searched on a grid): constant scale, power law (camera
//! response), radial polynomial fall-off (vignetting), Schlick's Fresnel term, an
//! angle-dependent lobe width, air-mass extinction with a turbidity, a time offset, and a
//! natural cubic spline as the fallback.

use std::collections::BTreeMap;

// The air-mass form is ESRA's beam extinction (gensky-rs's attenuated sun).
use gensky_rs::attenuation::rayleigh_optical_thickness;

/// What kind of quantity a candidate variable is, which decides the physical forms that
/// apply to it (every variable also gets a constant scale and the spline).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// A level (a luminance, an irradiance) or anything else: the power law.
    Plain,
    /// An angle in degrees (incidence, view angle): Schlick's Fresnel term and the
    /// angle-dependent lobe width.
    Degrees,
    /// A radius from an optical axis: the radial polynomial fall-off.
    Radius,
    /// A relative optical air mass: extinction with a turbidity.
    AirMass,
    /// A time axis: a clock offset.
    Time,
    /// A quantity no physical form of the library is about (a solar altitude, whose
    /// physics is the air mass's): the constant scale and the spline only.
    Other,
}

/// Words in a column name that mark an angle of incidence in degrees (a solar altitude is
/// an elevation, not an incidence: no Fresnel or lobe form for it).
const ANGLE_WORDS: [&str; 5] = ["angle", "incidence", "theta", "zenith", "deg"];
/// Words that mark a radius, an air mass, a time axis.
const RADIUS_WORDS: [&str; 2] = ["radius", "radial"];
const AIR_MASS_WORDS: [&str; 3] = ["air_mass", "airmass", "air mass"];
const TIME_WORDS: [&str; 6] = ["time", "minute", "hour", "clock", "second", "date"];
const OTHER_WORDS: [&str; 2] = ["altitude", "elevation"];

/// The kind of a candidate from its name (and values: an angle lies in [0, 90], a radius
/// is not negative, an air mass in [1, 40]).
pub fn units_of(name: &str, values: &[f64]) -> Units {
    let lower = name.to_ascii_lowercase();
    let has = |words: &[&str]| words.iter().any(|w| lower.contains(w));
    let within = |lo: f64, hi: f64| {
        values
            .iter()
            .all(|v| !v.is_finite() || (lo..=hi).contains(v))
    };
    if has(&OTHER_WORDS) {
        Units::Other
    } else if has(&AIR_MASS_WORDS) && within(1.0, 40.0) {
        Units::AirMass
    } else if has(&RADIUS_WORDS) && within(0.0, f64::INFINITY) {
        Units::Radius
    } else if has(&ANGLE_WORDS) && within(0.0, 90.0) {
        Units::Degrees
    } else if has(&TIME_WORDS) {
        Units::Time
    } else {
        Units::Plain
    }
}

/// The physical forms, named as the report names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Form {
    ConstantScale,
    PowerLaw,
    RadialPolynomial,
    Schlick,
    AngleLobe,
    AirMassExtinction,
    TimeOffset,
    Spline,
}

impl Form {
    /// The report's name of the form.
    pub fn name(self) -> &'static str {
        match self {
            Form::ConstantScale => "constant_scale",
            Form::PowerLaw => "power_law",
            Form::RadialPolynomial => "radial_polynomial",
            Form::Schlick => "fresnel_schlick",
            Form::AngleLobe => "angle_dependent_lobe",
            Form::AirMassExtinction => "air_mass_extinction",
            Form::TimeOffset => "time_offset",
            Form::Spline => "spline",
        }
    }

    /// Every physical form (the spline is the fallback, not in this list).
    pub const PHYSICAL: [Form; 7] = [
        Form::ConstantScale,
        Form::PowerLaw,
        Form::RadialPolynomial,
        Form::Schlick,
        Form::AngleLobe,
        Form::AirMassExtinction,
        Form::TimeOffset,
    ];
}

/// A variable's values seen by the forms: sorted copy for knots and interpolation.
pub struct Variable<'a> {
    pub name: &'a str,
    pub values: &'a [f64],
    pub units: Units,
    /// ln(predicted) (or predicted, in absolute mode) as a function of this variable,
    /// sorted by x, when the prediction is a function of it (a time axis).
    pub prediction_curve: Option<Vec<(f64, f64)>>,
    /// Spline knots (quantiles of the values).
    pub knots: Vec<f64>,
    pub min: f64,
    pub max: f64,
}

const SPLINE_KNOTS: usize = 6;

impl<'a> Variable<'a> {
    /// `prediction` is ln(predicted) (or predicted) per row.
    pub fn new(name: &'a str, values: &'a [f64], units: Units, prediction: &[f64]) -> Self {
        let mut sorted: Vec<f64> = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
        let mut knots: Vec<f64> = (0..SPLINE_KNOTS)
            .map(|k| {
                let q = 0.05 + 0.9 * k as f64 / (SPLINE_KNOTS - 1) as f64;
                sorted[((sorted.len() - 1) as f64 * q).round() as usize]
            })
            .collect();
        knots.dedup();
        Variable {
            name,
            values,
            units,
            prediction_curve: prediction_curve(values, prediction),
            knots,
            min,
            max,
        }
    }

    /// Whether `form` applies to this variable's values.
    pub fn admits(&self, form: Form) -> bool {
        match form {
            Form::ConstantScale => true,
            Form::PowerLaw => self.units == Units::Plain && self.min > 0.0,
            Form::RadialPolynomial => self.units == Units::Radius && self.min >= 0.0,
            Form::Schlick => self.units == Units::Degrees && self.min >= 0.0 && self.max <= 90.0,
            Form::AngleLobe => self.units == Units::Degrees && self.min >= 0.0 && self.max < 89.5,
            Form::AirMassExtinction => {
                self.units == Units::AirMass && self.min >= 1.0 && self.max <= 40.0
            }
            // A shift along the variable is a clock error only on a time axis along
            // which the prediction moves.
            Form::TimeOffset => self.units == Units::Time && self.prediction_curve.is_some(),
            Form::Spline => self.knots.len() >= 4,
        }
    }

    /// The grid of the form's non-linear parameter (one value for linear forms).
    pub fn grid(&self, form: Form) -> Vec<f64> {
        match form {
            // Schlick's (1 - F0) / F0, from F0 = 0.99 down to F0 = 1e-4.
            Form::Schlick => (0..49)
                .map(|k| 10f64.powf(-2.0 + 6.0 * k as f64 / 48.0))
                .collect(),
            // Offsets up to a tenth of the variable's range either way.
            Form::TimeOffset => {
                let span = (self.max - self.min) * 0.1;
                (0..=80).map(|k| span * (k as f64 / 40.0 - 1.0)).collect()
            }
            _ => vec![0.0],
        }
    }

    /// Number of linear coefficients of the form.
    pub fn dimension(&self, form: Form) -> usize {
        match form {
            Form::ConstantScale | Form::Schlick | Form::TimeOffset => 1,
            Form::PowerLaw | Form::AngleLobe | Form::AirMassExtinction => 2,
            Form::RadialPolynomial => 4,
            Form::Spline => self.knots.len(),
        }
    }

    /// The form's basis at x for the non-linear parameter g (written to `basis`), and its
    /// fixed offset.
    pub fn basis(&self, form: Form, g: f64, x: f64, basis: &mut [f64]) -> f64 {
        basis[0] = 1.0;
        match form {
            Form::ConstantScale => 0.0,
            Form::PowerLaw => {
                basis[1] = x.ln();
                0.0
            }
            // ln of a fall-off 1 + a r^2 + b r^4 is close to a polynomial in r^2; three
            // terms follow it to the corners of a wide view.
            Form::RadialPolynomial => {
                let r2 = x * x;
                basis[1] = r2;
                basis[2] = r2 * r2;
                basis[3] = r2 * r2 * r2;
                0.0
            }
            Form::Schlick => {
                let u = (1.0 - x.to_radians().cos()).max(0.0).powi(5);
                (1.0 + g * u).ln()
            }
            Form::AngleLobe => {
                basis[1] = x.to_radians().cos().max(1e-3).ln();
                0.0
            }
            Form::AirMassExtinction => {
                basis[1] = -0.8662 * x * rayleigh_optical_thickness(x);
                0.0
            }
            Form::TimeOffset => match &self.prediction_curve {
                Some(curve) => interpolate(curve, x + g) - interpolate(curve, x),
                None => 0.0,
            },
            Form::Spline => {
                natural_spline_basis(&self.knots, x, basis);
                0.0
            }
        }
    }

    /// The report's parameters of a fitted form (log mode: scale factors; absolute mode:
    /// offsets).
    pub fn parameters(&self, form: Form, g: f64, beta: &[f64], log: bool) -> BTreeMap<String, f64> {
        let mut p = BTreeMap::new();
        let level = |p: &mut BTreeMap<String, f64>| {
            if log {
                p.insert("scale".to_string(), beta[0].exp());
            } else {
                p.insert("offset".to_string(), beta[0]);
            }
        };
        level(&mut p);
        match form {
            Form::ConstantScale => {}
            Form::PowerLaw => {
                p.insert("exponent".to_string(), beta[1]);
            }
            Form::RadialPolynomial => {
                p.insert("k2".to_string(), beta[1]);
                p.insert("k4".to_string(), beta[2]);
                p.insert("k6".to_string(), beta[3]);
            }
            Form::Schlick => {
                p.insert("f0".to_string(), 1.0 / (1.0 + g));
            }
            Form::AngleLobe => {
                p.insert("cos_exponent".to_string(), beta[1]);
            }
            Form::AirMassExtinction => {
                p.insert("turbidity".to_string(), beta[1]);
            }
            // observed(x) = predicted(x + shift) times the scale
            Form::TimeOffset => {
                p.insert("shift".to_string(), g);
            }
            Form::Spline => {
                p.insert("knots".to_string(), self.knots.len() as f64);
            }
        }
        p
    }
}

/// The prediction as a function of x, sorted by x, when every row's prediction agrees
/// with it (to 1e-9): then the variable is an axis along which the prediction moves (a
/// time axis), and a shift along it is a form. Needs 20 distinct values.
fn prediction_curve(values: &[f64], prediction: &[f64]) -> Option<Vec<(f64, f64)>> {
    let mut pairs: Vec<(f64, f64)> = values
        .iter()
        .copied()
        .zip(prediction.iter().copied())
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut curve: Vec<(f64, f64)> = Vec::with_capacity(pairs.len());
    for (x, p) in pairs {
        match curve.last() {
            Some(&(lx, lp)) if lx == x => {
                if (lp - p).abs() > 1e-9 * (1.0 + lp.abs()) {
                    return None;
                }
            }
            _ => curve.push((x, p)),
        }
    }
    (curve.len() >= 20).then_some(curve)
}

/// Linear interpolation on a sorted curve, held constant beyond its ends.
pub fn interpolate(curve: &[(f64, f64)], x: f64) -> f64 {
    let i = curve.partition_point(|p| p.0 < x);
    if i == 0 {
        return curve[0].1;
    }
    if i >= curve.len() {
        return curve[curve.len() - 1].1;
    }
    let (x0, y0) = curve[i - 1];
    let (x1, y1) = curve[i];
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// The natural cubic spline basis with the given knots (Hastie, Tibshirani & Friedman,
/// The Elements of Statistical Learning, eq. 5.4-5.5): 1, x, and d_k(x) - d_{K-1}(x).
fn natural_spline_basis(knots: &[f64], x: f64, basis: &mut [f64]) {
    let k = knots.len();
    let scale = (knots[k - 1] - knots[0]).max(1e-300);
    let t = |v: f64| (v - knots[0]) / scale;
    let xt = t(x);
    basis[0] = 1.0;
    basis[1] = xt;
    let cube = |v: f64| if v > 0.0 { v * v * v } else { 0.0 };
    let d = |j: usize| {
        let (tj, tk) = (t(knots[j]), t(knots[k - 1]));
        (cube(xt - tj) - cube(xt - tk)) / (tk - tj)
    };
    let last = d(k - 2);
    for j in 0..k - 2 {
        basis[j + 2] = d(j) - last;
    }
}

/// Solve the small symmetric system `a x = b` (row-major n x n) by Gaussian elimination
/// with partial pivoting, with a tiny ridge for collinear bases.
pub fn solve(n: usize, a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    let trace: f64 = (0..n).map(|i| m[i * n + i]).sum();
    for i in 0..n {
        m[i * n + i] += 1e-10 * trace / n as f64 + 1e-300;
    }
    for col in 0..n {
        let pivot =
            (col..n).max_by(|&i, &j| m[i * n + col].abs().total_cmp(&m[j * n + col].abs()))?;
        if m[pivot * n + col].abs() < 1e-300 {
            return None;
        }
        if pivot != col {
            for k in 0..n {
                m.swap(col * n + k, pivot * n + k);
            }
            x.swap(col, pivot);
        }
        for i in col + 1..n {
            let f = m[i * n + col] / m[col * n + col];
            for k in col..n {
                m[i * n + k] -= f * m[col * n + k];
            }
            x[i] -= f * x[col];
        }
    }
    for col in (0..n).rev() {
        let mut s = x[col];
        for k in col + 1..n {
            s -= m[col * n + k] * x[k];
        }
        x[col] = s / m[col * n + col];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_recovers_a_known_system() {
        // [[2, 1], [1, 3]] x = [3, 5] -> x = (0.8, 1.4) by hand; the ridge is 1e-10.
        let x = solve(2, &[2.0, 1.0, 1.0, 3.0], &[3.0, 5.0]).unwrap();
        assert!(
            (x[0] - 0.8).abs() < 1e-8 && (x[1] - 1.4).abs() < 1e-8,
            "{x:?}"
        );
    }

    #[test]
    fn spline_basis_is_linear_beyond_the_last_knot() {
        // A natural spline is linear outside its knots: equal steps give equal differences.
        let knots = [0.0, 1.0, 2.0, 3.0, 4.0];
        let mut b = [[0.0; 5]; 3];
        for (i, x) in [5.0, 6.0, 7.0].iter().enumerate() {
            natural_spline_basis(&knots, *x, &mut b[i]);
        }
        for (k, ((b0, b1), b2)) in b[0].iter().zip(&b[1]).zip(&b[2]).enumerate() {
            let (d1, d2) = (b1 - b0, b2 - b1);
            assert!((d1 - d2).abs() < 1e-9, "basis {k}: {d1} {d2}");
        }
    }
}
