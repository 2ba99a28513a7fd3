//! Resumable studies: the steps done and the maps so far, written atomically (a temporary
//! file in the same directory, then a rename) so a study killed mid-write leaves either
//! the previous checkpoint or the new one, never half of one.

use crate::accumulate::GlareMaps;
use crate::schedule::Schedule;
use crate::study::{StudyConfig, StudyError};
use std::path::Path;

const MAGIC: &str = "annual-glare checkpoint 1";

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    write_atomic_with(path, &mut |w| w.write_all(bytes))
}

/// Write to `path` atomically what `write` puts into the file (buffered): a temporary
/// file in the same directory, synced, then renamed over `path`. What is large is
/// streamed into it rather than held in memory.
pub fn write_atomic_with(
    path: &Path,
    write: &mut dyn FnMut(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), StudyError> {
    let file = path.display().to_string();
    let werr = |e: std::io::Error| StudyError::Write {
        file: file.clone(),
        what: e.to_string(),
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut out = std::io::BufWriter::new(tempfile::NamedTempFile::new_in(dir).map_err(werr)?);
    write(&mut out).map_err(werr)?;
    let tmp = out.into_inner().map_err(|e| werr(e.into_error()))?;
    tmp.as_file().sync_all().map_err(werr)?;
    tmp.persist(path).map_err(|e| werr(e.error))?;
    Ok(())
}

/// Write a checkpoint: the study fingerprint, the index of the next step to do, the maps.
pub fn write(
    path: &Path,
    fingerprint: &str,
    next_step: usize,
    maps: &[GlareMaps],
) -> Result<(), StudyError> {
    // the maps streamed into the file (not held as one text: 64 MB a 4000 x 4000 map)
    let head = format!(
        "{MAGIC}\n{fingerprint}\nnext {next_step}\nvariants {}\n",
        maps.len()
    );
    write_atomic_with(path, &mut |out| {
        out.write_all(head.as_bytes())?;
        for m in maps {
            m.write_to(out)?;
        }
        Ok(())
    })
}

/// Read a checkpoint of this study: (next step, maps). A checkpoint of another study
/// (other view, site, scenes...) is refused rather than silently mixed in.
pub fn read(
    path: &Path,
    fingerprint: &str,
    sched: &Schedule,
    cfg: &StudyConfig,
) -> Result<(usize, Vec<GlareMaps>), StudyError> {
    let file = path.display().to_string();
    let err = |line: usize, what: String| StudyError::Checkpoint {
        file: format!("{file}:{line}"),
        what,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(0, e.to_string()))?;
    let mut lines = text.lines();
    if lines.next() != Some(MAGIC) {
        return Err(err(1, format!("expected '{MAGIC}'")));
    }
    if lines.next() != Some(fingerprint) {
        return Err(err(
            2,
            "written by a different study (view, site, step, threshold or scenes differ)".into(),
        ));
    }
    let field = |l: Option<&str>, key: &str, line: usize| -> Result<usize, StudyError> {
        l.and_then(|l| l.strip_prefix(key))
            .and_then(|v| v.trim().parse().ok())
            .ok_or_else(|| err(line, format!("expected '{key} N'")))
    };
    let next = field(lines.next(), "next", 3)?;
    let n = field(lines.next(), "variants", 4)?;
    if n > 64 {
        return Err(err(4, format!("{n} variants (at most 64)")));
    }
    let mut maps = Vec::with_capacity(n);
    for _ in 0..n {
        let mut m = GlareMaps::new(sched, cfg.width, cfg.height);
        m.read_text(&mut lines).map_err(|w| err(0, w))?;
        maps.push(m);
    }
    Ok((next, maps))
}
