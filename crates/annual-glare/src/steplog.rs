//! The per-step glare of a run, kept in memory for the study file's outputs (steps CSV,
//! monthly maps, covering plan) and appended to a log beside the checkpoint, so that a
//! resumed run has every step's pixels, not only the maps' sums.

use crate::schedule::TimeStep;
use crate::study::{StepGlare, StepSink, StudyError};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

/// One daylight step of one variant: the pixels over threshold (index, sr, cd/m2).
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    pub index: usize,
    pub pixels: Vec<(u32, f64, f64)>,
}

impl StepRecord {
    pub fn solid_angle(&self) -> f64 {
        self.pixels.iter().map(|p| p.1).sum()
    }
    /// Corneal irradiance (W/m2, eye facing the pixels), as [`StepGlare`].
    pub fn corneal(&self) -> f64 {
        self.pixels.iter().map(|p| p.1 * p.2).sum::<f64>() / rad_picture::WHITE_EFFICACY
    }
    pub fn max_luminance(&self) -> f64 {
        self.pixels.iter().map(|p| p.2).fold(0.0, f64::max)
    }
}

/// The log: records per variant, and the file they are appended to.
pub struct StepLog {
    pub records: Vec<Vec<StepRecord>>,
    path: Option<PathBuf>,
    pending: String,
    started: bool,
}

impl StepLog {
    /// A log of `variants` variants, written to `path` (None: memory only).
    pub fn new(variants: usize, path: Option<PathBuf>) -> StepLog {
        StepLog {
            records: vec![Vec::new(); variants],
            path,
            pending: String::new(),
            started: false,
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
}

impl StepSink for StepLog {
    fn resume(&mut self, next: usize) -> Result<(), StudyError> {
        self.started = true;
        let Some(path) = self.path.clone() else {
            return Ok(());
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|e| self.err(format!("cannot resume without the step log: {e}")))?;
        let mut kept = String::new();
        for (n, line) in text.lines().enumerate() {
            let bad = || {
                self.err(format!(
                    "line {}: expected 'step variant n p sr cd ...'",
                    n + 1
                ))
            };
            let w: Vec<&str> = line.split_whitespace().collect();
            if w.len() < 3 {
                return Err(bad());
            }
            let index: usize = w[0].parse().map_err(|_| bad())?;
            let variant: usize = w[1].parse().map_err(|_| bad())?;
            let count: usize = w[2].parse().map_err(|_| bad())?;
            if variant >= self.records.len() || w.len() != 3 + 3 * count {
                return Err(bad());
            }
            if index >= next {
                continue; // after the checkpoint: the run does these again
            }
            let mut pixels = Vec::with_capacity(count);
            for k in 0..count {
                let p = w[3 + 3 * k].parse().map_err(|_| bad())?;
                let o = w[4 + 3 * k].parse().map_err(|_| bad())?;
                let l = w[5 + 3 * k].parse().map_err(|_| bad())?;
                pixels.push((p, o, l));
            }
            self.records[variant].push(StepRecord { index, pixels });
            kept.push_str(line);
            kept.push('\n');
        }
        crate::checkpoint::write_atomic(&path, kept.as_bytes())
    }

    fn step(&mut self, variant: usize, step: &TimeStep, glare: &StepGlare) {
        let pixels: Vec<(u32, f64, f64)> = glare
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
        }
        if let Some(r) = self.records.get_mut(variant) {
            r.push(StepRecord {
                index: step.index,
                pixels,
            });
        }
    }

    fn checkpoint(&mut self, _next: usize) -> Result<(), StudyError> {
        self.start()?;
        let Some(path) = self.path.clone() else {
            return Ok(());
        };
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| self.err(e.to_string()))?;
        f.write_all(self.pending.as_bytes())
            .and_then(|_| f.sync_all())
            .map_err(|e| self.err(e.to_string()))?;
        self.pending.clear();
        Ok(())
    }
}
