//! Radiance RGBE/XYZE pictures and views: header, pixels, EXR/PNG export, view rays and
//! pixel solid angles -- the ground every other crate of the workspace stands on.
//!
//! Reading and writing follow Radiance 6.0a's src/common (header.c, resolu.c, color.c,
//! image.c) to the byte: a picture read and written back is identical to what
//! Radiance's own tools write for the same pixels (resolution line `-Y %8d +X %8d`,
//! run-length coding from 17 pixels up, FORMAT= last).
//!
//! - [`picture`]: [`Picture`] (floats, standard top-row-first layout) and [`RawPicture`]
//!   (RGBE in file order); files of 1 MiB and more are memory-mapped.
//! - [`header`], [`resolution`], [`scanline`], [`color`]: the pieces of the format;
//!   [`luminance`] and [`WHITE_EFFICACY`] are defined here once for the workspace.
//! - [`view`]: [`View`] (every -vt type, options, VIEW= lines, viewray/viewloc) and
//!   [`pixel_solid_angle`].
//! - [`export`]: OpenEXR import/export, sRGB PNG export.
//! - [`getinfo`], [`pvalue`], [`compare`]: the getinfo, pvalue and radcompare tools
//!   (plus pfilt's -1 -r Gaussian reduction used before comparing renders).
//!
//! ```no_run
//! use rad_picture::{Picture, luminance};
//! let pic = Picture::read("scene.hdr".as_ref()).unwrap();
//! let centre = pic.get(pic.width / 2, pic.height / 2);
//! println!("{} cd/m2", luminance(centre) / pic.header.exposure);
//! ```

/// C printf number formats, shared by the workspace (kept here for crates that print
/// through `rad_picture::cfmt`).
pub use rad_cli::cfmt;
pub mod color;
pub mod compare;
pub mod error;
pub mod export;
pub mod getinfo;
pub mod header;
pub mod headerio;
pub mod picture;
pub mod pvalue;
pub mod resolution;
pub mod scanline;
pub mod view;
pub mod vwrays;

pub use color::{bright, float_to_rgbe, luminance, rgbe_to_float, RGB_TO_Y, WHITE_EFFICACY};
pub use error::{PictureError, ViewError};
pub use glam::DVec3;
pub use header::{Format, Header};
pub use picture::{Picture, RawPicture, MAX_PIXELS};
pub use resolution::Resolution;
pub use view::{pixel_solid_angle, pixel_solid_angles, View, ViewType};
