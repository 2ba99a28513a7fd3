//! Helpers the annual-glare test files share.
#![allow(dead_code)]

use annual_glare::schedule::{Schedule, TimeStep};

pub fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// The schedule's step at a gensky month, day and hour.
pub fn step_at(s: &Schedule, month: u32, day: u32, hour: f64) -> TimeStep {
    let doy = annual_glare::schedule::MONTH_DAYS[..month as usize - 1]
        .iter()
        .sum::<u32>()
        + day
        - 1;
    let k = (hour * 60.0 / f64::from(s.step_minutes())).round() as usize;
    let st = s
        .step(doy as usize * s.steps_per_day() as usize + k)
        .unwrap();
    assert_eq!((st.month, st.day), (month, day));
    assert!((st.hour - hour).abs() < 1e-6, "{} {hour}", st.hour);
    st
}

/// The value of `key` in a golden's .cmd file.
pub fn golden_field(cmd: &str, key: &str) -> String {
    cmd.lines()
        .find_map(|l| l.strip_prefix(key))
        .unwrap_or_else(|| panic!("no {key}"))
        .trim()
        .to_string()
}

/// A result file's bytes with the run's own timings masked (trace and wall seconds in
/// summary.txt and summary.json, the wall time in report.html) and, with `command`, its
/// command line too (summary.txt's first line, summary.json's "command"): what a merge of
/// shards, or a view of a run of several, cannot repeat of a run of its own.
pub fn masked(p: &std::path::Path, command: bool) -> Vec<u8> {
    let b = std::fs::read(p).unwrap();
    let Ok(t) = String::from_utf8(b.clone()) else {
        return b;
    };
    t.lines()
        .map(|l| {
            if l.starts_with("trace_seconds\t")
                || l.starts_with("wall_seconds\t")
                || l.contains("\"wall_seconds\"")
                || (command && (l.starts_with("annual-glare ") || l.contains("\"command\"")))
            {
                "(run)".to_string()
            } else if let Some(i) = l.find("Wall time ") {
                format!("{}(timing)", &l[..i])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        .into_bytes()
}

/// The names of the files in `dir`, sorted.
pub fn file_names(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
