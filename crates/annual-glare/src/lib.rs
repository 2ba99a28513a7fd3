//! The annual reflected-glare study of Jakubiec & Reinhart (2014), "Assessing disability
//! glare potential of reflections from new construction": for every time step of a year, the
//! solid angle of the pixels of a view that are brighter than a threshold (30,000 cd/m2),
//! accumulated in time (a day x time-of-day map, sr per step) and in space (hours per pixel).
//!
//! The year's time steps ([`schedule`]), the accumulation of per-step results
//! ([`accumulate`]), the study ([`study`]: the view traced once per scene variant, then
//! re-shaded with gensky-rs's sun and sky at every daylight step, rayon over steps and
//! rows), checkpoints ([`checkpoint`]), result files ([`output`]) and PNG maps ([`plot`]).
//! One accumulator per scene variant gives the remediation comparison.
//!
//! Only the pixels that can reach the threshold are shaded at a step: pixels that see the
//! sky are not counted (the paper measures reflections; `direct` counts them) and, at
//! -ab 0 with the sun the only source, [`fastpath`] bounds every pixel's luminance by its
//! material's lobe around its mirror direction and finds, over an index of those
//! directions, the few pixels whose bound reaches the threshold at the step's sun.
//! The tests check that this finds the same pixels as shading every pixel.
//!
//! A study of a scene from a view (the bin `annual-glare` does this plus the files):
//!
//! ```no_run
//! use annual_glare::study::{RunOptions, Study, StudyConfig};
//! let mut view = rad_picture::View::default();
//! for opt in [["-vp", "-15", "6.7", "8"], ["-vd", "15", "0", "-7"]] {
//!     let words: Vec<String> = opt.iter().map(|s| s.to_string()).collect();
//!     view.parse_option(&words).unwrap();
//! }
//! view.setup().unwrap();
//! let mut cfg = StudyConfig::new(view, 256, 256);             // 10 min, +s, 30,000 cd/m2
//! cfg.site = gensky_rs::Site::from_degrees(40.0, 105.0, 105.0); // gensky -a -o -m
//! let study = Study::new(cfg, &[vec!["pv_array.rad".into()]]).unwrap();
//! let result = study.run(&RunOptions::default()).unwrap();
//! println!("{} sr-h", result.maps[0].total_sr_hours());
//! ```
//!
//! The bookkeeping alone:
//!
//! ```
//! use annual_glare::{schedule::Schedule, accumulate::GlareMaps};
//! let year = Schedule::new(10).unwrap();          // every 10 minutes
//! let mut maps = GlareMaps::new(&year, 2, 1);      // a 2 x 1 pixel view
//! let step = year.steps().nth(7 * 6).unwrap();     // 07:00 on 1 January
//! maps.record(&step, [(0usize, 1.0e-3f64)]);       // pixel 0 over threshold, 1e-3 sr
//! assert!((maps.total_sr_hours() - 1.0e-3 / 6.0).abs() < 1e-12);
//! ```

pub mod accumulate;
pub mod app;
pub mod checkpoint;
pub mod fastpath;
pub mod groups;
pub mod hazard;
pub mod moment;
pub mod output;
pub mod plot;
pub mod products;
pub mod ranking;
pub mod report;
pub mod schedule;
pub mod steplog;
pub mod study;
pub mod studyfile;
pub mod visibility;
pub mod weather;
pub mod weather_year;

/// The seed paper's proposed disability-glare threshold for reflections, in cd/m2
/// (Jakubiec & Reinhart 2014, from spot measurements of PV reflections at the control tower).
pub const DISABILITY_GLARE_THRESHOLD: f64 = 30_000.0;
