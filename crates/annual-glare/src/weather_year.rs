//! The weather-driven year beside the clear-sky year: the run with [`WeatherSky`] skies,
//! what each step's weather was (beam light, no beam, no data), the expected sr-h, glare
//! hours and hazard hours against the clear-sky worst case, the ratio expected / worst
//! case per month, and the pictures (the temporal map with the cloudy steps visible, the
//! months side by side).

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use crate::accumulate::GlareMaps;
use crate::output;
use crate::plot::{self, Align, Canvas};
use crate::schedule::{month_day, Schedule};
use crate::study::{RunOptions, Study, StudyError};
use crate::weather::{StepWeather, WeatherSky};

/// What a step's weather was, for the temporal map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepClass {
    /// gensky's sun below the horizon (not a daylight step of either year).
    Night,
    /// Sunshine: direct normal irradiance of at least 120 W/m2 (the WMO's definition of
    /// sunshine duration).
    Beam,
    /// Cloud: less beam light than that (gendaylit's sun still shines, dimmer, where the
    /// data has any), or none (the sky only, or gendaylit's error sky).
    NoBeam,
    /// The file has no usable data for the step (left out and counted).
    NoData,
}

/// The WMO's threshold of sunshine, direct normal irradiance in W/m2.
pub const SUNSHINE: f64 = 120.0;

/// Every step's class.
pub fn classify(study: &Study, ws: &WeatherSky) -> Vec<StepClass> {
    let sched = study.config.schedule;
    sched
        .steps()
        .map(|step| {
            if study.config.sky_at(&step).is_none() {
                return StepClass::Night;
            }
            match ws.at(&step) {
                StepWeather::NoData => StepClass::NoData,
                StepWeather::Measured { direct, .. } => {
                    let normal = if ws.direct_is_horizontal() {
                        study
                            .config
                            .sky_at(&step)
                            .map_or(0.0, |s| direct / s.altitude.sin().max(1e-6))
                    } else {
                        direct
                    };
                    if normal >= SUNSHINE {
                        StepClass::Beam
                    } else {
                        StepClass::NoBeam
                    }
                }
            }
        })
        .collect()
}

/// sr-h and glare hours of each month.
pub fn monthly(maps: &GlareMaps, sched: &Schedule) -> [(f64, f64); 12] {
    let spd = sched.steps_per_day() as usize;
    let h = f64::from(sched.step_minutes()) / 60.0;
    let mut out = [(0.0, 0.0); 12];
    for day in 0..365usize {
        let (m, _) = month_day(day as u32);
        for s in 0..spd {
            let v = maps.temporal(day, s);
            let o = &mut out[m as usize - 1];
            o.0 += v * h;
            if v > 0.0 {
                o.1 += h;
            }
        }
    }
    out
}

fn ratio(a: f64, b: f64) -> String {
    if b > 0.0 {
        format!("{:.3}", a / b)
    } else {
        "-".into()
    }
}

use crate::plot::MONTHS;
const BEAM: [u8; 3] = [255, 255, 255];
const NO_BEAM: [u8; 3] = [150, 172, 204];
const NO_DATA: [u8; 3] = [236, 160, 160];
const NIGHT: [u8; 3] = [205, 205, 205];

/// The weather year's temporal map: glare in the palette, beam-light steps without glare
/// white, steps without beam light (cloud) blue-grey, steps without data pink, night grey.
pub fn temporal_png(maps: &GlareMaps, classes: &[StepClass], title: &str, scale: f64) -> Canvas {
    let spd = maps.steps_per_day();
    let sx = 2i64;
    let sy = (288 / spd as i64).max(1);
    let (pw, ph) = (365 * sx, spd as i64 * sy);
    let (left, top, right, bottom) = (70i64, 60i64, 130i64, 90i64);
    let mut c = Canvas::new((left + pw + right) as u32, (top + ph + bottom) as u32);
    for day in 0..365usize {
        for s in 0..spd {
            let v = maps.temporal(day, s);
            let col = if v > 0.0 {
                plot::palette(v / scale)
            } else {
                match classes.get(day * spd + s) {
                    Some(StepClass::Beam) => BEAM,
                    Some(StepClass::NoBeam) => NO_BEAM,
                    Some(StepClass::NoData) => NO_DATA,
                    _ => NIGHT,
                }
            };
            let y = top + ph - (s as i64 + 1) * sy;
            c.rect(left + day as i64 * sx, y, sx, sy, col);
        }
    }
    c.frame(left, top, pw, ph);
    c.text(title, left + 40, 8, 20, Align::Left);
    c.day_hour_axes(left, top, pw, ph, sx, 28);
    c.legend(left + pw + 25, top, ph, scale, "sr", plot::fmt_sr);
    // the key to the background colours
    let ky = top + ph + 56;
    let mut kx = left;
    for (col, label) in [
        (BEAM, "sunshine (DNI >= 120 W/m2), no glare"),
        (NO_BEAM, "cloud (DNI < 120 W/m2)"),
        (NO_DATA, "no data"),
        (NIGHT, "night"),
    ] {
        c.rect(kx, ky, 16, 16, col);
        c.frame(kx, ky, 16, 16);
        c.text(label, kx + 22, ky + 1, 14, Align::Left);
        kx += 22 + 9 * label.len() as i64 + 24;
    }
    c
}

/// Bars of each month's sr-h, clear-sky year (grey) and weather year (colour), with the
/// ratio written above.
pub fn monthly_png(clear: &[(f64, f64); 12], weather: &[(f64, f64); 12], title: &str) -> Canvas {
    let (left, top, pw, ph) = (80i64, 64i64, 720i64, 300i64);
    let mut c = Canvas::new((left + pw + 40) as u32, (top + ph + 70) as u32);
    // headroom above the tallest bar for its ratio
    let max = 1.15
        * clear
            .iter()
            .chain(weather)
            .map(|m| m.0)
            .fold(0.0, f64::max)
            .max(1e-12);
    let bw = pw / 12;
    for m in 0..12 {
        let x = left + m as i64 * bw;
        let hc = ((clear[m].0 / max) * ph as f64).round() as i64;
        let hw = ((weather[m].0 / max) * ph as f64).round() as i64;
        c.rect(x + 6, top + ph - hc, bw / 2 - 6, hc, [170, 170, 170]);
        c.rect(
            x + bw / 2,
            top + ph - hw,
            bw / 2 - 6,
            hw,
            plot::palette(0.3),
        );
        c.text(MONTHS[m], x + bw / 2, top + ph + 8, 14, Align::Centre);
        if clear[m].0 > 0.0 {
            let r = format!("{:.2}", weather[m].0 / clear[m].0);
            c.text(&r, x + bw / 2, top + ph - hc - 20, 13, Align::Centre);
        }
    }
    c.frame(left, top, pw, ph);
    for k in 0..=4 {
        let v = max * k as f64 / 4.0;
        let y = top + ph - (ph * k) / 4;
        c.rect(left - 6, y, 6, 1, [0, 0, 0]);
        c.text(&plot::fmt_sr(v), left - 9, y - 7, 13, Align::Right);
    }
    c.text(title, left, 8, 18, Align::Left);
    c.text(
        "sr-h per month: grey clear-sky year (worst case), blue weather year; ratio above",
        left,
        32,
        13,
        Align::Left,
    );
    c
}

/// Run the weather year on `study` (its variants already traced) and write its products
/// beside the clear-sky year's `clear` maps. Returns the summary text.
#[allow(clippy::too_many_arguments)]
pub fn run(
    study: &mut Study,
    ws: WeatherSky,
    clear: &[GlareMaps],
    names: &[String],
    outdir: &Path,
    base: &RunOptions,
    clear_seconds: f64,
) -> Result<String, StudyError> {
    let sched = study.config.schedule;
    let step = sched.step_minutes();
    let t0 = std::time::Instant::now();
    let classes = classify(study, &ws);
    let file = ws.file.clone();
    study.config.weather = Some(Arc::new(ws));
    let opts = RunOptions {
        checkpoint: Some(outdir.join("checkpoint_weather.txt")),
        ..base.clone()
    };
    let res = study.run(&opts);
    study.config.weather = None;
    let res = res?;
    let seconds = t0.elapsed().as_secs_f64();
    let count = |k: StepClass| classes.iter().filter(|&&c| c == k).count();
    let (beam, no_beam, no_data) = (
        count(StepClass::Beam),
        count(StepClass::NoBeam),
        count(StepClass::NoData),
    );
    let mut s = String::new();
    let _ = writeln!(s, "[weather]");
    let _ = writeln!(s, "weather_file\t{file}");
    let _ = writeln!(s, "weather_steps\t{beam} sunshine (DNI >= 120 W/m2 as the WMO defines it); {no_beam} cloud (less or no beam light); {no_data} without data (left out)");
    let _ = writeln!(
        s,
        "weather_seconds\t{seconds:.2} ({:.2} x the clear-sky year's {clear_seconds:.2} s)",
        seconds / clear_seconds.max(1e-9)
    );
    let _ = writeln!(s);
    let scale = res
        .maps
        .iter()
        .chain(clear)
        .flat_map(|m| m.temporal_map().iter().copied())
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut csv = String::from("variant,month,clear_sr_hours,weather_sr_hours,ratio,clear_glare_hours,weather_glare_hours\n");
    for (k, maps) in res.maps.iter().enumerate() {
        let name = &names[k];
        let wname = format!("{name}_weather");
        s.push_str(&output::summary(&wname, maps, step));
        let c = &clear[k];
        let (cw, ww) = (
            c.window().map_or(0.0, |w| w.hours),
            maps.window().map_or(0.0, |w| w.hours),
        );
        let (ch, wh) = (c.hazard_hours(), maps.hazard_hours());
        let _ = writeln!(
            s,
            "expected_over_worst_sr_hours\t{} ({:.4} of {:.4} sr-h)",
            ratio(maps.total_sr_hours(), c.total_sr_hours()),
            maps.total_sr_hours(),
            c.total_sr_hours()
        );
        let _ = writeln!(
            s,
            "expected_over_worst_glare_hours\t{} ({wh_:.3} of {cw:.3} h)",
            ratio(ww, cw),
            wh_ = ww
        );
        let _ = writeln!(
            s,
            "expected_over_worst_hazard_hours\t{} after-image, {} permanent damage ({:.3} of {:.3} h, {:.3} of {:.3} h)",
            ratio(wh[1], ch[1]),
            ratio(wh[2], ch[2]),
            wh[1],
            ch[1],
            wh[2],
            ch[2]
        );
        let (mc, mw) = (monthly(c, &sched), monthly(maps, &sched));
        let mut line = String::from("monthly_expected_over_worst");
        for m in 0..12 {
            let _ = write!(line, "\t{} {}", MONTHS[m], ratio(mw[m].0, mc[m].0));
            let _ = writeln!(
                csv,
                "{name},{},{:.6},{:.6},{},{:.3},{:.3}",
                m + 1,
                mc[m].0,
                mw[m].0,
                ratio(mw[m].0, mc[m].0),
                mc[m].1,
                mw[m].1
            );
        }
        let _ = writeln!(s, "{line}");
        let _ = writeln!(s);
        output::write_text(
            &outdir.join(format!("{wname}_temporal.csv")),
            &output::temporal_csv(maps, step),
        )?;
        let title = format!(
            "{name}, weather year: {:.3} sr-h (clear-sky year {:.3})",
            maps.total_sr_hours(),
            c.total_sr_hours()
        );
        temporal_png(maps, &classes, &title, scale)
            .save(&outdir.join(format!("{wname}_temporal.png")))
            .map_err(|e| StudyError::Write {
                file: format!("{wname}_temporal.png"),
                what: e,
            })?;
        monthly_png(
            &mc,
            &mw,
            &format!("{name}: weather year against the clear-sky year"),
        )
        .save(&outdir.join(format!("{wname}_monthly.png")))
        .map_err(|e| StudyError::Write {
            file: format!("{wname}_monthly.png"),
            what: e,
        })?;
    }
    output::write_text(&outdir.join("weather_monthly.csv"), &csv)?;
    if let Some(cp) = &opts.checkpoint {
        let _ = std::fs::remove_file(cp);
    }
    Ok(s)
}
