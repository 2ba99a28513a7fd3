//! The Perez all-weather sky of Radiance's gendaylit (6.0a) and the weather files that
//! drive it (EPW, TMY3 CSV, Radiance's .wea; epw2wea).
//!
//! The annual study calls this as a library: [`DaylitParams`] (gendaylit's command line
//! as values), [`DaylitParams::compute`] a [`Run`] whose [`PerezSky`] gives the renderer
//! [`PerezSky::sun_source`] and [`PerezSky::sky_function`] (a native `skybright` of
//! perezlum.cal), or prints [`PerezSky::to_rad_text`], the text gendaylit writes.
//! Solar position is gensky-rs's (gendaylit links the same sun.c as gensky).
//!
//! ```
//! use gendaylit_rs::DaylitParams;
//! use gensky_rs::Site;
//! // gendaylit 6 21 12 -a 40 -o 105 -m 105 -W 800 120
//! let p = DaylitParams::irradiance(6, 21, 12.0, Site::from_degrees(40.0, 105.0, 105.0), 800.0, 120.0);
//! let run = p.compute("gendaylit");
//! let sky = run.sky().expect("a sky");
//! let sun = sky.sun_source().expect("beam light at noon");
//! assert!(sun.direction.z > 0.9 && sun.radiance > 1e6);
//! assert!(sky.sky_function().brightness(glam::DVec3::Z) > 0.0);
//! ```

pub mod cli;
pub mod daylit;
pub mod epw2wea;
pub mod perez;
pub mod scan;
pub mod weather;

pub use daylit::{DaylitParams, End, InputForm, PerezSky, PerezSkyFunction, PerezSun, Run, When};
