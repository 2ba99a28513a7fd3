//! The study's result files: the temporal map as CSV, the spatial map as a Radiance
//! picture, the summary text; all written atomically.

use crate::accumulate::{relative_reduction, GlareMaps};
use crate::checkpoint::write_atomic;
use crate::schedule::month_day;
use crate::study::StudyError;
use std::fmt::Write;
use std::path::Path;

/// The temporal map as CSV: one row per day (`day,month,mday`), one column per step of the
/// day (`HH:MM`), values in sr over threshold; empty cells where the sun is down.
pub fn temporal_csv(maps: &GlareMaps, step_minutes: u32) -> String {
    let spd = maps.steps_per_day();
    let mut s = String::from("day_of_year,month,day");
    for k in 0..spd {
        let m = k as u32 * step_minutes;
        let _ = write!(s, ",{:02}:{:02}", m / 60, m % 60);
    }
    s.push('\n');
    for day in 0..365 {
        let (mo, md) = month_day(day as u32);
        let _ = write!(s, "{},{mo},{md}", day + 1);
        for k in 0..spd {
            let v = maps.temporal(day, k);
            if v > 0.0 {
                let _ = write!(s, ",{v:e}");
            } else if maps.is_daylight(day, k) {
                s.push_str(",0");
            } else {
                s.push(',');
            }
        }
        s.push('\n');
    }
    s
}

/// The spatial map as a Radiance picture: every channel = hours over threshold.
pub fn write_spatial_picture(
    path: &Path,
    maps: &GlareMaps,
    view: &rad_picture::View,
) -> Result<(), StudyError> {
    write_map_picture(
        path,
        &[
            "annual-glare: pixel values are hours over threshold per year".to_string(),
            format!("VIEW={}", view.to_options()),
        ],
        maps.width(),
        maps.height(),
        &|i| maps.pixel_hours_at(i) as f32,
    )
}

/// Write a grey map (`value` of the pixel index, rows from the top, in every channel) as
/// a Radiance picture with these header lines, atomically: the bytes of
/// [`rad_picture::Picture::to_bytes`], made a scanline at a time (a 4000 x 4000 map would
/// take 192 MB as a picture in memory).
pub fn write_map_picture(
    path: &Path,
    header_lines: &[String],
    width: usize,
    height: usize,
    value: &(dyn Fn(usize) -> f32 + Sync),
) -> Result<(), StudyError> {
    use rayon::prelude::*;
    let mut header = rad_picture::Header::default();
    for l in header_lines {
        header.push_line(l.clone());
    }
    crate::checkpoint::write_atomic_with(path, &mut |out| {
        out.write_all(&header.to_bytes())?;
        out.write_all(
            rad_picture::Resolution::standard(width, height)
                .to_line()
                .as_bytes(),
        )?;
        if width == 0 {
            return Ok(());
        }
        // bands of scanlines encoded in parallel, written in order
        const BAND: usize = 64;
        for band in (0..height).step_by(BAND) {
            let rows: Vec<Vec<u8>> = (band..(band + BAND).min(height))
                .into_par_iter()
                .map(|y| {
                    let colrs: Vec<[u8; 4]> = (y * width..(y + 1) * width)
                        .map(|i| {
                            let v = value(i);
                            rad_picture::float_to_rgbe([v, v, v])
                        })
                        .collect();
                    let mut buf = Vec::with_capacity(width * 4);
                    rad_picture::scanline::encode_scanline(&colrs, &mut buf);
                    buf
                })
                .collect();
            for r in rows {
                out.write_all(&r)?;
            }
        }
        Ok(())
    })
}

fn clock(h: f64) -> String {
    let m = (h * 60.0).round() as i64;
    format!("{:02}:{:02}", m / 60, m % 60)
}

/// The summary of one variant.
pub fn summary(name: &str, maps: &GlareMaps, step_minutes: u32) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "[{name}]");
    let _ = writeln!(s, "sr_hours\t{:.6}", maps.total_sr_hours());
    let _ = writeln!(s, "daylight_steps\t{}", maps.daylight_steps());
    match maps.window() {
        None => {
            let _ = writeln!(s, "glare_hours\t0");
        }
        Some(w) => {
            let (m0, d0) = month_day(w.first_day as u32);
            let (m1, d1) = month_day(w.last_day as u32);
            let _ = writeln!(s, "glare_hours\t{:.3}", w.hours);
            let _ = writeln!(s, "first_date\t{m0:02}-{d0:02}");
            let _ = writeln!(s, "last_date\t{m1:02}-{d1:02}");
            let _ = writeln!(
                s,
                "time_window\t{} - {} (standard time, step starts; {} min steps)",
                clock(w.earliest),
                clock(w.latest + f64::from(step_minutes) / 60.0),
                step_minutes
            );
            let _ = writeln!(s, "peak_sr\t{:e}", w.peak_sr);
            let hz = maps.hazard_hours();
            let (ec, er) = maps.peak_irradiance();
            let _ = writeln!(s, "peak_corneal_irradiance\t{ec:.4} W/m2");
            let _ = writeln!(s, "peak_retinal_irradiance\t{er:.4} W/m2");
            let _ = writeln!(
                s,
                "hazard_hours\t{:.3} low after-image, {:.3} after-image, {:.3} permanent damage (Ho et al. 2011)",
                hz[0], hz[1], hz[2]
            );
        }
    }
    s
}

/// Summary of a remediation comparison.
pub fn comparison(base: &GlareMaps, option: &GlareMaps) -> String {
    match relative_reduction(base, option) {
        Some(r) => format!(
            "[comparison]\ndesign_sr_hours\t{:.6}\noption_sr_hours\t{:.6}\nrelative_reduction\t{:.4}\t({:.1} %)\n",
            base.total_sr_hours(),
            option.total_sr_hours(),
            r,
            100.0 * r
        ),
        None => "[comparison]\nrelative_reduction\tundefined (no glare in the design)\n".into(),
    }
}

/// Write a text file atomically.
pub fn write_text(path: &Path, text: &str) -> Result<(), StudyError> {
    write_atomic(path, text.as_bytes())
}

/// Write a picture atomically.
pub fn write_picture(path: &Path, pic: &rad_picture::Picture) -> Result<(), StudyError> {
    write_atomic(path, &pic.to_bytes())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_map_written_a_scanline_at_a_time_is_the_picture_to_bytes_writes() {
        // runs, flat stretches and values of every exponent, on odd sizes (the scanline
        // coder's run-length path needs rows of 8 to 32767 pixels)
        for (w, h) in [(37usize, 5usize), (3, 2), (130, 67)] {
            let value = |i: usize| -> f32 {
                match i % 11 {
                    0..=3 => 0.0,
                    4 => 1.0e-3 * i as f32,
                    5..=8 => 2.5,
                    _ => (i as f32).powi(3),
                }
            };
            let lines = ["a line".to_string(), "VIEW= -vtv".to_string()];
            let mut pic = rad_picture::Picture::new(w, h);
            for l in &lines {
                pic.header.push_line(l.clone());
            }
            for i in 0..w * h {
                pic.set(i % w, i / w, [value(i); 3]);
            }
            let d = tempfile::tempdir().unwrap();
            let path = d.path().join("map.hdr");
            super::write_map_picture(&path, &lines, w, h, &value).unwrap();
            assert!(std::fs::read(&path).unwrap() == pic.to_bytes(), "{w} x {h}");
        }
    }
}
