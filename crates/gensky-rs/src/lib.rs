//! Solar position and CIE skies, byte-compatible with Radiance's gensky (6.0a, the
//! build in `../shared/tools/radiance-ref`).
//!
//! The annual glare study calls this as a library: build [`SkyParams`] (gensky's
//! command line as values), [`SkyParams::compute`] a [`Sky`], then either hand the
//! renderer [`Sky::sun_source`] and [`Sky::sky_function`] (a native `skybr` of
//! skybright.cal) or print [`Sky::to_rad_text`], the scene text gensky writes.
//!
//! The binary `gensky` (src/bin/gensky.rs over [`cli::run`]) prints what the reference
//! prints, character for character, refusals included; the golden tests hold 2,602
//! reference runs. Known, deliberate differences from the reference: a missing value
//! after an option (`gensky 3 21 12 -a`) and an unknown option longer than gensky's
//! 128-byte message buffer are refused with a `Use error` where gensky crashes (SIGSEGV);
//! NaN inputs may print `nan` where gensky prints `-nan` or the reverse; absurd
//! magnitudes (`-o 1e12` with `-y`) may differ in the last digits and never loop for
//! ever. The reference binary is a -ffast-math build; the arithmetic here follows its
//! machine code's order of operations, not the C source's (see `solar`).
//!
//! One addition, off by default: `-T turbidity` (and `-E elevation_m`) replace gensky's
//! altitude-only solar radiance by a sun attenuated by the air mass at the site's
//! pressure, with a Linke turbidity and the Earth-Sun distance ([`attenuation`],
//! [`SkyParams::attenuated_sun`]); gensky 6.0a refuses both letters as unknown options.
//!
//! ```
//! use gensky_rs::{SkyParams, Site};
//! let mut p = SkyParams::at(7, 4, 14.5);
//! p.site = Site::from_degrees(42.0, 89.0, 75.0);
//! let sky = p.compute().unwrap();
//! let sun = sky.sun_source().expect("the sun is up at 14:30 in July");
//! assert!(sun.direction.z > 0.5);
//! let zenith = sky.sky_function().brightness(glam::DVec3::Z);
//! assert!(zenith > 0.0);
//! let text = p.gensky_text().unwrap(); // what `gensky 7 4 14.5 +s -a 42 -o 89 -m 75` prints
//! assert!(text.contains("void brightfunc skyfunc\n2 skybr skybright.cal\n"));
//! ```

pub mod attenuation;
pub mod cli;
pub mod sky;
pub mod skybright;
pub mod solar;

pub use attenuation::AttenuatedSun;
pub use sky::{Brightness, Sky, SkyError, SkyParams, SkyType, SunPosition, SunSource};
pub use skybright::{SkyFunction, SkyFunctionError};
pub use solar::Site;
