//! Measured against simulated, closing the loop: the residual r = ln(observed /
//! predicted) (absolute differences where values cross zero), the candidate variable a
//! smooth correction in which explains most of it under cross-validation, the physical
//! form that fits it ([`forms`]: constant scale, power law, radial fall-off, Schlick's
//! Fresnel term, angle-dependent lobe width, air-mass extinction, time offset, spline),
//! repeated until nothing lowers the error on held-out rows ([`engine`]). Three front
//! ends feed the one engine: CSV tables ([`table`]), pictures ([`image`]) and measured
//! irradiance series against gensky-rs's sun ([`sun`], with the readers of
//! [`measured`]); the binary `rad-calibrate` (src/bin) is [`cli`] behind clap.
//!
//! `RAD_CALIBRATE_DEBUG=1` prints, per step, every candidate's cross-validated explained
//! fraction per form and the z scores of the one chosen, on standard error.
//!
//! ```
//! use rad_calibrate::engine::{calibrate, Candidate, Dataset, Options};
//! use rad_calibrate::forms::Units;
//! // observed = 1.5 predicted exactly: a constant scale of 1.5, nothing else.
//! let x: Vec<f64> = (0..200).map(|i| f64::from(i) / 200.0).collect();
//! let predicted: Vec<f64> = x.iter().map(|v| 10.0 + v).collect();
//! let observed: Vec<f64> = predicted.iter().map(|p| 1.5 * p).collect();
//! let data = Dataset {
//!     observed,
//!     predicted,
//!     candidates: vec![Candidate { name: "x".into(), values: x, units: Units::Plain }],
//! };
//! let cal = calibrate(&data, &Options::default()).unwrap();
//! assert_eq!(cal.report.effects[0].form, "constant_scale");
//! assert!((cal.report.effects[0].parameters["scale"] - 1.5).abs() < 1e-9);
//! ```

pub mod cli;
pub mod engine;
pub mod forms;
pub mod image;
pub mod measured;
pub mod plot;
pub mod residual;
pub mod sun;
pub mod table;
