//! The study's files beyond the maps, per variant: the steps CSV (one row per daylight
//! step with Ho et al.'s quantities), the monthly hours maps (HDR + PNG, one colour scale),
//! the covering plan of the reflector groups, the directly visible sun, the hazard plot,
//! then summary.json, report.html and the visibility study.

use crate::accumulate::GlareMaps;
use crate::groups::{covering_plan, CoveringPlan, GroupMap};
use crate::steplog::{StepLog, StepRecord};
use crate::study::{Study, StudyError};
use crate::studyfile::Loaded;
use evalglare_rs::reflected::{hazard_class, ho_retinal, OcularHazard};
use glam::DVec3;
use std::fmt::Write;
use std::path::Path;

/// The header of NAME_steps.csv.
pub const STEPS_HEADER: &str = "month,day,hour,solar_hour,sun_altitude,sun_azimuth,omega_sr,max_cd_m2,mean_glare_cd_m2,corneal_w_m2,retinal_w_m2,subtended_rad,hazard";

/// Everything the files are made from.
pub struct Context<'a> {
    pub study: &'a Study,
    pub names: &'a [String],
    pub maps: &'a [GlareMaps],
    pub log: &'a StepLog,
    pub groups: &'a [GroupMap],
    pub file: Option<&'a Loaded>,
    pub outdir: &'a Path,
    /// Luminance pictures (21 June noon) behind the hours maps, per variant.
    pub backgrounds: &'a [Option<crate::plot::Background>],
    pub wall_seconds: f64,
    pub args: &'a [String],
}

/// The groups of each variant (warning once for each group that matches no surface).
pub fn variant_groups(study: &Study, file: Option<&Loaded>) -> Vec<GroupMap> {
    let specs = file.map(|l| l.file.groups.clone()).unwrap_or_default();
    let mut warned: Vec<String> = Vec::new();
    study
        .variants
        .iter()
        .map(|v| {
            let (map, unmatched) = GroupMap::new(v, &specs);
            for g in unmatched {
                if !warned.contains(&g) {
                    let spec = specs.iter().find(|s| s.name == g);
                    let what = spec
                        .and_then(|s| s.pattern.clone().map(|p| format!("pattern '{p}'")))
                        .or_else(|| {
                            spec.and_then(|s| s.modifier.clone().map(|m| format!("modifier '{m}'")))
                        })
                        .unwrap_or_default();
                    rad_cli::warning(format!(
                        "group '{g}' ({what}) matches no surface of variant '{}'",
                        v.name
                    ));
                    warned.push(g);
                }
            }
            map
        })
        .collect()
}

/// Refuse a view that sees no reflector in any variant (no pixel of a specular, patterned
/// or otherwise unbounded material, no pixel of a group) before the year runs; a variant
/// whose reflectors are out of sight (a remediation may hide them) gets a warning.
pub fn check_reflectors_visible(study: &Study, groups: &[GroupMap]) -> Result<(), String> {
    let blind: Vec<&str> = study
        .variants
        .iter()
        .zip(groups)
        .filter(|(v, g)| v.fast.reflector_pixels == 0 && !g.pixels.iter().any(|&n| n > 0))
        .map(|(v, _)| v.name.as_str())
        .collect();
    if blind.len() == study.variants.len() {
        return Err(
            "the view sees no reflector (no pixel of a specular surface or of a group): check the view and the scene".into(),
        );
    }
    for name in blind {
        rad_cli::warning(format!(
            "the view sees no reflector in variant '{name}' at this resolution (its result will be no glare)"
        ));
    }
    Ok(())
}

/// Ho et al.'s quantities of a step (evalglare-rs -RG): omega (rad), E_r (W/m2), class.
pub fn ho(rec: &StepRecord) -> (f64, f64, Option<OcularHazard>) {
    let sr = rec.solid_angle();
    if sr <= 0.0 {
        return (0.0, 0.0, None);
    }
    let (om, _, er) = ho_retinal(sr, rec.corneal());
    (om, er, Some(hazard_class(om, er)))
}

fn hazard_word(h: Option<OcularHazard>) -> &'static str {
    match h {
        None => "none",
        Some(OcularHazard::LowPotentialForAfterImage) => "low",
        Some(OcularHazard::PotentialForAfterImage) => "after-image",
        Some(OcularHazard::PotentialForPermanentEyeDamage) => "permanent-damage",
    }
}

/// NAME_steps.csv: one row per daylight step run.
pub fn steps_csv(study: &Study, records: &[StepRecord]) -> String {
    let cfg = &study.config;
    let mut s = String::from(STEPS_HEADER);
    s.push('\n');
    for r in records {
        let Some(step) = cfg.schedule.step(r.index) else {
            continue;
        };
        let Some(sky) = cfg.sky_at(&step) else {
            continue;
        };
        // + 0.0: an empty sum is -0.0, which would print as -0e0
        let sr = r.solid_angle() + 0.0;
        let (om, er, hz) = ho(r);
        let mean = if sr > 0.0 {
            r.corneal() * rad_picture::WHITE_EFFICACY / sr
        } else {
            0.0
        };
        let _ = writeln!(
            s,
            "{},{},{:.4},{:.4},{:.3},{:.3},{:e},{:.1},{:.1},{:.4},{:.4},{:.5},{}",
            step.month,
            step.day,
            step.hour,
            sky.solar_time.unwrap_or(f64::NAN),
            sky.altitude.to_degrees(),
            (180.0 + sky.azimuth.to_degrees()).rem_euclid(360.0),
            sr,
            r.max_luminance(),
            mean,
            r.corneal() + 0.0,
            er,
            om,
            hazard_word(hz)
        );
    }
    s
}

/// Hours over threshold per pixel in month `month` (0-based; rows from the top): one
/// month at a time, so that a large view holds one map, not twelve.
pub fn monthly_hours(study: &Study, records: &[StepRecord], month: usize) -> Vec<f64> {
    let n = study.config.width * study.config.height;
    let mut map = vec![0.0; n];
    for r in records {
        let Some(step) = study.config.schedule.step(r.index) else {
            continue;
        };
        if (step.month as usize).clamp(1, 12) - 1 != month {
            continue;
        }
        for p in r.pixels() {
            if let Some(h) = map.get_mut(p as usize) {
                *h += step.hours;
            }
        }
    }
    map
}

/// [`monthly_hours`] as counts of steps per pixel, and the hours of each count: `hours[n]`
/// is the sum of n steps' hours added one by one (every step of a schedule is as long),
/// so `hours[count[p]]` is bit for bit what [`monthly_hours`] adds up, in 2 bytes a pixel
/// (a month has at most 31 x 1440 steps) rather than 8.
pub fn monthly_counts(study: &Study, records: &[StepRecord], month: usize) -> (Vec<u16>, Vec<f64>) {
    let n = study.config.width * study.config.height;
    let mut count = vec![0u16; n];
    let mut most = 0u16;
    let mut step_hours = 0.0;
    for r in records {
        let Some(step) = study.config.schedule.step(r.index) else {
            continue;
        };
        if (step.month as usize).clamp(1, 12) - 1 != month {
            continue;
        }
        step_hours = step.hours;
        for p in r.pixels() {
            if let Some(c) = count.get_mut(p as usize) {
                *c += 1;
                most = most.max(*c);
            }
        }
    }
    let mut hours = Vec::with_capacity(most as usize + 1);
    let mut h = 0.0;
    hours.push(h);
    for _ in 0..most {
        h += step_hours;
        hours.push(h);
    }
    (count, hours)
}

/// The directly visible sun of a variant: (sr-h, hours). A step counts when the sun's
/// centre is in the view's frame and the ray from the view point toward it hits nothing;
/// its solid angle is the gensky sun's (0.533 degrees across).
pub fn sun_visible(study: &Study, variant: usize, records: &[StepRecord]) -> (f64, f64) {
    let cfg = &study.config;
    let Some(v) = study.variants.get(variant) else {
        return (0.0, 0.0);
    };
    let view = &cfg.view;
    let mut srh = 0.0;
    let mut hours = 0.0;
    for r in records {
        let Some(step) = cfg.schedule.step(r.index) else {
            continue;
        };
        let Some(sky) = cfg.sky_at(&step) else {
            continue;
        };
        let Some(sun) = sky.sun_source() else {
            continue;
        };
        let d: DVec3 = sun.direction.normalize();
        if view
            .pixel_of(view.vp + d * 1.0e4, cfg.width, cfg.height)
            .is_none()
        {
            continue;
        }
        let mut ray = v.renderer.primary_ray(view.vp, d, 0.0);
        if v.renderer.scene.intersect(&mut ray) {
            continue;
        }
        let half = (sun.angle_degrees / 2.0).to_radians();
        srh += 2.0 * std::f64::consts::PI * (1.0 - half.cos()) * step.hours;
        hours += step.hours;
    }
    (srh, hours)
}

/// What the files say about one variant (summary.json and the report read it).
#[derive(Debug, Clone, serde::Serialize)]
pub struct VariantSummary {
    pub name: String,
    pub sr_hours: f64,
    pub sun_visible_sr_hours: f64,
    pub sun_visible_hours: f64,
    pub glare_hours: f64,
    pub first_glare_date: Option<String>,
    pub last_glare_date: Option<String>,
    /// Earliest and latest solar hour of a glare step.
    pub solar_time_window: Option<[f64; 2]>,
    pub peak_sr: f64,
    /// Hours of glare steps by Ho et al.'s class.
    pub hazard_hours: HazardHours,
    /// Per month (1..12), the groups with glare (the covering plan).
    pub covering_plan: Vec<Vec<String>>,
    #[serde(skip)]
    pub plan: Option<CoveringPlan>,
    #[serde(skip)]
    pub monthly_sr_hours: [f64; 12],
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct HazardHours {
    pub low: f64,
    pub after_image: f64,
    pub permanent_damage: f64,
}

/// Write every file; returns the text added to summary.txt.
pub fn write_all(ctx: &Context) -> Result<String, StudyError> {
    let study = ctx.study;
    let cfg = &study.config;
    let (w, h) = (cfg.width, cfg.height);
    let wr = |name: &str, text: &str| crate::output::write_text(&ctx.outdir.join(name), text);
    let png = |c: crate::plot::Canvas, name: &str| {
        c.save(&ctx.outdir.join(name))
            .map_err(|e| StudyError::Write {
                file: name.into(),
                what: e,
            })
    };
    // the hours of a count grow with the count: a month's largest is that of its largest
    let month_max = ctx
        .log
        .records
        .iter()
        .flat_map(|r| (0..12).map(move |m| (r, m)))
        .map(|(r, m)| monthly_counts(study, r, m).1.last().copied().unwrap_or(0.0))
        .fold(0.0, f64::max);
    let mut text = String::new();
    let mut summaries = Vec::new();
    for (k, name) in ctx.names.iter().enumerate() {
        let records = &ctx.log.records[k];
        wr(&format!("{name}_steps.csv"), &steps_csv(study, records))?;
        for m in 0..12 {
            let (count, table) = monthly_counts(study, records, m);
            let hours = |i: usize| table[count[i] as usize];
            crate::output::write_map_picture(
                &ctx.outdir.join(format!("{name}_hours_{:02}.hdr", m + 1)),
                &[
                    format!(
                        "annual-glare: pixel values are hours over threshold in month {}",
                        m + 1
                    ),
                    format!("VIEW={}", cfg.view.to_options()),
                ],
                w,
                h,
                &|i| hours(i) as f32,
            )?;
            let title = format!(
                "{name}: hours over {} cd/m2, {}",
                cfg.threshold,
                crate::report::MONTH_NAMES[m]
            );
            let bg = ctx.backgrounds.get(k).and_then(|b| b.as_ref());
            png(
                crate::plot::hours_png(&hours, w, h, bg, &title, Some(month_max)),
                &format!("{name}_hours_{:02}.png", m + 1),
            )?;
        }
        let plan = (!ctx.groups[k].names.is_empty()).then(|| {
            let v = &study.variants[k];
            covering_plan(&ctx.groups[k], records, &cfg.schedule, &|p| {
                v.solid_angle(p as usize)
            })
        });
        if let Some(p) = &plan {
            wr(&format!("{name}_groups.csv"), &p.csv())?;
        }
        let (sun_srh, sun_h) = sun_visible(study, k, records);
        let mut points = Vec::new();
        let mut hz = [0.0f64; 3];
        let mut solar: Option<[f64; 2]> = None;
        let mut monthly_srh = [0.0; 12];
        for r in records {
            let (om, er, c) = ho(r);
            let Some(c) = c else { continue };
            let Some(step) = cfg.schedule.step(r.index) else {
                continue;
            };
            points.push((om, er));
            hz[c as usize] += step.hours;
            monthly_srh[(step.month as usize).clamp(1, 12) - 1] += r.solid_angle() * step.hours;
            if let Some(t) = cfg.sky_at(&step).and_then(|s| s.solar_time) {
                let e = solar.get_or_insert([t, t]);
                e[0] = e[0].min(t);
                e[1] = e[1].max(t);
            }
        }
        png(
            crate::hazard::hazard_png(
                &points,
                &format!("{name}: ocular hazard, a point per glare step"),
            ),
            &format!("{name}_hazard.png"),
        )?;
        let maps = &ctx.maps[k];
        let win = maps.window();
        let date = |d: usize| {
            let (m, dd) = crate::schedule::month_day(d as u32);
            format!("{m:02}-{dd:02}")
        };
        let s = VariantSummary {
            name: name.clone(),
            sr_hours: maps.total_sr_hours(),
            sun_visible_sr_hours: sun_srh,
            sun_visible_hours: sun_h,
            glare_hours: win.map_or(0.0, |w| w.hours),
            first_glare_date: win.map(|w| date(w.first_day)),
            last_glare_date: win.map(|w| date(w.last_day)),
            solar_time_window: solar,
            peak_sr: win.map_or(0.0, |w| w.peak_sr),
            hazard_hours: HazardHours {
                low: hz[0],
                after_image: hz[1],
                permanent_damage: hz[2],
            },
            covering_plan: (0..12)
                .map(|m| {
                    plan.as_ref()
                        .map(|p| p.to_cover(m).into_iter().map(String::from).collect())
                        .unwrap_or_default()
                })
                .collect(),
            plan,
            monthly_sr_hours: monthly_srh,
        };
        let _ = writeln!(
            text,
            "[{name} sun and groups]\nsun_visible_sr_hours\t{:.5}\nsun_visible_hours\t{:.2}",
            s.sun_visible_sr_hours, s.sun_visible_hours
        );
        if let Some(sw) = s.solar_time_window {
            let _ = writeln!(text, "solar_time_window\t{:.2} - {:.2} h", sw[0], sw[1]);
        }
        if s.plan.is_some() {
            for (m, rows) in s.covering_plan.iter().enumerate() {
                let _ = writeln!(
                    text,
                    "cover_{}\t{}",
                    crate::report::MONTH_NAMES[m],
                    if rows.is_empty() {
                        "none".into()
                    } else {
                        rows.join(" ")
                    }
                );
            }
        }
        text.push('\n');
        summaries.push(s);
    }
    let vis = crate::visibility::run_all(ctx)?;
    crate::report::write(ctx, &summaries, &vis)?;
    Ok(text)
}
