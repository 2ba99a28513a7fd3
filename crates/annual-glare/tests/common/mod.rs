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
