//! The views of a study of several views ranked by their annual sr-h: ranking.csv,
//! summary.txt, summary.json and a bar chart (ranking.png) in the study's folder, beside
//! the views' own folders.

use crate::accumulate::GlareMaps;
use crate::plot::{Align, Canvas};
use crate::study::StudyError;
use std::fmt::Write as _;
use std::path::Path;

/// One view's figures (one per variant where a study has several).
#[derive(Debug, Clone)]
pub struct ViewRow {
    pub name: String,
    /// The view as rpict options.
    pub view: String,
    /// sr-h of each variant.
    pub sr_hours: Vec<f64>,
    /// Hours with glare and the largest solid angle of a step, of the first variant.
    pub glare_hours: f64,
    pub peak_sr: f64,
    pub daylight_steps: usize,
}

impl ViewRow {
    pub fn new(name: &str, view: &rad_picture::View, maps: &[GlareMaps]) -> ViewRow {
        let w = maps.first().and_then(|m| m.window());
        ViewRow {
            name: name.to_string(),
            view: view.to_options(),
            sr_hours: maps.iter().map(|m| m.total_sr_hours()).collect(),
            glare_hours: w.map_or(0.0, |w| w.hours),
            peak_sr: w.map_or(0.0, |w| w.peak_sr),
            daylight_steps: maps.first().map_or(0, |m| m.daylight_steps()),
        }
    }
}

/// Rank the rows by the first variant's sr-h, largest first (equal sr-h: by name), and
/// write the four files; returns summary.txt's text.
pub fn write(
    dir: &Path,
    variants: &[String],
    threshold: f64,
    mut rows: Vec<ViewRow>,
) -> Result<String, StudyError> {
    let first = |r: &ViewRow| r.sr_hours.first().copied().unwrap_or(0.0);
    rows.sort_by(|a, b| first(b).total_cmp(&first(a)).then(a.name.cmp(&b.name)));
    let extra: Vec<&String> = variants.iter().skip(1).collect();
    let mut csv = String::from("rank,view,sr_hours,glare_hours,peak_sr,daylight_steps");
    for v in &extra {
        let _ = write!(csv, ",sr_hours_{v}");
    }
    csv.push_str(",view_options\n");
    let mut txt = format!(
        "annual-glare: {} views ranked by sr-h over {threshold} cd/m2{}\n\nrank\tview\tsr_hours\tglare_hours\tpeak_sr\n",
        rows.len(),
        variants
            .first()
            .map_or(String::new(), |v| format!(" (variant {v})"))
    );
    let mut json_rows = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let _ = write!(
            csv,
            "{},{},{:.6},{:.3},{:e},{}",
            i + 1,
            r.name,
            first(r),
            r.glare_hours,
            r.peak_sr,
            r.daylight_steps
        );
        for k in 1..r.sr_hours.len() {
            let _ = write!(csv, ",{:.6}", r.sr_hours[k]);
        }
        let _ = writeln!(csv, ",\"{}\"", r.view.replace('"', "\"\""));
        let _ = writeln!(
            txt,
            "{}\t{}\t{:.6}\t{:.3}\t{:e}",
            i + 1,
            r.name,
            first(r),
            r.glare_hours,
            r.peak_sr
        );
        let per_variant: serde_json::Map<String, serde_json::Value> = variants
            .iter()
            .zip(&r.sr_hours)
            .map(|(v, s)| (v.clone(), serde_json::json!(s)))
            .collect();
        json_rows.push(serde_json::json!({
            "rank": i + 1,
            "view": r.name,
            "view_options": r.view,
            "sr_hours": first(r),
            "sr_hours_by_variant": per_variant,
            "glare_hours": r.glare_hours,
            "peak_sr": r.peak_sr,
            "daylight_steps": r.daylight_steps,
        }));
    }
    let json = serde_json::json!({
        "software": format!("annual-glare {}", env!("CARGO_PKG_VERSION")),
        "threshold_cd_m2": threshold,
        "ranked_by": variants.first(),
        "views": json_rows,
    });
    crate::output::write_text(&dir.join("ranking.csv"), &csv)?;
    crate::output::write_text(&dir.join("summary.txt"), &txt)?;
    crate::output::write_text(
        &dir.join("summary.json"),
        &(serde_json::to_string_pretty(&json).unwrap_or_default() + "\n"),
    )?;
    let title = format!("views ranked by sr-h over {threshold} cd/m2");
    bar_chart(&rows, &title)
        .save(&dir.join("ranking.png"))
        .map_err(|what| StudyError::Write {
            file: dir.join("ranking.png").display().to_string(),
            what,
        })?;
    Ok(txt)
}

/// Horizontal bars, one per view in rank order, a value axis with 5 ticks.
fn bar_chart(rows: &[ViewRow], title: &str) -> Canvas {
    const BAR: i64 = 22;
    const GAP: i64 = 8;
    let (left, top, pw) = (200i64, 60i64, 560i64);
    let ph = rows.len().max(1) as i64 * (BAR + GAP);
    let mut c = Canvas::new((left + pw + 110) as u32, (top + ph + 70) as u32);
    c.text(title, 12, 12, 20, Align::Left);
    let max = rows
        .iter()
        .map(|r| r.sr_hours.first().copied().unwrap_or(0.0))
        .fold(0.0, f64::max);
    let scale = if max > 0.0 { max } else { 1.0 };
    for (i, r) in rows.iter().enumerate() {
        let y = top + i as i64 * (BAR + GAP) + GAP / 2;
        let v = r.sr_hours.first().copied().unwrap_or(0.0);
        let t = if max > 0.0 { v / max } else { 0.0 };
        let w = (t * pw as f64).round() as i64;
        c.rect(left, y, w.max(1), BAR, crate::plot::palette(t));
        c.text(&r.name, left - 10, y + 3, 16, Align::Right);
        c.text(&format!("{v:.4}"), left + w + 6, y + 4, 14, Align::Left);
    }
    c.frame(left, top, pw, ph);
    for k in 0..=4 {
        let x = left + pw * k / 4;
        c.rect(x, top + ph, 1, 6, [0, 0, 0]);
        c.text(
            &format!("{:.3}", scale * k as f64 / 4.0),
            x,
            top + ph + 9,
            14,
            Align::Centre,
        );
    }
    c.text("sr-h", left + pw / 2, top + ph + 32, 16, Align::Centre);
    c
}
