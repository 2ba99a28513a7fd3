//! PNG pictures of the two maps with axes, tick labels and a colour-scale legend, text
//! drawn with Radiance's helvet.fnt vector font (falsecolor-rs's psign).

use crate::accumulate::GlareMaps;
use falsecolor_rs::font::{self, psign, Font, SignStyle};
use image::{Rgb, RgbImage};

pub(crate) const MONTHS: [&str; 12] = [
    "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
];
const BLACK: [u8; 3] = [0, 0, 0];
const WHITE: [u8; 3] = [255, 255, 255];
const NIGHT: [u8; 3] = [205, 205, 205];

/// A perceptually ordered palette (dark blue, blue, green, yellow, red), t in [0, 1].
pub fn palette(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [20.0, 20.0, 120.0],
        [30.0, 110.0, 230.0],
        [40.0, 190.0, 90.0],
        [250.0, 220.0, 30.0],
        [220.0, 30.0, 30.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mut c = [0u8; 3];
    for k in 0..3 {
        c[k] = (STOPS[i][k] * (1.0 - f) + STOPS[i + 1][k] * f).round() as u8;
    }
    c
}

/// A canvas with the font.
pub struct Canvas {
    pub img: RgbImage,
    font: Option<Font>,
}

impl Canvas {
    pub fn new(w: u32, h: u32) -> Canvas {
        Canvas {
            img: RgbImage::from_pixel(w, h, Rgb(WHITE)),
            // without a font the pictures still come out, unlabelled
            font: font::helvet().ok(),
        }
    }

    pub fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as u32) < self.img.width() && (y as u32) < self.img.height() {
            self.img.put_pixel(x as u32, y as u32, Rgb(c));
        }
    }

    pub fn rect(&mut self, x0: i64, y0: i64, w: i64, h: i64, c: [u8; 3]) {
        for y in y0..y0 + h {
            for x in x0..x0 + w {
                self.put(x, y, c);
            }
        }
    }

    /// Text of `height` pixels; `(x, y)` is its top-left corner, or its top-right corner
    /// if `right` (for tick labels left of an axis), or its centre if `centre`.
    pub fn text(&mut self, s: &str, x: i64, y: i64, height: i64, align: Align) {
        let Some(font) = &self.font else { return };
        let style = SignStyle {
            height,
            aspect: 1.67,
            spacing: -0.4, // squeezed, as falsecolor's legend
            fg: [1.0; 3],
            bg: [0.0; 3],
        };
        let Ok(sign) = psign(font, &[s.as_bytes()], &style) else {
            return;
        };
        let x0 = match align {
            Align::Left => x,
            Align::Right => x - sign.width as i64,
            Align::Centre => x - sign.width as i64 / 2,
        };
        for yy in 0..sign.height {
            for xx in 0..sign.width {
                let c = falsecolor_rs::colr::colr_color(sign.get_up(xx, sign.height - 1 - yy));
                let a = f64::from(c[1]).clamp(0.0, 1.0);
                if a > 0.0 {
                    let (px, py) = (x0 + xx as i64, y + yy as i64);
                    if px >= 0
                        && py >= 0
                        && (px as u32) < self.img.width()
                        && (py as u32) < self.img.height()
                    {
                        let old = self.img.get_pixel(px as u32, py as u32).0;
                        let mut n = [0u8; 3];
                        for k in 0..3 {
                            n[k] = (f64::from(old[k]) * (1.0 - a)).round() as u8;
                        }
                        self.img.put_pixel(px as u32, py as u32, Rgb(n));
                    }
                }
            }
        }
    }

    /// A vertical colour bar from 0 (bottom) to `max` with 5 labelled ticks and a title.
    pub fn legend(
        &mut self,
        x: i64,
        y: i64,
        h: i64,
        max: f64,
        title: &str,
        fmt: fn(f64) -> String,
    ) {
        self.text(title, x, y - 24, 16, Align::Left);
        for yy in 0..h {
            let t = 1.0 - yy as f64 / (h - 1).max(1) as f64;
            self.rect(x, y + yy, 22, 1, palette(t));
        }
        self.frame(x, y, 22, h);
        for k in 0..=4 {
            let v = max * k as f64 / 4.0;
            let ty = y + h - 1 - (h - 1) * k / 4;
            self.rect(x + 22, ty, 5, 1, BLACK);
            self.text(&fmt(v), x + 30, ty - 7, 14, Align::Left);
        }
    }

    /// The axes of a day x time-of-day map whose plot area is `pw` x `ph` at (`left`, `top`),
    /// `sx` pixels a day: months along the bottom ("day of year" `label_dy` below the plot),
    /// hours every 3 up the side, "time of day" above.
    pub fn day_hour_axes(&mut self, left: i64, top: i64, pw: i64, ph: i64, sx: i64, label_dy: i64) {
        let mut d0 = 0i64;
        for (m, &n) in crate::schedule::MONTH_DAYS.iter().enumerate() {
            let x = left + d0 * sx;
            self.rect(x, top + ph, 1, 6, BLACK);
            self.text(
                MONTHS[m],
                x + (n as i64 * sx) / 2,
                top + ph + 8,
                14,
                Align::Centre,
            );
            d0 += n as i64;
        }
        self.text(
            "day of year",
            left + pw / 2,
            top + ph + label_dy,
            16,
            Align::Centre,
        );
        for h in (0..=24).step_by(3) {
            let y = top + ph - (h * ph) / 24;
            self.rect(left - 6, y, 6, 1, BLACK);
            self.text(&format!("{h:02}:00"), left - 9, y - 7, 14, Align::Right);
        }
        self.text("time of day", 8, top - 26, 16, Align::Left);
    }

    pub fn frame(&mut self, x: i64, y: i64, w: i64, h: i64) {
        self.rect(x - 1, y - 1, w + 2, 1, BLACK);
        self.rect(x - 1, y + h, w + 2, 1, BLACK);
        self.rect(x - 1, y - 1, 1, h + 2, BLACK);
        self.rect(x + w, y - 1, 1, h + 2, BLACK);
    }

    pub fn save(&self, path: &std::path::Path) -> Result<(), String> {
        let bytes = self.png_bytes()?;
        crate::checkpoint::write_atomic(path, &bytes).map_err(|e| e.to_string())
    }

    /// The picture as PNG bytes (for the report's inline pictures).
    pub fn png_bytes(&self) -> Result<Vec<u8>, String> {
        let mut bytes = Vec::new();
        self.img
            .write_to(
                &mut std::io::Cursor::new(&mut bytes),
                image::ImageFormat::Png,
            )
            .map_err(|e| e.to_string())?;
        Ok(bytes)
    }
}

#[derive(Debug, Clone, Copy)]
pub enum Align {
    Left,
    Right,
    Centre,
}

/// A solid angle for a legend label: 3 significant digits in C's %g manner.
pub fn fmt_sr(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        rad_picture::cfmt::fmt_g(v, 3)
    }
}

pub fn fmt_hours(v: f64) -> String {
    rad_picture::cfmt::fmt_g(v, 3)
}

/// Where the cells of [`temporal_png`] are (the report's hover reads it): the plot's
/// top-left corner, pixels per day and per step, the plot's height.
#[derive(Debug, Clone, Copy)]
pub struct TemporalLayout {
    pub left: i64,
    pub top: i64,
    pub day_px: i64,
    pub step_px: i64,
    pub height: i64,
}

pub fn temporal_layout(steps_per_day: usize) -> TemporalLayout {
    let step_px = (288 / steps_per_day as i64).max(1);
    TemporalLayout {
        left: 70,
        top: 60,
        day_px: 2,
        step_px,
        height: steps_per_day as i64 * step_px,
    }
}

/// The temporal map: day of year across, time of day up, colour = sr over threshold;
/// grey where the sun is down, white for daylight without glare. `scale`: the top of the
/// colour scale (a common one for the options of a comparison); None: the map's maximum.
pub fn temporal_png(maps: &GlareMaps, title: &str, scale: Option<f64>) -> Canvas {
    let spd = maps.steps_per_day();
    let TemporalLayout {
        left,
        top,
        day_px: sx,
        step_px: sy,
        height: ph,
    } = temporal_layout(spd);
    let pw = 365 * sx;
    let (right, bottom) = (130i64, 60i64);
    let mut c = Canvas::new((left + pw + right) as u32, (top + ph + bottom) as u32);
    let max = scale.unwrap_or_else(|| maps.temporal_map().iter().cloned().fold(0.0, f64::max));
    for day in 0..365 {
        for s in 0..spd {
            let v = maps.temporal(day, s);
            let col = if v > 0.0 {
                palette(v / max)
            } else if maps.is_daylight(day, s) {
                WHITE
            } else {
                NIGHT
            };
            let y = top + ph - (s as i64 + 1) * sy;
            c.rect(left + day as i64 * sx, y, sx, sy, col);
        }
    }
    c.frame(left, top, pw, ph);
    c.text(title, left + 60, 8, 20, Align::Left);
    c.day_hour_axes(left, top, pw, ph, sx, 32);
    c.legend(left + pw + 25, top, ph, max, "sr", fmt_sr);
    c
}

/// The grey picture of the scene behind an hours map: per pixel, the log of its luminance
/// between the picture's 2nd and 98th percentiles, as a grey level (made once for the
/// year's map and the twelve monthly ones, one byte a pixel).
pub struct Background {
    grey: Vec<u8>,
}

impl Background {
    /// From the luminance of every pixel (cd/m2, rows from the top).
    pub fn new(luminance: &[f64]) -> Background {
        let log = |l: f64| (l.max(1e-3)).log10();
        // the 2nd and 98th percentiles (as the sorted list's entries), selected in place
        // on a copy rather than a full sort
        let mut v: Vec<f64> = luminance.iter().map(|&l| log(l)).collect();
        let at = |v: &mut Vec<f64>, i: usize| -> Option<f64> {
            (i < v.len()).then(|| *v.select_nth_unstable_by(i, |a, b| a.total_cmp(b)).1)
        };
        let n = v.len();
        let lo = at(&mut v, n / 50).unwrap_or(0.0);
        let hi = at(&mut v, n * 49 / 50).unwrap_or(1.0);
        drop(v);
        let span = (hi - lo).max(1e-6);
        Background {
            grey: luminance
                .iter()
                .map(|&l| (40.0 + 150.0 * ((log(l) - lo) / span).clamp(0.0, 1.0)) as u8)
                .collect(),
        }
    }
}

/// The spatial map: hours over threshold per pixel over a grey picture of the scene
/// (`background`; None: black); `scale` as for [`temporal_png`].
pub fn spatial_png(
    maps: &GlareMaps,
    background: Option<&Background>,
    title: &str,
    scale: Option<f64>,
) -> Canvas {
    hours_png(
        &|i| maps.pixel_hours_at(i),
        maps.width(),
        maps.height(),
        background,
        title,
        scale,
    )
}

/// [`spatial_png`] of any hours-per-pixel map (`hours` of the pixel index, `w` x `h`, rows
/// from the top): the monthly maps use it.
pub fn hours_png(
    hours: &dyn Fn(usize) -> f64,
    w: usize,
    h: usize,
    background: Option<&Background>,
    title: &str,
    scale: Option<f64>,
) -> Canvas {
    let s = (512 / w.max(h) as i64).max(1);
    let (pw, ph) = (w as i64 * s, h as i64 * s);
    let (left, top, right, bottom) = (20i64, 50i64, 140i64, 20i64);
    let mut c = Canvas::new((left + pw + right) as u32, (top + ph + bottom) as u32);
    let max = scale.unwrap_or_else(|| (0..w * h).map(hours).fold(0.0, f64::max));
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let v = hours(i);
            let col = if v > 0.0 {
                palette(v / max)
            } else if let Some(b) = background {
                let g = b.grey[i];
                [g, g, g]
            } else {
                BLACK
            };
            c.rect(left + x as i64 * s, top + y as i64 * s, s, s, col);
        }
    }
    c.frame(left, top, pw, ph);
    c.text(title, left, 12, 20, Align::Left);
    c.legend(left + pw + 25, top, ph, max, "hours", fmt_hours);
    c
}
