//! What the calibrated sun does to an annual study: the study file's first view and first
//! variant, every step of the year, the solid angle over the threshold with gensky's sun
//! and with gensky-rs's attenuated sun (-T TURBIDITY -E ELEVATION) in the same run, summed
//! to sr-h. Uses annual-glare's library (its study file, `sky_at`, `sun_sky`, `step_over`).
//!
//! cargo run --release -p rad-calibrate --example airport_sun -- \
//!     [-step MINUTES] [-x W -y H] fixtures/airport/study.toml ELEVATION_M TURBIDITY...
//!
//! (-step, -x and -y override the study file's, as annual-glare's options do.)

use std::path::Path;

use annual_glare::schedule::Schedule;
use annual_glare::study::{Study, StudyConfig};
use annual_glare::studyfile;
use gensky_rs::{AttenuatedSun, Site, Sky, SkyParams, SunPosition};

fn main() -> Result<(), String> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut take = |flag: &str| -> Option<usize> {
        let i = args.iter().position(|a| a == flag)?;
        let v = args.get(i + 1)?.parse().ok();
        args.drain(i..(i + 2).min(args.len()));
        v
    };
    let (step, xres, yres) = (take("-step"), take("-x"), take("-y"));
    if args.len() < 3 {
        return Err("usage: airport_sun STUDY.toml ELEVATION_M TURBIDITY...".into());
    }
    let loaded = studyfile::load(Path::new(&args[0]))?;
    let elevation: f64 = args[1].parse().map_err(|_| "bad elevation")?;
    let turbidities: Vec<f64> = args[2..]
        .iter()
        .map(|a| a.parse().map_err(|_| format!("bad turbidity {a}")))
        .collect::<Result<_, _>>()?;
    let f = &loaded.file;
    let mut view = rad_picture::View::default();
    let (_, spec) = loaded.views.first().ok_or("no view")?;
    parse_words(spec.options.as_deref(), |w| {
        let n = view.parse_option(w).map_err(|e| e.to_string())?;
        Ok(n.ok_or("bad view option")?)
    })?;
    view.setup().map_err(|e| e.to_string())?;
    let [fw, fh] = f.resolution.unwrap_or([128, 128]);
    let (w, h) = (xres.unwrap_or(fw), yres.unwrap_or(fh));
    let mut cfg = StudyConfig::new(view, w, h);
    let site = f.site.as_ref().ok_or("no site")?;
    cfg.site = Site::from_degrees(site.latitude, site.longitude, site.meridian);
    cfg.schedule = Schedule::new(step.map(|v| v as u32).or(f.step_minutes).unwrap_or(10))
        .map_err(|e| e.to_string())?;
    if let Some(t) = f.threshold {
        cfg.threshold = t;
    }
    let mut render = rtrace_rs::rpict::rpict_render_defaults();
    // RenderOptions::parse_option counts the words after the option's own.
    parse_words(f.render.as_deref(), |w| {
        let n = render.parse_option(w).map_err(|e| e.to_string())?;
        Ok(n.ok_or("bad render option")? + 1)
    })?;
    cfg.render = render;
    let (name, scene) = loaded.variants.first().ok_or("no variant")?.clone();
    let start = std::time::Instant::now();
    let study = Study::new(cfg, &[scene]).map_err(|e| e.to_string())?;
    let cfg = &study.config;
    let variant = &study.variants[0];
    let mut before = 0.0;
    let mut after = vec![0.0; turbidities.len()];
    for step in cfg.schedule.steps() {
        let Some(sky) = cfg.sky_at(&step) else {
            continue;
        };
        let sr_h = |sky: &Sky| {
            study
                .step_over(variant, &cfg.sun_sky(sky), sky)
                .solid_angle()
                * step.hours
        };
        before += sr_h(&sky);
        for (k, &t) in turbidities.iter().enumerate() {
            let p = SkyParams {
                sun_position: SunPosition::Time {
                    month: step.month as i32,
                    day: step.day as i32,
                    hour: step.hour,
                    solar_time: false,
                },
                site: cfg.site,
                sky_type: cfg.sky_type,
                sun: cfg.sun,
                attenuated_sun: Some(AttenuatedSun {
                    turbidity: t,
                    elevation_m: elevation,
                }),
                ..SkyParams::default()
            };
            let Ok(sky) = p.compute() else { continue };
            after[k] += sr_h(&sky);
        }
    }
    println!(
        "{} variant {name}, {w}x{h} every {} min: gensky's sun {before:.4} sr-h",
        args[0],
        cfg.schedule.step_minutes()
    );
    for (t, a) in turbidities.iter().zip(&after) {
        println!(
            "  attenuated sun -T {t} -E {elevation}: {a:.4} sr-h ({:+.1} %)",
            100.0 * (a / before - 1.0)
        );
    }
    println!("  ({:.0} s)", start.elapsed().as_secs_f64());
    Ok(())
}

/// Parse the words of a study file's option string with `parse`, which takes the words
/// from one option on and says how many it used.
fn parse_words(
    text: Option<&str>,
    mut parse: impl FnMut(&[String]) -> Result<usize, String>,
) -> Result<(), String> {
    let words: Vec<String> = text
        .unwrap_or("")
        .split_whitespace()
        .map(String::from)
        .collect();
    let mut i = 0;
    while i < words.len() {
        i += parse(&words[i..])?;
    }
    Ok(())
}
