//! Accumulation of a year of per-step glare results into the paper's two maps: the temporal
//! map (solid angle over threshold per day and time of day) and the spatial map (hours over
//! threshold per pixel), plus the annual total in steradian-hours.
//!
//! Everything is kept so that the order in which steps are recorded does not change a bit
//! of the result (what lets the shards of a study, run anywhere, merge into the files of
//! one run): a temporal cell is written by its own step only, per-pixel and hazard hours
//! are counts of steps times the step length, the total is summed over the temporal map
//! in its own order, peaks are maxima.

use crate::schedule::{Schedule, TimeStep};
use evalglare_rs::reflected::{hazard_class, ho_retinal, OcularHazard};

/// The temporal and spatial maps of one study (one design or remediation option).
#[derive(Debug, Clone)]
pub struct GlareMaps {
    days: usize,
    steps_per_day: usize,
    width: usize,
    height: usize,
    /// Solid angle over threshold (sr), `days x steps_per_day`, row = day of year.
    temporal: Vec<f64>,
    /// Steps over threshold per pixel, row-major from the top of the view (the hours over
    /// threshold are these times the step length, made when asked for: a large view
    /// holds 4 bytes a pixel, not 12).
    pixel_steps: Vec<u32>,
    /// The length of a step in hours.
    step_hours: f64,
    /// Whether each cell of the temporal map was a daylight step (sun above the horizon).
    daylight: Vec<bool>,
    sr_hours: f64,
    /// Hours in each Ho et al. (2011) hazard class (low, after-image, permanent damage) of
    /// the glare steps, the whole over-threshold solid angle taken as one source.
    hazard_hours: [f64; 3],
    hazard_steps: [u64; 3],
    /// Largest corneal irradiance (W/m2) and retinal irradiance (W/m2) of a step.
    peak_corneal: f64,
    peak_retinal: f64,
}

/// The temporal facts of a study: when glare happens.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlareWindow {
    /// Hours of the year with glare (steps with any pixel over threshold x step length).
    pub hours: f64,
    /// First and last day of the year (0-based) with glare.
    pub first_day: usize,
    pub last_day: usize,
    /// Earliest and latest time of day (decimal hours, start of the step) with glare.
    pub earliest: f64,
    pub latest: f64,
    /// Largest solid angle over threshold of one step (sr).
    pub peak_sr: f64,
}

impl GlareMaps {
    pub fn new(schedule: &Schedule, width: usize, height: usize) -> GlareMaps {
        let steps_per_day = schedule.steps_per_day() as usize;
        GlareMaps {
            days: 365,
            steps_per_day,
            width,
            height,
            temporal: vec![0.0; 365 * steps_per_day],
            pixel_steps: vec![0; width * height],
            step_hours: f64::from(schedule.step_minutes()) / 60.0,
            daylight: vec![false; 365 * steps_per_day],
            sr_hours: 0.0,
            hazard_hours: [0.0; 3],
            hazard_steps: [0; 3],
            peak_corneal: 0.0,
            peak_retinal: 0.0,
        }
    }

    /// Record one step: the pixels over threshold, each with its solid angle in sr.
    /// Pixel indices outside the view are ignored (the caller's view and ours disagree only
    /// through a bug, which the totals then show rather than a panic).
    pub fn record(&mut self, step: &TimeStep, over: impl IntoIterator<Item = (usize, f64)>) {
        let mut omega = 0.0;
        for (pixel, solid_angle) in over {
            if let Some(n) = self.pixel_steps.get_mut(pixel) {
                *n += 1;
                omega += solid_angle;
            }
        }
        let cell = step.day_of_year as usize * self.steps_per_day + step.step_of_day as usize;
        if let Some(t) = self.temporal.get_mut(cell) {
            *t += omega;
        }
        // a run records its steps in the temporal map's order: this running sum is the
        // sum over the map that a merge computes
        self.sr_hours += omega * self.step_hours;
    }

    /// The total, summed over the temporal map in its order (zeros add nothing, so this
    /// is the running sum of a run in step order).
    fn update_total(&mut self) {
        let h = self.step_hours;
        self.sr_hours = self.temporal.iter().fold(0.0, |acc, &v| acc + v * h);
    }

    /// Add the steps of `other`, a map of the same study that recorded other steps (a
    /// shard); Err if both recorded the same step.
    pub fn merge(&mut self, other: &GlareMaps) -> Result<(), String> {
        if (self.days, self.steps_per_day, self.width, self.height)
            != (other.days, other.steps_per_day, other.width, other.height)
        {
            return Err("maps of different sizes".into());
        }
        for (i, (&d, &o)) in other.daylight.iter().zip(&other.temporal).enumerate() {
            if d {
                if self.daylight[i] {
                    return Err(format!("step {} of the year is in both parts", i));
                }
                self.daylight[i] = true;
                self.temporal[i] = o;
            }
        }
        for (i, &n) in other.pixel_steps.iter().enumerate() {
            self.pixel_steps[i] += n;
        }
        for k in 0..3 {
            self.hazard_steps[k] += other.hazard_steps[k];
            self.hazard_hours[k] = self.hazard_steps[k] as f64 * self.step_hours;
        }
        self.peak_corneal = self.peak_corneal.max(other.peak_corneal);
        self.peak_retinal = self.peak_retinal.max(other.peak_retinal);
        self.update_total();
        Ok(())
    }

    /// Record a glare step's ocular-hazard quantities: solid angle over threshold (sr) and
    /// the corneal irradiance of those pixels (W/m2), through evalglare-rs's Ho et al.
    /// retinal irradiance and hazard class. Steps without glare are not recorded.
    pub fn record_hazard(&mut self, _step: &TimeStep, solid_angle: f64, corneal: f64) {
        if solid_angle <= 0.0 {
            return;
        }
        let (omega, _, e_r) = ho_retinal(solid_angle, corneal);
        let k = match hazard_class(omega, e_r) {
            OcularHazard::LowPotentialForAfterImage => 0,
            OcularHazard::PotentialForAfterImage => 1,
            OcularHazard::PotentialForPermanentEyeDamage => 2,
        };
        self.hazard_steps[k] += 1;
        self.hazard_hours[k] = self.hazard_steps[k] as f64 * self.step_hours;
        self.peak_corneal = self.peak_corneal.max(corneal);
        self.peak_retinal = self.peak_retinal.max(e_r);
    }

    /// Hours of glare steps by Ho et al. class: low potential for after-image, potential
    /// for after-image, potential for permanent eye damage.
    pub fn hazard_hours(&self) -> [f64; 3] {
        self.hazard_hours
    }

    /// Largest corneal and retinal irradiance of a glare step (W/m2).
    pub fn peak_irradiance(&self) -> (f64, f64) {
        (self.peak_corneal, self.peak_retinal)
    }

    /// Mark a step as a daylight step (one the study evaluated).
    pub fn mark_daylight(&mut self, step: &TimeStep) {
        let cell = step.day_of_year as usize * self.steps_per_day + step.step_of_day as usize;
        if let Some(d) = self.daylight.get_mut(cell) {
            *d = true;
        }
    }

    /// Whether a cell of the temporal map was evaluated (the sun was up).
    pub fn is_daylight(&self, day_of_year: usize, step_of_day: usize) -> bool {
        day_of_year < self.days
            && step_of_day < self.steps_per_day
            && self.daylight[day_of_year * self.steps_per_day + step_of_day]
    }

    /// Number of daylight steps recorded.
    pub fn daylight_steps(&self) -> usize {
        self.daylight.iter().filter(|&&d| d).count()
    }

    /// When glare happens (None: never).
    pub fn window(&self) -> Option<GlareWindow> {
        let hours_per_step = 24.0 / self.steps_per_day as f64;
        let mut w: Option<GlareWindow> = None;
        for day in 0..self.days {
            for s in 0..self.steps_per_day {
                let v = self.temporal[day * self.steps_per_day + s];
                if v <= 0.0 {
                    continue;
                }
                let t = s as f64 * hours_per_step;
                let g = w.get_or_insert(GlareWindow {
                    hours: 0.0,
                    first_day: day,
                    last_day: day,
                    earliest: t,
                    latest: t,
                    peak_sr: 0.0,
                });
                g.hours += hours_per_step;
                g.last_day = day;
                g.earliest = g.earliest.min(t);
                g.latest = g.latest.max(t);
                g.peak_sr = g.peak_sr.max(v);
            }
        }
        w
    }

    /// The whole temporal map, `days x steps_per_day`, row = day of year.
    pub fn temporal_map(&self) -> &[f64] {
        &self.temporal
    }

    /// The hours over threshold of pixel `i` (rows from the top; 0 outside the view).
    pub fn pixel_hours_at(&self, i: usize) -> f64 {
        self.pixel_steps
            .get(i)
            .map_or(0.0, |&n| n as f64 * self.step_hours)
    }

    /// The largest hours over threshold of a pixel (0 for none).
    pub fn max_pixel_hours(&self) -> f64 {
        let h = self.step_hours;
        self.pixel_steps
            .iter()
            .fold(0.0, |m, &n| f64::max(m, n as f64 * h))
    }

    /// The whole spatial map, hours per pixel, rows from the top.
    pub fn pixel_hours_map(&self) -> Vec<f64> {
        let h = self.step_hours;
        self.pixel_steps.iter().map(|&n| n as f64 * h).collect()
    }

    /// Serialise (the checkpoint format): a line of sizes and the total, then the
    /// temporal, daylight and pixel values, one per line (`{:e}` round-trips f64).
    pub fn write_text(&self, out: &mut String) {
        let _ = self.write_chunks(&mut |chunk| {
            out.push_str(chunk);
            Ok(())
        });
    }

    /// [`write_text`](Self::write_text) into a writer, a megabyte at a time (a 4000 x
    /// 4000 map is 64 MB of text).
    pub fn write_to(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        self.write_chunks(&mut |chunk| out.write_all(chunk.as_bytes()))
    }

    fn write_chunks(
        &self,
        sink: &mut dyn FnMut(&str) -> std::io::Result<()>,
    ) -> std::io::Result<()> {
        use std::fmt::Write;
        const CHUNK: usize = 1 << 20;
        let mut out = String::with_capacity(CHUNK + 64);
        let _ = writeln!(
            out,
            "maps {} {} {} {} {:e} {:e} {:e} {:e} {:e} {:e}",
            self.days,
            self.steps_per_day,
            self.width,
            self.height,
            self.sr_hours,
            self.hazard_hours[0],
            self.hazard_hours[1],
            self.hazard_hours[2],
            self.peak_corneal,
            self.peak_retinal
        );
        for v in &self.temporal {
            let _ = writeln!(out, "{v:e}");
        }
        for d in &self.daylight {
            out.push_str(if *d { "1\n" } else { "0\n" });
        }
        for &n in &self.pixel_steps {
            if n == 0 {
                out.push_str("0e0\n"); // what {:e} writes for 0.0, without formatting it
            } else {
                let _ = writeln!(out, "{:e}", n as f64 * self.step_hours);
            }
            if out.len() >= CHUNK {
                sink(&out)?;
                out.clear();
            }
        }
        sink(&out)
    }

    /// Read what [`write_text`](Self::write_text) wrote, for maps shaped like `self`.
    /// Errors say what was expected.
    pub fn read_text<'a>(
        &mut self,
        lines: &mut impl Iterator<Item = &'a str>,
    ) -> Result<(), String> {
        let head = lines.next().ok_or("missing 'maps' line")?;
        let w: Vec<&str> = head.split_whitespace().collect();
        let want = [
            self.days.to_string(),
            self.steps_per_day.to_string(),
            self.width.to_string(),
            self.height.to_string(),
        ];
        if w.len() != 11 || w[0] != "maps" || w[1..5] != want {
            return Err(format!(
                "expected 'maps {} {} {} {}' and 6 totals, found '{head}'",
                want[0], want[1], want[2], want[3]
            ));
        }
        let mut totals = [0.0f64; 6];
        for (t, v) in totals.iter_mut().zip(&w[5..]) {
            *t = v.parse().map_err(|_| format!("bad total '{v}'"))?;
        }
        self.sr_hours = totals[0];
        self.hazard_hours = [totals[1], totals[2], totals[3]];
        let steps = |h: f64| (h / self.step_hours).round().max(0.0) as u64;
        self.hazard_steps = self.hazard_hours.map(steps);
        self.peak_corneal = totals[4];
        self.peak_retinal = totals[5];
        let mut num = |what: &str| -> Result<f64, String> {
            let l = lines
                .next()
                .ok_or(format!("file ends in the {what} values"))?;
            l.trim()
                .parse::<f64>()
                .map_err(|_| format!("bad {what} value '{l}'"))
        };
        for i in 0..self.temporal.len() {
            self.temporal[i] = num("temporal")?;
        }
        for i in 0..self.daylight.len() {
            self.daylight[i] = num("daylight")? != 0.0;
        }
        let h = self.step_hours;
        for i in 0..self.pixel_steps.len() {
            self.pixel_steps[i] = (num("pixel")? / h).round().max(0.0) as u32;
        }
        Ok(())
    }

    /// The annual total: solid angle over threshold integrated over time, sr-h (the paper's
    /// 3.57 sr-h for the tower view of the original array).
    pub fn total_sr_hours(&self) -> f64 {
        self.sr_hours
    }

    /// Solid angle over threshold (sr) for a day of the year and a step of the day.
    pub fn temporal(&self, day_of_year: usize, step_of_day: usize) -> f64 {
        if day_of_year >= self.days || step_of_day >= self.steps_per_day {
            return 0.0;
        }
        self.temporal[day_of_year * self.steps_per_day + step_of_day]
    }

    /// Hours over threshold of a pixel (column, row from the top).
    pub fn pixel_hours(&self, col: usize, row: usize) -> f64 {
        if col >= self.width || row >= self.height {
            return 0.0;
        }
        self.pixel_steps[row * self.width + col] as f64 * self.step_hours
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    pub fn steps_per_day(&self) -> usize {
        self.steps_per_day
    }
}

/// A remediation option compared with the baseline design: the relative reduction of the
/// annual sr-h total (the paper: a less reflective panel gives 3.29 against 3.57 sr-h, 8 %).
pub fn relative_reduction(baseline: &GlareMaps, option: &GlareMaps) -> Option<f64> {
    let b = baseline.total_sr_hours();
    if b > 0.0 {
        Some(1.0 - option.total_sr_hours() / b)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_pixel_glaring_one_hour_a_day_gives_365_hours() {
        // Hand count: 6 ten-minute steps a day x 365 days = 365 h on that pixel, and
        // 365 h x 2e-3 sr = 0.73 sr-h.
        let year = Schedule::new(10).unwrap();
        let mut maps = GlareMaps::new(&year, 3, 2);
        for step in year.steps().filter(|s| s.hour >= 7.0 && s.hour < 8.0) {
            maps.record(&step, [(4, 2.0e-3)]);
        }
        assert!((maps.pixel_hours(1, 1) - 365.0).abs() < 1e-9);
        assert_eq!(maps.pixel_hours(0, 0), 0.0);
        assert!((maps.total_sr_hours() - 0.73).abs() < 1e-12);
        assert!((maps.temporal(100, 42) - 2.0e-3).abs() < 1e-15);
        assert_eq!(maps.temporal(100, 48), 0.0);
    }

    #[test]
    fn paper_remediation_ratio() {
        // 3.29 / 3.57 sr-h: the paper reports "only 8.0 % less glare".
        let year = Schedule::new(60).unwrap();
        let step = year.step(7).unwrap();
        let mut base = GlareMaps::new(&year, 1, 1);
        let mut option = GlareMaps::new(&year, 1, 1);
        base.record(&step, [(0, 3.57)]);
        option.record(&step, [(0, 3.29)]);
        let r = relative_reduction(&base, &option).unwrap();
        assert!((r - 0.0784).abs() < 5e-4, "{r}");
    }

    #[test]
    fn out_of_view_pixels_are_ignored() {
        let year = Schedule::new(60).unwrap();
        let mut maps = GlareMaps::new(&year, 1, 1);
        maps.record(&year.step(0).unwrap(), [(5, 1.0)]);
        assert_eq!(maps.total_sr_hours(), 0.0);
    }

    #[test]
    fn window_and_text_round_trip() {
        // Hand count: glare on days 10 and 20 at 07:00 and 07:10 (2 steps each, 10 min):
        // 4 x 1/6 h = 0.667 h, first day 10, last 20, 07:00 to 07:10.
        let year = Schedule::new(10).unwrap();
        let mut maps = GlareMaps::new(&year, 2, 2);
        for day in [10usize, 20] {
            for s in [42usize, 43] {
                let step = year.step(day * 144 + s).unwrap();
                maps.mark_daylight(&step);
                maps.record(&step, [(3, 1.0e-3 * (day as f64))]);
            }
        }
        let w = maps.window().unwrap();
        assert!((w.hours - 4.0 / 6.0).abs() < 1e-12);
        assert_eq!((w.first_day, w.last_day), (10, 20));
        assert!((w.earliest - 7.0).abs() < 1e-12 && (w.latest - (7.0 + 1.0 / 6.0)).abs() < 1e-12);
        assert!((w.peak_sr - 0.02).abs() < 1e-15);
        assert_eq!(maps.daylight_steps(), 4);
        // Ho et al.: 1e-3 sr subtends 2 acos(1 - 1e-3 / 2 pi) = 0.03569 rad, a retinal image
        // of 0.017 x 0.03569 m; 10 W/m2 at the cornea gives 0.5 x 10 x (0.002 / d_r)^2 =
        // 54.3 W/m2 = 5.43e-3 W/cm2, over the after-image line 3.59e-5 / 0.03569 = 1.0e-3
        // and under the burn line 0.118 / 0.03569 = 3.3 W/cm2 (by hand).
        let st = year.step(10 * 144 + 42).unwrap();
        maps.record_hazard(&st, 1.0e-3, 10.0);
        maps.record_hazard(&st, 0.0, 10.0);
        assert_eq!(maps.hazard_hours(), [0.0, 1.0 / 6.0, 0.0]);
        let (ec, er) = maps.peak_irradiance();
        assert_eq!(ec, 10.0);
        assert!((er - 54.3).abs() < 0.1, "{er}");
        let mut text = String::new();
        maps.write_text(&mut text);
        let mut back = GlareMaps::new(&year, 2, 2);
        back.read_text(&mut text.lines()).unwrap();
        // {:e} prints the shortest round-tripping digits: equal bit for bit
        assert_eq!(back.total_sr_hours(), maps.total_sr_hours());
        assert_eq!(back.temporal_map(), maps.temporal_map());
        assert_eq!(back.pixel_hours_map(), maps.pixel_hours_map());
        assert!(back.is_daylight(10, 42) && !back.is_daylight(10, 44));
        assert_eq!(back.hazard_hours(), maps.hazard_hours());
        assert_eq!(back.peak_irradiance(), maps.peak_irradiance());
        let mut wrong = GlareMaps::new(&year, 3, 2);
        assert!(wrong.read_text(&mut text.lines()).is_err());
    }
}
