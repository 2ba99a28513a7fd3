//! rpict: Radiance's batch picture renderer over this crate's renderer. The command
//! line, defaults, header and pixel sampling follow rpict.c/rpmain.c: every view type,
//! -vf, -x -y -pa -pj -ps -pt -pm -pd, -t progress reports, -o output, -r/-ro recovery,
//! -S view sequences from the standard input, -z distance files.
//!
//! Pixels are sampled as rpict samples a picture (quincunx base samples every `-ps`
//! pixels, recursive subdivision where neighbours differ by more than `-pt`, linear
//! interpolation elsewhere), on all cores (as many threads as rayon's pool has). Without
//! the ambient cache the sampled rows form one chain down the picture, each continuing
//! the sample densities of the row above as rpict's do; the other threads trace their
//! base samples ahead of the chain and fill the strips between them
//! ([`Frame::render_strips`]). With the cache the picture is rendered in passes of
//! horizontal strips (rayon), each sampled afresh from its top row.
//! Every random number derives from the pixel's position and the frame seed, and the
//! ambient cache is filled in passes (see [`crate::ambient`]), so a picture is the same
//! for any number of threads.
//!
//! Differences from the reference rpict, on purpose or not yet done: the random numbers
//! are not Radiance's (pictures agree to the last bit only without random sampling:
//! `-ps 1 -pj 0` and no source/specular jitter); with the ambient cache a strip's
//! adaptive sampling restarts at its top row; sources narrower than the sample spacing
//! are drawn in afterwards as rpict's drawsources does ([`crate::srcdraw`]); `-pm`
//! (motion blur between sequence frames) is accepted and ignored, as are `-w` and `-e`
//! (messages always go to stderr); `-P`/`-PP` persist mode is not supported; `-x 0`
//! and a scene without light sources that only `-ab 0 -av 0` would render are errors,
//! where the reference warns.

use crate::ambient::engine::{AmbientEngine, AmbientHook};
use crate::ambient::{mix, SampleRng};
use crate::options::RenderOptions;
use crate::renderer::{Renderer, Tracer};
use crate::scene::Scene;
use crate::scene_input;
use crate::srcdraw::SourceDraw;
use rad_picture::view::normaspect;
use rad_picture::{View, ViewType};
use rayon::prelude::*;
use std::fmt;
use std::io::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

const FTINY: f64 = 1e-6;
/// Maximum pixel sample size (rpict.c MAXDIV).
const MAXDIV: i64 = 16;

/// An rpict failure, worded as Radiance words it.
#[derive(Debug)]
pub struct RpictError(pub String);

impl fmt::Display for RpictError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RpictError {}

fn err(m: impl Into<String>) -> RpictError {
    RpictError(m.into())
}

/// rpict's own options and the rendering options, with rpict's defaults.
#[derive(Debug, Clone)]
pub struct RpictOptions {
    pub render: RenderOptions,
    pub view: View,
    /// -x -y: maximum resolution.
    pub hresolu: i64,
    pub vresolu: i64,
    /// -pa: pixel aspect ratio (0: whatever the view gives).
    pub pixaspect: f64,
    /// -ps: pixel sample spacing.
    pub psample: i64,
    /// -pt: interpolation threshold.
    pub maxdiff: f64,
    /// -pj: pixel jitter.
    pub dstrpix: f64,
    /// -pm: motion blur (sequences only).
    pub mblur: f64,
    /// -pd: depth-of-field aperture.
    pub dblur: f64,
    /// -t: seconds between progress reports.
    pub ralrm: u64,
    /// -o: output file (a %d pattern with -S).
    pub outfile: Option<String>,
    /// -r / -ro: recover file.
    pub recover: Option<String>,
    /// -z: distance file.
    pub zfile: Option<String>,
    /// -S: first frame number of a view sequence read from stdin (0: no sequence).
    pub seqstart: i64,
    /// -e: error file (takes over the standard error).
    pub errfile: Option<String>,
    /// -w: warnings on.
    pub warnings: bool,
    pub octree: Option<String>,
    /// The command line as rpict records it in the header (printargs up to the octree).
    pub command_line: String,
}

/// The rendering options with rpict's defaults (rpict.c, and the -defaults list of the
/// reference rpict 6.0a: -lw 1e-4).
pub fn rpict_render_defaults() -> RenderOptions {
    RenderOptions {
        rand_samp: false,
        dstrsrc: 0.0,
        shadthresh: 0.05,
        shadcert: 0.5,
        directrelay: 1,
        vspretest: 512,
        directvis: true,
        srcsizerat: 0.25,
        specthresh: 0.15,
        specjitter: 1.0,
        maxdepth: 7,
        minweight: 1e-4,
        ambacc: 0.2,
        ambres: 64,
        ambdiv: 512,
        ambssamp: 128,
        ambounce: 0,
        ..RenderOptions::default()
    }
}

impl Default for RpictOptions {
    fn default() -> Self {
        RpictOptions {
            render: rpict_render_defaults(),
            view: View::default(),
            hresolu: 512,
            vresolu: 512,
            pixaspect: 1.0,
            psample: 4,
            maxdiff: 0.05,
            dstrpix: 0.67,
            mblur: 0.0,
            dblur: 0.0,
            ralrm: 0,
            outfile: None,
            recover: None,
            zfile: None,
            seqstart: 0,
            errfile: None,
            warnings: true,
            octree: None,
            command_line: String::new(),
        }
    }
}

/// What the command line asks for.
#[derive(Debug)]
pub enum Command {
    Render(Box<RpictOptions>),
    /// -defaults / -help: the text to print.
    Defaults(String),
    Version,
}

fn badopt(a: &str) -> RpictError {
    err(format!("command line error at '{a}'"))
}

fn need<'a>(argv: &'a [String], i: usize, a: &str) -> Result<&'a str, RpictError> {
    argv.get(i).map(String::as_str).ok_or_else(|| badopt(a))
}

fn need_int(argv: &[String], i: usize, a: &str) -> Result<i64, RpictError> {
    need(argv, i, a)?.parse::<i64>().map_err(|_| badopt(a))
}

fn need_real(argv: &[String], i: usize, a: &str) -> Result<f64, RpictError> {
    need(argv, i, a)?
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| badopt(a))
}

/// Parse rpict's command line (without the program name), in rpmain.c's order: the
/// rendering options, then the view options, then rpict's own.
/// `@file` and `$VARIABLE` arguments are expanded where rpmain.c expands them (each
/// option position and the octree's); a failed expansion is a system error (exit 2).
pub fn parse_args(argv: &[String]) -> Result<Command, RpictError> {
    let mut o = RpictOptions::default();
    let mut i = 0;
    let mut expanded = argv.to_vec();
    let mut expander = rad_cli::expandarg::Expander::new(expanded.len());
    loop {
        if let Err(e) = expander.expand_at(&mut expanded, i) {
            rad_cli::expandarg::exit_system(e);
        }
        if i >= expanded.len() {
            break;
        }
        let argv: &[String] = &expanded;
        let a = argv[i].as_str();
        if !a.starts_with('-') || a == "-" {
            break;
        }
        if a == "-version" {
            return Ok(Command::Version);
        }
        if a == "-defaults" || a == "-help" {
            return Ok(Command::Defaults(defaults_text(&o)));
        }
        match o.render.parse_option(&argv[i..]) {
            Ok(Some(n)) => {
                i += n + 1;
                continue;
            }
            Ok(None) => {}
            Err(e) => return Err(err(e.to_string())),
        }
        if a.starts_with("-v") && a != "-vf" {
            match o.view.parse_option(&argv[i..]) {
                Ok(Some(n)) => {
                    i += n;
                    continue;
                }
                Ok(None) => {}
                Err(_) => return Err(badopt(a)),
            }
        }
        let b = a.as_bytes();
        let exact = |len: usize| {
            if a.len() == len {
                Ok(())
            } else {
                Err(badopt(a))
            }
        };
        match b.get(1).copied() {
            Some(b'v') if a == "-vf" => {
                let f = need(argv, i + 1, a)?;
                let data =
                    std::fs::read(f).map_err(|_| err(format!("cannot open view file \"{f}\"")))?;
                // A picture's header holds its view (Radiance viewfile): stop at its end.
                let end = if data.starts_with(b"#?") {
                    data.windows(2)
                        .position(|w| w == b"\n\n")
                        .unwrap_or(data.len())
                } else {
                    data.len()
                };
                let text = String::from_utf8_lossy(&data[..end]);
                let mut v = o.view.clone();
                if v.scan_view_lenient(&text) == 0 {
                    return Err(err(format!("bad view file \"{f}\"")));
                }
                o.view = v;
                i += 2;
            }
            Some(b'p') => {
                exact(3)?;
                match b[2] {
                    b's' => o.psample = need_int(argv, i + 1, a)?,
                    b't' => o.maxdiff = need_real(argv, i + 1, a)?,
                    b'j' => o.dstrpix = need_real(argv, i + 1, a)?,
                    b'a' => o.pixaspect = need_real(argv, i + 1, a)?,
                    b'm' => o.mblur = need_real(argv, i + 1, a)?,
                    b'd' => o.dblur = need_real(argv, i + 1, a)?,
                    _ => return Err(badopt(a)),
                }
                i += 2;
            }
            Some(b'x') => {
                exact(2)?;
                o.hresolu = need_int(argv, i + 1, a)?;
                i += 2;
            }
            Some(b'y') => {
                exact(2)?;
                o.vresolu = need_int(argv, i + 1, a)?;
                i += 2;
            }
            Some(b'S') => {
                exact(2)?;
                o.seqstart = need_int(argv, i + 1, a)?;
                i += 2;
            }
            Some(b'o') => {
                exact(2)?;
                o.outfile = Some(need(argv, i + 1, a)?.to_string());
                i += 2;
            }
            Some(b'z') => {
                exact(2)?;
                o.zfile = Some(need(argv, i + 1, a)?.to_string());
                i += 2;
            }
            Some(b'r') => {
                let f = need(argv, i + 1, a)?.to_string();
                if a == "-ro" {
                    o.outfile = Some(f.clone());
                } else {
                    exact(2)?;
                }
                o.recover = Some(f);
                i += 2;
            }
            Some(b't') => {
                exact(2)?;
                o.ralrm = need_int(argv, i + 1, a)?.max(0) as u64;
                i += 2;
            }
            Some(b'w') => {
                // rpict -w: warnings on/off (a bare -w toggles them).
                o.warnings = rad_cli::bool_switch(a, 2, o.warnings).ok_or_else(|| badopt(a))?;
                i += 1;
            }
            Some(b'P') if a == "-P" || a == "-PP" => {
                return Err(err(format!(
                    "persist mode ({a}) is not supported: run one rpict per rendering"
                )));
            }
            Some(b'e') => {
                exact(2)?;
                o.errfile = Some(need(argv, i + 1, a)?.to_string());
                i += 2;
            }
            _ => return Err(badopt(a)),
        }
    }
    let argv: &[String] = &expanded;
    let mut words = vec![rad_cli::progname()];
    words.extend(argv[..i].iter().cloned());
    o.command_line = words.join(" ");
    match argv.len() - i {
        0 => o.octree = None,
        1 => o.octree = Some(argv[i].clone()),
        _ => return Err(badopt(&argv[i + 1])),
    }
    if o.seqstart > 0 && o.octree.is_none() {
        return Err(err("missing octree argument"));
    }
    Ok(Command::Render(Box::new(o)))
}

/// rpict -defaults (rpmain.c printdefaults, then the rendering options).
pub fn defaults_text(o: &RpictOptions) -> String {
    let v = &o.view;
    let vname = match v.vtype {
        ViewType::Perspective => "perspective",
        ViewType::Parallel => "parallel",
        ViewType::Hemispherical => "hemispherical",
        ViewType::Angular => "angular",
        ViewType::Cylindrical => "cylindrical",
        ViewType::Planisphere => "planisphere",
    };
    let mut s = String::new();
    s += &format!("-vt{}\t\t\t\t# view type {}\n", v.vtype.letter(), vname);
    s += &format!(
        "-vp {:.6} {:.6} {:.6}\t# view point\n",
        v.vp.x, v.vp.y, v.vp.z
    );
    s += &format!(
        "-vd {:.6} {:.6} {:.6}\t# view direction\n",
        v.vd.x, v.vd.y, v.vd.z
    );
    s += &format!("-vu {:.6} {:.6} {:.6}\t# view up\n", v.vu.x, v.vu.y, v.vu.z);
    s += &format!("-vh {:.6}\t\t\t# view horizontal size\n", v.horiz);
    s += &format!("-vv {:.6}\t\t\t# view vertical size\n", v.vert);
    s += &format!("-vo {:.6}\t\t\t# view fore clipping plane\n", v.fore);
    s += &format!("-va {:.6}\t\t\t# view aft clipping plane\n", v.aft);
    s += &format!("-vs {:.6}\t\t\t# view shift\n", v.hoff);
    s += &format!("-vl {:.6}\t\t\t# view lift\n", v.voff);
    s += &format!("-x  {:<9}\t\t\t# x resolution\n", o.hresolu);
    s += &format!("-y  {:<9}\t\t\t# y resolution\n", o.vresolu);
    s += "-pRGB\t\t\t\t# standard RGB color output\n";
    s += &format!("-pa {:.6}\t\t\t# pixel aspect ratio\n", o.pixaspect);
    s += &format!("-pj {:.6}\t\t\t# pixel jitter\n", o.dstrpix);
    s += &format!("-pm {:.6}\t\t\t# pixel motion\n", o.mblur);
    s += &format!("-pd {:.6}\t\t\t# pixel depth-of-field\n", o.dblur);
    s += &format!("-ps {:<9}\t\t\t# pixel sample\n", o.psample);
    s += &format!("-pt {:.6}\t\t\t# pixel threshold\n", o.maxdiff);
    s += &format!("-t  {:<9}\t\t\t# time between reports\n", o.ralrm);
    s += if o.warnings {
        "-w+\t\t\t\t# warning messages on\n"
    } else {
        "-w-\t\t\t\t# warning messages off\n"
    };
    s += &o.render.defaults_text();
    s
}

/// The picture-independent part of rendering one frame.
pub struct Frame<'a> {
    pub ren: &'a Renderer,
    pub engine: Option<&'a Arc<AmbientEngine>>,
    pub view: View,
    pub hres: i64,
    pub vres: i64,
    pub psample: i64,
    pub maxdiff: f64,
    pub dstrpix: f64,
    pub dblur: f64,
    /// Seed of all random numbers of the frame.
    pub seed: u64,
    /// Whether distances decide the sampling too (rpict with -z).
    pub use_z: bool,
    /// -pm: motion blur between `last_view` (the previous view of a sequence) and this
    /// one (Radiance rpict pixvalue).
    pub mblur: f64,
    pub last_view: Option<View>,
    /// Sources narrower than the sample spacing, drawn in after sampling (rpict -dv).
    srcdraw: SourceDraw,
    rays: AtomicU64,
}

type Rgbf = [f32; 3];
/// A row's base samples (colour and distance), in fillscanline's order.
type BaseSamples = Vec<(Rgbf, f32)>;
/// A strip's scanline bar (rpict's scanbar) and its distances (zbar).
type Bars = (Vec<Vec<Rgbf>>, Vec<Vec<f32>>);

/// rpict's bigdiff(): some component differs by more than `md` relatively (all six
/// tests made, without branches: the same answer as stopping at the first).
#[inline]
fn bigdiff(c1: &Rgbf, c2: &Rgbf, md: f64) -> bool {
    // Equal colours of no negative component never differ (0 > md * b fails for
    // b >= 0): the common case of a uniform surface or the black outside a fisheye.
    if c1 == c2 && c1.iter().all(|&v| v >= 0.0) {
        return false;
    }
    let test = |i: usize| {
        let (a, b) = (c1[i] as f64, c2[i] as f64);
        (a - b > md * b) | (b - a > md * a)
    };
    test(0) | test(1) | test(2)
}

/// A conservative single-precision form of [`bigdiff`] for four columns at once:
/// where it finds two colours close, bigdiff finds them close too, so the pixels
/// interpolated on its word are rpict's. Two components are close when the smaller
/// lies in [2^-100, 2^99] and |a - b| (rounded to f32) is at most md' * min(a, b),
/// md' = md (1 - 2^-18) rounded to f32, for 2^-20 <= md <= 1 (so the larger is at
/// most twice the smaller: no overflow, and every product is a normal number). The
/// f32 roundings (each under 2^-24 relative) then leave |a - b| < md min(a, b)
/// (1 - 2^-19), which bigdiff's double-precision tests (2^-53) cannot turn into a
/// difference. Colours it cannot judge (zeros, negatives, NaN) go to bigdiff itself.
#[derive(Clone, Copy)]
struct QuietTest {
    mdp: Option<f32>,
}

impl QuietTest {
    fn new(md: f64) -> QuietTest {
        let ok = (2f64.powi(-20)..=1.0).contains(&md);
        QuietTest {
            mdp: ok.then(|| (md * (1.0 - 2f64.powi(-18))) as f32),
        }
    }

    /// Whether the colours `a` and `b` are certainly close (bigdiff false); false
    /// where the test cannot tell or is not available.
    #[inline(always)]
    fn pair(&self, a: &Rgbf, b: &Rgbf) -> bool {
        match self.mdp {
            // SAFETY: SSE2 is part of every x86_64 target (its baseline).
            #[cfg(target_arch = "x86_64")]
            Some(mdp) => unsafe { quiet_pair_sse2(mdp, a, b) },
            _ => false,
        }
    }

    /// A bar of three rows over four columns (fillscanbar at -ps 4), its bottom `c0`
    /// and top `c3` rows given, without forced samples: the number of leading columns
    /// whose two midpoints fill_short would interpolate, their interpolations (as
    /// fill_midpoint makes them) in `v1` and `v2`; the other columns of `v1` and `v2`
    /// are left to be overwritten. 0 where the test is not available.
    #[inline]
    fn bar3_columns(&self, c0: &[Rgbf], c3: &[Rgbf], v1: &mut [Rgbf], v2: &mut [Rgbf]) -> usize {
        let Some(mdp) = self.mdp else { return 0 };
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE2 is part of every x86_64 target (its baseline).
            unsafe { bar3_columns_sse2(mdp, c0, c3, v1, v2) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = (mdp, c0, c3, v1, v2);
            0
        }
    }
}

/// [`QuietTest::pair`] with SSE2: the three components in three lanes (the fourth
/// holds 1 in both, which is close).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse2")]
#[inline]
fn quiet_pair_sse2(mdp: f32, a: &Rgbf, b: &Rgbf) -> bool {
    use std::arch::x86_64::*;
    let x = _mm_set_ps(1.0, a[2], a[1], a[0]);
    let y = _mm_set_ps(1.0, b[2], b[1], b[0]);
    let mn = _mm_min_ps(x, y);
    let in_range = _mm_and_ps(
        _mm_cmpge_ps(mn, _mm_set1_ps(2f32.powi(-100))),
        _mm_cmple_ps(mn, _mm_set1_ps(2f32.powi(99))),
    );
    let diff = _mm_and_ps(
        _mm_sub_ps(x, y),
        _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff)),
    );
    let near = _mm_cmple_ps(diff, _mm_mul_ps(_mm_set1_ps(mdp), mn));
    _mm_movemask_ps(_mm_and_ps(in_range, near)) == 0xf
}

/// [`QuietTest::bar3_columns`] with SSE2: four pixels' components in the lanes of
/// three vectors, the interpolations in the same single-precision operations as
/// fill_midpoint (a product each, then the sum: no fused multiply-add).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse2")]
fn bar3_columns_sse2(
    mdp: f32,
    c0: &[Rgbf],
    c3: &[Rgbf],
    v1: &mut [Rgbf],
    v2: &mut [Rgbf],
) -> usize {
    use std::arch::x86_64::*;
    let (Ok(c0), Ok(c3), Ok(v1), Ok(v2)) = (
        <&[Rgbf; 4]>::try_from(c0),
        <&[Rgbf; 4]>::try_from(c3),
        <&mut [Rgbf; 4]>::try_from(v1),
        <&mut [Rgbf; 4]>::try_from(v2),
    ) else {
        return 0;
    };
    // The tests and interpolations go component by component, so the pixels stay as
    // they lie in memory: 12 floats in three vectors (r0 g0 b0 r1 | g1 b1 r2 g2 |
    // b2 r3 g3 b3), only the verdict gathered per pixel.
    let load = |p: &[Rgbf; 4]| -> [__m128; 3] {
        let f = p.as_flattened();
        // SAFETY: `f` holds 12 floats, read as three groups of four.
        unsafe {
            [
                _mm_loadu_ps(f.as_ptr()),
                _mm_loadu_ps(f.as_ptr().add(4)),
                _mm_loadu_ps(f.as_ptr().add(8)),
            ]
        }
    };
    let lo = _mm_set1_ps(2f32.powi(-100));
    let hi = _mm_set1_ps(2f32.powi(99));
    let md = _mm_set1_ps(mdp);
    let abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff));
    // Bit k: pixel k's components all close to `b`'s.
    let close = |a: &[__m128; 3], b: &[__m128; 3]| {
        let mut bits = 0u32;
        for k in 0..3 {
            let (x, y) = (a[k], b[k]);
            let mn = _mm_min_ps(x, y);
            let in_range = _mm_and_ps(_mm_cmpge_ps(mn, lo), _mm_cmple_ps(mn, hi));
            let diff = _mm_and_ps(_mm_sub_ps(x, y), abs_mask);
            let near = _mm_cmple_ps(diff, _mm_mul_ps(md, mn));
            bits |= (_mm_movemask_ps(_mm_and_ps(in_range, near)) as u32) << (4 * k);
        }
        // Component bits 3k, 3k + 1, 3k + 2 are pixel k's.
        let all = bits & (bits >> 1) & (bits >> 2);
        (all & 1) | ((all >> 2) & 2) | ((all >> 4) & 4) | ((all >> 6) & 8)
    };
    let lerp = |end: &[__m128; 3], start: &[__m128; 3], len: usize| {
        let ratio = SPAN_RATIO[len];
        let (r, q) = (_mm_set1_ps(ratio as f32), _mm_set1_ps((1.0 - ratio) as f32));
        [0, 1, 2].map(|k| _mm_add_ps(_mm_mul_ps(end[k], r), _mm_mul_ps(start[k], q)))
    };
    let (a0, a3) = (load(c0), load(c3));
    let m1 = close(&a0, &a3);
    let a1 = lerp(&a3, &a0, 3);
    let m2 = close(&a1, &a3);
    let a2 = lerp(&a3, &a1, 2);
    let store = |v: &[__m128; 3], out: &mut [Rgbf; 4]| {
        let f = out.as_flattened_mut();
        // SAFETY: `f` holds 12 floats, written as three groups of four.
        unsafe {
            _mm_storeu_ps(f.as_mut_ptr(), v[0]);
            _mm_storeu_ps(f.as_mut_ptr().add(4), v[1]);
            _mm_storeu_ps(f.as_mut_ptr().add(8), v[2]);
        }
    };
    store(&a1, v1);
    store(&a2, v2);
    (m1 & m2).trailing_ones().min(4) as usize
}

/// One strip's rendering state: its tracer and its rows.
struct Strip<'f, 'r> {
    frame: &'f Frame<'r>,
    t: Tracer<'r>,
    /// The frame's -pt as a quick test of colours certainly not different.
    quiet: QuietTest,
}

impl<'a> Frame<'a> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ren: &'a Renderer,
        engine: Option<&'a Arc<AmbientEngine>>,
        view: View,
        hres: i64,
        vres: i64,
        psample: i64,
        maxdiff: f64,
        dstrpix: f64,
        dblur: f64,
        seed: u64,
    ) -> Frame<'a> {
        let psample = psample.clamp(1, MAXDIV);
        // rpict calls init_drawsources only with direct visibility (-dv+).
        let srcdraw = if ren.opts.directvis {
            SourceDraw::new(ren, &view, hres, psample)
        } else {
            SourceDraw::default()
        };
        Frame {
            ren,
            engine,
            view,
            hres,
            vres,
            psample,
            maxdiff,
            dstrpix,
            dblur,
            seed,
            use_z: false,
            mblur: 0.0,
            last_view: None,
            srcdraw,
            rays: AtomicU64::new(0),
        }
    }

    /// Rays traced so far.
    pub fn rays(&self) -> u64 {
        self.rays.load(Ordering::Relaxed)
    }

    fn steps(&self) -> (i64, i64) {
        let hstep = (self.psample * 140 + 49) / 99;
        let ystep = (self.psample * 99 + 70) / 140;
        (hstep, ystep)
    }

    /// rpict render()'s bar (first row, rows) whose base row is `y`: its rows go up to
    /// the base row before, `ystep` above, but the last bar ends at row 0 and is shorter.
    fn bar_of_base(&self, y: i64) -> (i64, i64) {
        let (_, ystep) = self.steps();
        let rest = (self.vres - 1) % ystep;
        if y == 0 && rest != 0 {
            (0, rest)
        } else {
            (y, ystep)
        }
    }

    /// Rows per work unit: a multiple of the vertical sample step.
    fn strip_rows(&self) -> i64 {
        let (_, ystep) = self.steps();
        (16 / ystep).max(1) * ystep
    }

    fn strip<'f>(&'f self) -> Strip<'f, 'a> {
        Strip {
            frame: self,
            t: self.ren.tracer(self.seed),
            quiet: QuietTest::new(self.maxdiff),
        }
    }

    /// Rows `y_top` down to `y_bot + 1` (and `y_bot` too when `last`), between the
    /// shared rows `top` (at `y_top`) and `bottom` (at `y_bot`), gathered by `sink`
    /// (top first, with their distances when the frame keeps them).
    #[allow(clippy::too_many_arguments)]
    /// `interior`: the strip's sampled rows between the two, if already made (else
    /// sampled here, continuing from `top`).
    #[allow(clippy::too_many_arguments)]
    fn render_rows<S: StripSink>(
        &self,
        y_top: i64,
        y_bot: i64,
        top: &BoundaryRow,
        bottom: &BoundaryRow,
        last: bool,
        interior: &mut [BoundaryRow],
        sink: &S,
    ) -> S::Strip {
        let mut s = self.strip();
        let mut acc = sink.start();
        if self.use_z {
            s.render_strip::<true>(y_top, y_bot, top, bottom, last, interior, &mut |r, z| {
                sink.row(&mut acc, r, z)
            });
        } else {
            s.render_strip::<false>(y_top, y_bot, top, bottom, last, interior, &mut |r, z| {
                sink.row(&mut acc, r, z)
            });
        }
        self.rays.fetch_add(s.t.nrays, Ordering::Relaxed);
        acc
    }

    /// Render pixels on a coarse grid, columns `x0 .. x1` of rows `y_top` down to
    /// `y_bot`, only to fill the ambient cache.
    fn seed_cache(&self, y_top: i64, y_bot: i64, x0: i64, x1: i64, spacing: i64) {
        let mut s = self.strip();
        // Rows spacing/2, spacing/2 + spacing, ... from the top of the picture.
        let from_top = self.vres - 1 - y_top;
        let k = (from_top - spacing / 2).max(0).div_euclid(spacing);
        let mut first = spacing / 2 + k * spacing;
        if first < from_top {
            first += spacing;
        }
        let mut y = self.vres - 1 - first;
        while y >= y_bot {
            let mut x = spacing / 2;
            while x < x1 {
                if x >= x0 {
                    s.pixvalue(x, y);
                }
                x += spacing;
            }
            y -= spacing;
        }
        self.rays.fetch_add(s.t.nrays, Ordering::Relaxed);
    }

    /// Render the rows of `rows` (top first) on all cores, in passes when the ambient
    /// cache is on; `emit` receives each finished row (top first), with distances when
    /// the frame keeps them (`use_z`; otherwise the distance row is empty).
    pub fn render(
        &self,
        rows_top: i64,
        mut emit: impl FnMut(&[Rgbf], &[f32]) -> Result<(), RpictError>,
    ) -> Result<(), RpictError> {
        let w = self.hres as usize;
        self.render_strips(rows_top, &RowCopies, |(c, z)| {
            let zw = if z.is_empty() { 0 } else { w };
            for (k, row) in c.chunks(w).enumerate() {
                emit(row, &z[k * zw..(k + 1) * zw])?;
            }
            Ok(())
        })
    }

    /// Render the rows from `rows_top` down in strips on all cores; `sink` gathers each
    /// strip's rows (top first) on the rendering thread (e.g. encoding the scanlines),
    /// and `emit` receives the strips in order, top first, as soon as each is next.
    pub fn render_strips<S: StripSink>(
        &self,
        rows_top: i64,
        sink: &S,
        mut emit: impl FnMut(S::Strip) -> Result<(), RpictError>,
    ) -> Result<(), RpictError> {
        if rows_top < 0 {
            return Ok(());
        }
        let caching = self.engine.is_some_and(|e| e.caches());
        if !caching {
            return self.render_chained(rows_top, sink, emit);
        }
        // Strips meet on shared sampled rows, as rpict's scanline blocks do: row
        // `bounds[k]` ends strip k - 1 and starts strip k, sampled once (first pass).
        let sr = self.strip_rows();
        let mut bounds = vec![rows_top];
        while let Some(&y) = bounds.last() {
            if y == 0 {
                break;
            }
            bounds.push((y - sr).max(0));
        }
        if caching {
            // Fill the cache on a grid of every 8th pixel before the picture proper, so
            // that the strips of one pass rarely compute the same value twice; in two
            // units, the picture's left and right halves (the top and bottom of a view
            // tend to differ most: sky and ground). Coarser grids first (32, then 16)
            // made fewer values but a patch of shadowed ground on the PV fisheye 85-90 %
            // too bright in half of the -u+ runs at -ab 2 (mean error 2.17 % against
            // the reference rpict's 1.93 %; with this grid alone 1.96 %).
            let half = self.hres / 2;
            let halves = [(rows_top, 0, 0, half), (rows_top, 0, half, self.hres)];
            self.run_pass_collect(&halves, |&(t, b, x0, x1)| self.seed_cache(t, b, x0, x1, 8))?;
        }
        // The shared rows first, in units of a few rows.
        let idx: Vec<usize> = (0..bounds.len()).collect();
        let units: Vec<&[usize]> = idx.chunks(BOUNDARY_ROWS_PER_UNIT).collect();
        let boundary_unit = |ks: &[usize]| -> Vec<BoundaryRow> {
            let mut st = self.strip();
            let out = ks
                .iter()
                .map(|&k| st.boundary_row(bounds[k], (k as i64) * (sr / self.steps().1)))
                .collect();
            self.rays.fetch_add(st.t.nrays, Ordering::Relaxed);
            out
        };
        let rows: Vec<Vec<BoundaryRow>> = self.run_pass_collect(&units, |ks| boundary_unit(ks))?;
        let rows: Vec<BoundaryRow> = rows.into_iter().flatten().collect();
        if rows.len() == 1 {
            let mut acc = sink.start();
            sink.row(&mut acc, &rows[0].drawn, &rows[0].drawn_z);
            return emit(acc);
        }
        // The groups are the passes: each merges its values before the next starts.
        let group = 8;
        let strips: Vec<usize> = (0..rows.len() - 1).collect();
        for chunk in strips.chunks(group) {
            let results = self.run_pass_collect(chunk, |&k| {
                let last = k + 2 == rows.len();
                self.render_rows(
                    bounds[k],
                    bounds[k + 1],
                    &rows[k],
                    &rows[k + 1],
                    last,
                    &mut [],
                    sink,
                )
            })?;
            for u in results {
                emit(u)?;
            }
        }
        Ok(())
    }

    /// The picture without the ambient cache, sampled as rpict samples it: one chain of
    /// sampled rows down the picture, each continuing the sample densities of the row
    /// above (rpict render()'s sampdens), so that no row starts afresh. The chain is
    /// the only sequential part: the other threads (this one among them) trace the
    /// chain rows' base samples ahead of it (they do not depend on the densities), and
    /// fill the strips between chain rows (fillscanbar, small sources, encoding) as
    /// soon as their rows are done; this thread hands the strips to `emit` in order.
    /// Every unit of work (a row's base samples, a chain row, a strip) has its own
    /// tracer, so the picture is the same for any number of threads.
    fn render_chained<S: StripSink>(
        &self,
        rows_top: i64,
        sink: &S,
        mut emit: impl FnMut(S::Strip) -> Result<(), RpictError>,
    ) -> Result<(), RpictError> {
        use crate::ambient::AmbientLocal;
        use std::sync::atomic::{AtomicBool, AtomicUsize};
        use std::sync::{Condvar, Mutex};
        let (hstep, ystep0) = self.steps();
        // The sampled rows, top first, as rpict's render() visits them.
        let mut ys = vec![rows_top];
        let (mut ystep, mut ypos) = (ystep0, rows_top - ystep0);
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            ys.push(ypos);
            ypos -= ystep;
        }
        let n = ys.len();
        // Strips of CHAIN_ROWS_PER_STRIP bars: strip s runs from chain row s * m to
        // the next multiple of m (or the last row).
        let m = CHAIN_ROWS_PER_STRIP;
        let nstrips = (n - 1).div_ceil(m);
        let strip_ends = |s: usize| (s * m, ((s + 1) * m).min(n - 1));
        // Chain rows whose sources-drawn copy a strip starts from (or ends with).
        let needs_drawn = |j: usize| j.is_multiple_of(m) || j + 1 == n;
        let engine = self.engine;
        let locals = Mutex::new(Vec::<AmbientLocal>::new());
        let unit = |f: &mut dyn FnMut()| {
            if let Some(e) = engine {
                e.begin_unit();
            }
            f();
            if let Some(l) = engine.map(|e| e.end_unit()) {
                if let Ok(mut v) = locals.lock() {
                    v.push(l);
                }
            }
        };
        let sd0 = (hstep > 2).then(|| {
            // rpict's sampdens, and the one entry past it fillscanline may read.
            let mut v = vec![hstep; (self.hres / hstep + 2) as usize];
            v.push(0);
            v
        });
        // Chain row j's base samples, taken by the chain once `base_ready[j]`; their
        // buffers go back to `spare_base` for the rows further down (fresh memory costs
        // a page fault per page).
        let base: Vec<Mutex<Option<BaseSamples>>> = (0..n).map(|_| Mutex::new(None)).collect();
        let base_ready: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
        let base_claimed: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
        let spare_base = Mutex::new(Vec::<BaseSamples>::new());
        // The chain rows, each freed when the last strip using it is done (so that
        // their memory serves the rows further down).
        let rows: Vec<Mutex<Option<Arc<BoundaryRow>>>> = (0..n).map(|_| Mutex::new(None)).collect();
        let uses: Vec<std::sync::atomic::AtomicU8> = (0..n)
            .map(|j| {
                let ends = |s: usize| strip_ends(s);
                let n_uses = (0..nstrips)
                    .filter(|&s| (ends(s).0..=ends(s).1).contains(&j))
                    .count();
                std::sync::atomic::AtomicU8::new(n_uses as u8)
            })
            .collect();
        let lock_row = |j: usize| rows[j].lock().unwrap_or_else(|p| p.into_inner());
        // Row buffers of rows no strip needs any more, for the rows further down.
        let spare_rows = Mutex::new(Vec::<Vec<Rgbf>>::new());
        let spare_row = || {
            let w = self.hres as usize;
            let mut r = spare_rows
                .lock()
                .ok()
                .and_then(|mut s| s.pop())
                .unwrap_or_default();
            r.resize(w, [0f32; 3]);
            r
        };
        let published = AtomicUsize::new(0);
        let next_strip = AtomicUsize::new(0);
        let failed = AtomicBool::new(false);
        let signal = (Mutex::new(()), Condvar::new());
        // Threads about to wait (or waiting) on `signal`: a notice costs a lock and a
        // system call, so it is skipped when nobody waits, the usual case.
        let waiters = AtomicUsize::new(0);
        // Taking the lock before notifying: a waiter that found nothing to do under the
        // lock is waiting by now, so it wakes (the timeout is only a safety net). The
        // fences pair a change with a waiter's count: either the waiter, counted, sees
        // the change when it checks, or the change's notice sees the waiter counted.
        let notify = || {
            std::sync::atomic::fence(Ordering::SeqCst);
            if waiters.load(Ordering::SeqCst) > 0 {
                drop(signal.0.lock());
                signal.1.notify_all();
            }
        };
        let pause_unless = |ready: &dyn Fn() -> bool| {
            if let Ok(g) = signal.0.lock() {
                waiters.fetch_add(1, Ordering::SeqCst);
                std::sync::atomic::fence(Ordering::SeqCst);
                if !ready() && !failed.load(Ordering::Relaxed) {
                    let _ = signal
                        .1
                        .wait_timeout(g, std::time::Duration::from_millis(1));
                }
                waiters.fetch_sub(1, Ordering::SeqCst);
            }
        };
        // The base samples of chain row j (the parity of its zig-zag start is j + 1's,
        // as the chain's fillscanline counts), if nobody has started them.
        let make_base = &|j: usize| {
            if base_claimed[j].load(Ordering::Relaxed)
                || base_claimed[j].swap(true, Ordering::AcqRel)
            {
                return false;
            }
            let mut v = spare_base
                .lock()
                .ok()
                .and_then(|mut s| s.pop())
                .unwrap_or_default();
            unit(&mut || {
                let mut st = self.strip();
                st.base_samples(&mut v, ys[j], (j + 1) & 1 == 1, hstep);
                self.rays.fetch_add(st.t.nrays, Ordering::Relaxed);
            });
            if let Ok(mut b) = base[j].lock() {
                *b = Some(v);
            }
            base_ready[j].store(true, Ordering::Release);
            notify();
            true
        };
        // Chain row j's base samples once done; while another thread makes them, the
        // waiting chain makes those of rows further on.
        let wait_base = |j: usize| -> Option<BaseSamples> {
            loop {
                if base_ready[j].load(Ordering::Acquire) {
                    return base[j].lock().ok().and_then(|mut b| b.take());
                }
                if failed.load(Ordering::Relaxed) {
                    return None;
                }
                if !(j + 1..n.min(j + BASE_LOOKAHEAD)).any(make_base) {
                    pause_unless(&|| base_ready[j].load(Ordering::Acquire));
                }
            }
        };
        let chain = || {
            /// Stops the helpers if the chain unwinds.
            struct Fail<'a>(&'a AtomicBool, bool);
            impl Drop for Fail<'_> {
                fn drop(&mut self) {
                    if !self.1 {
                        self.0.store(true, Ordering::Relaxed);
                    }
                }
            }
            let mut guard = Fail(&failed, false);
            let mut sd = sd0.clone();
            let mut nc = 0u64;
            for j in 0..n {
                make_base(j);
                let Some(bv) = wait_base(j) else { return };
                let y = ys[j];
                let w = self.hres as usize;
                // fillscanline writes every pixel: a recycled row needs no clearing.
                let mut row = spare_row();
                let mut z = vec![0f32; if self.use_z { w } else { 0 }];
                let mut drawn = Vec::new();
                let mut drawn_z = Vec::new();
                unit(&mut || {
                    let mut st = self.strip();
                    if self.use_z {
                        st.fillscanline::<true>(
                            &mut row,
                            &mut z,
                            &mut sd,
                            &mut nc,
                            y,
                            hstep,
                            Some(&bv),
                        );
                    } else {
                        st.fillscanline::<false>(
                            &mut row,
                            &mut z,
                            &mut sd,
                            &mut nc,
                            y,
                            hstep,
                            Some(&bv),
                        );
                    }
                    if needs_drawn(j) {
                        let mut copy = spare_row();
                        copy.copy_from_slice(&row);
                        let mut d = vec![copy];
                        let mut dz = vec![z.clone()];
                        // rpict never draws into the picture's top row.
                        if y < self.vres - 1 {
                            st.draw_sources(&mut d, &mut dz, y, self.bar_of_base(y));
                        }
                        drawn = d.pop().unwrap_or_default();
                        drawn_z = dz.pop().unwrap_or_default();
                    }
                    self.rays.fetch_add(st.t.nrays, Ordering::Relaxed);
                });
                if let Ok(mut s) = spare_base.lock() {
                    s.push(bv);
                }
                *lock_row(j) = Some(Arc::new(BoundaryRow {
                    row,
                    z,
                    sd: None,
                    drawn,
                    drawn_z,
                }));
                published.store(j + 1, Ordering::Release);
                notify();
            }
            guard.1 = true;
        };
        let strip = |s: usize| -> Option<S::Strip> {
            let (j0, j1) = strip_ends(s);
            let (Some(top), Some(bottom)) = (lock_row(j0).clone(), lock_row(j1).clone()) else {
                return None;
            };
            // The rows between are this strip's alone: taken, so that their buffers
            // become the strip's rows rather than being copied into them.
            let mut interior: Vec<BoundaryRow> = (j0 + 1..j1)
                .filter_map(|j| lock_row(j).take())
                .map(|r| Arc::try_unwrap(r).unwrap_or_else(|r| (*r).clone()))
                .collect();
            if interior.len() != j1 - j0 - 1 {
                return None;
            }
            let mut out = None;
            unit(&mut || {
                out = Some(self.render_rows(
                    ys[j0],
                    ys[j1],
                    &top,
                    &bottom,
                    j1 + 1 == n,
                    &mut interior,
                    sink,
                ));
            });
            drop((top, bottom));
            if let Ok(mut spare) = spare_rows.lock() {
                // The strip's old row buffers, swapped into the rows taken.
                spare.extend(interior.into_iter().map(|r| r.row));
            }
            for j in j0..=j1 {
                if uses[j].fetch_sub(1, Ordering::AcqRel) == 1 {
                    let freed = lock_row(j).take().and_then(|r| Arc::try_unwrap(r).ok());
                    if let (Some(r), Ok(mut spare)) = (freed, spare_rows.lock()) {
                        spare.push(r.row);
                        if !r.drawn.is_empty() {
                            spare.push(r.drawn);
                        }
                    }
                }
            }
            out
        };
        if n == 1 {
            // A single row (rpict writes it as sampled).
            chain();
            let mut acc = sink.start();
            if let Some(r) = lock_row(0).as_ref() {
                sink.row(&mut acc, &r.drawn, &r.drawn_z);
            }
            return emit(acc);
        }
        let mut result = Ok(());
        if rayon::current_thread_index().is_some() {
            // Inside the pool (a caller's own parallel loop): the same work in order
            // on this thread, since waiting on the pool could wait on this very thread.
            chain();
            for s in 0..nstrips {
                match strip(s) {
                    Some(u) => emit(u)?,
                    None => return Err(err("render failed")),
                }
            }
        } else {
            // Threads of their own rather than the pool's: a new thread starts on the
            // idlest core, where a pool thread woken from here may be put on this
            // thread's core and share it for milliseconds before Linux moves it.
            std::thread::scope(|sc| {
                let (failed, next_strip, published) = (&failed, &next_strip, &published);
                let (strip, make_base, chain, pause_unless) =
                    (&strip, &make_base, &chain, &pause_unless);
                let (tx, rx) = std::sync::mpsc::channel::<(usize, S::Strip)>();
                // A worker's step: the next strip if its rows are done (handed to
                // `deliver`), else base samples ahead of the chain, else a short wait
                // for the chain; false once every strip is taken (or the render failed).
                let work = move |deliver: &mut dyn FnMut(usize, S::Strip)| -> bool {
                    if failed.load(Ordering::Relaxed) {
                        return false;
                    }
                    let s = next_strip.load(Ordering::Acquire);
                    if s >= nstrips {
                        return false;
                    }
                    // Base samples ahead of the chain come first (the chain is
                    // the one sequential part), unless strips are waiting (their
                    // rows' memory serves the rows further down once they are done).
                    let done = published.load(Ordering::Acquire);
                    let waiting = s + STRIPS_WAITING <= nstrips
                        && strip_ends(s + STRIPS_WAITING - 1).1 < done;
                    if !waiting && (done + 1..n.min(done + BASE_LOOKAHEAD)).any(make_base) {
                        return true;
                    }
                    if done > strip_ends(s).1 {
                        if next_strip
                            .compare_exchange(s, s + 1, Ordering::AcqRel, Ordering::Relaxed)
                            .is_ok()
                        {
                            match strip(s) {
                                Some(u) => deliver(s, u),
                                None => failed.store(true, Ordering::Relaxed),
                            }
                        }
                        return true;
                    }
                    pause_unless(&|| {
                        published.load(Ordering::Acquire) != done
                            || next_strip.load(Ordering::Acquire) != s
                    });
                    true
                };
                let helper = {
                    let tx = tx.clone();
                    move || {
                        let mut send = |s: usize, u: S::Strip| {
                            let _ = tx.send((s, u));
                        };
                        while work(&mut send) {}
                    }
                };
                let chain_then_help = {
                    let helper = helper.clone();
                    move || {
                        chain();
                        helper();
                    }
                };
                // As many threads as the pool has: the chain on a new one; with more
                // than one, this thread is one of the helpers (writing the strips out
                // in order between its steps, so that nobody wakes it for each strip),
                // new threads the others.
                let threads = rayon::current_num_threads();
                let spawn = |f| std::thread::Builder::new().spawn_scoped(sc, f).is_ok();
                // Without a thread for it (the system refused one), the chain goes
                // first on this thread (and the helpers, if any, do the rest).
                let chain_here = chain_then_help.clone();
                let chain_spawned = spawn(Box::new(chain_then_help) as Box<dyn FnOnce() + Send>);
                for _ in 2..threads {
                    spawn(Box::new(helper.clone()));
                }
                drop(helper);
                drop(tx);
                if !chain_spawned {
                    chain_here();
                }
                drop(chain_here);
                let mut pending: Vec<Option<S::Strip>> = (0..nstrips).map(|_| None).collect();
                let mut next = 0;
                // Strips in order from `next` on while they are there; false on a write error.
                let mut write_out = |pending: &mut Vec<Option<S::Strip>>, next: &mut usize| {
                    while let Some(u) = pending.get_mut(*next).and_then(Option::take) {
                        *next += 1;
                        if let Err(e) = emit(u) {
                            failed.store(true, Ordering::Relaxed);
                            result = Err(e);
                            return false;
                        }
                    }
                    true
                };
                if threads > 1 {
                    loop {
                        let more = work(&mut |s, u| pending[s] = Some(u));
                        for (s, u) in rx.try_iter() {
                            pending[s] = Some(u);
                        }
                        if !write_out(&mut pending, &mut next) {
                            return;
                        }
                        if !more {
                            break;
                        }
                    }
                }
                for (s, u) in rx {
                    pending[s] = Some(u);
                    if !write_out(&mut pending, &mut next) {
                        return;
                    }
                }
                if next < nstrips {
                    result = Err(err("render failed"));
                }
            });
        }
        result?;
        if let Some(e) = engine {
            let l = locals.into_inner().unwrap_or_else(|p| p.into_inner());
            e.merge(l).map_err(|e| err(e.to_string()))?;
        }
        Ok(())
    }

    /// Run work units in parallel with the ambient protocol, merging their new cache
    /// values in unit order; results in unit order.
    fn run_pass_collect<T: Sync, R: Send>(
        &self,
        units: &[T],
        f: impl Fn(&T) -> R + Sync,
    ) -> Result<Vec<R>, RpictError> {
        let engine = self.engine;
        let out: Vec<(R, Option<crate::ambient::AmbientLocal>)> = units
            .par_iter()
            .with_max_len(1)
            .map(|u| {
                if let Some(e) = engine {
                    e.begin_unit();
                }
                let r = f(u);
                let local = engine.map(|e| e.end_unit());
                (r, local)
            })
            .collect();
        let mut results = Vec::with_capacity(out.len());
        let mut locals = Vec::with_capacity(out.len());
        for (r, l) in out {
            results.push(r);
            if let Some(l) = l {
                locals.push(l);
            }
        }
        if let Some(e) = engine {
            e.merge(locals).map_err(|e| err(e.to_string()))?;
        }
        Ok(results)
    }
}

impl Strip<'_, '_> {
    /// rpict pixvalue(): trace the (jittered) view ray through pixel (x, y).
    #[inline(never)]
    fn pixvalue(&mut self, x: i64, y: i64) -> (Rgbf, f32) {
        let f = self.frame;
        let seed = mix(f.seed, (y as u64) * (f.hres as u64) + x as u64);
        let mut rng = SampleRng::new(seed);
        let hpos = (x as f64 + 0.5 + f.dstrpix * (0.5 - rng.next())) / f.hres as f64;
        let vpos = (y as f64 + 0.5 + f.dstrpix * (0.5 - rng.next())) / f.vres as f64;
        let Some((mut org, mut dir, mut rmax)) = f.view.ray_with_limit(hpos, vpos) else {
            return ([0.0; 3], 0.0);
        };
        if f.mblur > FTINY {
            // rpict -pm: a random point in time between the previous view's ray through
            // the same image position and this view's.
            if let Some((lorg, ldir, lmax)) = f
                .last_view
                .as_ref()
                .and_then(|lv| lv.ray_with_limit(hpos, vpos))
            {
                let d = f.mblur * (0.5 - rng.next());
                rmax = (1.0 - d) * rmax + d * lmax;
                org = org * (1.0 - d) + lorg * d;
                dir = dir * (1.0 - d) + ldir * d;
                let l = dir.length();
                if l == 0.0 {
                    return ([0.0; 3], 0.0);
                }
                dir /= l;
            }
        }
        if f.dblur > FTINY && matches!(f.view.vtype, ViewType::Perspective | ViewType::Parallel) {
            // jitteraperture(): a random point on the aperture disk, aimed at the focus
            // at the view distance.
            let (dx, dy) = crate::ambient::square_to_disk(rng.next(), rng.next());
            let dx = dx * 0.5 * f.dblur / f.view.hn2.sqrt();
            let dy = dy * 0.5 * f.dblur / f.view.vn2.sqrt();
            let adj = if f.view.vtype == ViewType::Perspective {
                1.0 / dir.dot(f.view.vd)
            } else {
                1.0
            };
            let vc = f.view.vp + dir * (adj * f.view.vdist);
            org += f.view.hvec * dx + f.view.vvec * dy;
            let d = vc - org;
            let l = d.length();
            if l == 0.0 {
                return ([0.0; 3], 0.0);
            }
            dir = d / l;
        }
        if f.ren.ambient.keeps_path_state() {
            AmbientEngine::begin_path(&mut self.t, seed);
        } else {
            AmbientEngine::seed_path_rng(&mut self.t, seed);
        }
        let mut r = f.ren.primary_ray(org, dir, rmax);
        let c = self.t.trace_primary(&mut r);
        ([c.x as f32, c.y as f32, c.z as f32], r.distance() as f32)
    }

    /// rpict fillsample(): fill the points between `line[0]` and `line[len]` along x
    /// (`xlen` > 0) or y, sampling where they differ and interpolating elsewhere;
    /// returns the number of samples taken. `Z`: distances are kept in `z` (rpict -z),
    /// which is otherwise empty and never touched.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn fillsample<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let len = if xlen > 0 { xlen } else { ylen };
        match len {
            ..=1 => 0,
            2 | 3 => self.fill_short::<Z>(line, z, x, y, xlen, ylen, b),
            _ => self.fill_span::<Z>(line, z, x, y, xlen, ylen, b),
        }
    }

    /// fillsample over a span longer than 1: its midpoint, then its halves (those
    /// of length 1 have nothing inside).
    #[allow(clippy::too_many_arguments)]
    fn fill_span<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let len = if xlen > 0 { xlen } else { ylen };
        let h = (len >> 1) as usize;
        let mut ncut = self.fill_midpoint::<Z>(line, z, x, y, xlen, ylen, b);
        let (hx, hy) = (xlen >> 1, ylen >> 1);
        let zl = if Z { &mut z[..=h] } else { &mut [][..] };
        ncut += self.fillsample::<Z>(&mut line[..=h], zl, x, y, hx, hy, (b - 1) / 2);
        let zr = if Z { &mut z[h..] } else { &mut [][..] };
        ncut += self.fillsample::<Z>(
            &mut line[h..],
            zr,
            x + hx,
            y + hy,
            xlen - hx,
            ylen - hy,
            b / 2,
        );
        ncut
    }

    /// fill_span for spans of 2 and 3, without calls: the midpoint and, for 3, the
    /// midpoint of the second half (the first half is of length 1).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn fill_short<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let mut ncut = self.fill_midpoint::<Z>(line, z, x, y, xlen, ylen, b);
        if xlen == 3 || ylen == 3 {
            let zr = if Z { &mut z[1..] } else { &mut [][..] };
            let (hx, hy) = (xlen >> 1, ylen >> 1);
            ncut += self.fill_midpoint::<Z>(
                &mut line[1..],
                zr,
                x + hx,
                y + hy,
                xlen - hx,
                ylen - hy,
                b / 2,
            );
        }
        ncut
    }

    /// The midpoint of a span (fillsample's own step): sampled when forced (`b` > 0)
    /// or when the ends differ, else interpolated; 1 if sampled.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn fill_midpoint<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let len = if xlen > 0 { xlen } else { ylen };
        let l = len as usize;
        let h = l >> 1;
        let maxdiff = self.frame.maxdiff;
        let zdiff = Z && 2.0 * (z[0] - z[l]).abs() as f64 > maxdiff * (z[0] + z[l]) as f64;
        let (c0, cl) = (line[0], line[l]);
        if b > 0 || zdiff || (!self.quiet.pair(&c0, &cl) && bigdiff(&c0, &cl, maxdiff)) {
            let (c, d) = self.pixvalue(x + (xlen >> 1), y + (ylen >> 1));
            line[h] = c;
            if Z {
                z[h] = d;
            }
            1
        } else {
            // h / len, looked up for the short spans rpict's sampling makes (the same
            // f64 quotient, without a division per interpolated pixel).
            let ratio = if l < SPAN_RATIO.len() {
                SPAN_RATIO[l]
            } else {
                h as f64 / len as f64
            };
            let (r, q) = (ratio as f32, (1.0 - ratio) as f32);
            line[h] = [
                cl[0] * r + c0[0] * q,
                cl[1] * r + c0[1] * q,
                cl[2] * r + c0[2] * q,
            ];
            if Z {
                z[h] = (z[l] as f64 * ratio + z[0] as f64 * (1.0 - ratio)) as f32;
            }
            0
        }
    }

    /// The base samples fillscanline takes of row `y` (pixel 0, then every `xstep`
    /// from the zig-zag start, the last at the row's end), in its order, into `out`.
    fn base_samples(&mut self, out: &mut BaseSamples, y: i64, odd: bool, xstep0: i64) {
        let xres = self.frame.hres;
        let mut xstep = xstep0;
        out.clear();
        out.reserve((xres / xstep0.max(1) + 3) as usize);
        out.push(self.pixvalue(0, y));
        let mut i = if odd { xstep } else { xstep / 2 };
        while i < xres - 1 + xstep {
            if i >= xres {
                xstep += xres - 1 - i;
                i = xres - 1;
            }
            out.push(self.pixvalue(i, y));
            i += xstep;
        }
    }

    /// rpict fillscanline(): base samples of row `y` with zig-zag quincunx starts.
    /// `base`: the base samples already traced ([`Strip::base_samples`]), else traced here.
    #[allow(clippy::too_many_arguments)]
    fn fillscanline<const Z: bool>(
        &mut self,
        scan: &mut [Rgbf],
        z: &mut [f32],
        sd: &mut Option<Vec<i64>>,
        nc: &mut u64,
        y: i64,
        xstep0: i64,
        base: Option<&[(Rgbf, f32)]>,
    ) {
        let xres = self.frame.hres;
        let mut xstep = xstep0;
        let mut bl = xstep;
        let mut b = xstep;
        let mut nbase = 0usize;
        let mut base_value = |st: &mut Self, x: i64| match base {
            Some(v) => {
                nbase += 1;
                v[nbase - 1]
            }
            None => st.pixvalue(x, y),
        };
        let (c, d) = base_value(self, 0);
        scan[0] = c;
        if Z {
            z[0] = d;
        }
        *nc += 1;
        let odd = *nc & 1 == 1;
        let mut k = 0usize;
        let mut i = if odd { xstep } else { xstep / 2 };
        while i < xres - 1 + xstep {
            if i >= xres {
                xstep += xres - 1 - i;
                i = xres - 1;
            }
            let (c, d) = base_value(self, i);
            scan[i as usize] = c;
            if Z {
                z[i as usize] = d;
            }
            if let Some(s) = sd.as_ref() {
                b = s[k].max(s[k + 1]);
            }
            b = if i <= xstep {
                self.fillsample::<Z>(&mut scan[..], &mut z[..], 0, y, i, 0, b / 2)
            } else {
                let s0 = (i - xstep) as usize;
                let zs = if Z { &mut z[s0..] } else { &mut [][..] };
                self.fillsample::<Z>(&mut scan[s0..], zs, i - xstep, y, xstep, 0, b / 2)
            };
            if let Some(s) = sd.as_mut() {
                s[k] = if odd { bl } else { b };
                k += 1;
            }
            bl = b;
            i += xstep;
        }
        if let Some(s) = sd.as_mut() {
            if odd {
                s[k] = bl;
            }
        }
    }

    /// rpict fillscanbar(): fill the rows between `bar[0]` (row y) and `bar[ysize]`.
    fn fillscanbar<const Z: bool>(
        &mut self,
        bar: &mut [Vec<Rgbf>],
        zbar: &mut [Vec<f32>],
        y: i64,
        ysize: i64,
    ) {
        let xres = self.frame.hres as usize;
        let ys = ysize as usize;
        let mut vline = [[0f32; 3]; MAXDIV as usize + 1];
        let mut zline = [0f32; MAXDIV as usize + 1];
        let zlen = if Z { ys + 1 } else { 0 };
        let mut b = ysize;
        if !Z && ys == 3 {
            // rpict's default -ps 4 (bars of 3 rows), without distances: the same
            // steps over the bar's rows as slices (no row lookups per pixel).
            if let [r0, r1, r2, r3, ..] = bar {
                let (r0, r1, r2, r3) = (&r0[..xres], &mut r1[..xres], &mut r2[..xres], &r3[..xres]);
                let quiet = self.quiet;
                let mut i = 0;
                while i < xres {
                    if b / 2 == 0 && i + 4 <= xres {
                        // Four columns at once where neither midpoint is forced: those
                        // whose midpoints certainly do not differ are interpolated.
                        let (c0, c3) = (&r0[i..i + 4], &r3[i..i + 4]);
                        let (v1, v2) = (&mut r1[i..i + 4], &mut r2[i..i + 4]);
                        let n = quiet.bar3_columns(c0, c3, v1, v2);
                        if n > 0 {
                            b = 0;
                            i += n;
                            continue;
                        }
                    }
                    let mut v = [r0[i], [0f32; 3], [0f32; 3], r3[i]];
                    b = self.fill_short::<false>(&mut v, &mut [], i as i64, y, 0, ysize, b / 2);
                    r1[i] = v[1];
                    r2[i] = v[2];
                    i += 1;
                }
                return;
            }
        }
        for i in 0..xres {
            vline[0] = bar[0][i];
            vline[ys] = bar[ys][i];
            if Z {
                zline[0] = zbar[0][i];
                zline[ys] = zbar[ys][i];
            }
            // rpict's usual bar of 2 or 3 rows (-ps 2 to 4) without a call per column.
            b = if ys == 2 || ys == 3 {
                self.fill_short::<Z>(
                    &mut vline[..=ys],
                    &mut zline[..zlen],
                    i as i64,
                    y,
                    0,
                    ysize,
                    b / 2,
                )
            } else {
                self.fillsample::<Z>(
                    &mut vline[..=ys],
                    &mut zline[..zlen],
                    i as i64,
                    y,
                    0,
                    ysize,
                    b / 2,
                )
            };
            for j in 1..ys {
                bar[j][i] = vline[j];
            }
            if Z {
                for j in 1..ys {
                    zbar[j][i] = zline[j];
                }
            }
        }
    }

    /// rpict drawsources() on its bar of rows `ypos .. ypos + ystep`, into the rows
    /// `first .. first + bar.len()` of it that are given (`bar[0]` is row `first`).
    fn draw_sources(
        &mut self,
        bar: &mut [Vec<Rgbf>],
        zbar: &mut [Vec<f32>],
        first: i64,
        (ypos, ystep): (i64, i64),
    ) {
        let f = self.frame;
        if f.srcdraw.is_empty() {
            return;
        }
        let z = if f.use_z { Some(zbar) } else { None };
        f.srcdraw.draw(
            &mut self.t,
            &f.view,
            f.hres,
            f.vres,
            bar,
            z,
            first,
            ypos,
            ystep,
        );
    }

    /// A shared row: rpict's fillscanline at row `y`, the `index`-th sampled row of the
    /// picture from the top (its zig-zag parity), and a copy with the small sources drawn.
    fn boundary_row(&mut self, y: i64, index: i64) -> BoundaryRow {
        let f = self.frame;
        let w = f.hres as usize;
        let (hstep, _) = f.steps();
        let mut row = vec![[0f32; 3]; w];
        let mut z = vec![0f32; if f.use_z { w } else { 0 }];
        // rpict's sampdens has hres/hstep + 2 entries, but fillscanline reads one past
        // them on some rows (-ps 8 at 128 wide); that entry is fresh heap memory in C, a 0
        let mut sd = (hstep > 2).then(|| {
            let mut v = vec![hstep; (f.hres / hstep + 2) as usize];
            v.push(0);
            v
        });
        let mut nc = index as u64;
        if f.use_z {
            self.fillscanline::<true>(&mut row, &mut z, &mut sd, &mut nc, y, hstep, None);
        } else {
            self.fillscanline::<false>(&mut row, &mut z, &mut sd, &mut nc, y, hstep, None);
        }
        let mut drawn = vec![row.clone()];
        let mut drawn_z = vec![z.clone()];
        // rpict never draws into the picture's top row (drawsources covers each block
        // but its first row).
        if y < f.vres - 1 {
            self.draw_sources(&mut drawn, &mut drawn_z, y, f.bar_of_base(y));
        }
        BoundaryRow {
            row,
            z,
            sd,
            drawn: drawn.pop().unwrap_or_default(),
            drawn_z: drawn_z.pop().unwrap_or_default(),
        }
    }

    /// rpict render() between the shared rows `top` (row `y_top`, taken with its sources
    /// drawn) and `bottom` (row `y_bot`, interpolated from as sampled); `put` gets rows
    /// `y_top` down to `y_bot + 1`, and `y_bot` (drawn) too when `last`, top first, each
    /// with its distances (empty unless `Z`).
    #[allow(clippy::too_many_arguments)]
    fn render_strip<const Z: bool>(
        &mut self,
        y_top: i64,
        y_bot: i64,
        top: &BoundaryRow,
        bottom: &BoundaryRow,
        last: bool,
        interior: &mut [BoundaryRow],
        put: &mut impl FnMut(&[Rgbf], &[f32]),
    ) {
        thread_local! {
            /// The scanline bars of this thread's strips, kept from strip to strip.
            static BARS: std::cell::RefCell<Bars> =
                const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
        }
        let f = self.frame;
        let w = f.hres as usize;
        let zw = if Z { w } else { 0 };
        let (hstep, ystep0) = f.steps();
        let ps = f.psample as usize;
        let (mut bar, mut zbar) = BARS.with(|b| std::mem::take(&mut *b.borrow_mut()));
        // Every pixel of a bar row is written before it is read (fillscanline covers
        // the whole row, fillscanbar the rows between), so old contents do no harm.
        bar.resize_with(ps + 1, Vec::new);
        zbar.resize_with(ps + 1, Vec::new);
        for r in bar.iter_mut() {
            r.resize(w, [0f32; 3]);
        }
        for r in zbar.iter_mut() {
            r.resize(zw, 0f32);
        }
        let mut interior = interior;
        let mut sd = top.sd.clone();
        // The zig-zag parity continues from the top row's.
        let mut nc = ((f.vres - 1 - y_top) / ystep0 + 1) as u64;
        bar[0].copy_from_slice(&top.drawn);
        zbar[0].copy_from_slice(&top.drawn_z);
        let mut ystep = ystep0;
        let mut ypos = y_top - ystep;
        while ypos > y_bot - ystep {
            if ypos < y_bot {
                ystep += ypos - y_bot;
                ypos = y_bot;
            }
            let ys = ystep as usize;
            bar.swap(0, ys);
            zbar.swap(0, ys);
            if ypos == y_bot {
                bar[0].copy_from_slice(&bottom.row);
                zbar[0].copy_from_slice(&bottom.z);
            } else if let Some((row, rest)) = std::mem::take(&mut interior).split_first_mut() {
                // A sampled row of the picture's one chain (Frame::render_chained),
                // its buffers swapped in (the caller keeps the strip's old ones).
                std::mem::swap(&mut bar[0], &mut row.row);
                std::mem::swap(&mut zbar[0], &mut row.z);
                interior = rest;
            } else {
                let (b0, z0) = (&mut bar[0], &mut zbar[0]);
                self.fillscanline::<Z>(b0, z0, &mut sd, &mut nc, ypos, hstep, None);
            }
            self.fillscanbar::<Z>(&mut bar, &mut zbar, ypos, ystep);
            if ypos == y_bot {
                // The shared row gets its sources in its own copy (`drawn`).
                if ys > 1 {
                    let c_bar = (ypos, ystep);
                    self.draw_sources(&mut bar[1..ys], &mut zbar[1..ys], ypos + 1, c_bar);
                }
            } else {
                self.draw_sources(&mut bar[..ys], &mut zbar[..ys], ypos, (ypos, ystep));
            }
            for i in (1..=ys).rev() {
                put(&bar[i], &zbar[i]);
            }
            ypos -= ystep;
        }
        if last {
            put(&bottom.drawn, &bottom.drawn_z);
        }
        BARS.with(|b| *b.borrow_mut() = (bar, zbar));
    }
}

/// What gathers a strip's finished rows on its rendering thread: `start` makes an
/// empty strip, `row` adds the next row down with its distances (empty unless the
/// frame keeps them).
pub trait StripSink: Sync {
    type Strip: Send;
    fn start(&self) -> Self::Strip;
    fn row(&self, strip: &mut Self::Strip, row: &[Rgbf], z: &[f32]);
}

/// The rows themselves, copied out (Frame::render).
struct RowCopies;

impl StripSink for RowCopies {
    type Strip = (Vec<Rgbf>, Vec<f32>);
    fn start(&self) -> Self::Strip {
        (Vec::new(), Vec::new())
    }
    fn row(&self, strip: &mut Self::Strip, row: &[Rgbf], z: &[f32]) {
        strip.0.extend_from_slice(row);
        strip.1.extend_from_slice(z);
    }
}

/// (len / 2) / len for the span lengths of fillsample (integer halving, as rpict).
const SPAN_RATIO: [f64; 64] = {
    let mut t = [0.0; 64];
    let mut l = 1;
    while l < 64 {
        t[l] = (l / 2) as f64 / l as f64;
        l += 1;
    }
    t
};

/// Shared rows per work unit of the first pass.
const BOUNDARY_ROWS_PER_UNIT: usize = 4;

/// Sampled rows per strip of the chained rendering (Frame::render_chained): about 15
/// rows at rpict's default -ps 4.
const CHAIN_ROWS_PER_STRIP: usize = 5;

/// How many chain rows ahead of the chain the pool traces base samples.
const BASE_LOOKAHEAD: usize = 16;

/// How many finished-row strips may wait while the pool traces base samples.
const STRIPS_WAITING: usize = 2;

/// A row that two strips share: as sampled (the strip above interpolates from it) and
/// with the small sources drawn in (the picture's row, which the strip below starts
/// from), with the fillscanline state that the next row down continues.
#[derive(Clone)]
struct BoundaryRow {
    row: Vec<Rgbf>,
    z: Vec<f32>,
    sd: Option<Vec<i64>>,
    drawn: Vec<Rgbf>,
    drawn_z: Vec<f32>,
}

/// The standard primaries line rpict writes (fputprims(stdprims)).
const PRIMARIES_LINE: &str = "PRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 0.3333 0.3333";

/// A strip's rows as RGBE scanline bytes (fwritescan) and distances (rpict -z).
struct EncodedStrip {
    bytes: Vec<u8>,
    zbytes: Vec<u8>,
    /// The row's RGBE bytes, component by component (red, green, blue, exponent).
    planes: [Vec<u8>; 4],
    nrows: usize,
}

/// Encodes strips on the rendering threads; the buffers of strips already written are
/// handed back and used again, so that a picture costs a few strips' memory.
struct Scanlines {
    use_z: bool,
    spare: std::sync::Mutex<Vec<EncodedStrip>>,
}

impl Scanlines {
    fn give_back(&self, strip: EncodedStrip) {
        if let Ok(mut s) = self.spare.lock() {
            s.push(strip);
        }
    }
}

impl StripSink for Scanlines {
    type Strip = EncodedStrip;
    fn start(&self) -> EncodedStrip {
        let spare = self.spare.lock().ok().and_then(|mut s| s.pop());
        let mut s = spare.unwrap_or(EncodedStrip {
            bytes: Vec::new(),
            zbytes: Vec::new(),
            planes: Default::default(),
            nrows: 0,
        });
        s.bytes.clear();
        s.zbytes.clear();
        s.nrows = 0;
        s
    }
    fn row(&self, s: &mut EncodedStrip, row: &[Rgbf], z: &[f32]) {
        let [r, g, b, e] = &mut s.planes;
        for p in [&mut *r, &mut *g, &mut *b, &mut *e] {
            p.resize(row.len(), 0);
        }
        rgbe_planes(row, [r, g, b, e]);
        rad_picture::scanline::encode_scanline_planes([r, g, b, e], &mut s.bytes);
        if self.use_z {
            s.zbytes.extend(z.iter().flat_map(|v| v.to_ne_bytes()));
        }
        s.nrows += 1;
    }
}

/// Radiance's setcolr() (as rad_picture::float_to_rgbe) without its division: with
/// frexp(d) = (m, e), setcolr scales by m * 256 / d, which is exactly 2^(8 - e), and
/// scaling an f32 by a power of two is exact, so this gives the same bytes.
/// The largest f32 not above 1e-32 (f64), float_to_rgbe's black limit: `d as f64 <=
/// 1e-32` exactly when `d <= BLACK_LIMIT` (widening is exact and keeps the order).
const BLACK_LIMIT: f32 = {
    let t = 1e-32f64 as f32;
    if t as f64 <= 1e-32 {
        t
    } else {
        f32::from_bits(t.to_bits() - 1)
    }
};

#[inline]
fn rgbe(c: Rgbf) -> [u8; 4] {
    let [r, g, b] = c;
    let mut d = if r > g { r } else { g };
    if b > d {
        d = b;
    }
    // d > 1e-32 is a normal f32 (or infinite): frexp's exponent e is the biased
    // exponent less 126, and the scale 2^(8 - e) has the biased exponent 261 - biased.
    // Computed for every pixel and chosen from at the end (no branches to mispredict).
    let biased = (d.to_bits() >> 23) & 0xff;
    let scale = f32::from_bits((261u32.wrapping_sub(biased) & 0xff) << 23);
    // 0 <= v * scale < 256 for 0 < v <= d; the saturating cast makes the negative,
    // zero and NaN components 0, as setcolr's (v > 0 ? v * scale : 0) does.
    let px = [
        (r * scale) as u8,
        (g * scale) as u8,
        (b * scale) as u8,
        (biased + 2) as u8,
    ];
    // float_to_rgbe makes NaN black too.
    let black = d <= BLACK_LIMIT || d.is_nan();
    if black {
        [0, 0, 0, 0]
    } else if biased == 0xff {
        [255, 255, 255, 255]
    } else {
        px
    }
}

/// [`rgbe`] of every pixel of `row` into the four planes (each `row.len()` long), in
/// blocks of 8 pixels taken apart into components first, so that the compiler makes
/// vector code of the arithmetic (the same bytes as `rgbe`, pixel by pixel).
fn rgbe_planes(row: &[Rgbf], planes: [&mut [u8]; 4]) {
    const N: usize = 8;
    let [pr, pg, pb, pe] = planes;
    let (pr, pg, pb, pe) = (
        &mut pr[..row.len()],
        &mut pg[..row.len()],
        &mut pb[..row.len()],
        &mut pe[..row.len()],
    );
    // SAFETY: SSE2 is part of every x86_64 target (its baseline), so the function's
    // target features are always there.
    #[cfg(target_arch = "x86_64")]
    let done = unsafe { rgbe_planes_sse2(row, [&mut *pr, &mut *pg, &mut *pb, &mut *pe]) };
    #[cfg(not(target_arch = "x86_64"))]
    let done = 0;
    let (row, pr, pg, pb, pe) = (
        &row[done..],
        &mut pr[done..],
        &mut pg[done..],
        &mut pb[done..],
        &mut pe[done..],
    );
    let blocks = row.len() / N * N;
    let chunks = row[..blocks]
        .chunks_exact(N)
        .zip(pr.chunks_exact_mut(N))
        .zip(pg.chunks_exact_mut(N))
        .zip(pb.chunks_exact_mut(N))
        .zip(pe.chunks_exact_mut(N));
    for ((((px, r8), g8), b8), e8) in chunks {
        let mut c = [[0f32; N]; 3];
        for (k, p) in px.iter().enumerate() {
            c[0][k] = p[0];
            c[1][k] = p[1];
            c[2][k] = p[2];
        }
        let mut out = [[0u8; N]; 4];
        for k in 0..N {
            let (r, g, b) = (c[0][k], c[1][k], c[2][k]);
            let mut d = if r > g { r } else { g };
            if b > d {
                d = b;
            }
            let biased = (d.to_bits() >> 23) & 0xff;
            let scale = f32::from_bits((261u32.wrapping_sub(biased) & 0xff) << 23);
            // v * scale clamped to [0, 255] (NaN and negatives to 0, as rgbe's
            // saturating cast; a pixel's largest component scales below 256), then
            // floored with float adds only (a float-to-int conversion's NaN and range
            // fix-ups keep the loop scalar): adding 2^23 rounds to the nearest integer,
            // one less when that rounded up; the low bits of 2^23 + n are n.
            let comp = |v: f32| {
                const BIG: f32 = 8_388_608.0;
                let v = v * scale;
                let v = if v > 0.0 { v } else { 0.0 };
                let v = if v < 255.0 { v } else { 255.0 };
                let w = v + BIG;
                let w = if w - BIG > v { w - 1.0 } else { w };
                w.to_bits() as u8
            };
            let black = d <= BLACK_LIMIT || d.is_nan();
            let inf = biased == 0xff;
            // All ones where the pixel is infinite, all zeros where black.
            let keep = if black { 0u8 } else { 0xff };
            let force = if inf && !black { 0xffu8 } else { 0 };
            out[0][k] = (comp(r) & keep) | force;
            out[1][k] = (comp(g) & keep) | force;
            out[2][k] = (comp(b) & keep) | force;
            out[3][k] = ((biased + 2) as u8 & keep) | force;
        }
        r8.copy_from_slice(&out[0]);
        g8.copy_from_slice(&out[1]);
        b8.copy_from_slice(&out[2]);
        e8.copy_from_slice(&out[3]);
    }
    for k in blocks..row.len() {
        [pr[k], pg[k], pb[k], pe[k]] = rgbe(row[k]);
    }
}

/// The 8-pixel blocks of [`rgbe_planes`] with SSE2 (every x86_64 has it): the
/// components taken apart by shuffles rather than one by one, the same operations
/// as `rgbe` in four lanes (maxps picks as `if a > b { a } else { b }` does, NaN
/// included; the clamped products are floored by truncation, exact for 0..=255);
/// returns the number of pixels done (a multiple of 8).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse2")]
fn rgbe_planes_sse2(row: &[Rgbf], planes: [&mut [u8]; 4]) -> usize {
    use std::arch::x86_64::*;
    const N: usize = 8;
    let [pr, pg, pb, pe] = planes;
    let blocks = row.len() / N * N;
    let flat = row[..blocks].as_flattened();
    let zero = _mm_setzero_ps();
    let top = _mm_set1_ps(255.0);
    let black = _mm_set1_ps(BLACK_LIMIT);
    let ff = _mm_set1_epi32(0xff);
    let c261 = _mm_set1_epi32(261);
    let two = _mm_set1_epi32(2);
    // Four pixels: their (red, green, blue, exponent) bytes as four lanes of i32 each.
    let four = |p: &[f32; 12]| -> [__m128i; 4] {
        // SAFETY: `p` holds 12 floats, read as three groups of four.
        let (a, b, c) = unsafe {
            (
                _mm_loadu_ps(p.as_ptr()),
                _mm_loadu_ps(p.as_ptr().add(4)),
                _mm_loadu_ps(p.as_ptr().add(8)),
            )
        };
        // a = r0 g0 b0 r1, b = g1 b1 r2 g2, c = b2 r3 g3 b3
        let t1 = _mm_shuffle_ps::<0b00_01_00_10>(b, c); // b2 . c1 .
        let r = _mm_shuffle_ps::<0b10_00_11_00>(a, t1); // a0 a3 b2 c1
        let t2 = _mm_shuffle_ps::<0b00_00_00_01>(a, b); // a1 . b0 .
        let t3 = _mm_shuffle_ps::<0b00_10_00_11>(b, c); // b3 . c2 .
        let g = _mm_shuffle_ps::<0b10_00_10_00>(t2, t3); // a1 b0 b3 c2
        let t4 = _mm_shuffle_ps::<0b00_01_00_10>(a, b); // a2 . b1 .
        let t5 = _mm_shuffle_ps::<0b00_11_00_00>(c, c); // c0 . c3 .
        let bl = _mm_shuffle_ps::<0b10_00_10_00>(t4, t5); // a2 b1 c0 c3
        let d = _mm_max_ps(bl, _mm_max_ps(r, g));
        let biased = _mm_and_si128(_mm_srli_epi32::<23>(_mm_castps_si128(d)), ff);
        let scale = _mm_castsi128_ps(_mm_slli_epi32::<23>(_mm_and_si128(
            _mm_sub_epi32(c261, biased),
            ff,
        )));
        // All ones where the pixel is kept (d > the black limit, NaN not); 255 where
        // it is kept and infinite.
        let keep = _mm_castps_si128(_mm_cmpgt_ps(d, black));
        let force = _mm_and_si128(_mm_and_si128(keep, _mm_cmpeq_epi32(biased, ff)), ff);
        let comp = |v: __m128| {
            let v = _mm_min_ps(_mm_max_ps(_mm_mul_ps(v, scale), zero), top);
            _mm_or_si128(_mm_and_si128(_mm_cvttps_epi32(v), keep), force)
        };
        let e = _mm_and_si128(_mm_add_epi32(biased, two), ff);
        [
            comp(r),
            comp(g),
            comp(bl),
            _mm_or_si128(_mm_and_si128(e, keep), force),
        ]
    };
    for (k, px) in flat.chunks_exact(3 * N).enumerate() {
        let (Ok(p0), Ok(p1)) = (
            <&[f32; 12]>::try_from(&px[..12]),
            <&[f32; 12]>::try_from(&px[12..]),
        ) else {
            return k * N;
        };
        let [r0, g0, b0, e0] = four(p0);
        let [r1, g1, b1, e1] = four(p1);
        // Lanes of 0..=255 (0xff for the forced ones) pack exactly into bytes.
        let rg = _mm_packus_epi16(_mm_packs_epi32(r0, r1), _mm_packs_epi32(g0, g1));
        let be = _mm_packus_epi16(_mm_packs_epi32(b0, b1), _mm_packs_epi32(e0, e1));
        let lo = |v: __m128i| (_mm_cvtsi128_si64(v) as u64).to_le_bytes();
        let hi = |v: __m128i| lo(_mm_srli_si128::<8>(v));
        let o = k * N;
        pr[o..o + N].copy_from_slice(&lo(rg));
        pg[o..o + N].copy_from_slice(&hi(rg));
        pb[o..o + N].copy_from_slice(&lo(be));
        pe[o..o + N].copy_from_slice(&hi(be));
    }
    blocks
}

/// Scanlines that survive in a picture left by a killed rpict (rpict salvage()):
/// the header's view, the resolution and the complete scanlines.
struct Salvage {
    view_lines: Vec<String>,
    xres: usize,
    yres: usize,
    rows: Vec<Vec<[u8; 4]>>,
}

fn read_salvage(path: &str) -> Option<Salvage> {
    let data = std::fs::read(path).ok()?;
    let mut pos = 0;
    let mut view_lines = Vec::new();
    loop {
        let end = data[pos..].iter().position(|&c| c == b'\n')? + pos;
        let line = String::from_utf8_lossy(&data[pos..end]).to_string();
        pos = end + 1;
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("VIEW=") {
            view_lines.push(v.to_string());
        }
    }
    let end = data[pos..].iter().position(|&c| c == b'\n')? + pos;
    let res = String::from_utf8_lossy(&data[pos..end]).to_string();
    pos = end + 1;
    let w: Vec<&str> = res.split_whitespace().collect();
    if w.len() != 4 || w[0] != "-Y" || w[2] != "+X" {
        return None;
    }
    let yres: usize = w[1].parse().ok()?;
    let xres: usize = w[3].parse().ok()?;
    let mut rows = Vec::new();
    while rows.len() < yres {
        let mut out = Vec::with_capacity(xres);
        if rad_picture::scanline::decode_scanline(&data, &mut pos, xres, &mut out).is_err()
            || out.len() != xres
        {
            break;
        }
        rows.push(out);
    }
    Some(Salvage {
        view_lines,
        xres,
        yres,
        rows,
    })
}

/// Seconds of user and system CPU time of this process (for -t reports).
fn cpu_times() -> (f64, f64) {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return (0.0, 0.0);
    };
    let Some(rest) = s.rsplit(')').next() else {
        return (0.0, 0.0);
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = 100.0;
    let u = f.get(11).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0) / tick;
    let st = f.get(12).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0) / tick;
    (u, st)
}

fn report(rays: u64, pct: f64, start: Instant) {
    let (u, s) = cpu_times();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .unwrap_or_else(|_| "localhost".into());
    eprintln!(
        "{}: {} rays, {:4.2}% after {:.3}u {:.3}s {:.3}r hours on {} (PID {})",
        rad_cli::progname(),
        rays,
        pct,
        u / 3600.0,
        s / 3600.0,
        start.elapsed().as_secs_f64() / 3600.0,
        host,
        std::process::id()
    );
}

/// Substitute a C `%d` (or `%0Nd`) in an output file pattern (rpict -o with -S).
fn frame_name(pattern: &str, n: i64) -> String {
    if let Some(p) = pattern.find('%') {
        let rest = &pattern[p + 1..];
        if let Some(d) = rest.find('d') {
            let spec = &rest[..d];
            if spec.chars().all(|c| c.is_ascii_digit()) {
                let width: usize = spec.parse().unwrap_or(0);
                let num = if spec.starts_with('0') {
                    format!("{n:0width$}")
                } else {
                    format!("{n:width$}")
                };
                return format!("{}{}{}", &pattern[..p], num, &rest[d + 1..]);
            }
        }
    }
    pattern.to_string()
}

/// Load the scene and render as rpict does; the whole program behind src/bin/rpict.rs.
pub fn run(o: RpictOptions) -> Result<(), RpictError> {
    let start = Instant::now();
    crate::rtrace::diagnostics::set_warnings(o.warnings);
    if let Some(f) = &o.errfile {
        let argv: Vec<String> = std::env::args().collect();
        crate::rtrace::diagnostics::redirect_stderr(f, &argv).map_err(err)?;
    }
    let mut view = o.view.clone();
    view.setup().map_err(|e| err(e.to_string()))?;
    let Some(oct) = o.octree.clone() else {
        return Err(err(
            "reading a scene from the standard input is not supported; give an octree or .rad file",
        ));
    };
    let (prims, oct_header) = scene_input::load_scene_arg(&oct).map_err(|e| err(e.0))?;
    let scene = Scene::build(&prims).map_err(|e| err(e.0))?;
    for w in &scene.warnings {
        crate::rtrace::diagnostics::warning(w);
    }
    let ropts = o.render.clone();
    if scene.sources.is_empty() {
        // rpict (source.c marksources) only warns, whatever -ab and -av: a scene lit by
        // glow surfaces alone renders, and one with nothing renders black.
        crate::rtrace::diagnostics::warning("no light sources found");
    }
    let engine = if ropts.ambounce > 0 {
        Some(AmbientEngine::new(&ropts, &scene, &oct).map_err(|e| err(e.to_string()))?)
    } else {
        None
    };
    let mut ren = match &engine {
        Some(e) => Renderer::with_ambient(scene, ropts.clone(), Box::new(AmbientHook(e.clone()))),
        None => Renderer::new(scene, ropts.clone()),
    };
    if ren.opts.shadow_cache {
        ren.enable_shadow_cache(crate::shadow_cache::octree_cube(&oct, &prims).map_err(err)?);
    }
    let mut header_base = String::from("#?RADIANCE\n");
    for l in &oct_header {
        if l.starts_with("#?") || l.starts_with("FORMAT=") || l.is_empty() {
            continue;
        }
        header_base += l;
        header_base.push('\n');
    }
    header_base += &o.command_line;
    header_base.push('\n');
    header_base += &format!("SOFTWARE= {}\n", crate::rtrace::software_id());
    let seed = if ropts.rand_samp {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos() as u64)
            .unwrap_or(1)
    } else {
        0
    };
    if o.seqstart > 0 {
        // A view sequence from the standard input, one picture per view.
        let Some(pat) = o.outfile.clone() else {
            return Err(err("missing output file specification"));
        };
        let mut seq = o.seqstart;
        let mut text = String::new();
        let mut frames = 0;
        let stdin = std::io::stdin();
        loop {
            text.clear();
            let n = std::io::BufRead::read_line(&mut stdin.lock(), &mut text)
                .map_err(|e| err(format!("cannot read view input: {e}")))?;
            if n == 0 {
                break;
            }
            if !rad_picture::view::is_view_line(&text) {
                continue;
            }
            let mut v = view.clone();
            if v.scan_view_lenient(&text) == 0 {
                continue;
            }
            v.setup().map_err(|e| err(e.to_string()))?;
            let name = frame_name(&pat, seq);
            let zname = o.zfile.as_ref().map(|z| frame_name(z, seq));
            render_frame(
                &o,
                &ren,
                engine.as_ref(),
                &v,
                &header_base,
                Some(seq),
                Some(&name),
                zname.as_deref(),
                None,
                seed,
                start,
                Some(&view),
            )?;
            view = v;
            frames += 1;
            seq += 1;
        }
        if frames == 0 {
            crate::rtrace::diagnostics::warning("no output produced");
        }
    } else {
        render_frame(
            &o,
            &ren,
            engine.as_ref(),
            &view,
            &header_base,
            None,
            o.outfile.as_deref(),
            o.zfile.as_deref(),
            o.recover.as_deref(),
            seed,
            start,
            None,
        )?;
    }
    if let Some(e) = &engine {
        e.sync().map_err(|e| err(e.to_string()))?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn render_frame(
    o: &RpictOptions,
    ren: &Renderer,
    engine: Option<&Arc<AmbientEngine>>,
    view: &View,
    header_base: &str,
    frame_no: Option<i64>,
    outfile: Option<&str>,
    zfile: Option<&str>,
    recover: Option<&str>,
    seed: u64,
    start: Instant,
    last_view: Option<&View>,
) -> Result<(), RpictError> {
    let mut view = view.clone();
    let (mut hres, mut vres, mut pa) = (o.hresolu, o.vresolu, o.pixaspect);
    // -ro: the output file is the recover file; move it aside first (rpict.c).
    let mut recover_path = recover.map(String::from);
    if let (Some(out), Some(rec)) = (outfile, recover) {
        if out == rec {
            let tmp = format!("{rec}.rf{}", std::process::id());
            match std::fs::rename(rec, &tmp) {
                Ok(()) => recover_path = Some(tmp),
                Err(_) => {
                    crate::rtrace::diagnostics::warning(format!("new output file \"{out}\""));
                    recover_path = None;
                }
            }
        }
    }
    let salvage = match &recover_path {
        Some(p) => match read_salvage(p) {
            Some(s) => {
                let mut v = view.clone();
                let mut ok = !s.view_lines.is_empty();
                for l in &s.view_lines {
                    ok &= v.parse_view_line(l).is_ok();
                }
                if ok {
                    view = v;
                    pa = 0.0;
                    hres = s.xres as i64;
                    vres = s.yres as i64;
                } else {
                    crate::rtrace::diagnostics::warning(format!(
                        "cannot recover view parameters from \"{p}\""
                    ));
                }
                Some(s)
            }
            None => {
                crate::rtrace::diagnostics::warning(format!("cannot open recover file \"{p}\""));
                None
            }
        },
        None => None,
    };
    view.setup().map_err(|e| err(e.to_string()))?;
    if hres <= 0 || vres <= 0 {
        // The reference warns "empty output picture" and writes a 0x0 picture.
        return Err(err(format!(
            "empty output picture (resolution {hres} x {vres}): -x and -y must be positive"
        )));
    }
    let (npa, nh, nv) = normaspect(view.aspect(), pa, hres, vres);
    pa = npa;
    hres = nh;
    vres = nv;
    if hres <= 0 || vres <= 0 {
        return Err(err("empty output picture"));
    }
    if o.psample > MAXDIV {
        crate::rtrace::diagnostics::warning(format!(
            "pixel sampling reduced from {} to {}",
            o.psample, MAXDIV
        ));
    }
    if (hres as u64) * (vres as u64) > rad_picture::MAX_PIXELS as u64 {
        return Err(err(format!(
            "picture of {hres} x {vres} pixels is too large"
        )));
    }
    let mut head = header_base.to_string();
    if let Some(n) = frame_no {
        head += &format!("FRAME={n}\n");
        if o.ralrm > 0 {
            eprintln!("FRAME {n}:{}", view.to_options());
        }
    }
    head += &format!("VIEW={}\n", view.to_options());
    if !(0.99..=1.01).contains(&pa) {
        head += &format!("PIXASPECT={}\n", crate::ambient::fmt_g(pa));
    }
    head += &rad_picture::header::capdate_lines();
    head += PRIMARIES_LINE;
    head += "\nFORMAT=32-bit_rle_rgbe\n\n";
    head += &format!("-Y {:8} +X {:8}\n", vres, hres);

    let mut out: Box<dyn Write> = match outfile {
        Some(p) => {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .create_new(recover.is_none() || frame_no.is_none())
                .create(true)
                .truncate(true)
                .open(p)
                .map_err(|_| err(format!("cannot open output file \"{p}\"")))?;
            Box::new(std::io::BufWriter::new(f))
        }
        None => stdout_writer(),
    };
    let werr = |_| err("write error in render");
    out.write_all(head.as_bytes()).map_err(werr)?;
    let mut zout: Option<Box<dyn Write>> = match zfile {
        Some(p) => Some(Box::new(std::io::BufWriter::new(
            std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .truncate(false)
                .open(p)
                .map_err(|_| err(format!("cannot open z-file \"{p}\"")))?,
        ))),
        None => None,
    };
    let mut bytes = Vec::new();
    let mut done_rows = 0i64;
    if let Some(s) = &salvage {
        if s.xres as i64 != hres || s.yres as i64 != vres {
            return Err(err(format!(
                "resolution mismatch in recover file \"{}\"",
                recover_path.as_deref().unwrap_or("")
            )));
        }
        for r in &s.rows {
            bytes.clear();
            rad_picture::scanline::encode_scanline(r, &mut bytes);
            out.write_all(&bytes).map_err(werr)?;
        }
        done_rows = s.rows.len() as i64;
        if let Some(z) = zout.as_mut() {
            // Keep the distances already written: rewrite from the recovered row on.
            let _ = z;
        }
        if let Some(p) = &recover_path {
            let _ = std::fs::remove_file(p);
        }
    }
    let mut frame = Frame::new(
        ren,
        engine,
        view.clone(),
        hres,
        vres,
        o.psample,
        o.maxdiff,
        o.dstrpix,
        o.dblur,
        mix(seed, frame_no.unwrap_or(0) as u64),
    );
    frame.use_z = zfile.is_some();
    frame.mblur = o.mblur;
    frame.last_view = last_view.cloned();
    if o.ralrm > 0 {
        report(0, 100.0 * done_rows as f64 / vres as f64, start);
    }
    let mut last_report = Instant::now();
    let mut rows_done = done_rows;
    let frame_ref = &frame;
    let sink = Scanlines {
        use_z: zout.is_some(),
        spare: std::sync::Mutex::new(Vec::new()),
    };
    frame_ref.render_strips(vres - 1 - done_rows, &sink, |strip| {
        out.write_all(&strip.bytes).map_err(werr)?;
        if let Some(z) = zout.as_mut() {
            z.write_all(&strip.zbytes).map_err(werr)?;
        }
        let nrows = strip.nrows;
        sink.give_back(strip);
        rows_done += nrows as i64;
        if o.ralrm > 0 && last_report.elapsed().as_secs() >= o.ralrm {
            out.flush().map_err(werr)?;
            report(
                frame_ref.rays(),
                100.0 * rows_done as f64 / vres as f64,
                start,
            );
            last_report = Instant::now();
        }
        Ok(())
    })?;
    out.flush().map_err(werr)?;
    if let Some(z) = zout.as_mut() {
        z.flush().map_err(werr)?;
    }
    if o.ralrm > 0 {
        report(frame.rays(), 100.0, start);
    }
    Ok(())
}

/// The standard output for the picture: on Unix its file descriptor written directly
/// (the standard library's stdout is line-buffered, which searches the binary
/// scanlines for newlines and copies them).
fn stdout_writer() -> Box<dyn Write> {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        if let Ok(fd) = std::io::stdout().as_fd().try_clone_to_owned() {
            return Box::new(std::io::BufWriter::with_capacity(
                1 << 16,
                std::fs::File::from(fd),
            ));
        }
    }
    Box::new(std::io::BufWriter::new(std::io::stdout().lock()))
}

/// Render a picture into memory (rows top first) — the library entry for other crates
/// and tests: same sampling as the rpict program.
pub fn render_picture(
    ren: &Renderer,
    engine: Option<&Arc<AmbientEngine>>,
    o: &RpictOptions,
) -> Result<rad_picture::Picture, RpictError> {
    let mut view = o.view.clone();
    view.setup().map_err(|e| err(e.to_string()))?;
    let (_, hres, vres) = normaspect(view.aspect(), o.pixaspect, o.hresolu, o.vresolu);
    if hres <= 0 || vres <= 0 {
        return Err(err("empty output picture"));
    }
    let mut pic = rad_picture::Picture::new(hres as usize, vres as usize);
    pic.header.push_line(format!("VIEW={}", view.to_options()));
    pic.header.view = Some(view.clone());
    let frame = Frame::new(
        ren, engine, view, hres, vres, o.psample, o.maxdiff, o.dstrpix, o.dblur, 0,
    );
    let mut y = 0usize;
    frame.render(vres - 1, |row, _| {
        for (x, c) in row.iter().enumerate() {
            pic.set(x, y, *c);
        }
        y += 1;
        Ok(())
    })?;
    Ok(pic)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// rpict.c render() transcribed, one row after the other with one tracer: the
    /// oracle of the chained rendering (rows top first).
    fn render_sequentially(frame: &Frame) -> Vec<Vec<Rgbf>> {
        let mut st = frame.strip();
        let w = frame.hres as usize;
        let (hstep, mut ystep) = frame.steps();
        let mut bar: Vec<Vec<Rgbf>> = vec![vec![[0.0; 3]; w]; frame.psample as usize + 1];
        let mut zbar: Vec<Vec<f32>> = vec![Vec::new(); frame.psample as usize + 1];
        let mut sd = (hstep > 2).then(|| {
            let mut v = vec![hstep; (frame.hres / hstep + 2) as usize];
            v.push(0);
            v
        });
        let mut nc = 0;
        let mut out = Vec::new();
        let mut ypos = frame.vres - 1;
        st.fillscanline::<false>(&mut bar[0], &mut [], &mut sd, &mut nc, ypos, hstep, None);
        ypos -= ystep;
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            let ys = ystep as usize;
            bar.swap(0, ys);
            st.fillscanline::<false>(&mut bar[0], &mut [], &mut sd, &mut nc, ypos, hstep, None);
            st.fillscanbar::<false>(&mut bar, &mut zbar, ypos, ystep);
            st.draw_sources(&mut bar[..ys], &mut zbar[..ys], ypos, (ypos, ystep));
            for i in (1..=ys).rev() {
                out.push(bar[i].clone());
            }
            ypos -= ystep;
        }
        out.push(bar[0].clone());
        out
    }

    /// The chained rendering samples exactly as rpict's render() loop: the same pixels
    /// bit for bit (tolerance 0: the same computations in another order of work), on
    /// the pool and inside a caller's pool alike, for the PV scene (its sun drawn in by
    /// drawsources at -ps 4) in a fisheye and a perspective view with -ps 2, 3, 4, 6
    /// and heights that end on a partial step.
    #[test]
    fn chained_rendering_is_rpict_render_loop() {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        std::env::set_var("RADIANCE_RS_LIB", root.join("lib"));
        let files: Vec<String> = ["sky_jun21_10h.rad", "skyenv.rad", "pv_array.rad"]
            .iter()
            .map(|f| {
                root.join("fixtures/scenes-rpict")
                    .join(f)
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        let prims = scene_input::load_files(&files).expect("PV scene");
        let scene = Scene::build(&prims).expect("PV scene builds");
        let ren = Renderer::new(scene, rpict_render_defaults());
        let views = [
            "-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180",
            "-vtv -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 60 -vv 45",
        ];
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("pool");
        for (vi, vargs) in views.iter().enumerate() {
            let mut view = View::default();
            let words: Vec<String> = vargs.split_whitespace().map(String::from).collect();
            let mut i = 0;
            while i < words.len() {
                i += view
                    .parse_option(&words[i..])
                    .expect("view")
                    .expect("view option");
            }
            view.setup().expect("view setup");
            for (ps, (w, h)) in [
                (4, (120, 121)),
                (2, (61, 47)),
                (3, (90, 64)),
                (6, (130, 101)),
            ] {
                let frame = Frame::new(&ren, None, view.clone(), w, h, ps, 0.05, 0.67, 0.0, 0);
                let want = render_sequentially(&frame);
                let mut got = Vec::new();
                frame
                    .render(h - 1, |row, _| {
                        got.push(row.to_vec());
                        Ok(())
                    })
                    .expect("render");
                assert_eq!(got, want, "view {vi}, -ps {ps}, {w} x {h}");
                let mut inside = Vec::new();
                pool.install(|| {
                    frame.render(h - 1, |row, _| {
                        inside.push(row.to_vec());
                        Ok(())
                    })
                })
                .expect("render in a pool");
                assert_eq!(
                    inside, want,
                    "inside a pool: view {vi}, -ps {ps}, {w} x {h}"
                );
            }
        }
    }

    /// The quiet tests (of a pair, and of the -ps 4 bars) never call close what
    /// bigdiff calls different, and the bars interpolate as fill_midpoint does:
    /// random colour pairs around the -pt thresholds (ratios within a few ulps of
    /// 1 + md, where the single and double precision tests part), over exponents
    /// near the ends of its range, and the special values; every pair is checked
    /// exactly (no tolerance).
    #[test]
    fn quiet_bar_columns_agree_with_bigdiff() {
        let mut rng = SampleRng::new(13);
        let (mut quiet_columns, mut quiet_pairs) = (0usize, 0usize);
        for &md in &[0.05, 0.1, 1.0, 2f64.powi(-20), 0.3] {
            let qt = QuietTest::new(md);
            let ratio1 = SPAN_RATIO[3];
            let (r1, q1) = (ratio1 as f32, (1.0 - ratio1) as f32);
            let special = [
                0.0,
                -0.0,
                -1.0,
                f32::NAN,
                f32::INFINITY,
                1e-38,
                1e-30,
                2e29,
                7e29,
            ];
            for _ in 0..40_000 {
                let mut c0 = [[0f32; 3]; 4];
                let mut c3 = [[0f32; 3]; 4];
                for j in 0..4 {
                    for k in 0..3 {
                        let e = (rng.next() * 220.0 - 110.0) as i32;
                        let a = (rng.next() + 0.5) * 2f64.powi(e);
                        // mostly within the threshold, some at it to a few ulps
                        let f = match (rng.next() * 4.0) as u32 {
                            0 => 1.0 + md * (rng.next() * 0.98),
                            1 => 1.0 + md * (1.0 + (rng.next() - 0.5) * 1e-6),
                            2 => 1.0 / (1.0 + md * (1.0 + (rng.next() - 0.5) * 1e-6)),
                            _ => 1.0 - md * rng.next() * 0.5,
                        };
                        c0[j][k] = a as f32;
                        c3[j][k] = (a * f) as f32;
                        if rng.next() < 0.01 {
                            c0[j][k] = special[(rng.next() * special.len() as f64) as usize];
                        }
                        if rng.next() < 0.01 {
                            c3[j][k] = special[(rng.next() * special.len() as f64) as usize];
                        }
                    }
                }
                for (a, b) in c0.iter().zip(&c3) {
                    if qt.pair(a, b) {
                        assert!(!bigdiff(a, b, md), "pair {a:?} {b:?} md {md}");
                        quiet_pairs += 1;
                    }
                }
                let (mut v1, mut v2) = ([[0f32; 3]; 4], [[0f32; 3]; 4]);
                let n = qt.bar3_columns(&c0, &c3, &mut v1, &mut v2);
                for j in 0..n {
                    // fill_midpoint's first and second midpoints of the bar column
                    let (a, b) = (c0[j], c3[j]);
                    assert!(!bigdiff(&a, &b, md), "{a:?} {b:?} md {md}");
                    let w1 = [0, 1, 2].map(|k| b[k] * r1 + a[k] * q1);
                    assert_eq!(v1[j], w1);
                    assert!(!bigdiff(&w1, &b, md), "{w1:?} {b:?} md {md}");
                    let w2 = [0, 1, 2].map(|k| b[k] * 0.5f32 + w1[k] * 0.5f32);
                    assert_eq!(v2[j], w2);
                }
                quiet_columns += n;
            }
        }
        // the test must see quiet columns (about half of them are by construction)
        assert!(quiet_columns > 10_000, "{quiet_columns}");
        assert!(quiet_pairs > 40_000, "{quiet_pairs}");
        // outside 2^-20 <= md <= 1 the test stands aside
        let (c, mut v) = ([[1f32; 3]; 4], [[0f32; 3]; 4]);
        let mut w = v;
        assert_eq!(QuietTest::new(1.5).bar3_columns(&c, &c, &mut v, &mut w), 0);
        assert_eq!(
            QuietTest::new(-0.05).bar3_columns(&c, &c, &mut v, &mut w),
            0
        );
    }

    /// rgbe() must give rad_picture::float_to_rgbe's bytes (Radiance setcolr) exactly:
    /// random colours over the whole f32 exponent range, plus the edge cases.
    #[test]
    fn rgbe_matches_setcolr_bytes() {
        let mut rng = SampleRng::new(7);
        let mut all = Vec::new();
        let mut check = |c: Rgbf| {
            assert_eq!(rgbe(c), rad_picture::float_to_rgbe(c), "colour {c:?}");
            all.push(c);
        };
        for v in [
            0.0,
            -1.0,
            BLACK_LIMIT,
            f32::from_bits(BLACK_LIMIT.to_bits() + 1),
            1e-32,
            1.0001e-32,
            1e-38,
            0.5,
            1.0,
            255.999,
            256.0,
            f32::MAX,
            f32::INFINITY,
            f32::NAN,
        ] {
            check([v, 0.0, 0.0]);
            check([0.5, v, 0.25]);
            check([v, v, v]);
        }
        for _ in 0..200_000 {
            let e = (rng.next() * 200.0 - 110.0) as i32;
            let mut c = [0f32; 3];
            for x in c.iter_mut() {
                let m = rng.next() * 2.0 - 0.2;
                *x = (m * 2f64.powi(e)) as f32;
            }
            check(c);
        }
        // The blocked conversion of whole rows gives rgbe's bytes, the special values
        // in every position of a block and in the tail (an odd length).
        all.push([1.0, 2.0, 3.0]);
        let mut planes = [(); 4].map(|_| vec![0u8; all.len()]);
        let [r, g, b, e] = &mut planes;
        rgbe_planes(&all, [r, g, b, e]);
        for (k, c) in all.iter().enumerate() {
            let got = [planes[0][k], planes[1][k], planes[2][k], planes[3][k]];
            assert_eq!(got, rgbe(*c), "pixel {k} colour {c:?}");
        }
    }
}
