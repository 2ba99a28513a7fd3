//! The calibration loop: the residual of observed against predicted, the candidate
//! variable that a smooth correction in it explains best under cross-validation, the
//! physical form that fits it, repeated on what is left until nothing lowers the error on
//! held-out rows. An effect that does not lower the held-out error is not reported.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::Serialize;
use thiserror::Error;

use crate::forms::{solve, Form, Units, Variable};
use crate::residual::Residuals;

/// One candidate explanatory variable.
#[derive(Debug, Clone)]
pub struct Candidate {
    pub name: String,
    pub values: Vec<f64>,
    pub units: Units,
}

/// Observed and predicted values per row, with the candidate variables.
#[derive(Debug, Clone, Default)]
pub struct Dataset {
    pub observed: Vec<f64>,
    pub predicted: Vec<f64>,
    pub candidates: Vec<Candidate>,
}

/// How the loop splits and stops.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Fraction of rows held out of every fit, in (0, 1).
    pub holdout: f64,
    pub seed: u64,
    /// Cross-validation folds on the training rows.
    pub folds: usize,
    pub max_effects: usize,
    /// The z score of the cross-validated improvement an effect needs over no correction
    /// (paired over rows).
    pub min_z: f64,
    /// The z score a variable's effect needs over a constant scale to be named (else the
    /// constant scale stands alone).
    pub min_z_over_constant: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            holdout: 0.25,
            seed: 1,
            folds: 5,
            max_effects: 6,
            // The best of some 30 variable-form pairs is picked: z > 4 keeps the chance of
            // naming an effect in pure noise below 0.1 % (30 x 3.2e-5).
            min_z: 4.0,
            // Real residuals are heavy-tailed (the low sun): the variable's gain over a
            // constant is often carried by a few rows. Noise is kept out by min_z.
            min_z_over_constant: 2.0,
        }
    }
}

#[derive(Debug, Error, PartialEq)]
pub enum EngineError {
    #[error("holdout fraction {0} is not in (0, 1)")]
    Holdout(f64),
    #[error("observed has {observed} values but predicted has {predicted}")]
    Length { observed: usize, predicted: usize },
    #[error("candidate {name} has {got} values, expected {expected}")]
    CandidateLength {
        name: String,
        got: usize,
        expected: usize,
    },
    #[error("all predicted values are zero or negative")]
    NoPositivePrediction,
    #[error("only {0} rows with finite values: at least 20 are needed")]
    TooFew(usize),
}

/// Error statistics of a (corrected) prediction against the observations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorStats {
    /// RMS of ln(observed / predicted); null in absolute mode.
    pub rmse_log: Option<f64>,
    /// RMS error relative to the observed mean.
    pub rmse_rel: f64,
    /// Mean bias (predicted - observed) relative to the observed mean.
    pub mbe_rel: f64,
}

/// An effect found and added.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Effect {
    pub name: String,
    pub variable: String,
    pub form: String,
    pub parameters: BTreeMap<String, f64>,
    /// Fraction of the residual's mean square (at this step, on the training rows) that
    /// the effect removes out of fold.
    pub explained_fraction: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Holdout {
    pub fraction: f64,
    pub n: usize,
    pub error_before: ErrorStats,
    pub error_after: ErrorStats,
}

/// The report, as `--report` writes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub n: usize,
    pub error_before: ErrorStats,
    pub effects: Vec<Effect>,
    pub error_after: ErrorStats,
    pub holdout: Holdout,
}

/// The report and the per-row values the plot and the table need.
#[derive(Debug, Clone)]
pub struct Calibration {
    pub report: Report,
    /// Rows used (finite observed, predicted and candidates), indices into the dataset.
    pub rows: Vec<usize>,
    /// Residual before and after all effects, per used row.
    pub residual_before: Vec<f64>,
    pub residual_after: Vec<f64>,
    /// Index of each effect's candidate (None for a constant scale).
    pub effect_candidates: Vec<Option<usize>>,
    /// Whether a row (of `rows`) is held out.
    pub held_out: Vec<bool>,
    /// ln residuals (true) or absolute differences (false).
    pub log: bool,
}

/// SplitMix64: a small, fixed, seedable generator for the holdout and fold assignment.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
    fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = (self.next_u64() % (i as u64 + 1)) as usize;
            items.swap(i, j);
        }
    }
}

const MAXD: usize = 8;

/// Normal equations of one fold for one grid value.
#[derive(Clone, Copy)]
struct Acc {
    xtx: [f64; MAXD * MAXD],
    xtr: [f64; MAXD],
    rtr: f64,
}

impl Acc {
    const ZERO: Acc = Acc {
        xtx: [0.0; MAXD * MAXD],
        xtr: [0.0; MAXD],
        rtr: 0.0,
    };
    fn minus(&self, o: &Acc) -> Acc {
        let mut a = *self;
        a.xtx.iter_mut().zip(o.xtx).for_each(|(x, y)| *x -= y);
        a.xtr.iter_mut().zip(o.xtr).for_each(|(x, y)| *x -= y);
        a.rtr -= o.rtr;
        a
    }
    fn plus(&mut self, o: &Acc) {
        self.xtx.iter_mut().zip(o.xtx).for_each(|(x, y)| *x += y);
        self.xtr.iter_mut().zip(o.xtr).for_each(|(x, y)| *x += y);
        self.rtr += o.rtr;
    }
    fn beta(&self, d: usize) -> Option<Vec<f64>> {
        let mut a = vec![0.0; d * d];
        for i in 0..d {
            for j in 0..d {
                a[i * d + j] = self.xtx[i * MAXD + j];
            }
        }
        solve(d, &a, &self.xtr[..d])
    }
    /// The sum of squares left after the correction beta.
    fn sse(&self, d: usize, beta: &[f64]) -> f64 {
        let mut s = self.rtr;
        for i in 0..d {
            s -= 2.0 * beta[i] * self.xtr[i];
            for j in 0..d {
                s += beta[i] * self.xtx[i * MAXD + j] * beta[j];
            }
        }
        s.max(0.0)
    }
}

/// A form fitted per fold (for out-of-fold predictions) and on all training rows.
struct FormFit {
    form: Form,
    cv_sse: f64,
    fold_fits: Vec<(f64, Vec<f64>)>,
    full: (f64, Vec<f64>),
}

struct Problem<'a> {
    r: &'a [f64],
    train: &'a [usize],
    fold: &'a [usize],
    folds: usize,
}

fn fit_form(var: &Variable, form: Form, p: &Problem) -> Option<FormFit> {
    let d = var.dimension(form);
    let grid = var.grid(form);
    let mut accs = vec![vec![Acc::ZERO; p.folds]; grid.len()];
    let mut basis = [0.0; MAXD];
    for &i in p.train {
        let x = var.values[i];
        let f = p.fold[i];
        for (gi, &g) in grid.iter().enumerate() {
            let offset = var.basis(form, g, x, &mut basis);
            let t = p.r[i] - offset;
            let a = &mut accs[gi][f];
            for j in 0..d {
                a.xtr[j] += basis[j] * t;
                for k in 0..d {
                    a.xtx[j * MAXD + k] += basis[j] * basis[k];
                }
            }
            a.rtr += t * t;
        }
    }
    let totals: Vec<Acc> = accs
        .iter()
        .map(|folds| {
            let mut t = Acc::ZERO;
            folds.iter().for_each(|a| t.plus(a));
            t
        })
        .collect();
    let mut cv_sse = 0.0;
    let mut fold_fits = Vec::with_capacity(p.folds);
    for f in 0..p.folds {
        let mut best: Option<(f64, f64, Vec<f64>, f64)> = None;
        for ((g, total), folds) in grid.iter().zip(&totals).zip(&accs) {
            let g = *g;
            let train = total.minus(&folds[f]);
            let Some(beta) = train.beta(d) else { continue };
            let sse = train.sse(d, &beta);
            if best.as_ref().is_none_or(|b| sse < b.0) {
                let held = folds[f].sse(d, &beta);
                best = Some((sse, g, beta, held));
            }
        }
        let (_, g, beta, held) = best?;
        cv_sse += held;
        fold_fits.push((g, beta));
    }
    let mut full: Option<(f64, usize, Vec<f64>)> = None;
    for (gi, total) in totals.iter().enumerate() {
        let Some(beta) = total.beta(d) else {
            continue;
        };
        let sse = total.sse(d, &beta);
        if full.as_ref().is_none_or(|b| sse < b.0) {
            full = Some((sse, gi, beta));
        }
    }
    let (_, gi, beta) = full?;
    // The final fit refines the non-linear parameter between the grid's neighbours
    // (golden section; the cross-validation above keeps to the grid).
    let (g, beta) = if grid.len() > 1 {
        refine(
            var,
            form,
            p,
            grid[gi.saturating_sub(1)],
            grid[(gi + 1).min(grid.len() - 1)],
        )
        .unwrap_or((grid[gi], beta))
    } else {
        (grid[gi], beta)
    };
    Some(FormFit {
        form,
        cv_sse,
        fold_fits,
        full: (g, beta),
    })
}

/// Sum of squares and coefficients of the form at one value of its non-linear parameter
/// on all training rows.
fn fit_at(var: &Variable, form: Form, p: &Problem, g: f64) -> Option<(f64, Vec<f64>)> {
    let d = var.dimension(form);
    let mut a = Acc::ZERO;
    let mut basis = [0.0; MAXD];
    for &i in p.train {
        let t = p.r[i] - var.basis(form, g, var.values[i], &mut basis);
        for j in 0..d {
            a.xtr[j] += basis[j] * t;
            for k in 0..d {
                a.xtx[j * MAXD + k] += basis[j] * basis[k];
            }
        }
        a.rtr += t * t;
    }
    let beta = a.beta(d)?;
    Some((a.sse(d, &beta), beta))
}

/// Golden-section search of the non-linear parameter in [lo, hi].
fn refine(var: &Variable, form: Form, p: &Problem, lo: f64, hi: f64) -> Option<(f64, Vec<f64>)> {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let f = |g: f64| fit_at(var, form, p, g).map_or(f64::INFINITY, |x| x.0);
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..30 {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    let g = 0.5 * (a + b);
    fit_at(var, form, p, g).map(|(_, beta)| (g, beta))
}

fn correction(var: &Variable, form: Form, g: f64, beta: &[f64], x: f64) -> f64 {
    let mut basis = [0.0; MAXD];
    let offset = var.basis(form, g, x, &mut basis);
    offset + beta.iter().zip(&basis).map(|(b, v)| b * v).sum::<f64>()
}

/// Per training row, the squared residual left out of fold.
fn out_of_fold_sq(var: &Variable, fit: &FormFit, p: &Problem) -> Vec<f64> {
    p.train
        .iter()
        .map(|&i| {
            let (g, beta) = &fit.fold_fits[p.fold[i]];
            let e = p.r[i] - correction(var, fit.form, *g, beta, var.values[i]);
            e * e
        })
        .collect()
}

/// z score of the paired improvement of `after` over `before` (per-row squares).
fn paired_z(before: &[f64], after: &[f64]) -> f64 {
    let n = before.len() as f64;
    let d: Vec<f64> = before.iter().zip(after).map(|(b, a)| b - a).collect();
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0).max(1.0);
    if var <= 0.0 {
        return if mean > 0.0 { f64::INFINITY } else { 0.0 };
    }
    mean / (var / n).sqrt()
}

fn effect_name(form: Form) -> &'static str {
    match form {
        Form::ConstantScale => "scale",
        Form::PowerLaw => "response curve",
        Form::RadialPolynomial => "radial fall-off",
        Form::Schlick => "Fresnel rise",
        Form::AngleLobe => "angle-dependent lobe width",
        Form::AirMassExtinction => "air-mass extinction",
        Form::TimeOffset => "time offset",
        Form::Spline => "smooth trend",
    }
}

/// Error statistics of `predicted * exp(correction)` (log) or `predicted + correction`.
fn stats(o: &[f64], p: &[f64], c: &[f64], rows: &[usize], log: bool) -> ErrorStats {
    let obs: Vec<f64> = rows.iter().map(|&i| o[i]).collect();
    let sim: Vec<f64> = rows
        .iter()
        .map(|&i| if log { p[i] * c[i].exp() } else { p[i] + c[i] })
        .collect();
    let res = Residuals::new(&obs, &sim).ok();
    let rmse_log = log.then(|| {
        let s: f64 = obs
            .iter()
            .zip(&sim)
            .map(|(o, s)| (o / s).ln().powi(2))
            .sum();
        (s / obs.len().max(1) as f64).sqrt()
    });
    ErrorStats {
        rmse_log,
        rmse_rel: res.map_or(f64::NAN, |r| r.nrmse),
        mbe_rel: res.map_or(f64::NAN, |r| r.nmbe),
    }
}

/// Error statistics of a prediction against observations (ln errors over the pairs where
/// both are positive; null when none is).
pub fn error_stats(observed: &[f64], predicted: &[f64]) -> ErrorStats {
    let zero = vec![0.0; observed.len()];
    let rows: Vec<usize> = (0..observed.len())
        .filter(|&i| observed[i].is_finite() && predicted[i].is_finite())
        .collect();
    let log = rows
        .iter()
        .all(|&i| observed[i] > 0.0 && predicted[i] > 0.0);
    stats(observed, predicted, &zero, &rows, log)
}

/// Run the loop.
pub fn calibrate(data: &Dataset, opts: &Options) -> Result<Calibration, EngineError> {
    if !(opts.holdout > 0.0 && opts.holdout < 1.0) {
        return Err(EngineError::Holdout(opts.holdout));
    }
    let n_all = data.observed.len();
    if data.predicted.len() != n_all {
        return Err(EngineError::Length {
            observed: n_all,
            predicted: data.predicted.len(),
        });
    }
    for c in &data.candidates {
        if c.values.len() != n_all {
            return Err(EngineError::CandidateLength {
                name: c.name.clone(),
                got: c.values.len(),
                expected: n_all,
            });
        }
    }
    let finite: Vec<usize> = (0..n_all)
        .filter(|&i| {
            data.observed[i].is_finite()
                && data.predicted[i].is_finite()
                && data.candidates.iter().all(|c| c.values[i].is_finite())
        })
        .collect();
    if !finite.is_empty() && finite.iter().all(|&i| data.predicted[i] <= 0.0) {
        return Err(EngineError::NoPositivePrediction);
    }
    // Ln residuals unless values cross zero (then absolute differences).
    let log = finite
        .iter()
        .all(|&i| data.observed[i] > 0.0 && data.predicted[i] > 0.0);
    let rows = finite;
    let n = rows.len();
    if n < 20 {
        return Err(EngineError::TooFew(n));
    }
    // Compact copies over the used rows.
    let o: Vec<f64> = rows.iter().map(|&i| data.observed[i]).collect();
    let p: Vec<f64> = rows.iter().map(|&i| data.predicted[i]).collect();
    let level: Vec<f64> = p.iter().map(|&v| if log { v.ln() } else { v }).collect();
    let values: Vec<Vec<f64>> = data
        .candidates
        .iter()
        .map(|c| rows.iter().map(|&i| c.values[i]).collect())
        .collect();
    let vars: Vec<Variable> = data
        .candidates
        .iter()
        .zip(&values)
        .map(|(c, v)| Variable::new(&c.name, v, c.units, &level))
        .collect();
    let constant_var = Variable::new("(constant)", &p, Units::Plain, &level);

    let mut rng = SplitMix(opts.seed);
    let mut order: Vec<usize> = (0..n).collect();
    rng.shuffle(&mut order);
    let n_test = ((opts.holdout * n as f64).round() as usize).clamp(1, n - 10);
    let mut held_out = vec![false; n];
    order[..n_test].iter().for_each(|&i| held_out[i] = true);
    let test: Vec<usize> = (0..n).filter(|&i| held_out[i]).collect();
    let mut train: Vec<usize> = (0..n).filter(|&i| !held_out[i]).collect();
    rng.shuffle(&mut train);
    let mut fold = vec![0usize; n];
    for (k, &i) in train.iter().enumerate() {
        fold[i] = k % opts.folds;
    }
    train.sort_unstable();

    let r0: Vec<f64> = o
        .iter()
        .zip(&p)
        .map(|(o, p)| if log { (o / p).ln() } else { o - p })
        .collect();
    let mut total = vec![0.0; n];
    let mut effects = Vec::new();
    let mut effect_candidates = Vec::new();
    let all: Vec<usize> = (0..n).collect();
    for _ in 0..opts.max_effects {
        let r: Vec<f64> = r0.iter().zip(&total).map(|(a, b)| a - b).collect();
        let problem = Problem {
            r: &r,
            train: &train,
            fold: &fold,
            folds: opts.folds,
        };
        let e0: f64 = train.iter().map(|&i| r[i] * r[i]).sum();
        let Some(constant) = fit_form(&constant_var, Form::ConstantScale, &problem) else {
            break;
        };
        // Every variable: its spline and its physical forms, cross-validated.
        let fits: Vec<(usize, Vec<FormFit>)> = vars
            .par_iter()
            .enumerate()
            .map(|(v, var)| {
                let forms: Vec<FormFit> = Form::PHYSICAL
                    .iter()
                    .chain([Form::Spline].iter())
                    .filter(|&&f| f != Form::ConstantScale && var.admits(f))
                    .filter_map(|&f| fit_form(var, f, &problem))
                    .collect();
                (v, forms)
            })
            .collect();
        // Rank the variables by what a smooth correction in them explains; among those
        // within 5 % of the best (monotone transforms of one another explain the same),
        // the one whose physical form fits best is named.
        let spline_sse = |forms: &[FormFit]| {
            forms
                .iter()
                .find(|f| f.form == Form::Spline)
                .map_or(f64::INFINITY, |f| f.cv_sse)
        };
        let best_spline = fits
            .iter()
            .map(|(_, f)| spline_sse(f))
            .fold(f64::INFINITY, f64::min);
        if std::env::var_os("RAD_CALIBRATE_DEBUG").is_some() {
            for (v, forms) in &fits {
                let list: Vec<String> = forms
                    .iter()
                    .map(|f| format!("{} {:.4}", f.form.name(), 1.0 - f.cv_sse / e0))
                    .collect();
                eprintln!("{}: {}", data.candidates[*v].name, list.join(", "));
            }
        }
        // A physical form is named when it explains at least 90 % of what the best spline
        // (of any variable) explains; among those, the one that fits best. Else the best
        // spline is the fallback.
        let mut physical: Option<(usize, usize, f64)> = None; // (var, form index, sse)
        let mut fallback: Option<(usize, usize, f64)> = None;
        for (v, forms) in &fits {
            let s = spline_sse(forms);
            if !s.is_finite() || e0 - s < 0.95 * (e0 - best_spline) {
                continue;
            }
            if let Some(k) = forms.iter().position(|f| f.form == Form::Spline) {
                if fallback.is_none_or(|c| s < c.2) {
                    fallback = Some((*v, k, s));
                }
            }
            let physical_best = forms
                .iter()
                .filter(|f| f.form != Form::Spline)
                .map(|f| f.cv_sse)
                .fold(f64::INFINITY, f64::min);
            // The simplest physical form within 1 % of the variable's best one.
            let pick = forms
                .iter()
                .enumerate()
                .filter(|(_, f)| {
                    f.form != Form::Spline
                        && f.cv_sse <= physical_best + 0.01 * (e0 - physical_best)
                })
                .min_by_key(|(_, f)| var_dimension(&vars[*v], f.form))
                .filter(|(_, f)| e0 - f.cv_sse >= 0.9 * (e0 - best_spline));
            if let Some((k, f)) = pick {
                if physical.is_none_or(|c| f.cv_sse < c.2) {
                    physical = Some((*v, k, f.cv_sse));
                }
            }
        }
        let choice = physical.or(fallback);
        let constant_sq = out_of_fold_sq(&constant_var, &constant, &problem);
        let zero_sq: Vec<f64> = train.iter().map(|&i| r[i] * r[i]).collect();
        // The variable's effect must beat a constant scale; else a constant scale may
        // stand alone.
        let mut chosen: Option<(Option<usize>, &FormFit)> = None;
        if let Some((v, k, _)) = choice {
            let fit = &fits
                .iter()
                .find(|(i, _)| *i == v)
                .expect("a ranked variable")
                .1[k];
            let sq = out_of_fold_sq(&vars[v], fit, &problem);
            if std::env::var_os("RAD_CALIBRATE_DEBUG").is_some() {
                eprintln!(
                    "chosen {} {}: z over constant {:.2}, over none {:.2}",
                    data.candidates[v].name,
                    fit.form.name(),
                    paired_z(&constant_sq, &sq),
                    paired_z(&zero_sq, &sq)
                );
            }
            if paired_z(&constant_sq, &sq) > opts.min_z_over_constant
                && paired_z(&zero_sq, &sq) > opts.min_z
            {
                chosen = Some((Some(v), fit));
            }
        }
        if chosen.is_none() && paired_z(&zero_sq, &constant_sq) > opts.min_z {
            chosen = Some((None, &constant));
        }
        let Some((v, fit)) = chosen else { break };
        let var = v.map_or(&constant_var, |v| &vars[v]);
        let (g, beta) = &fit.full;
        let c: Vec<f64> = all
            .iter()
            .map(|&i| correction(var, fit.form, *g, beta, var.values[i]))
            .collect();
        let held_before: f64 = test.iter().map(|&i| r[i] * r[i]).sum();
        let held_after: f64 = test.iter().map(|&i| (r[i] - c[i]).powi(2)).sum();
        if held_after >= held_before * (1.0 - 1e-3) {
            break;
        }
        let variable = v.map_or("(constant)".to_string(), |v| {
            data.candidates[v].name.clone()
        });
        effects.push(Effect {
            name: format!("{} in {}", effect_name(fit.form), variable),
            variable,
            form: fit.form.name().to_string(),
            parameters: var.parameters(fit.form, *g, beta, log),
            explained_fraction: 1.0 - fit.cv_sse / e0,
        });
        effect_candidates.push(v);
        total.iter_mut().zip(&c).for_each(|(t, c)| *t += c);
    }
    let zero = vec![0.0; n];
    let report = Report {
        n,
        error_before: stats(&o, &p, &zero, &all, log),
        effects,
        error_after: stats(&o, &p, &total, &all, log),
        holdout: Holdout {
            fraction: opts.holdout,
            n: test.len(),
            error_before: stats(&o, &p, &zero, &test, log),
            error_after: stats(&o, &p, &total, &test, log),
        },
    };
    let residual_after = r0.iter().zip(&total).map(|(a, b)| a - b).collect();
    Ok(Calibration {
        report,
        rows,
        residual_before: r0,
        residual_after,
        effect_candidates,
        held_out,
        log,
    })
}

fn var_dimension(var: &Variable, form: Form) -> usize {
    var.dimension(form) + usize::from(var.grid(form).len() > 1)
}

impl Calibration {
    /// The table printed on standard output: errors before and after, overall and held
    /// out, then one line per effect.
    pub fn table(&self) -> String {
        let r = &self.report;
        let fmt = |e: &ErrorStats| {
            format!(
                "{:>10} {:>10.4} {:>10.4}",
                e.rmse_log.map_or("-".to_string(), |v| format!("{v:.4}")),
                e.rmse_rel,
                e.mbe_rel
            )
        };
        let mut s = format!(
            "{:<24} {:>6} {:>10} {:>10} {:>10}\n",
            "rows", "n", "rmse_log", "rmse_rel", "mbe_rel"
        );
        s += &format!(
            "{:<24} {:>6} {}\n",
            "all, before",
            r.n,
            fmt(&r.error_before)
        );
        s += &format!("{:<24} {:>6} {}\n", "all, after", r.n, fmt(&r.error_after));
        s += &format!(
            "{:<24} {:>6} {}\n",
            "held out, before",
            r.holdout.n,
            fmt(&r.holdout.error_before)
        );
        s += &format!(
            "{:<24} {:>6} {}\n",
            "held out, after",
            r.holdout.n,
            fmt(&r.holdout.error_after)
        );
        if r.effects.is_empty() {
            s += "no effect lowers the held-out error\n";
        }
        for (k, e) in r.effects.iter().enumerate() {
            let params: Vec<String> = e
                .parameters
                .iter()
                .map(|(k, v)| format!("{k}={v:.6}"))
                .collect();
            s += &format!(
                "effect {}: {} (variable {}, form {}, explains {:.1} %): {}\n",
                k + 1,
                e.name,
                e.variable,
                e.form,
                100.0 * e.explained_fraction,
                params.join(" ")
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dataset(n: usize, seed: u64, effect: impl Fn(f64) -> f64) -> Dataset {
        let mut rng = SplitMix(seed);
        let x: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let predicted: Vec<f64> = (0..n).map(|_| 1.0 + rng.uniform()).collect();
        let observed = (0..n)
            .map(|i| predicted[i] * (effect(x[i]) + 0.02 * rng.normal()).exp())
            .collect();
        Dataset {
            observed,
            predicted,
            candidates: vec![Candidate {
                name: "x".into(),
                values: x,
                units: Units::Plain,
            }],
        }
    }

    #[test]
    fn a_constant_scale_is_found_alone() {
        // ln(1.2) = 0.1823 added to every row, noise 0.02: the scale is fitted to within
        // 4 standard errors (0.02 / sqrt(750) = 7e-4).
        let d = dataset(1000, 3, |_| 1.2f64.ln());
        let c = calibrate(&d, &Options::default()).unwrap();
        let e = &c.report.effects;
        assert_eq!(e.len(), 1, "{:?}", e);
        assert_eq!(e[0].form, "constant_scale");
        assert!(
            (e[0].parameters["scale"] - 1.2).abs() < 1.2 * 0.003,
            "{:?}",
            e[0]
        );
    }

    #[test]
    fn noise_alone_gives_no_effect() {
        let d = dataset(2000, 5, |_| 0.0);
        let c = calibrate(&d, &Options::default()).unwrap();
        assert!(c.report.effects.is_empty(), "{:?}", c.report.effects);
    }

    #[test]
    fn bad_holdout_and_negative_predictions_are_refused() {
        let mut d = dataset(100, 1, |_| 0.0);
        let bad = Options {
            holdout: 1.0,
            ..Options::default()
        };
        assert_eq!(calibrate(&d, &bad).unwrap_err(), EngineError::Holdout(1.0));
        d.predicted.iter_mut().for_each(|p| *p = -1.0);
        assert_eq!(
            calibrate(&d, &Options::default()).unwrap_err(),
            EngineError::NoPositivePrediction
        );
    }
}
