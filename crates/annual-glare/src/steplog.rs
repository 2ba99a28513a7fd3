//! The per-step glare of a run, kept in memory for the study file's outputs (steps CSV,
//! monthly maps, covering plan) and appended to a log beside the checkpoint, so that a
//! resumed run has every step's pixels, not only the maps' sums.
//!
//! A large view has millions of pixel-steps over threshold in a year (about 27 million at
//! 4000 x 4000 with hourly steps): memory keeps each step's pixels as runs of consecutive
//! indices (a reflection is a patch of the picture: a few runs a row) and its sums, made
//! from the exact values when the step is recorded; the log's text is written out as the
//! steps come (a buffer of [`FLUSH_BYTES`]), made durable at each checkpoint, and read back
//! line by line.

use crate::schedule::TimeStep;
use crate::study::{StepGlare, StepSink, StudyError};
use std::fmt::Write as _;
use std::io::{BufRead, Write as _};
use std::path::PathBuf;

/// The log text held before it is appended to the file (between checkpoints too).
const FLUSH_BYTES: usize = 4 << 20;

/// One daylight step of one variant: the pixels over threshold (ascending runs of
/// indices) and what the files need of their solid angles and luminances.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    pub index: usize,
    /// (first pixel, number of pixels) of each run, in the order of the step's pixels.
    runs: Vec<(u32, u32)>,
    count: usize,
    solid_angle: f64,
    corneal: f64,
    max_luminance: f64,
}

impl StepRecord {
    /// The record of `pixels` (index, sr, cd/m2), in their order.
    pub fn new(index: usize, pixels: &[(u32, f64, f64)]) -> StepRecord {
        let mut runs: Vec<(u32, u32)> = Vec::new();
        for &(p, _, _) in pixels {
            match runs.last_mut() {
                Some((first, n)) if first.checked_add(*n) == Some(p) => *n += 1,
                _ => runs.push((p, 1)),
            }
        }
        runs.shrink_to_fit();
        StepRecord {
            index,
            runs,
            count: pixels.len(),
            // a fold from +0.0: an empty sum() is -0.0, which prints as -0e0
            solid_angle: pixels.iter().fold(0.0, |a, p| a + p.1),
            corneal: pixels.iter().map(|p| p.1 * p.2).sum::<f64>() / rad_picture::WHITE_EFFICACY,
            max_luminance: pixels.iter().map(|p| p.2).fold(0.0, f64::max),
        }
    }

    pub fn solid_angle(&self) -> f64 {
        self.solid_angle
    }
    /// Corneal irradiance (W/m2, eye facing the pixels), as [`StepGlare`].
    pub fn corneal(&self) -> f64 {
        self.corneal
    }
    pub fn max_luminance(&self) -> f64 {
        self.max_luminance
    }
    /// Number of pixels over threshold.
    pub fn len(&self) -> usize {
        self.count
    }
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
    /// The pixels over threshold, in the step's order.
    pub fn pixels(&self) -> impl Iterator<Item = u32> + '_ {
        self.runs.iter().flat_map(|&(p, n)| p..p + n)
    }
}

/// The log: records per variant, and the file they are appended to.
pub struct StepLog {
    pub records: Vec<Vec<StepRecord>>,
    path: Option<PathBuf>,
    pending: String,
    started: bool,
    /// An error appending to the file between checkpoints, told at the next one.
    failed: Option<String>,
}

impl StepLog {
    /// A log of `variants` variants, written to `path` (None: memory only).
    pub fn new(variants: usize, path: Option<PathBuf>) -> StepLog {
        StepLog {
            records: vec![Vec::new(); variants],
            path,
            pending: String::new(),
            started: false,
            failed: None,
        }
    }

    fn err(&self, what: String) -> StudyError {
        StudyError::Checkpoint {
            file: self
                .path
                .as_ref()
                .map_or("(log)".into(), |p| p.display().to_string()),
            what,
        }
    }

    fn start(&mut self) -> Result<(), StudyError> {
        if !self.started {
            self.started = true;
            if let Some(p) = &self.path {
                std::fs::write(p, "").map_err(|e| self.err(e.to_string()))?;
            }
        }
        Ok(())
    }

    /// Append the pending text to the file (and make it durable with `sync`).
    fn flush(&mut self, sync: bool) -> Result<(), StudyError> {
        self.start()?;
        let Some(path) = self.path.clone() else {
            return Ok(());
        };
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| self.err(e.to_string()))?;
        f.write_all(self.pending.as_bytes())
            .and_then(|_| if sync { f.sync_all() } else { Ok(()) })
            .map_err(|e| self.err(e.to_string()))?;
        self.pending.clear();
        Ok(())
    }
}

/// A step's pixels over threshold: (index, sr, cd/m2).
type Pixels = Vec<(u32, f64, f64)>;

/// One line of the log, `step variant n p sr cd ...`: (step, variant, pixels).
fn parse_line(line: &str) -> Option<(usize, usize, Pixels)> {
    let mut w = line.split_whitespace();
    let index: usize = w.next()?.parse().ok()?;
    let variant: usize = w.next()?.parse().ok()?;
    let count: usize = w.next()?.parse().ok()?;
    let mut pixels = Vec::with_capacity(count.min(1 << 20));
    for _ in 0..count {
        let p = w.next()?.parse().ok()?;
        let o = w.next()?.parse().ok()?;
        let l = w.next()?.parse().ok()?;
        pixels.push((p, o, l));
    }
    w.next().is_none().then_some((index, variant, pixels))
}

impl StepSink for StepLog {
    fn resume(&mut self, next: usize) -> Result<(), StudyError> {
        self.started = true;
        let Some(path) = self.path.clone() else {
            return Ok(());
        };
        let log = std::fs::File::open(&path)
            .map_err(|e| self.err(format!("cannot resume without the step log: {e}")))?;
        // the lines kept go to a new log beside the old one, which replaces it only when a
        // line was dropped (the steps after the checkpoint, which the run does again)
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let file = path.display().to_string();
        let werr = |e: std::io::Error| StudyError::Checkpoint {
            file: file.clone(),
            what: e.to_string(),
        };
        let tmp = tempfile::NamedTempFile::new_in(&dir).map_err(werr)?;
        let mut kept = std::io::BufWriter::new(tmp);
        let mut dropped = false;
        for (n, line) in std::io::BufReader::new(log).lines().enumerate() {
            let line = line.map_err(werr)?;
            let bad = || StudyError::Checkpoint {
                file: file.clone(),
                what: format!("line {}: expected 'step variant n p sr cd ...'", n + 1),
            };
            let (index, variant, pixels) = parse_line(&line).ok_or_else(bad)?;
            if variant >= self.records.len() {
                return Err(bad());
            }
            if index >= next {
                dropped = true; // after the checkpoint: the run does these again
                continue;
            }
            self.records[variant].push(StepRecord::new(index, &pixels));
            kept.write_all(line.as_bytes())
                .and_then(|_| kept.write_all(b"\n"))
                .map_err(werr)?;
        }
        if dropped {
            let tmp = kept.into_inner().map_err(|e| werr(e.into_error()))?;
            tmp.as_file().sync_all().map_err(werr)?;
            tmp.persist(&path).map_err(|e| werr(e.error))?;
        }
        Ok(())
    }

    fn step(&mut self, variant: usize, step: &TimeStep, glare: &StepGlare) {
        let pixels: Pixels = glare
            .pixels
            .iter()
            .zip(&glare.luminances)
            .map(|(&(p, o), &l)| (p as u32, o, l))
            .collect();
        if self.path.is_some() {
            let _ = write!(self.pending, "{} {variant} {}", step.index, pixels.len());
            for (p, o, l) in &pixels {
                let _ = write!(self.pending, " {p} {o:e} {l:e}");
            }
            self.pending.push('\n');
            if self.pending.len() >= FLUSH_BYTES && self.failed.is_none() {
                if let Err(e) = self.flush(false) {
                    self.failed = Some(e.to_string());
                }
            }
        }
        if let Some(r) = self.records.get_mut(variant) {
            r.push(StepRecord::new(step.index, &pixels));
        }
    }

    fn checkpoint(&mut self, _next: usize) -> Result<(), StudyError> {
        if let Some(e) = self.failed.take() {
            return Err(self.err(e));
        }
        self.flush(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_keeps_its_pixels_as_runs_and_its_sums_exactly() {
        let px = [
            (3u32, 1.5e-6, 4.0e4),
            (4, 2.5e-6, 5.0e4),
            (5, 1.0e-6, 3.5e4),
            (9, 3.0e-6, 6.0e4),
            (2, 1.0e-7, 3.1e4),
        ];
        let r = StepRecord::new(7, &px);
        assert_eq!(r.runs, vec![(3, 3), (9, 1), (2, 1)]);
        assert_eq!(r.pixels().collect::<Vec<_>>(), vec![3, 4, 5, 9, 2]);
        assert_eq!(r.len(), 5);
        // the sums of the pixels in their order, bit for bit
        assert_eq!(r.solid_angle(), px.iter().fold(0.0, |a, p| a + p.1));
        let corneal = px.iter().map(|p| p.1 * p.2).sum::<f64>() / rad_picture::WHITE_EFFICACY;
        assert_eq!(r.corneal(), corneal);
        assert_eq!(r.max_luminance(), 6.0e4);
        let empty = StepRecord::new(1, &[]);
        assert!(empty.is_empty());
        assert_eq!(empty.solid_angle().to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn log_lines_parse_back_and_bad_ones_are_refused() {
        assert_eq!(
            parse_line("12 0 2 5 1e-6 4e4 6 2e-6 5e4"),
            Some((12, 0, vec![(5, 1e-6, 4e4), (6, 2e-6, 5e4)]))
        );
        assert_eq!(parse_line("12 0 0"), Some((12, 0, vec![])));
        assert_eq!(parse_line("12 0 2 5 1e-6 4e4"), None);
        assert_eq!(parse_line("12 0 1 5 1e-6 4e4 7"), None);
        assert_eq!(parse_line("x 0 0"), None);
    }
}
