//! One moment of the study (`-at MM DD HH:MM`, the paper's Figure 3): every variant's view
//! shaded with gensky's sun and sky of that moment, written as a Radiance picture, a false
//! colour PNG with the pixels over the threshold outlined, and evalglare-rs's -RG figures
//! (solid angle, corneal and retinal irradiance, Ho et al.'s hazard class) of the picture.

use crate::plot::{palette, Align, Canvas};
use crate::study::{Study, StudyError};
use gensky_rs::{SkyParams, SunPosition};
use std::fmt::Write;
use std::path::Path;

/// Log10 luminance range of the false colour scale (cd/m2).
const LOG_MIN: f64 = 1.0;
const LOG_MAX: f64 = 7.0;

/// Render the moment; prints and writes `NAME_MMDD_HHMM.hdr`, `.png` and `moment.txt`.
pub fn render(
    study: &Study,
    outdir: &Path,
    month: u32,
    day: u32,
    hour: f64,
    solar: bool,
) -> Result<(), StudyError> {
    let cfg = &study.config;
    let params = SkyParams {
        sun_position: SunPosition::Time {
            month: month as i32,
            day: day as i32,
            hour,
            solar_time: solar,
        },
        site: cfg.site,
        sky_type: cfg.sky_type,
        sun: cfg.sun,
        ..SkyParams::default()
    };
    let sky = params
        .compute()
        .map_err(|e| StudyError::Scene(format!("-at: {e}")))?;
    let hm = (hour * 60.0).round() as u32;
    let tag = format!(
        "{month:02}{day:02}_{}{:02}{:02}",
        if solar { "s" } else { "" },
        hm / 60,
        hm % 60
    );
    let mut text = format!(
        "moment\t{month:02}-{day:02} {:02}:{:02} {} time\nsun_altitude_deg\t{:.3}\nsun_azimuth_deg\t{:.3} (from north, clockwise)\nsolar_hour\t{:.4}\n",
        hm / 60,
        hm % 60,
        if solar { "solar" } else { "standard" },
        sky.altitude.to_degrees(),
        180.0 + sky.azimuth.to_degrees(),
        sky.solar_time.unwrap_or(f64::NAN),
    );
    if sky.altitude <= 0.0 {
        text.push_str("the sun is below the horizon: nothing to render\n");
        print!("{text}");
        return crate::output::write_text(&outdir.join(format!("moment_{tag}.txt")), &text);
    }
    let ss = cfg.sun_sky(&sky);
    let ev = evalglare_rs::io::eval_view(&cfg.view).map_err(|e| StudyError::View(e.to_string()))?;
    let geom = evalglare_rs::reflected::ReflectedGeometry::new(&ev, cfg.width, cfg.height);
    for v in &study.variants {
        let rgb = v.shade_all(&ss);
        let mut pic = rad_picture::Picture::new(cfg.width, cfg.height);
        pic.header.push_line(format!(
            "annual-glare -at {month} {day} {}{:02}:{:02}: variant {}",
            if solar { "+" } else { "" },
            hm / 60,
            hm % 60,
            v.name
        ));
        pic.header
            .push_line(format!("VIEW={}", cfg.view.to_options()));
        let mut pixels = Vec::with_capacity(rgb.len());
        for (i, c) in rgb.iter().enumerate() {
            let p = [c.x as f32, c.y as f32, c.z as f32];
            // the paper's measure: reflections only (pixels that see the sky are not counted)
            let keep = v.counted.get(i).copied().unwrap_or(false);
            pixels.push(if keep { p } else { [0.0; 3] });
            pic.set(i % cfg.width, i / cfg.width, p);
        }
        crate::output::write_picture(&outdir.join(format!("{}_{tag}.hdr", v.name)), &pic)?;
        let g = evalglare_rs::reflected::reflected_glare(&geom, &pixels, 1.0, None, cfg.threshold);
        let _ = writeln!(
            text,
            "[{}]\nomega_sr\t{:e}\npixels_over\t{}\ncorneal_w_m2\t{:.3}\nretinal_w_m2\t{:.3}\nsubtended_rad\t{:.5}\nhazard\t{}",
            v.name,
            g.solid_angle,
            g.pixels,
            g.corneal_irradiance,
            g.retinal_irradiance,
            g.subtended_angle,
            g.hazard
        );
        let lum: Vec<f64> = rgb
            .iter()
            .map(|c| rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32]))
            .collect();
        let over: Vec<bool> = pixels
            .iter()
            .map(|p| rad_picture::luminance(*p) > cfg.threshold)
            .collect();
        let title = format!(
            "{} {month:02}-{day:02} {:02}:{:02}{}: {:.2e} sr over {} cd/m2",
            v.name,
            hm / 60,
            hm % 60,
            if solar { " solar" } else { "" },
            g.solid_angle,
            cfg.threshold
        );
        falsecolor_png(&lum, &over, cfg.width, cfg.height, &title)
            .save(&outdir.join(format!("{}_{tag}.png", v.name)))
            .map_err(|e| StudyError::Write {
                file: format!("{}_{tag}.png", v.name),
                what: e,
            })?;
    }
    print!("{text}");
    crate::output::write_text(&outdir.join(format!("moment_{tag}.txt")), &text)
}

/// Log-luminance false colours (10 to 10^7 cd/m2), the pixels over threshold outlined in
/// white, with a legend.
pub fn falsecolor_png(lum: &[f64], over: &[bool], w: usize, h: usize, title: &str) -> Canvas {
    let scale = 512usize.div_ceil(w.max(1)).clamp(1, 16);
    let (pw, ph) = ((w * scale) as i64, (h * scale) as i64);
    let (x0, y0) = (20i64, 40i64);
    let mut c = Canvas::new((pw + 150) as u32, (ph + 60) as u32);
    c.text(title, x0, 12, 14, Align::Left);
    let is_over = |x: i64, y: i64| -> bool {
        x >= 0
            && y >= 0
            && (x as usize) < w
            && (y as usize) < h
            && over[y as usize * w + x as usize]
    };
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let l = lum[y as usize * w + x as usize];
            let t = ((l.max(1e-9).log10() - LOG_MIN) / (LOG_MAX - LOG_MIN)).clamp(0.0, 1.0);
            let col = if l > 0.0 { palette(t) } else { [0, 0, 0] };
            c.rect(
                x0 + x * scale as i64,
                y0 + y * scale as i64,
                scale as i64,
                scale as i64,
                col,
            );
            if is_over(x, y) {
                // outline: the edges toward pixels not over threshold
                let s = scale as i64;
                let (px, py) = (x0 + x * s, y0 + y * s);
                let white = [255, 255, 255];
                if !is_over(x - 1, y) {
                    c.rect(px, py, 1, s, white);
                }
                if !is_over(x + 1, y) {
                    c.rect(px + s - 1, py, 1, s, white);
                }
                if !is_over(x, y - 1) {
                    c.rect(px, py, s, 1, white);
                }
                if !is_over(x, y + 1) {
                    c.rect(px, py + s - 1, s, 1, white);
                }
            }
        }
    }
    // legend: decades of luminance
    let lx = x0 + pw + 20;
    let lh = ph.min(400);
    for k in 0..lh {
        let t = 1.0 - k as f64 / lh as f64;
        c.rect(lx, y0 + k, 20, 1, palette(t));
    }
    c.frame(lx, y0, 20, lh);
    for d in 0..=((LOG_MAX - LOG_MIN) as i64) {
        let y = y0 + lh - (d as f64 / (LOG_MAX - LOG_MIN) * lh as f64) as i64;
        c.text(
            &format!("1e{}", d + LOG_MIN as i64),
            lx + 26,
            y - 5,
            11,
            Align::Left,
        );
    }
    c.text("cd/m2", lx, y0 - 14, 11, Align::Left);
    c
}
