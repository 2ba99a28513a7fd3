//! The PNG plot of a calibration: the residual against each effect's variable, before
//! (blue) and after (red) the effects, with axes, tick labels and a legend (annual-glare's
//! canvas and Radiance's helvet.fnt).

use std::path::Path;

use annual_glare::plot::{Align, Canvas};

use crate::engine::{Calibration, Dataset};

const BEFORE: [u8; 3] = [60, 110, 220];
const AFTER: [u8; 3] = [220, 40, 40];
const BLACK: [u8; 3] = [0, 0, 0];
const GREY: [u8; 3] = [170, 170, 170];
const PANEL_W: i64 = 760;
const PANEL_H: i64 = 400;
const LEFT: i64 = 90;
const TOP: i64 = 50;
const PLOT_W: i64 = 620;
const PLOT_H: i64 = 290;
/// At most this many points per series are drawn (an even subsample).
const MAX_POINTS: usize = 20_000;

fn label(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".to_string()
        } else {
            s.to_string()
        }
    }
}

fn range(values: impl Iterator<Item = f64>, robust: bool) -> (f64, f64) {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (0.0, 1.0);
    }
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    let (lo, hi) = if robust {
        (q(0.002), q(0.998))
    } else {
        (v[0], v[v.len() - 1])
    };
    if hi > lo {
        let pad = 0.04 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// Draw the plot: one panel per effect's variable (or the first candidate when no effect
/// was found), written atomically.
pub fn write_plot(
    path: &Path,
    data: &Dataset,
    cal: &Calibration,
    title: &str,
) -> Result<(), String> {
    let mut panels: Vec<(String, Option<usize>)> = cal
        .report
        .effects
        .iter()
        .zip(&cal.effect_candidates)
        .map(|(e, &c)| (format!("{} ({})", e.variable, e.form), c))
        .collect();
    if panels.is_empty() {
        panels.push((
            data.candidates.first().map_or("row".to_string(), |c| {
                format!("{} (no effect found)", c.name)
            }),
            (!data.candidates.is_empty()).then_some(0),
        ));
    }
    panels.truncate(4);
    let mut canvas = Canvas::new(PANEL_W as u32, (PANEL_H * panels.len() as i64 + 30) as u32);
    canvas.text(title, PANEL_W / 2, 8, 18, Align::Centre);
    let ylabel = if cal.log {
        "ln(observed / predicted)"
    } else {
        "observed - predicted"
    };
    let step = cal.rows.len().div_ceil(MAX_POINTS).max(1);
    for (k, (name, cand)) in panels.iter().enumerate() {
        let y0 = 30 + PANEL_H * k as i64;
        let xs: Vec<f64> = match cand {
            Some(c) => cal
                .rows
                .iter()
                .map(|&i| data.candidates[*c].values[i])
                .collect(),
            None => (0..cal.rows.len()).map(|i| i as f64).collect(),
        };
        let (xmin, xmax) = range(xs.iter().copied(), false);
        let (ymin, ymax) = range(
            cal.residual_before
                .iter()
                .chain(&cal.residual_after)
                .copied(),
            true,
        );
        let px = |x: f64| LEFT + ((x - xmin) / (xmax - xmin) * (PLOT_W - 1) as f64).round() as i64;
        let py = |y: f64| {
            y0 + TOP + PLOT_H
                - 1
                - ((y - ymin) / (ymax - ymin) * (PLOT_H - 1) as f64).round() as i64
        };
        if ymin < 0.0 && ymax > 0.0 {
            canvas.rect(LEFT, py(0.0), PLOT_W, 1, GREY);
        }
        for (series, colour) in [(&cal.residual_before, BEFORE), (&cal.residual_after, AFTER)] {
            for i in (0..xs.len()).step_by(step) {
                let y = series[i];
                if y >= ymin && y <= ymax {
                    canvas.rect(px(xs[i]) - 1, py(y) - 1, 2, 2, colour);
                }
            }
        }
        canvas.frame(LEFT, y0 + TOP, PLOT_W, PLOT_H);
        for t in 0..=4 {
            let f = t as f64 / 4.0;
            let (xv, yv) = (xmin + f * (xmax - xmin), ymin + f * (ymax - ymin));
            let (tx, ty) = (px(xv), py(yv));
            canvas.rect(tx, y0 + TOP + PLOT_H, 1, 6, BLACK);
            canvas.text(&label(xv), tx, y0 + TOP + PLOT_H + 9, 14, Align::Centre);
            canvas.rect(LEFT - 6, ty, 6, 1, BLACK);
            canvas.text(&label(yv), LEFT - 9, ty - 7, 14, Align::Right);
        }
        canvas.text(
            name,
            LEFT + PLOT_W / 2,
            y0 + TOP + PLOT_H + 30,
            16,
            Align::Centre,
        );
        canvas.text(ylabel, LEFT, y0 + TOP - 22, 14, Align::Left);
        // Legend, top right.
        let lx = LEFT + PLOT_W - 170;
        for (j, (what, colour)) in [("before", BEFORE), ("after the effects", AFTER)]
            .iter()
            .enumerate()
        {
            let ly = y0 + TOP - 40 + 18 * j as i64;
            canvas.rect(lx, ly + 3, 10, 10, *colour);
            canvas.text(what, lx + 16, ly, 14, Align::Left);
        }
    }
    canvas.save(path)
}
