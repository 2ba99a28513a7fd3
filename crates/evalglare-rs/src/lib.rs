//! Glare source detection and glare metrics from HDR pictures, a drop-in for evalglare 3.06
//! (J. Wienold, Fraunhofer ISE / EPFL), plus the seed paper's reflected-glare metric.
//!
//! evalglare finds glare sources in a picture with a view (pixels brighter than a threshold,
//! merged within a search radius, optionally smoothed and with peaks split off) and reports
//! DGP, DGI, UGR, VCP, CGI and more. This crate repeats its algorithm step by step, in its
//! pixel order and precisions, so that its numbers and its source table agree with the
//! reference; see [`evaluate::evaluate`] for a run and [`options::parse`] for its command
//! line. [`reflected`] holds the solid angle over 30,000 cd/m2, corneal and retinal
//! irradiance and the ocular-hazard class of Ho et al. (2011), as a pure function for the
//! annual study.
//!
//! The reference is the evalglare 3.06 binary of pyradiance 1.3.1, a `-ffast-math` build:
//! where the last bit of a double decides (a source centre on a pixel edge), the arithmetic
//! follows its machine code, not its source. Known differences (see the README):
//!  * -vth and -vts views are sized with glibc's vector sine and cosine as in 3.06's binary
//!    ([`mvec`]); where libmvec cannot be linked, scalar ones stand in (last bits differ);
//!  * pictures smaller than 21 pixels: evalglare reads outside the picture to size its
//!    search radius; here the radius check reports "less than 1 pixel" instead;
//!  * a wide picture is not read beyond its width in the peak search (evalglare bounds x by
//!    the height there);
//!  * NaN or infinite pixel values, values that are not numbers, and -Q pictures that do not
//!    fit are refused with a message (3.06 prints nan, takes 0, or crashes).
//!
//! ```
//! use evalglare_rs::reflected::{ho_retinal, hazard_class, OcularHazard};
//! let (omega, _d_r, e_r) = ho_retinal(9.5e-3, 940.0);
//! assert_eq!(hazard_class(omega, e_r), OcularHazard::PotentialForAfterImage);
//! ```

// evalglare uses 3.1415927 and 3.14159265359 for pi in its formulas; the same truncated
// values are used here on purpose, and comparisons keep Radiance's written form.
#![allow(
    clippy::approx_constant,
    clippy::manual_range_contains,
    clippy::needless_range_loop
)]

pub mod evaluate;
pub mod frame;
pub mod geometry;
pub mod io;
pub mod metrics;
pub mod multi;
pub mod mvec;
pub mod options;
pub mod reflected;
pub mod stats;

pub use evaluate::{evaluate, EvalError, Input, OutPicture, Report};
pub use options::{parse, Command, Options};
pub use reflected::{reflected_glare, OcularHazard, ReflectedGeometry, ReflectedGlare};
